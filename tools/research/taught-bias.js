// The bias fused learns on a gyro, clean and timing-degraded (tools/accuracy/degrade.js, seed 1):
// the median |b| over each file's second half, °/s. On a calibrated gyro anything but ~0 is taught
// by the tilt corrections (issue 16, item 2: jank must not teach a bias).
// node tools/research/taught-bias.js <log>...

import { replayLog } from "../replay.js";
import { EstimateRow } from "../core.js";
import { loadEvents } from "../accuracy/events.js";
import { degradeEvents } from "../accuracy/degrade.js";
import { nameOf } from "../accuracy/categories.js";
import { median } from "../lib/stats.js";

const quiet = () => {};

/** Median |bias| (°/s) over the second half of a fused replay of `events`. */
async function taughtBias(file, events) {
  const r = await replayLog(file, { method: "fused", events, onWarning: quiet });
  const { stride: s, estimates: e } = r;
  const n = r.times.length;
  const b = [];
  const bx = EstimateRow.Bx;
  for (let i = Math.floor(n / 2); i < n; i++) {
    const k = i * s + bx;
    b.push((Math.hypot(e[k], e[k + 1], e[k + 2]) * 180) / Math.PI);
  }
  return median(b);
}

const files = process.argv.slice(2);
const usage = "usage: node tools/research/taught-bias.js <log>...";
if (files.includes("--help")) {
  console.log(usage);
  process.exit(0);
}
if (files.length === 0) {
  console.error(usage);
  process.exit(1);
}
const rows = [];
for (const file of files) {
  const events = await loadEvents(file, quiet);
  const name = nameOf(file);
  const degraded = degradeEvents(events, { seed: 1, stream: name }).events;
  rows.push([name, await taughtBias(file, events), await taughtBias(file, degraded)]);
  console.log(`${name.padEnd(40)} clean ${rows.at(-1)[1].toFixed(2)}  degraded ${rows.at(-1)[2].toFixed(2)}`);
}
const over = rows.filter((r) => r[2] > 1).length;
const mid = (k) => median(rows.map((r) => r[k])).toFixed(2);
console.log(
  `median clean ${mid(1)}, degraded ${mid(2)} °/s; ` +
    `worst degraded ${Math.max(...rows.map((r) => r[2])).toFixed(2)}; ` +
    `degraded over 1°/s: ${over} of ${rows.length}`,
);
