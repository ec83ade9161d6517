// How much knowing the raw gyro's bias is worth: fused replayed as is, and on the gyro corrected by
// one constant bias, as the platform's orientation implies it and as the truth does (the median
// over 1-s spans that turn ≤ 0.3 rad of the raw gyro's excess rotation; first order, per axis).
// node tools/research/platform-bias.js <log>...

import { Quaternion, Vector3 } from "three";
import { replayLog } from "../replay.js";
import { loadEvents } from "../accuracy/events.js";
import { fileMetrics } from "../accuracy/metrics.js";
import { median } from "../lib/stats.js";
import { quaternionWxyz } from "../lib/angles.js";

const D2R = Math.PI / 180;
const SPAN_S = 1;
const MAX_TURN = 0.3;
const quiet = () => {};

/** The bias (deg/s, device frame) that `list`'s orientations ({t, q}) imply for the raw gyro. */
function impliedBias(motion, list) {
  const axes = [[], [], []];
  let j = 0;
  let k = 0;
  for (let i = 0; i < list.length; i += 6) {
    const a = list[i];
    while (j < list.length && list[j].t < a.t + SPAN_S) j++;
    if (j >= list.length) break;
    const b = list[j];
    const platform = quaternionWxyz(a.q).invert().multiply(quaternionWxyz(b.q));
    if (2 * Math.acos(Math.min(1, Math.abs(platform.w))) > MAX_TURN) continue;
    while (k < motion.length && motion[k].t <= a.t) k++;
    const gyro = new Quaternion();
    let t0 = a.t;
    for (let m = k; m < motion.length && motion[m].t <= b.t; m++) {
      const r = motion[m].rotationRate;
      const w = new Vector3(r.alpha, r.beta, r.gamma).multiplyScalar(D2R);
      const turn = new Quaternion().setFromAxisAngle(w.clone().normalize(), w.length() * (motion[m].t - t0));
      if (w.length() > 0) gyro.multiply(turn);
      t0 = motion[m].t;
    }
    const e = platform.invert().multiply(gyro);
    if (e.w < 0) e.set(-e.x, -e.y, -e.z, -e.w);
    [e.x, e.y, e.z].forEach((v, n) => axes[n].push((2 * v) / (b.t - a.t) / D2R));
  }
  return axes.map((v) => (v.length ? median(v) : 0));
}

/** `events` with `b` (deg/s) taken off every motion event's rate. */
function corrected(events, b) {
  return events.map((e) => {
    if (e.type !== "motion" || !e.rotationRate) return e;
    const { alpha, beta, gamma } = e.rotationRate;
    return { ...e, rotationRate: { alpha: alpha - b[0], beta: beta - b[1], gamma: gamma - b[2] } };
  });
}

const drift = { "as is": [], platform: [], truth: [] };
for (const file of process.argv.slice(2)) {
  const events = await loadEvents(file, quiet);
  const motion = events.filter((e) => e.type === "motion" && e.rotationRate);
  const biases = {
    "as is": [0, 0, 0],
    platform: impliedBias(motion, events.filter((e) => e.type === "os_orientation")),
    truth: impliedBias(motion, events.filter((e) => e.type === "truth")),
  };
  const cells = [];
  for (const [name, b] of Object.entries(biases)) {
    const r = await replayLog(file, { method: "fused", events: corrected(events, b), onWarning: quiet });
    const m = fileMetrics(r);
    drift[name].push(m.drift);
    const bias = b.map((x) => x.toFixed(2)).join(" ");
    cells.push(`${name} [${bias}]°/s ${m.drift.toFixed(1)}° / ${m.inclination.toFixed(2)}°`);
  }
  console.log(file.split("/").pop().padEnd(44), cells.join("  "));
}
console.log("median drift", Object.entries(drift).map(([k, v]) => `${k} ${median(v).toFixed(2)}`).join("  "));
