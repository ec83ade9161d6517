//! exp(−dt/τ) for first-order low-pass filters, cached: browser samples come at a nearly fixed
//! interval, and exp() is a large share of the per-sample cost in WebAssembly.

#[derive(Clone, Copy, Debug)]
pub struct Decay {
    tau: f64,
    dt: f64,
    value: f64,
}

impl Decay {
    /// Intervals closer than this to the cached one reuse it, s (error < 1e-4/τ).
    const TOLERANCE_S: f64 = 1e-4;

    pub fn new(tau_s: f64) -> Self {
        Decay { tau: tau_s.max(1e-9), dt: 0.0, value: 1.0 }
    }

    /// exp(−dt/τ) for dt ≥ 0 (negative or non-finite dt count as 0).
    pub fn at(&mut self, dt: f64) -> f64 {
        let dt = if dt.is_finite() { dt.max(0.0) } else { 0.0 };
        if (dt - self.dt).abs() > Self::TOLERANCE_S {
            self.dt = dt;
            self.value = (-dt / self.tau).exp();
        }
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
    fn matches_exp_within_tolerance() {
        let mut d = Decay::new(0.5);
        for dt in [0.0, 1.0 / 60.0, 0.01671, 0.1, 5.0, -1.0, f64::NAN] {
            let want = (-(if dt.is_finite() { dt.max(0.0) } else { 0.0 }) / 0.5).exp();
            assert!((d.at(dt) - want).abs() < 3e-4, "{dt}");
        }
    }
}
