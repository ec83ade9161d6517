#!/usr/bin/env node
// panowalk: the command line of PanoWalk. Each command is a module in tools/commands/ that exports
// `usage` (one line) and `run(args)`; bad input exits 2 with `file:line: reason`.

import { readdirSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { LogError } from "../web/src/log.js";

const dir = join(dirname(fileURLToPath(import.meta.url)), "commands");
const commands = readdirSync(dir).filter((f) => f.endsWith(".js")).map((f) => f.slice(0, -3)).sort();

/** Thrown by commands for a wrong command line (exit 1). */
export class UsageError extends Error {}

async function usage(message) {
  if (message) console.error(`panowalk: ${message}`);
  console.error("usage:");
  for (const c of commands) console.error(`  panowalk ${(await import(join(dir, `${c}.js`))).usage}`);
  console.error("Logs are DeviceMotion logs (../shared/LOG_FORMAT.md), .jsonl or .jsonl.gz.\nExit codes: 0 ok, 1 usage, 2 bad input (file:line: reason).");
  process.exit(1);
}

const [command, ...args] = process.argv.slice(2);
if (!command || command === "-h" || command === "--help") await usage();
if (!commands.includes(command)) await usage(`unknown command ${command}`);
try {
  const mod = await import(join(dir, `${command}.js`));
  await mod.run(args);
} catch (e) {
  if (e instanceof LogError) {
    console.error(`panowalk: ${e.message}`);
    process.exit(2);
  }
  if (e.code === "ENOENT" || e.code === "EISDIR") {
    console.error(`panowalk: ${e.path}: ${e.code === "ENOENT" ? "no such file" : "is a directory"}`);
    process.exit(2);
  }
  if (e.code?.startsWith?.("ERR_PARSE_ARGS") || e.name === "UsageError") {
    console.error(`panowalk ${command}: ${e.message}`);
    console.error(`usage: panowalk ${(await import(join(dir, `${command}.js`))).usage}`);
    process.exit(1);
  }
  console.error(e);
  process.exit(1);
}
