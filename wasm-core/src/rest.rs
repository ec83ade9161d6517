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
    low_pass_k(state, x, decay.gain(dt))
}

/// The same step with its gain `k` given.
fn low_pass_k(state: &mut Option<Vector3<f64>>, x: &Vector3<f64>, k: f64) -> Vector3<f64> {
    let y = match *state {
        None => *x,
        Some(y) => y + (x - y) * k,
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
        let k = self.decay.gain(dt);
        if let Some(g) = gyro {
            let lp = low_pass_k(&mut self.gyro_lp, g, k);
            // `&`, not `&&`: in motion the first test is a coin flip, and a branch on it costs more
            // than the second test (~1 % of the core's time in WebAssembly).
            still &= ((g - lp).norm_squared() < p.gyro_dev_rad_s.powi(2)) & (g.norm_squared() < p.gyro_max_rad_s.powi(2));
        }
        if let Some(a) = accel {
            let lp = low_pass_k(&mut self.accel_lp, a, k);
            still &= (a - lp).norm_squared() < p.accel_dev_m_s2.powi(2);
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

/// A gyro sample let through by [`StillDelay`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Released {
    pub t: f64,
    pub dt: f64,
    pub gyro: Vector3<f64>,
    /// Still (instantaneously) at the sample and for `lag_s` after it.
    pub still: bool,
    /// At rest at the sample and still for `lag_s` after it.
    pub rest: bool,
}

/// Holds gyro samples back `lag_s`, then lets them through with whether the phone stayed still
/// after them. The first samples of a motion pass a rest detector before it notices; held back,
/// they never reach the bias estimators as "still".
#[derive(Clone, Debug)]
pub struct StillDelay {
    lag_s: f64,
    /// A ring of the held samples: `len` of them from `head` on (indices wrap by a mask).
    held: Box<[Released; Self::CAPACITY]>,
    head: usize,
    len: usize,
    last_motion_t: f64,
}

impl StillDelay {
    /// Most samples held (400 Hz × 0.3 s fits); beyond, the oldest leave unconfirmed. A power of
    /// two, so that wrapping is a mask (a VecDeque's bookkeeping was ~2 % of the core's time).
    const CAPACITY: usize = 256;
    const EMPTY: Released = Released { t: 0.0, dt: 0.0, gyro: Vector3::new(0.0, 0.0, 0.0), still: false, rest: false };

    pub fn new(lag_s: f64) -> Self {
        StillDelay { lag_s, held: Box::new([Self::EMPTY; Self::CAPACITY]), head: 0, len: 0, last_motion_t: f64::NEG_INFINITY }
    }

    /// Takes the sample at `t`, `dt` after the previous, with the detector's view of it.
    pub fn push(&mut self, t: f64, dt: f64, gyro: Vector3<f64>, still_now: bool, rest: bool) {
        if !still_now {
            self.last_motion_t = t;
        }
        if self.len == Self::CAPACITY {
            self.head = (self.head + 1) & (Self::CAPACITY - 1);
            self.len -= 1;
        }
        self.held[(self.head + self.len) & (Self::CAPACITY - 1)] = Released { t, dt, gyro, still: still_now, rest };
        self.len += 1;
    }

    /// The next sample at least `lag_s` older than `now`, confirmed against what came after it.
    /// `known_still` (a calibration the user holds still for) confirms it whatever happened.
    pub fn pop(&mut self, now: f64, known_still: bool) -> Option<Released> {
        let front = self.held[self.head & (Self::CAPACITY - 1)];
        if self.len == 0 || front.t > now - self.lag_s {
            return None;
        }
        self.head = (self.head + 1) & (Self::CAPACITY - 1);
        self.len -= 1;
        let quiet_since = self.last_motion_t < front.t;
        Some(Released { still: known_still || (front.still && quiet_since), rest: known_still || (front.rest && quiet_since), ..front })
    }

    /// Drops what is held and what was seen (after a gap, or when the clock restarts).
    pub fn clear(&mut self) {
        self.len = 0;
        self.last_motion_t = f64::NEG_INFINITY;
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
    fn delay_withholds_the_samples_just_before_a_motion() {
        let mut d = StillDelay::new(0.3);
        let mut out = Vec::new();
        for k in 0..120 {
            let t = k as f64 / 60.0;
            let moving = t >= 1.5;
            d.push(t, 1.0 / 60.0, Vector3::zeros(), !moving, !moving);
            while let Some(r) = d.pop(t, false) {
                out.push(r);
            }
        }
        let confirmed_last = out.iter().filter(|r| r.rest).map(|r| r.t).fold(0.0, f64::max);
        assert!(confirmed_last < 1.5 - 0.29, "last confirmed sample {confirmed_last}");
        assert!(out.iter().filter(|r| r.t < 1.1).all(|r| r.rest));
        assert!(out.windows(2).all(|w| w[0].t < w[1].t), "in order");
    }

    #[test]
    fn delay_keeps_order_across_wrap_and_drops_the_oldest_when_full() {
        // 400 Hz for 3 s: ~120 held at a time, the ring wraps several times.
        let mut d = StillDelay::new(0.3);
        let mut out = Vec::new();
        for k in 0..1200 {
            let t = k as f64 / 400.0;
            d.push(t, 1.0 / 400.0, Vector3::new(t, 0.0, 0.0), true, true);
            while let Some(r) = d.pop(t, false) {
                out.push(r.t);
            }
        }
        assert_eq!(out.len(), 1200 - 120);
        assert!(out.windows(2).all(|w| w[1] > w[0]) && out[0] == 0.0);
        // Never popped: only the newest CAPACITY stay, and come out oldest first.
        let mut d = StillDelay::new(10.0);
        for k in 0..300 {
            d.push(k as f64, 1.0, Vector3::zeros(), true, true);
        }
        let rest: Vec<f64> = std::iter::from_fn(|| d.pop(1000.0, false).map(|r| r.t)).collect();
        assert_eq!(rest, (44..300).map(|k| k as f64).collect::<Vec<_>>());
        assert!(d.pop(1000.0, false).is_none());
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
