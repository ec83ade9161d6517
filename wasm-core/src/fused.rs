//! The `fused` estimator: an error-state Kalman filter on attitude and gyro bias.
//!
//! Error state δx = [δθ (world frame, rad), δb (rad/s)], q_true = Exp(δθ)·q_est.
//! - Prediction after each RK4 step: δθ grows by −R·δb·h, so bias and attitude errors correlate;
//!   as the phone tilts, each bias component becomes visible to the tilt correction in turn (this
//!   is how a bias about the vertical becomes observable).
//! - Tilt correction: accelerometer readings rotated into the world frame and low-passed there (VQF's
//!   idea), so walking accelerations average out; gated by a χ² test, with recovery after a long
//!   rejection.
//! - At rest: the low-passed raw gyro measures the bias directly.
//! - Heading aid (optional): the platform's absolute orientation as a slow, gated reference for the
//!   heading about world z; its own heading offset is anchored at the first reading.

use crate::rest::low_pass;
use nalgebra::{SMatrix, SVector, UnitQuaternion, Vector2, Vector3};
use std::f64::consts::PI;

type M6 = SMatrix<f64, 6, 6>;
type V6 = SVector<f64, 6>;

const G: f64 = 9.81;

/// Tuning of [`FusedFilter`]; angles in rad, rates in rad/s.
#[derive(Clone, Copy, Debug)]
pub struct FusedParams {
    /// Gyro angle random walk, rad/√s.
    pub gyro_noise: f64,
    /// Extra rate noise per unit of rate (scale-factor and misalignment errors), dimensionless.
    pub gyro_scale_noise: f64,
    /// Bias random walk, rad/s/√s.
    pub bias_walk: f64,
    /// Prior standard deviation of the bias, rad/s (≈ 3 deg/s: raw phone gyros reach 6).
    pub bias_init: f64,
    /// Largest bias magnitude accepted, rad/s.
    pub bias_max: f64,
    /// Time constant of the world-frame accelerometer low-pass, s.
    pub accel_tau_s: f64,
    /// Tilt measurement noise in motion and at rest, rad.
    pub tilt_noise: f64,
    pub tilt_noise_rest: f64,
    /// Tilt updates are rejected beyond this Mahalanobis distance² (χ², 2 dof).
    pub tilt_gate: f64,
    /// After this long without an accepted tilt update, the tilt uncertainty is inflated, s.
    pub tilt_recover_s: f64,
    /// Noise of the at-rest bias measurement, rad/s.
    pub rest_bias_noise: f64,
    /// Use the platform's absolute orientation as a heading reference.
    pub heading_aid: bool,
    /// Heading reference noise, rad, and the least time between two heading updates, s.
    pub heading_noise: f64,
    pub heading_interval_s: f64,
    /// Heading innovations beyond this many σ are rejected; after `heading_reanchor_s` of rejection
    /// the reference's offset is anchored again.
    pub heading_gate_sigma: f64,
    pub heading_reanchor_s: f64,
}

impl Default for FusedParams {
    fn default() -> Self {
        FusedParams {
            gyro_noise: 0.003,
            gyro_scale_noise: 0.01,
            bias_walk: 3e-4,
            bias_init: 0.05,
            bias_max: 0.6,
            accel_tau_s: 2.0,
            tilt_noise: 0.03,
            tilt_noise_rest: 0.01,
            tilt_gate: 16.0,
            tilt_recover_s: 5.0,
            rest_bias_noise: 0.002,
            heading_aid: true,
            heading_noise: 0.35,
            heading_interval_s: 0.5,
            heading_gate_sigma: 3.0,
            heading_reanchor_s: 30.0,
        }
    }
}

#[derive(Clone, Debug)]
pub struct FusedFilter {
    params: FusedParams,
    p: M6,
    bias: Vector3<f64>,
    accel_world_lp: Option<Vector3<f64>>,
    accel_trusted: bool,
    tilt_rejected_s: f64,
    heading_offset: Option<f64>,
    heading_rejected_s: f64,
    since_heading_s: f64,
}

