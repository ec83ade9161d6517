//! The gyro bias as the platform's own orientation implies it.
//!
//! Between two platform orientations (`deviceorientation`, absolute or not) the device turned by
//! q_a⁻¹·q_b; the raw gyro integrated over the same span turned by more, by its bias × the span.
//! The platform fuses a bias-corrected gyro (iOS's CoreMotion, Android's calibrated gyro), so on a
//! raw gyro this is a measurement of all three bias components, the one about the vertical too,
//! which the tilt sees only as the phone tilts. Only short spans that turn little are used: the
//! comparison is then linear, and the platform's own heading corrections (its compass) and a
//! reading a little out of step with our samples cost little.

use crate::integration::rotation;
use nalgebra::{UnitQuaternion, Vector3};

/// When spans are measured, rad and s.
#[derive(Clone, Copy, Debug)]
pub struct PlatformRateParams {
    /// The span over which the two rotations are compared, s. Default 1.
    pub span_s: f64,
    /// Spans that turned more than this are not used, rad. Default 0.3.
    pub max_turn: f64,
    /// Nor spans that start or end turning faster than this (a reading out of step with our
    /// samples by one interval then errs by rate × interval), rad/s. Default 0.5.
    pub max_end_rate: f64,
}

impl Default for PlatformRateParams {
    fn default() -> Self {
        PlatformRateParams { span_s: 1.0, max_turn: 0.3, max_end_rate: 0.5 }
    }
}

/// One span's mean raw gyro bias (device frame, rad/s) and the span, s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BiasWitness {
    pub bias: Vector3<f64>,
    pub span_s: f64,
}

/// An end of a span is calm only if the last gyro sample is this recent, s.
const FRESH_S: f64 = 0.1;

#[derive(Clone, Copy, Debug)]
struct Anchor {
    t: f64,
    q: UnitQuaternion<f64>,
    /// The raw gyro's rotation since `t` (device frame).
    gyro: UnitQuaternion<f64>,
    calm: bool,
}

impl Anchor {
    /// The bias the span from here to the platform orientation `q` at `t` implies, if it turned
    /// at most `max_turn`.
    fn witness(&self, t: f64, q: &UnitQuaternion<f64>, max_turn: f64) -> Option<BiasWitness> {
        let platform = self.q.inverse() * q;
        if platform.angle() > max_turn {
            return None;
        }
        // G·P⁻¹ = Exp(∫ P(τ)·b dτ) for a constant bias b (P(τ): the turn since the anchor), and P
        // over the span averages to its half-way turn, to second order.
        let excess = self.gyro * platform.inverse();
        let span_s = t - self.t;
        let bias = platform.powf(0.5).inverse_transform_vector(&excess.scaled_axis()) / span_s;
        Some(BiasWitness { bias, span_s })
    }
}

/// Pairs platform orientations with the raw gyro's rotation between them.
#[derive(Clone, Debug)]
pub struct PlatformRate {
    params: PlatformRateParams,
    anchor: Option<Anchor>,
    /// The last raw rate and its time.
    last: Option<(f64, Vector3<f64>)>,
}

impl PlatformRate {
    pub fn new(params: PlatformRateParams) -> Self {
        PlatformRate { params, anchor: None, last: None }
    }

    /// One raw gyro sample (rad/s) at `t`: integrated from the last one, the rate between them
    /// taken as their mean.
    pub fn gyro(&mut self, t: f64, w: Vector3<f64>) {
        if let (Some(a), Some((t0, w0))) = (self.anchor.as_mut(), self.last) {
            if t0 >= a.t && t > t0 {
                a.gyro *= rotation(&((w0 + w) * (0.5 * (t - t0))));
            }
        }
        self.last = Some((t, w));
    }

    /// A gap, a restart: the span in progress says nothing.
    pub fn reset(&mut self) {
        self.anchor = None;
        self.last = None;
    }

    /// A platform orientation at `t` (device → its world); `bias` the current estimate (for
    /// the rate the phone turns at). Returns the bias the span that ends here implies, if usable.
    pub fn reference(&mut self, t: f64, q: UnitQuaternion<f64>, bias: &Vector3<f64>) -> Option<BiasWitness> {
        let p = self.params;
        if self.anchor.is_some_and(|a| t - a.t < p.span_s) {
            return None;
        }
        let calm = self.last.is_some_and(|(tl, w)| t - tl < FRESH_S && (w - bias).norm() <= p.max_end_rate);
        let witness = self.anchor.filter(|a| a.calm && calm && t - a.t <= 2.0 * p.span_s).and_then(|a| a.witness(t, &q, p.max_turn));
        self.anchor = Some(Anchor { t, q, gyro: UnitQuaternion::identity(), calm });
        witness
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A phone turning slowly about a tilted axis, its raw gyro `bias` off, platform readings
    /// at every sample: each span's witness is the bias.
    #[test]
    fn a_span_measures_the_raw_gyros_bias() {
        let bias = Vector3::new(0.1, -0.02, 0.05);
        let w_true = Vector3::new(0.05, 0.1, -0.08);
        let mut pr = PlatformRate::new(PlatformRateParams::default());
        let mut q = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.0);
        let mut witnesses = Vec::new();
        for k in 0..=300 {
            let t = k as f64 / 60.0;
            if k > 0 {
                q *= rotation(&(w_true / 60.0));
            }
            pr.gyro(t, w_true + bias);
            witnesses.extend(pr.reference(t, q, &Vector3::zeros()));
        }
        assert_eq!(witnesses.len(), 5, "one a second after the first reading, over 5 s");
        for w in witnesses {
            assert!((w.bias - bias).norm() < 5e-4, "{:?}", w.bias);
            assert!((w.span_s - 1.0).abs() < 0.02);
        }
    }

    #[test]
    fn fast_turns_and_stale_spans_give_nothing() {
        let mut pr = PlatformRate::new(PlatformRateParams::default());
        let fast = Vector3::new(0.0, 0.0, 2.0);
        for k in 0..=120 {
            let t = k as f64 / 60.0;
            pr.gyro(t, fast);
            assert!(pr.reference(t, UnitQuaternion::identity(), &Vector3::zeros()).is_none());
        }
        pr.reset();
        pr.gyro(0.0, Vector3::zeros());
        assert!(pr.reference(0.0, UnitQuaternion::identity(), &Vector3::zeros()).is_none());
        pr.gyro(5.0, Vector3::zeros());
        assert!(pr.reference(5.0, UnitQuaternion::identity(), &Vector3::zeros()).is_none(), "a 5-s span is stale");
    }
}
