// `panowalk replay`: JSON Lines of estimates (header, then one line per motion event) and a summary.

import { createWriteStream } from "node:fs";
import { replayLog } from "../replay.js";
import { parseArgs } from "node:util";
import { FLAG_REST } from "../core.js";
import { CORE_OPTIONS, coreOptions, UsageError } from "../cli-options.js";

export const usage = "replay <log> [--method gyro|static|seed|fused] [--no-heading-aid] [--accel-sign auto|1|-1] [--out <file>]";

export async function run(args) {
  const { values, positionals } = parseArgs({ args, options: { ...CORE_OPTIONS, out: { type: "string" } }, allowPositionals: true });
  if (positionals.length !== 1) throw new UsageError("replay takes one log");
  const { methods, headingAid, accelSign } = coreOptions(values);
  return replayCommand(positionals[0], { method: methods[0], headingAid, accelSign, out: values.out });
}

const round = (x, digits) => Number(x.toFixed(digits));

export async function replayCommand(file, { method, headingAid, accelSign, out }) {
  const r = await replayLog(file, { method, headingAid, accelSign });
  const sink = out ? createWriteStream(out) : process.stdout;
  const write = (obj) => sink.write(JSON.stringify(obj) + "\n");
  write({ type: "header", format: "panowalk-estimates", version: 1, source: file, method, headingAid, stride: r.stride });
  const { times, estimates: e, stride } = r;
  for (let i = 0; i < times.length; i++) {
    const o = i * stride;
    write({
      type: "estimate",
      t: times[i],
      q: [round(e[o], 9), round(e[o + 1], 9), round(e[o + 2], 9), round(e[o + 3], 9)],
      bias: [round(e[o + 4], 7), round(e[o + 5], 7), round(e[o + 6], 7)],
      rest: (e[o + 7] & FLAG_REST) !== 0,
    });
  }
  if (out) await new Promise((resolve) => sink.end(resolve));
  const last = (times.length - 1) * stride;
  const deg = (x) => ((x * 180) / Math.PI).toFixed(2);
  const summary = [
    `${file}: ${times.length} motion events, method ${method}${method === "fused" ? `, heading aid ${headingAid ? "on" : "off"}` : ""}`,
    `  ignored ${r.counters.ignored}, clipped ${r.counters.clipped}, gaps ${r.counters.gaps}, heading references ${r.counters.headingRefs}, accel sign ${r.accelSign > 0 ? "+1" : "-1"}`,
    times.length ? `  final bias [${deg(e[last + 4])}, ${deg(e[last + 5])}, ${deg(e[last + 6])}] deg/s` : "",
    Object.keys(r.skipped).length ? `  skipped unknown types: ${JSON.stringify(r.skipped)}` : "",
  ].filter(Boolean);
  console.error(summary.join("\n"));
}