impl FusedFilter {
    pub fn new(params: FusedParams) -> Self {
        let mut f = FusedFilter {
            params,
            p: M6::zeros(),
            bias: Vector3::zeros(),
            accel_world_lp: None,
            accel_trusted: false,
            tilt_rejected_s: 0.0,
            heading_offset: None,
            heading_rejected_s: 0.0,
            since_heading_s: f64::INFINITY,
        };
        f.reset_covariance();
        f
    }

    fn reset_covariance(&mut self) {
        let tilt = 0.2f64.powi(2);
        let b = self.params.bias_init.powi(2);
        self.p = M6::from_diagonal(&V6::new(tilt, tilt, 1e-6, b, b, b));
    }

    /// A new attitude (re-initialised from the accelerometer): forget attitude errors, keep the bias.
    pub fn reset_attitude(&mut self) {
        let bias_p = self.p.fixed_view::<3, 3>(3, 3).into_owned();
        self.reset_covariance();
        self.p.fixed_view_mut::<3, 3>(3, 3).copy_from(&bias_p);
        self.accel_world_lp = None;
        self.heading_offset = None;
    }

    pub fn bias(&self) -> Vector3<f64> {
        self.bias
    }

    pub fn accel_trusted(&self) -> bool {
        self.accel_trusted
    }

    /// Standard deviations of the error state: attitude (rad) and bias (rad/s).
    pub fn sigma(&self) -> (Vector3<f64>, Vector3<f64>) {
        let d = self.p.diagonal().map(|v| v.max(0.0).sqrt());
        (d.fixed_rows::<3>(0).into(), d.fixed_rows::<3>(3).into())
    }

    /// Covariance propagation after an RK4 step of `h` s ending at `q`, at rate magnitude `rate`.
    pub fn predict(&mut self, q: &UnitQuaternion<f64>, h: f64, rate: f64) {
        let p = &self.params;
        let mut f = M6::identity();
        f.fixed_view_mut::<3, 3>(0, 3).copy_from(&(q.to_rotation_matrix().matrix() * -h));
        let rate_var = p.gyro_noise.powi(2) + (p.gyro_scale_noise * rate).powi(2);
        let q_diag = V6::new(rate_var, rate_var, rate_var, p.bias_walk.powi(2), p.bias_walk.powi(2), p.bias_walk.powi(2)) * h;
        self.p = f * self.p * f.transpose() + M6::from_diagonal(&q_diag);
        self.since_heading_s += h;
    }

    /// Feeds one accelerometer reading (device frame) seen at attitude `q`, `dt` s after the last.
    pub fn feed_accel(&mut self, q: &UnitQuaternion<f64>, accel: &Vector3<f64>, dt: f64) {
        let world = q * accel;
        low_pass(&mut self.accel_world_lp, &world, dt, self.params.accel_tau_s);
    }

    /// Tilt correction from the low-passed world-frame accelerometer.
    pub fn correct_tilt(&mut self, q: &mut UnitQuaternion<f64>, h: f64, rest: bool) {
        let Some(a) = self.accel_world_lp else { return };
        let n = a.norm();
        if !(0.5 * G..=1.5 * G).contains(&n) {
            self.reject_tilt(h);
            return;
        }
        let u = a / n;
        // u ≈ e_z + e_z × δθ = (−δθy, δθx, 0).
        let r = Vector2::new(u.x, u.y);
        let mut hm = SMatrix::<f64, 2, 6>::zeros();
        hm[(0, 1)] = -1.0;
        hm[(1, 0)] = 1.0;
        let sigma = if rest { self.params.tilt_noise_rest } else { self.params.tilt_noise };
        let rm = SMatrix::<f64, 2, 2>::identity() * sigma * sigma;
        let s = hm * self.p * hm.transpose() + rm;
        let Some(s_inv) = s.try_inverse() else { return };
        if (r.transpose() * s_inv * r)[0] > self.params.tilt_gate {
            self.reject_tilt(h);
            return;
        }
        self.accel_trusted = true;
        self.tilt_rejected_s = 0.0;
        let k = self.p * hm.transpose() * s_inv;
        self.apply(q, k * r, &(M6::identity() - k * hm));
    }

