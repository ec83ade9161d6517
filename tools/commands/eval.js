// `panowalk eval`: drift, inclination and heading errors against the logs' truth, per file and median.

import { basename } from "node:path";
import { replayLog } from "../replay.js";
import { parseArgs } from "node:util";
import { evaluate, median } from "../eval.js";
import { CORE_OPTIONS, coreOptions, UsageError } from "../cli-options.js";

export const usage = "eval <log>... [--method gyro|static|seed|fused|all] [--no-heading-aid] [--json]";

export async function run(args) {
  const { values, positionals } = parseArgs({ args, options: { ...CORE_OPTIONS, json: { type: "boolean", default: false } }, allowPositionals: true });
  if (positionals.length === 0) throw new UsageError("eval takes one or more logs");
  return evalCommand(positionals, { ...coreOptions(values, { allowAll: true }), json: values.json });
}

const f = (x) => (Number.isFinite(x) ? x.toFixed(2).padStart(7) : "      -");

export async function evalCommand(files, { methods, headingAid, accelSign, json }) {
  const rows = [];
  for (const file of files) {
    for (const method of methods) {
      const m = evaluate(await replayLog(file, { method, headingAid, accelSign }));
      rows.push({ file, method, ...(m ? { ...m, series: undefined } : { n: 0 }) });
    }
  }
  if (json) {
    console.log(JSON.stringify(rows));
    return rows;
  }
  console.log(`${"file".padEnd(44)} ${"method".padEnd(7)} drift_rmse drift_max incl_rmse head_rmse      n   (degrees)`);
  for (const r of rows) {
    console.log(`${basename(r.file).padEnd(44)} ${r.method.padEnd(7)}    ${f(r.driftRmse)}   ${f(r.driftMax)}   ${f(r.inclinationRmse)}   ${f(r.headingRmse)} ${String(r.n).padStart(6)}`);
  }
  if (files.length > 1) {
    for (const method of methods) {
      const mine = rows.filter((r) => r.method === method && r.n > 0);
      console.log(`${`median of ${mine.length} files`.padEnd(44)} ${method.padEnd(7)}    ${f(median(mine.map((r) => r.driftRmse)))}   ${f(median(mine.map((r) => r.driftMax)))}   ${f(median(mine.map((r) => r.inclinationRmse)))}   ${f(median(mine.map((r) => r.headingRmse)))}`);
    }
  }
  return rows;
}
