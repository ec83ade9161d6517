// How late our published attitude is: each estimate replaced by the one `shift` samples away
// (slerp between neighbours; negative = a later one), then scored. Prints per file and the medians.
// node tools/research/time-shift.js <log>... [env SHIFTS="-0.5,-0.25,0" METHOD=fused]

import { replayLog } from "../replay.js";
import { loadEvents } from "../accuracy/events.js";
import { fileMetrics } from "../accuracy/metrics.js";
import { median } from "../lib/stats.js";
import { quaternionWxyz } from "../lib/angles.js";

const shifts = (process.env.SHIFTS ?? "-0.75,-0.5,-0.35,-0.25,0").split(",").map(Number);
const method = process.env.METHOD ?? "fused";
const quiet = () => {};

/** `r`'s estimates with each quaternion taken `shift` samples earlier (slerp); the ends kept. */
function shifted(r, shift) {
  const est = new Float64Array(r.estimates);
  for (let i = 0; i < r.times.length; i++) {
    const x = i - shift;
    const i0 = Math.floor(x);
    if (i0 < 0 || i0 + 1 >= r.times.length) continue;
    const next = quaternionWxyz(r.estimates, (i0 + 1) * r.stride);
    const a = quaternionWxyz(r.estimates, i0 * r.stride).slerp(next, x - i0);
    est.set([a.w, a.x, a.y, a.z], i * r.stride);
  }
  return { ...r, estimates: est };
}

const incl = shifts.map(() => []);
const drift = shifts.map(() => []);
for (const file of process.argv.slice(2)) {
  const events = await loadEvents(file, quiet);
  const phases = events[0]?.movement_phases ?? null;
  const r = await replayLog(file, { method, events, onWarning: quiet });
  const cells = shifts.map((shift, k) => {
    const m = fileMetrics(shifted(r, shift), phases);
    incl[k].push(m.broadInclination ?? m.inclination);
    drift[k].push(m.broadDrift ?? m.drift);
    return `${shift}: ${incl[k].at(-1).toFixed(2)} / ${drift[k].at(-1).toFixed(2)}`;
  });
  console.log(file.split("/").pop().padEnd(48), cells.join("  "));
}
const medians = (v) => shifts.map((s, k) => `${s}: ${median(v[k]).toFixed(3)}`).join("  ");
console.log("median inclination", medians(incl));
console.log("median drift      ", medians(drift));