    fn reject_tilt(&mut self, h: f64) {
        self.accel_trusted = false;
        self.tilt_rejected_s += h;
        if self.tilt_rejected_s > self.params.tilt_recover_s {
            // Long rejection: we, not the accelerometer, are probably wrong. Open up the tilt.
            self.p[(0, 0)] += 0.1;
            self.p[(1, 1)] += 0.1;
            self.tilt_rejected_s = 0.0;
        }
    }

    /// At rest the low-passed raw gyro is the bias.
    pub fn correct_rest_bias(&mut self, q: &mut UnitQuaternion<f64>, gyro_mean: &Vector3<f64>) {
        let r = gyro_mean - self.bias;
        let mut hm = SMatrix::<f64, 3, 6>::zeros();
        hm.fixed_view_mut::<3, 3>(0, 3).fill_with_identity();
        let s = hm * self.p * hm.transpose() + SMatrix::<f64, 3, 3>::identity() * self.params.rest_bias_noise.powi(2);
        let Some(s_inv) = s.try_inverse() else { return };
        let k = self.p * hm.transpose() * s_inv;
        self.apply(q, k * r, &(M6::identity() - k * hm));
    }

    /// Heading correction from the platform's absolute orientation (device → its own z-up world).
    pub fn correct_heading(&mut self, q: &mut UnitQuaternion<f64>, q_ref: &UnitQuaternion<f64>) {
        if !self.params.heading_aid || self.since_heading_s < self.params.heading_interval_s {
            return;
        }
        let interval = self.since_heading_s.min(60.0);
        self.since_heading_s = 0.0;
        let d = q_ref * q.inverse();
        let yaw = 2.0 * d.k.atan2(d.w);
        let Some(offset) = self.heading_offset else {
            self.heading_offset = Some(yaw);
            return;
        };
        let r = wrap(yaw - offset);
        let s = self.p[(2, 2)] + self.params.heading_noise.powi(2);
        if r * r > self.params.heading_gate_sigma.powi(2) * s {
            self.heading_rejected_s += interval;
            if self.heading_rejected_s > self.params.heading_reanchor_s {
                self.heading_offset = Some(yaw);
                self.heading_rejected_s = 0.0;
            }
            return;
        }
        self.heading_rejected_s = 0.0;
        let k: V6 = self.p.column(2) / s;
        let mut hm = SMatrix::<f64, 1, 6>::zeros();
        hm[(0, 2)] = 1.0;
        self.apply(q, k * r, &(M6::identity() - k * hm));
    }

    /// After a gap of `seconds` without samples: the attitude may be anything the user did meanwhile.
    pub fn on_gap(&mut self, seconds: f64) {
        for i in 0..3 {
            self.p[(i, i)] += 0.25;
        }
        let b = (self.params.bias_walk.powi(2) * seconds.min(3600.0)).min(self.params.bias_init.powi(2));
        for i in 3..6 {
            self.p[(i, i)] += b;
        }
        self.accel_world_lp = None;
    }

    /// Applies an error-state correction `dx` with covariance factor `i_kh` (= I − K·H).
    fn apply(&mut self, q: &mut UnitQuaternion<f64>, dx: V6, i_kh: &M6) {
        if !dx.iter().all(|v| v.is_finite()) {
            return;
        }
        let dtheta: Vector3<f64> = dx.fixed_rows::<3>(0).into();
        let db: Vector3<f64> = dx.fixed_rows::<3>(3).into();
        if dtheta.norm() > PI {
            return;
        }
        let rot = UnitQuaternion::from_scaled_axis(dtheta);
        *q = rot * *q;
        q.renormalize();
        if let Some(a) = &mut self.accel_world_lp {
            *a = rot * *a;
        }
        let b = self.bias + db;
        let max = self.params.bias_max;
        self.bias = if b.norm() > max { b * (max / b.norm()) } else { b };
        let p = i_kh * self.p;
        let p = (p + p.transpose()) * 0.5;
        if p.iter().all(|v| v.is_finite()) && (0..6).all(|i| p[(i, i)] > 0.0) {
            self.p = p;
        } else {
            self.reset_covariance();
        }
    }
}

/// Wraps an angle to (−π, π].
pub fn wrap(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(2.0 * PI) - PI;
    if w == -PI { PI } else { w }
}
