// deviceorientation(absolute) → the platform's device → z-up world quaternion [w, x, y, z]. W3C
// Euler angles are intrinsic Z-X'-Y'' (alpha about z, beta about x', gamma about y''), world ENU
// when absolute. Used as a heading reference for the core and written to logs as os_orientation.

const D2 = Math.PI / 360; // degrees → half angle in radians

/** Writes [w, x, y, z] of R_z(alpha)·R_x(beta)·R_y(gamma) into out (length 4); returns out or null. */
export function orientationQuaternion(alpha, beta, gamma, out) {
  if (![alpha, beta, gamma].every((v) => typeof v === "number" && Number.isFinite(v))) return null;
  const cz = Math.cos(alpha * D2), sz = Math.sin(alpha * D2);
  const cx = Math.cos(beta * D2), sx = Math.sin(beta * D2);
  const cy = Math.cos(gamma * D2), sy = Math.sin(gamma * D2);
  // (cz + sz k)(cx + sx i) = cz cx + cz sx i + sz cx k + sz sx j
  const w1 = cz * cx, x1 = cz * sx, y1 = sz * sx, z1 = sz * cx;
  // · (cy + sy j)
  out[0] = w1 * cy - y1 * sy;
  out[1] = x1 * cy - z1 * sy;
  out[2] = w1 * sy + y1 * cy;
  out[3] = z1 * cy + x1 * sy;
  return out;
}

/**
 * Listens to deviceorientationabsolute (or deviceorientation with absolute = true, iOS has
 * webkitCompassHeading instead) and calls onReading(t, q, absolute). Returns a stop function.
 */
export function watchOrientation(onReading) {
  const q = [1, 0, 0, 0];
  let sawAbsolute = false;
  const handle = (ev, absoluteEvent) => {
    if (absoluteEvent) sawAbsolute = true;
    else if (sawAbsolute) return; // prefer the absolute stream where both exist
    let alpha = ev.alpha;
    let absolute = absoluteEvent || ev.absolute === true;
    // iOS: alpha is relative to the start; webkitCompassHeading is clockwise from north.
    if (!absolute && typeof ev.webkitCompassHeading === "number" && ev.webkitCompassHeading >= 0) {
      alpha = (360 - ev.webkitCompassHeading) % 360;
      absolute = true;
    }
    if (!orientationQuaternion(alpha, ev.beta, ev.gamma, q)) return;
    onReading(ev.timeStamp / 1000, q, absolute);
  };
  const abs = (ev) => handle(ev, true);
  const rel = (ev) => handle(ev, false);
  window.addEventListener("deviceorientationabsolute", abs);
  window.addEventListener("deviceorientation", rel);
  return () => {
    window.removeEventListener("deviceorientationabsolute", abs);
    window.removeEventListener("deviceorientation", rel);
  };
}
