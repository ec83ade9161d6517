// DeviceMotion fields → the core's sample row, per ../shared/PLATFORM.md §1: every engine delivers
// rotationRate.alpha/beta/gamma as the rates about device x/y/z in deg/s; the core wants rad/s.
// The sign of accelerationIncludingGravity (inverted on iOS) is decided from the data inside the
// core (wasm-core/src/frames.rs), never from the user agent.

const DEG = Math.PI / 180;
const num = (v) => (typeof v === "number" && Number.isFinite(v) ? v : NaN);

/** Number of values per row: [t, gx, gy, gz, ax, ay, az]. */
export const ROW = 7;

/**
 * Writes one motion event (a log `motion` line or a DeviceMotionEvent, with `t` in seconds) into
 * `out` at `offset`: t s, gyro rad/s, accelerationIncludingGravity m/s², NaN where missing.
 */
export function writeMotionRow(out, offset, t, ev) {
  const r = ev.rotationRate;
  const a = ev.accelerationIncludingGravity;
  out[offset] = t;
  out[offset + 1] = r ? num(r.alpha) * DEG : NaN;
  out[offset + 2] = r ? num(r.beta) * DEG : NaN;
  out[offset + 3] = r ? num(r.gamma) * DEG : NaN;
  out[offset + 4] = a ? num(a.x) : NaN;
  out[offset + 5] = a ? num(a.y) : NaN;
  out[offset + 6] = a ? num(a.z) : NaN;
}

/** True when a DeviceMotionEvent carries no data at all (desktop Chromium fires one such event). */
export function isEmptyMotion(ev) {
  const r = ev.rotationRate;
  const a = ev.accelerationIncludingGravity;
  const has = (o, keys) => o && keys.some((k) => typeof o[k] === "number");
  return !has(r, ["alpha", "beta", "gamma"]) && !has(a, ["x", "y", "z"]);
}
