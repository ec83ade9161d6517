// Allan deviation of a rate signal, to characterise the simulated gyro the way the study did
// (bias coefficient of the still output at 0, 10, …, 60 minutes of operation).

/**
 * Overlapping Allan deviation of `x` (uniformly sampled every `dt` s) at cluster sizes `ms`
 * (samples). Returns [{tau_s, adev}] in the units of x.
 */
export function allanDeviation(x, dt, ms) {
  const n = x.length;
  const cum = new Float64Array(n + 1);
  for (let i = 0; i < n; i++) cum[i + 1] = cum[i] + x[i];
  const out = [];
  for (const m of ms) {
    if (2 * m >= n) break;
    let s = 0;
    const count = n - 2 * m + 1;
    for (let k = 0; k < count; k++) {
      const a = (cum[k + m] - cum[k]) / m;
      const b = (cum[k + 2 * m] - cum[k + m]) / m;
      s += (b - a) * (b - a);
    }
    out.push({ tau_s: m * dt, adev: Math.sqrt(s / (2 * count)) });
  }
  return out;
}

/** Octave-spaced cluster sizes 1, 2, 4, … up to n / 4. */
export const octaves = (n) => {
  const ms = [];
  for (let m = 1; m <= n / 4; m *= 2) ms.push(m);
  return ms;
};

/**
 * Bias coefficient of a still window: the floor (minimum) of its Allan deviation curve over
 * τ ∈ [dt, window / 4], i.e. the bias instability without the 0.664 flicker factor. Same unit as x.
 */
export function biasCoefficient(x, dt) {
  const curve = allanDeviation(x, dt, octaves(x.length));
  return Math.min(...curve.map((c) => c.adev));
}
