// Oxford step counts for variants of the step parameters, split into halves to tune on one and check
// on the other (issue 16, docs/STEPS-NOTES.md §13).
//
//   node tools/research/steps-sweep.js [--rate 60|native] [--offsets 0,4,8,12,16] [--files] [variant]...
//
// A variant is name=value[,name=value]... of StepParams (none, or "base": the defaults). Per variant:
// the mean absolute count error (%) over the offsets (ms, the input started later, as `panowalk steps
// --offsets`), overall and for the hand files; by subject, Jamie (24 files) against Carmelo and
// Dario (24; the held-out half of §3); by file order, the _1 files against the _2 files; and the
// detected steps that match no true step and the true steps missed (±0.3 s, one to one, nearest
// pairs first), summed over the offsets. --files adds each file's counts per offset.

import { readdirSync } from "node:fs";
import { basename } from "node:path";
import { parseArgs } from "node:util";
import { detectSteps, motionRows } from "../commands/steps.js";
import { dropStart } from "../step-scores.js";
import { readStepLog } from "../lib/log-arrays.js";
import { mean } from "../lib/stats.js";

const DIR = new URL("../../../shared/datasets/steps/", import.meta.url).pathname;
const MATCH_S = 0.3;

const { values, positionals } = parseArgs({
  options: {
    rate: { type: "string", default: "60" },
    offsets: { type: "string", default: "0,4,8,12,16" },
    files: { type: "boolean", default: false },
  },
  allowPositionals: true,
});
const hz = values.rate === "native" ? 0 : Number(values.rate);
const offsets = values.offsets.split(",").map((ms) => Number(ms) / 1000);
if (!(hz === 0 || (hz >= 10 && hz <= 1000)) || offsets.some((o) => !(o >= 0 && o < 1))) {
  console.error("usage: steps-sweep.js [--rate 60|native] [--offsets ms,ms,...] [--files] [name=value,...]...");
  process.exit(1);
}
/** "name=value,name=value" → {name: value}; "base" or "" → the defaults. */
function paramsOf(v) {
  if (v === "base" || v === "") return {};
  return Object.fromEntries(v.split(",").map((kv) => kv.split("=")).map(([k, x]) => [k, Number(x)]));
}
const variants = (positionals.length ? positionals : ["base"]).map((v) => ({ label: v, params: paramsOf(v) }));

const logs = [];
for (const f of readdirSync(DIR).filter((f) => f.endsWith(".jsonl.gz")).sort()) {
  const log = await readStepLog(`${DIR}${f}`);
  logs.push({
    name: basename(f, ".jsonl.gz"),
    hand: log.header.position === "hand",
    jamie: log.header.subject === "Jamie",
    first: /_1$/.test(basename(f, ".jsonl.gz")),
    truth: log.truth,
    rows: offsets.map((o) => motionRows(dropStart(log, o), hz)),
  });
}

/** {extra, missed}: detected steps without a true step within MATCH_S and true steps without one. */
function matched(det, truth) {
  const pairs = [];
  let j0 = 0;
  for (let i = 0; i < det.length; i++) {
    while (j0 < truth.length && truth[j0] < det[i] - MATCH_S) j0++;
    for (let j = j0; j < truth.length && truth[j] <= det[i] + MATCH_S; j++) {
      pairs.push([Math.abs(det[i] - truth[j]), i, j]);
    }
  }
  pairs.sort((a, b) => a[0] - b[0]);
  const [d, t] = [new Set(), new Set()];
  for (const [, i, j] of pairs) {
    if (!d.has(i) && !t.has(j)) d.add(i), t.add(j);
  }
  return { extra: det.length - d.size, missed: truth.length - t.size };
}

for (const { label, params } of variants) {
  const files = logs.map((l) => {
    const runs = l.rows.map((rows) => {
      const det = detectSteps(rows, params);
      const err = (Math.abs(det.length - l.truth.length) / l.truth.length) * 100;
      return { count: det.length, err, ...matched(det, l.truth) };
    });
    const sum = (k) => runs.reduce((s, r) => s + r[k], 0);
    const counts = runs.map((r) => r.count);
    return { ...l, counts, err: mean(runs.map((r) => r.err)), extra: sum("extra"), missed: sum("missed") };
  });
  const mae = (of) => mean(files.filter(of).map((f) => f.err)).toFixed(3);
  const halves = (of) => `${mae(of)} / ${mae((f) => of(f) && f.hand)}`;
  const sum = (k) => files.reduce((s, f) => s + f[k], 0);
  console.log(`${label}`);
  const bySubject = `Jamie ${halves((f) => f.jamie)}   Carmelo+Dario ${halves((f) => !f.jamie)}`;
  console.log(`  all ${halves(() => true)}   ${bySubject}   (overall / hand)`);
  const byOrder = `_1 ${mae((f) => f.first)}   _2 ${mae((f) => !f.first)}`;
  console.log(`  ${byOrder}   extra ${sum("extra")}   missed ${sum("missed")}`);
  if (values.files) {
    for (const f of files) {
      const counts = f.counts.join(" ");
      console.log(`    ${f.name.padEnd(42)} ${String(f.truth.length).padStart(4)}  ${counts}  ${f.err.toFixed(2)}`);
    }
  }
}
