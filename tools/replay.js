// Replays a log through the WASM core: motion rows in batches, os_orientation as heading references.

import { MotionCore } from "./core.js";
import { readLogFile } from "./logfile.js";
import { writeMotionRow, ROW } from "../web/src/frames.js";

const BATCH = 2048;

/**
 * Runs `path` through a new core. Returns {header, times, estimates (Float64Array, stride
 * `stride`), truth: [{t, q}], steps: [t], stepCount, counters, accelSign, skipped}.
 */
export async function replayLog(path, { method = "fused", headingAid = true, accelSign = 0, onWarning } = {}) {
  const core = new MotionCore(method, headingAid, accelSign);
  const stride = MotionCore.outputStride();
  const rows = new Float64Array(BATCH * ROW);
  let n = 0;
  const times = [];
  const chunks = [];
  const truth = [];
  const steps = [];
  let header = null;
  let end = null;
  let stepCount = null;
  const flush = () => {
    if (n === 0) return;
    chunks.push(core.pushBatch(rows.subarray(0, n * ROW)));
    n = 0;
  };
  for await (const ev of readLogFile(path, onWarning)) {
    switch (ev.type) {
      case "header":
        header = ev;
        break;
      case "motion":
        writeMotionRow(rows, n * ROW, ev.t, ev);
        times.push(ev.t);
        if (++n === BATCH) flush();
        break;
      case "os_orientation":
        flush();
        core.pushHeadingReference(ev.t, ...ev.q, ev.absolute === true);
        break;
      case "truth":
        truth.push({ t: ev.t, q: ev.q });
        break;
      case "step":
        steps.push(ev.t);
        break;
      case "step_count":
        stepCount = ev.count;
        break;
      case "_end":
        end = ev;
        break;
    }
  }
  flush();
  const estimates = new Float64Array(times.length * stride);
  let o = 0;
  for (const c of chunks) {
    estimates.set(c, o);
    o += c.length;
  }
  const [samples, ignored, clipped, gaps, headingRefs] = core.counters();
  const result = {
    header,
    method,
    stride,
    times: Float64Array.from(times),
    estimates,
    truth,
    steps,
    stepCount: stepCount ?? (steps.length || null),
    counters: { samples, ignored, clipped, gaps, headingRefs },
    accelSign: core.accelSign(),
    skipped: end?.skipped ?? {},
  };
  core.free();
  return result;
}
