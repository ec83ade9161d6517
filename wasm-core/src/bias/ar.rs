//! Autoregressive model of a still gyro's output, fitted by Yule–Walker (Levinson–Durbin), the
//! order chosen by Akaike's information criterion.

/// Highest AR order considered.
pub const MAX_ORDER: usize = 4;

/// Variance floor, (rad/s)²: the 0.1 deg/s quantisation of browsers (step² / 12).
pub const VAR_FLOOR: f64 = 2.5e-7;

/// x_k − mean = Σ coeffs[i]·(x_{k−1−i} − mean) + e_k, var(e) = noise_var.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArModel {
    pub order: usize,
    pub coeffs: [f64; MAX_ORDER],
    pub noise_var: f64,
    pub mean: f64,
}

/// Fits orders 0..=`max_order` and keeps the one with the smallest AIC = N·ln σ²ₖ + 2k.
/// Returns `None` for fewer than 8 samples or non-finite data.
pub fn fit(x: &[f64], max_order: usize) -> Option<ArModel> {
    let n = x.len();
    let p = max_order.min(MAX_ORDER);
    if n < 8 || x.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let mut r = [0.0; MAX_ORDER + 1];
    for (lag, rl) in r.iter_mut().enumerate().take(p + 1) {
        *rl = (lag..n).map(|k| (x[k] - mean) * (x[k - lag] - mean)).sum::<f64>() / n as f64;
    }
    let white = ArModel { order: 0, coeffs: [0.0; MAX_ORDER], noise_var: r[0].max(VAR_FLOOR), mean };
    if r[0] <= VAR_FLOOR * 1e-3 {
        return Some(white);
    }
    let aic = |var: f64, k: usize| n as f64 * var.max(VAR_FLOOR * 1e-3).ln() + 2.0 * k as f64;
    let mut best = (aic(r[0], 0), white);
    let mut a = [0.0; MAX_ORDER];
    let mut err = r[0];
    for k in 1..=p {
        let acc: f64 = (1..k).map(|j| a[j - 1] * r[k - j]).sum();
        let lambda = (r[k] - acc) / err;
        if !lambda.is_finite() || lambda.abs() >= 1.0 {
            break;
        }
        let prev = a;
        a[k - 1] = lambda;
        for j in 1..k {
            a[j - 1] = prev[j - 1] - lambda * prev[k - j - 1];
        }
        err *= 1.0 - lambda * lambda;
        let score = aic(err, k);
        if score < best.0 {
            best = (score, ArModel { order: k, coeffs: a, noise_var: err.max(VAR_FLOOR), mean });
        }
    }
    Some(best.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic standard-normal-ish noise (sum of uniforms).
    pub fn noise(seed: &mut u64) -> f64 {
        let mut s = 0.0;
        for _ in 0..12 {
            *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            s += (*seed >> 11) as f64 / (1u64 << 53) as f64;
        }
        s - 6.0
    }

    #[test]
    fn recovers_an_ar2_process() {
        let (a1, a2, sd) = (0.6, -0.3, 0.01);
        let mut seed = 7;
        let mut x = vec![0.0, 0.0];
        for k in 2..20000 {
            let v = a1 * x[k - 1] + a2 * x[k - 2] + sd * noise(&mut seed);
            x.push(v);
        }
        let m = fit(&x, MAX_ORDER).unwrap();
        assert_eq!(m.order, 2, "{m:?}");
        assert!((m.coeffs[0] - a1).abs() < 0.03 && (m.coeffs[1] - a2).abs() < 0.03, "{m:?}");
        assert!((m.noise_var.sqrt() - sd).abs() < 0.001);
    }

    #[test]
    fn white_noise_gets_order_zero_or_tiny_coeffs() {
        let mut seed = 3;
        let x: Vec<f64> = (0..5000).map(|_| 0.02 + 0.003 * noise(&mut seed)).collect();
        let m = fit(&x, MAX_ORDER).unwrap();
        assert!((m.mean - 0.02).abs() < 2e-4);
        assert!(m.coeffs.iter().all(|c| c.abs() < 0.05), "{m:?}");
    }

    #[test]
    fn constant_quantised_signal_and_bad_input() {
        let m = fit(&[0.0; 100], MAX_ORDER).unwrap();
        assert_eq!(m.order, 0);
        assert_eq!(m.noise_var, VAR_FLOOR);
        assert!(fit(&[1.0, f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], 2).is_none());
        assert!(fit(&[1.0; 3], 2).is_none());
    }
}
