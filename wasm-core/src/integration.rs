//! Attitude by RK4 on q̇ = ½ q ⊗ ω, as the study did it: one step spans two sample intervals and
//! uses the rates at t, t + h/2 and t + h (three consecutive samples). Real, uneven timestamps
//! are used; a lone leftover interval is integrated on its own; nothing is integrated across a gap.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// q̇ = q ⊗ (0, u) with u = ω/2, ω in the device (body) frame; written out (12 products).
fn q_dot(q: &Quaternion<f64>, u: &Vector3<f64>) -> Quaternion<f64> {
    let v = q.imag();
    let s = -v.dot(u);
    let r = u * q.w + v.cross(u);
    Quaternion::new(s, r.x, r.y, r.z)
}

/// One classic RK4 step of length `h` from `q` with the rates at the start, middle and end.
/// The result is normalised; a non-finite result leaves `q` unchanged. Inlined into both callers:
/// as a call it cost ~2 % of the core's time in WebAssembly (instruction counts).
#[inline(always)]
pub fn rk4_step(
    q: &UnitQuaternion<f64>,
    w_start: &Vector3<f64>,
    w_mid: &Vector3<f64>,
    w_end: &Vector3<f64>,
    h: f64,
) -> UnitQuaternion<f64> {
    let q0 = q.into_inner();
    let (u1, um, u4) = (w_start * 0.5, w_mid * 0.5, w_end * 0.5);
    let k1 = q_dot(&q0, &u1);
    let k2 = q_dot(&(q0 + k1 * (h / 2.0)), &um);
    let k3 = q_dot(&(q0 + k2 * (h / 2.0)), &um);
    let k4 = q_dot(&(q0 + k3 * h), &u4);
    let q1 = q0 + (k1 + (k2 + k3) * 2.0 + k4) * (h * (1.0 / 6.0));
    let n2 = q1.norm_squared();
    if n2.is_finite() && n2 > 1e-12 {
        normalized(q1)
    } else {
        *q
    }
}

/// `q` (finite, not near zero) scaled to unit length; near unit (e = ‖q‖² − 1 below 1e-6) by
/// nalgebra's `renormalize_fast`, one Newton step for 1/√‖q‖² from 1 (error ⅜e² < 4e-13), which
/// skips a square root and a division.
pub fn normalized(q: Quaternion<f64>) -> UnitQuaternion<f64> {
    let n2 = q.norm_squared();
    if (n2 - 1.0).abs() < 1e-6 {
        let mut u = UnitQuaternion::new_unchecked(q);
        u.renormalize_fast();
        u
    } else {
        // Not nalgebra's `new_normalize`: it divides by the norm, this multiplies by its
        // reciprocal, which gives other bits (and the estimates have always been these).
        UnitQuaternion::new_unchecked(q * (1.0 / n2.sqrt()))
    }
}

/// Exp of the rotation vector `rv` (rad): the unit quaternion turning by |rv| about rv. Below
/// ~0.06 rad by a series (its norm is off by < 1.5e-12: callers normalise), else by sin/cos.
pub fn rotation(rv: &Vector3<f64>) -> UnitQuaternion<f64> {
    let v = rv * 0.5;
    let a2 = v.norm_squared();
    if !(a2 < 1e-3) {
        return UnitQuaternion::from_scaled_axis(*rv);
    }
    let c = 1.0 - a2 * (0.5 - a2 * (1.0 / 24.0));
    let s = 1.0 - a2 * (1.0 / 6.0 - a2 * (1.0 / 120.0));
    UnitQuaternion::new_unchecked(Quaternion::from_parts(c, v * s))
}

/// `q * v`, the vector turned by `q`: nalgebra's formula, the same bits, but always inlined (its
/// operator stays a call, with the vector returned through memory, in WebAssembly).
#[inline(always)]
pub fn rotate(q: &UnitQuaternion<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let u = q.imag();
    let t = u.cross(v) * 2.0;
    t * q.w + u.cross(&t) + v
}

#[derive(Clone, Copy, Debug)]
struct Rate {
    t: f64,
    w: Vector3<f64>,
}

