// One path from motion events to the newest attitude and steps: live sensors and replayed logs
// both call motion()/screen()/orientation(); the frame loop calls flush() once, which hands the
// batch to the core (attitude, bias, rest and steps). Also keeps the sample rate and forwards
// every event to the recorder if one listens.

import { MotionCore } from "../../wasm-core/pkg/panowalk_core.js";
import { writeMotionRow, ROW } from "./frames.js";

const MAX_ROWS = 4096; // a replay at high speed can bring many rows per frame
const RATE_WINDOW = 64;
export const FLAG_REST = 1;
export const FLAG_INITIALIZED = 4;
// "fused": on a simulated walk with the study's gyro bias (3 °/s) "static" drifted 27° in 9 s and
// "fused" 1.4°; tests/browser/live-sensors.test.js checks that it does not take a steady turn for bias.
export const DEFAULT_METHOD = "fused";

export class MotionPipeline {
  /** method: the core's bias method ("gyro" | "static" | "seed" | "fused"). */
  constructor(method = DEFAULT_METHOD) {
    this.method = method;
    this.rows = new Float64Array(MAX_ROWS * ROW);
    this.views = []; // cached subarray views by row count, so flushing allocates no view
    this.stepStride = MotionCore.stepStride();
    this.n = 0;
    this.estimate = new Float64Array(MotionCore.outputStride());
    this.stepBuffer = new Float64Array(64 * this.stepStride);
    this.times = new Float64Array(RATE_WINDOW);
    this.timeCount = 0;
    this.screenAngle = 0;
    this.screenOverride = null; // a replayed log's screen angle
    this.recorder = null;
    this.listeners = { motion: [], orientation: [], screen: [], step: [] };
    this.reset();
  }

  /** A fresh core (time starts over: a replay after live sensors, or a second replay). */
  reset() {
    this.core?.free();
    this.core = new MotionCore(this.method, true, 0);
    this.n = 0;
    this.timeCount = 0;
    this.samples = 0;
    this.lastT = -Infinity;
    this.estimate.fill(0);
    this.estimate[0] = 1;
  }

  on(kind, fn) {
    this.listeners[kind].push(fn);
  }

  motion(t, ev) {
    if (!(t >= this.lastT)) return; // out-of-order event: the core needs non-decreasing t
    this.lastT = t;
    if (this.n === MAX_ROWS) this.flush();
    writeMotionRow(this.rows, this.n * ROW, t, ev);
    this.n++;
    this.samples++;
    this.times[this.timeCount++ % RATE_WINDOW] = t;
    for (const fn of this.listeners.motion) fn(t, this.rows, (this.n - 1) * ROW);
    this.recorder?.motion(t, ev);
  }

  orientation(t, q, absolute) {
    this.flush();
    this.core.pushHeadingReference(t, q[0], q[1], q[2], q[3], absolute);
    for (const fn of this.listeners.orientation) fn(t, q, absolute);
    this.recorder?.orientation(t, q, absolute);
  }

  screen(t, angle, fromLog = false) {
    if (fromLog) this.screenOverride = angle;
    else this.screenAngle = angle;
    for (const fn of this.listeners.screen) fn(t, angle);
    this.recorder?.screen(t, angle);
  }

  /** The angle the camera must use: a replayed log's while replaying, else the device's. */
  angle() {
    return this.screenOverride ?? this.screenAngle;
  }

  /** Hands the batch to the core; the newest estimate is then in this.estimate. */
  flush() {
    if (this.n === 0) return false;
    const view = (this.views[this.n] ??= this.rows.subarray(0, this.n * ROW));
    this.core.pushBatchLatest(view, this.estimate); // the newest estimate, into our own buffer
    this.n = 0;
    // The core's step detector ran on the same rows; steps are rare, so an object per step is fine.
    const evs = this.stepBuffer;
    for (let n; (n = this.core.takeStepsInto(evs)) > 0; ) {
      for (let i = 0; i < n * this.stepStride; i += this.stepStride) {
        const step = { t: evs[i], cadence: evs[i + 1], heading: evs[i + 2] }; // heading: deg clockwise from world +Y, NaN = none
        for (const fn of this.listeners.step) fn(step);
      }
      if (n * this.stepStride < evs.length) break;
    }
    return true;
  }

  /** Events per second over the last RATE_WINDOW samples. */
  sampleRate() {
    const k = Math.min(this.timeCount, RATE_WINDOW);
    if (k < 2) return 0;
    const last = this.times[(this.timeCount - 1) % RATE_WINDOW];
    const first = this.times[(this.timeCount - k) % RATE_WINDOW];
    return last > first ? (k - 1) / (last - first) : 0;
  }

  initialized() {
    return (this.estimate[7] & FLAG_INITIALIZED) !== 0;
  }

  stepCount() {
    return this.estimate.length > 8 ? this.estimate[8] : 0;
  }

  cadence() {
    return this.core.cadence();
  }

  rest() {
    return (this.estimate[7] & FLAG_REST) !== 0;
  }
}
