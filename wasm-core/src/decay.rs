//! exp(−dt/τ) for first-order low-pass filters, cached: browser samples come at a nearly fixed
//! interval, and exp() is a large share of the per-sample cost in WebAssembly. Intervals near the
//! cached one use a series about it.

#[derive(Clone, Copy, Debug)]
pub struct Decay {
    /// 1/τ: a product per call instead of a division.
    rate: f64,
    dt: f64,
    value: f64,
}

impl Decay {
    /// |dt − cached dt| / τ below this uses a 3rd-order series about the cached value (error < 1e-9).
    const SERIES_X: f64 = 0.01;

    pub fn new(tau_s: f64) -> Self {
        Decay { rate: 1.0 / tau_s.max(1e-9), dt: 0.0, value: 1.0 }
    }

    /// exp(−dt/τ) for dt ≥ 0 (negative or non-finite dt count as 0).
    pub fn at(&mut self, dt: f64) -> f64 {
        let dt = if dt > 0.0 && dt.is_finite() { dt } else { 0.0 };
        let d = dt - self.dt;
        if d == 0.0 {
            return self.value;
        }
        // Jittery intervals: exp(−dt/τ) = cached · exp(−d/τ), the second factor by its series.
        let x = d * self.rate;
        if x.abs() < Self::SERIES_X {
            return self.value * (1.0 - x * (1.0 - x * (0.5 - x * (1.0 / 6.0))));
        }
        self.dt = dt;
        self.value = (-dt * self.rate).exp();
        self.value
    }

    /// The low-pass gain 1 − exp(−dt/τ).
    pub fn gain(&mut self, dt: f64) -> f64 {
        1.0 - self.at(dt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_exp() {
        let mut d = Decay::new(0.15);
        // Each interval after the first 1/60 s: the series about it (jitter), or a fresh exp().
        for dt in [1.0 / 60.0, 0.0175, 0.0155, 0.01671, 0.1, 5.0, 0.0, -1.0, f64::NAN] {
            let want = (-(if dt.is_finite() { dt.max(0.0) } else { 0.0 }) / 0.15).exp();
            let got = d.at(dt);
            assert!((got - want).abs() <= 1e-9 * want, "{dt}: {got} vs {want}");
        }
    }
}