/// What one gyro sample did to the integration.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Advance {
    /// Seconds of motion committed into the attitude by this sample (0 if it was only held).
    pub h: f64,
    /// The sample came after a gap: integration restarted from it.
    pub gap: bool,
    /// The sample's time did not advance: it was not used.
    pub ignored: bool,
    /// |What this step's rotation would lose without its middle sample|² (rad², to first
    /// order): a sample of the integration's own error at half the rate, large when fast motion
    /// is sampled coarsely or unevenly (see `FusedParams::coarse_noise`).
    pub coarse_sq: f64,
}

/// Pairs samples into RK4 steps. Rates are stored raw and the bias is subtracted when a step is
/// taken, so a bias estimate that improves in between is used at once.
#[derive(Clone, Debug)]
pub struct Rk4Stepper {
    start: Option<Rate>,
    mid: Option<Rate>,
    /// Longest interval between two gyro samples that is still integrated, in seconds.
    pub max_gap_s: f64,
}

impl Rk4Stepper {
    pub fn new(max_gap_s: f64) -> Self {
        Rk4Stepper { start: None, mid: None, max_gap_s }
    }

    /// Time of the last gyro sample taken in.
    pub fn last_t(&self) -> Option<f64> {
        self.mid.or(self.start).map(|r| r.t)
    }

    /// Forgets the held samples (the attitude itself lives with the caller).
    pub fn reset(&mut self) {
        self.start = None;
        self.mid = None;
    }

    /// Takes one raw gyro sample and advances `q` when a step completes.
    pub fn push(&mut self, t: f64, w_raw: Vector3<f64>, bias: &Vector3<f64>, q: &mut UnitQuaternion<f64>) -> Advance {
        let new = Rate { t, w: w_raw };
        let Some(start) = self.start else {
            self.start = Some(new);
            return Advance::default();
        };
        let last = self.mid.unwrap_or(start);
        let dt = t - last.t;
        if !(dt > 0.0) {
            return Advance { ignored: true, ..Advance::default() };
        }
        if dt > self.max_gap_s {
            // Finish the odd leftover interval, then restart: a stale rate is never stretched.
            let h = self.mid.map_or(0.0, |mid| {
                *q = single_interval(q, &start, &mid, bias);
                mid.t - start.t
            });
            self.start = Some(new);
            self.mid = None;
            return Advance { h, gap: true, ..Advance::default() };
        }
        match self.mid {
            None => {
                self.mid = Some(new);
                Advance::default()
            }
            Some(mid) => {
                let h = t - start.t;
                let w_mid = rate_at(start.t + h / 2.0, &start, &mid, &new);
                *q = rk4_step(q, &(start.w - bias), &(w_mid - bias), &(new.w - bias), h);
                self.start = Some(new);
                self.mid = None;
                let coarse_sq = coarse(&start, &mid, &new).norm_squared();
                Advance { h, coarse_sq, ..Advance::default() }
            }
        }
    }

    /// `q` advanced through a held (not yet committed) interval: what to show now, without lag
    /// (also what the tilt low-pass and the step heading see). Never integrated further, so one
    /// quaternion product does instead of an RK4 step: the rotation vector of a linearly varying
    /// rate to second order, h(ωa + ωb)/2 + h²/12 (ωa × ωb) (the coning term; within 1e-5 rad of
    /// RK4 at 60 Hz and 5 rad/s). Inlined (two callers): as a call, ~1 % in WebAssembly.
    #[inline(always)]
    pub fn provisional(&self, q: &UnitQuaternion<f64>, bias: &Vector3<f64>) -> UnitQuaternion<f64> {
        match (self.start, self.mid) {
            (Some(start), Some(mid)) => {
                let (wa, wb, h) = (start.w - bias, mid.w - bias, mid.t - start.t);
                let rv = (wa + wb) * (0.5 * h) + wa.cross(&wb) * (h * h * (1.0 / 12.0));
                UnitQuaternion::new_unchecked(q.into_inner() * rotation(&rv).into_inner())
            }
            _ => *q,
        }
    }
}

/// What dropping the middle sample `b` would change in the rotation through `a`, `b`, `c`
/// (rad, to first order): the rate's departure from linear between the ends, weighted by the
/// step. A bias cancels out of it.
fn coarse(a: &Rate, b: &Rate, c: &Rate) -> Vector3<f64> {
    let (d1, d2) = (b.t - a.t, c.t - b.t);
    (b.w * (d1 + d2) - a.w * d2 - c.w * d1) * 0.5
}

