// Plain-JS gyro integration, the same scheme as wasm-core/src/integration.rs (RK4 on q̇ = ½ q ⊗ ω,
// one step per two sample intervals with the rates at t, t + h/2, t + h): the JS baseline of the
// benchmark. Scalars only, no allocation per sample.

/** Integrates rows [t, gx, gy, gz, …] (stride `stride`, rad/s) from identity; returns [w, x, y, z]. */
export function rk4Integrate(rows, stride = 7) {
  let qw = 1, qx = 0, qy = 0, qz = 0;
  const n = Math.floor(rows.length / stride);
  // q̇ = ½ q ⊗ (0, ω), into the k arrays
  const k = new Float64Array(16);
  const dot = (o, w, x, y, z, gx, gy, gz) => {
    k[o] = 0.5 * (-x * gx - y * gy - z * gz);
    k[o + 1] = 0.5 * (w * gx + y * gz - z * gy);
    k[o + 2] = 0.5 * (w * gy - x * gz + z * gx);
    k[o + 3] = 0.5 * (w * gz + x * gy - y * gx);
  };
  for (let i = 0; i + 2 < n; i += 2) {
    const a = i * stride, b = a + stride, c = b + stride;
    const h = rows[c] - rows[a];
    if (!(h > 0 && h < 0.5)) continue;
    const ax = rows[a + 1], ay = rows[a + 2], az = rows[a + 3];
    const bx = rows[b + 1], by = rows[b + 2], bz = rows[b + 3];
    const cx = rows[c + 1], cy = rows[c + 2], cz = rows[c + 3];
    const hh = h / 2;
    dot(0, qw, qx, qy, qz, ax, ay, az);
    dot(4, qw + hh * k[0], qx + hh * k[1], qy + hh * k[2], qz + hh * k[3], bx, by, bz);
    dot(8, qw + hh * k[4], qx + hh * k[5], qy + hh * k[6], qz + hh * k[7], bx, by, bz);
    dot(12, qw + h * k[8], qx + h * k[9], qy + h * k[10], qz + h * k[11], cx, cy, cz);
    const s = h / 6;
    let w = qw + s * (k[0] + 2 * k[4] + 2 * k[8] + k[12]);
    let x = qx + s * (k[1] + 2 * k[5] + 2 * k[9] + k[13]);
    let y = qy + s * (k[2] + 2 * k[6] + 2 * k[10] + k[14]);
    let z = qz + s * (k[3] + 2 * k[7] + 2 * k[11] + k[15]);
    const norm = Math.sqrt(w * w + x * x + y * y + z * z);
    if (!(norm > 1e-6)) continue;
    qw = w / norm; qx = x / norm; qy = y / norm; qz = z / norm;
  }
  return [qw, qx, qy, qz];
}
