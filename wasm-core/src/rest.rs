//! Rest detection: the phone is at rest when gyro and accelerometer stay close to their own
//! low-passed values for a while. Comparing with the local mean (not with zero) works whatever the
//! gyro's bias, which may be several deg/s.

use crate::decay::Decay;
use nalgebra::Vector3;

/// Tuning of [`RestDetector`].
#[derive(Clone, Copy, Debug)]
pub struct RestParams {
    /// Largest deviation of the gyro from its low-passed value, rad/s.
    pub gyro_dev_rad_s: f64,
    /// Largest deviation of the accelerometer from its low-passed value, m/s².
    pub accel_dev_m_s2: f64,
    /// How long both must hold before the phone counts as at rest, s.
    pub min_duration_s: f64,
    /// Time constant of the low-pass filters, s.
    pub lp_tau_s: f64,
    /// A gyro reading above this is never still, whatever the local mean, rad/s: no phone's
    /// bias is that large, so this keeps garbage out of the bias estimators.
    pub gyro_max_rad_s: f64,
}

impl Default for RestParams {
    fn default() -> Self {
        RestParams { gyro_dev_rad_s: 2f64.to_radians(), accel_dev_m_s2: 0.5, min_duration_s: 1.5, lp_tau_s: 0.5, gyro_max_rad_s: 0.6 }
    }
}

#[derive(Clone, Debug)]
pub struct RestDetector {
    params: RestParams,
    gyro_lp: Option<Vector3<f64>>,
    accel_lp: Option<Vector3<f64>>,
    decay: Decay,
    still_for_s: f64,
    still_now: bool,
}

/// First-order low-pass step; the first value initialises the filter.
pub fn low_pass(state: &mut Option<Vector3<f64>>, x: &Vector3<f64>, dt: f64, decay: &mut Decay) -> Vector3<f64> {
    let y = match *state {
        None => *x,
        Some(y) => y + (x - y) * decay.gain(dt),
    };
    *state = Some(y);
    y
}

impl RestDetector {
    pub fn new(params: RestParams) -> Self {
        RestDetector { params, gyro_lp: None, accel_lp: None, decay: Decay::new(params.lp_tau_s), still_for_s: 0.0, still_now: true }
    }

    /// Feeds one sample `dt` seconds after the previous one.
    pub fn update(&mut self, dt: f64, gyro: Option<&Vector3<f64>>, accel: Option<&Vector3<f64>>) {
        let p = self.params;
        let mut still = true;
        if let Some(g) = gyro {
            let lp = low_pass(&mut self.gyro_lp, g, dt, &mut self.decay);
            still &= (g - lp).norm() < p.gyro_dev_rad_s && g.norm() < p.gyro_max_rad_s;
        }
        if let Some(a) = accel {
            let lp = low_pass(&mut self.accel_lp, a, dt, &mut self.decay);
            still &= (a - lp).norm() < p.accel_dev_m_s2;
        }
        self.still_now = still;
        self.still_for_s = if still { self.still_for_s + dt.clamp(0.0, 1.0) } else { 0.0 };
    }

    /// Still for at least `min_duration_s`.
    pub fn rest(&self) -> bool {
        self.still_for_s >= self.params.min_duration_s
    }

    /// The latest sample alone looked still.
    pub fn still_now(&self) -> bool {
        self.still_now
    }

    /// Low-passed raw gyro: at rest, this is the bias.
    pub fn gyro_mean(&self) -> Option<Vector3<f64>> {
        self.gyro_lp
    }

    /// The accelerometer's sign turned out inverted: flip its history instead of forgetting it.
    pub fn flip_accel(&mut self) {
        self.accel_lp = self.accel_lp.map(|a| -a);
    }

    /// Forget everything (after a gap).
    pub fn reset(&mut self) {
        *self = RestDetector::new(self.params);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn still_biased_phone_is_at_rest_and_mean_is_bias() {
        let mut r = RestDetector::new(RestParams::default());
        let bias = Vector3::new(0.07, -0.02, 0.09); // 4-5 deg/s, as an uncalibrated gyro
        for i in 0..120 {
            let wobble = if i % 2 == 0 { 0.0017 } else { -0.0017 };
            r.update(1.0 / 60.0, Some(&(bias + Vector3::repeat(wobble))), Some(&Vector3::new(0.0, 0.0, 9.8)));
        }
        assert!(r.rest());
        assert!((r.gyro_mean().unwrap() - bias).norm() < 0.002);
    }

    #[test]
    fn shaking_is_not_rest() {
        let mut r = RestDetector::new(RestParams::default());
        for i in 0..300 {
            let s = (i as f64 * 0.5).sin();
            r.update(1.0 / 60.0, Some(&Vector3::new(0.5 * s, 0.0, 0.0)), Some(&Vector3::new(0.0, 2.0 * s, 9.8)));
        }
        assert!(!r.rest());
    }
}