/// RK4 over one interval with the rate linearly interpolated at its middle.
fn single_interval(q: &UnitQuaternion<f64>, a: &Rate, b: &Rate, bias: &Vector3<f64>) -> UnitQuaternion<f64> {
    let w_mid = (a.w + b.w) * 0.5 - bias;
    rk4_step(q, &(a.w - bias), &w_mid, &(b.w - bias), b.t - a.t)
}

/// The rate at time `t` by linear interpolation through three samples (exact at even spacing).
fn rate_at(t: f64, a: &Rate, b: &Rate, c: &Rate) -> Vector3<f64> {
    let (p, r) = if t <= b.t { (a, b) } else { (b, c) };
    let span = r.t - p.t;
    if span <= 0.0 {
        return b.w;
    }
    let f = ((t - p.t) / span).clamp(0.0, 1.0);
    p.w + (r.w - p.w) * f
}

#[cfg(test)]
mod tests {
    use super::*;

    fn closed_form(w: Vector3<f64>, t: f64) -> UnitQuaternion<f64> {
        UnitQuaternion::from_scaled_axis(w * t)
    }

    #[test]
    fn coarse_is_the_middle_samples_departure_from_linear() {
        let r = |t: f64, w: Vector3<f64>| Rate { t, w };
        let (a, c) = (r(0.0, Vector3::new(1.0, 0.0, 0.0)), r(0.05, Vector3::new(2.0, 1.0, 0.0)));
        // On the line between the ends (uneven spacing too): nothing lost.
        let on_line = r(0.02, Vector3::new(1.4, 0.4, 0.0));
        assert!(coarse(&a, &on_line, &c).norm() < 1e-15);
        // 0.5 rad/s above the line about z: half the step × 0.5.
        let off = r(0.02, Vector3::new(1.4, 0.4, 0.5));
        assert!((coarse(&a, &off, &c) - Vector3::new(0.0, 0.0, 0.0125)).norm() < 1e-15);
    }

    #[test]
    fn rk4_matches_closed_form_at_constant_rate() {
        // 0.5 rad/s about a skew axis, 60 Hz for 10 s: error < 1e-9 rad.
        let w = Vector3::new(0.3, -0.2, 0.346410161513775);
        let mut q = UnitQuaternion::identity();
        let mut s = Rk4Stepper::new(0.3);
        let zero = Vector3::zeros();
        let n = 600;
        for i in 0..=n {
            s.push(i as f64 / 60.0, w, &zero, &mut q);
        }
        let err = q.angle_to(&closed_form(w, n as f64 / 60.0));
        assert!(err < 1e-9, "error {err:e} rad");
    }

    #[test]
    fn rk4_error_at_fast_turns_is_fourth_order() {
        // 3 rad/s: one RK4 step is ~h^5 accurate, so halving h cuts the error ~16x after 10 s... per step 32x.
        let w = Vector3::new(0.0, 3.0, 0.0);
        let run = |rate: f64| {
            let mut q = UnitQuaternion::identity();
            let mut s = Rk4Stepper::new(0.3);
            let n = (10.0 * rate) as usize;
            for i in 0..=n {
                s.push(i as f64 / rate, w, &Vector3::zeros(), &mut q);
            }
            q.angle_to(&closed_form(w, 10.0))
        };
        let (e60, e120) = (run(60.0), run(120.0));
        assert!(e60 < 1e-5, "{e60:e}");
        assert!(e60 / e120 > 12.0, "ratio {}", e60 / e120);
    }

    #[test]
    fn steps_span_two_intervals_and_hold_the_odd_one() {
        let mut s = Rk4Stepper::new(0.3);
        let mut q = UnitQuaternion::identity();
        let w = Vector3::new(0.0, 0.0, 1.0);
        let z = Vector3::zeros();
        assert_eq!(s.push(0.00, w, &z, &mut q).h, 0.0);
        assert_eq!(s.push(0.02, w, &z, &mut q).h, 0.0);
        assert!((s.push(0.04, w, &z, &mut q).h - 0.04).abs() < 1e-15);
        assert!((q.angle() - 0.04).abs() < 1e-9);
        s.push(0.06, w, &z, &mut q);
        let shown = s.provisional(&q, &z);
        assert!((shown.angle() - 0.06).abs() < 1e-9, "held interval is shown");
        assert!((q.angle() - 0.04).abs() < 1e-9, "but not committed");
    }

    #[test]
    fn shown_interval_follows_rk4_when_the_rate_changes() {
        // 60 Hz, a rate swinging from about x to about y at 5 rad/s: the held interval shown
        // by one product stays within 1e-5 rad of an RK4 step over it.
        let (wa, wb, h) = (Vector3::new(5.0, 0.0, 0.0), Vector3::new(0.0, 5.0, 0.0), 1.0 / 60.0);
        let q0 = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.0);
        let mut s = Rk4Stepper::new(0.3);
        let mut q = q0;
        s.push(0.0, wa, &Vector3::zeros(), &mut q);
        s.push(h, wb, &Vector3::zeros(), &mut q);
        let rk4 = rk4_step(&q0, &wa, &((wa + wb) * 0.5), &wb, h);
        let err = s.provisional(&q, &Vector3::zeros()).angle_to(&rk4);
        assert!(err < 1e-5, "{err:e} rad");
    }

    #[test]
    fn uneven_timestamps_use_real_times() {
        let w = Vector3::new(0.7, 0.0, 0.0);
        let mut s = Rk4Stepper::new(0.3);
        let mut q = UnitQuaternion::identity();
        let mut t = 0.0;
        let mut i = 0u32;
        while t < 5.0 {
            s.push(t, w, &Vector3::zeros(), &mut q);
            i += 1;
            t += 0.0167 + 0.004 * ((i * 7919 % 13) as f64 / 13.0 - 0.5);
        }
        let last = s.last_t().unwrap();
        let shown = s.provisional(&q, &Vector3::zeros());
        assert!(shown.angle_to(&closed_form(w, last)) < 1e-9);
    }

    #[test]
    fn gap_is_not_integrated_and_leftover_is() {
        let w = Vector3::new(0.0, 1.0, 0.0);
        let mut s = Rk4Stepper::new(0.3);
        let mut q = UnitQuaternion::identity();
        let z = Vector3::zeros();
        for i in 0..=3 {
            s.push(i as f64 * 0.1, w, &z, &mut q); // Firefox-like 100 ms
        }
        // 0.0..0.2 committed, 0.3 held; then the tab is hidden for 120 s.
        let a = s.push(120.3, w, &z, &mut q);
        assert!(a.gap);
        assert!((a.h - 0.1).abs() < 1e-12, "leftover interval committed");
        assert!((q.angle() - 0.3).abs() < 1e-6, "nothing across the gap");
        assert!(s.push(120.3, w, &z, &mut q).ignored, "repeated t");
        assert!(s.push(119.0, w, &z, &mut q).ignored, "backwards t");
    }

    #[test]
    fn normalized_near_unit_is_the_newton_step_bit_for_bit() {
        // renormalize_fast's q·(3 − ‖q‖²)/2 equals q·(1 − e/2), e = ‖q‖² − 1 (exact near 1).
        let mut x = 0x2545f4914f6cdd1du64;
        for _ in 0..100_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let c = |k: u32| ((x >> (16 * k)) & 0xffff) as f64 / 65536.0 - 0.5;
            let v = Quaternion::new(c(0), c(1), c(2), c(3) + 0.3);
            let q = v * (1.0 / v.norm()) * (1.0 + ((x % 2001) as f64 - 1000.0) * 4e-10);
            let e = q.norm_squared() - 1.0;
            assert!(e.abs() < 1e-6);
            assert_eq!(normalized(q).into_inner(), q * (1.0 - 0.5 * e));
        }
    }

    #[test]
    fn rotate_is_nalgebras_product_bit_for_bit() {
        let mut x = 0x9e3779b97f4a7c15u64;
        let mut c = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 * 20.0 - 10.0
        };
        for _ in 0..100_000 {
            let q = UnitQuaternion::from_quaternion(Quaternion::new(c(), c(), c(), c()));
            let v = Vector3::new(c(), c(), c());
            assert_eq!(rotate(&q, &v), q * v);
        }
    }

    #[test]
    fn bias_is_subtracted() {
        let mut s = Rk4Stepper::new(0.3);
        let mut q = UnitQuaternion::identity();
        let b = Vector3::new(0.01, -0.02, 0.05);
        for i in 0..=120 {
            s.push(i as f64 / 60.0, b, &b, &mut q);
        }
        assert!(q.angle() < 1e-15);
    }
}
