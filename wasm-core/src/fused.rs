//! The `fused` estimator: an error-state Kalman filter on attitude, gyro bias and the slowly
//! varying error of the tilt measurement.
//!
//! State x = [δθ (world frame, rad), δb (rad/s), e (tilt measurement error, 2-D)],
//! q_true = Exp(δθ)·q_est, b_true = b_est + δb.
//! - Prediction after each RK4 step: δθ grows by −R·δb·h, so bias and attitude errors correlate;
//!   as the phone tilts, each bias component becomes visible to the tilt correction in turn (this
//!   is how a bias about the vertical becomes observable).
//! - Tilt correction: accelerometer readings rotated into the world frame and low-passed there (VQF's
//!   idea), so walking accelerations average out. What is left (sustained accelerations, turns,
//!   accelerometer bias) varies slowly; it is modelled as a Gauss–Markov state `e`, so it is not
//!   mistaken for gyro bias, which makes the tilt error grow without bound. χ²-gated.
//! - Acceleration rejection and recovery: shaken hard (a run, a swing), a slow world-frame mean of
//!   the accelerometer is the tilt measurement instead; a tilt rejected for long, or that the slow
//!   mean keeps saying is off, snaps to it (heading kept).
//! - At rest: the low-passed raw gyro measures the bias directly.
//! - Platform bias aid: the bias that spans between two platform orientations imply
//!   (platform_rate.rs) is measured, all three components: firmly once the bias is known to be
//!   large, weakly before (a calibrated gyro's bias is smaller than what the spans err by).
//! - Heading aid (optional): the platform's absolute orientation as a slow, gated reference for the
//!   heading about world z; its heading offset is anchored at the first reading. While the gyro
//!   counts as calibrated it only bounds long-term drift, and only while it moves steadily.
//! - The integration's own error (what each step would lose at half the rate) is process noise.
//!
//! As VQF is laid out: [`FusedParams`] (tuning), `Coefficients` (derived from them once) and
//! `State` (all it learns). The filter also schedules itself: the core hands it every RK4 step
//! ([`FusedFilter::after_step`]) and the gyro samples its still delay releases
//! ([`FusedFilter::take_still`]); it runs every `filter_interval_s`.

use crate::decay::Decay;
use crate::frames::G;
use crate::integration::{normalized, rotate, rotation, Advance};
use crate::platform_rate::BiasWitness;
use crate::rest::{low_pass, StillDelay};
use crate::sample::all_finite;
use nalgebra::{SMatrix, SVector, UnitQuaternion, Vector2, Vector3};
use std::f64::consts::PI;

const N: usize = 8;
type Mn = SMatrix<f64, N, N>;
type Vn = SVector<f64, N>;

/// A heading reference is used only by a filter run within this of its time, s.
const HEADING_REF_FRESH_S: f64 = 0.25;

/// Tuning of [`FusedFilter`]; angles in rad, rates in rad/s.
#[derive(Clone, Copy, Debug)]
pub struct FusedParams {
    /// The filter runs once the RK4 steps since its last run span at least this, s (the attitude
    /// moves on every step): every 3 steps at 60 Hz and 50 Hz, 5 at 100 Hz. Default 0.09 (every 4
    /// steps at 60 Hz cost accuracy on real recordings: FrontPocket 3.4° → 4.9° of drift).
    pub filter_interval_s: f64,
    /// Gyro angle random walk, rad/√s. Default 0.003.
    pub gyro_noise: f64,
    /// Extra rate noise per unit of rate (scale-factor and misalignment errors), dimensionless.
    /// Default 0.01.
    pub gyro_scale_noise: f64,
    /// Bias random walk, rad/s/√s. Default 3e-4.
    pub bias_walk: f64,
    /// Prior standard deviation of the bias, rad/s: small, as for the calibrated gyros browsers
    /// deliver. Default 0.15°/s.
    pub bias_init: f64,
    /// The bias's standard deviation once a large bias is detected, rad/s (raw gyros reach
    /// 6 deg/s). Default 2°/s.
    pub large_bias_init: f64,
    /// Largest bias magnitude accepted, rad/s. Default 0.6.
    pub bias_max: f64,
    /// Time constant of the world-frame accelerometer low-pass, s. Default 0.1.
    pub accel_tau_s: f64,
    /// White tilt measurement noise in motion, rad (per update, see `noise_interval_s`). Default 0.01.
    pub tilt_noise: f64,
    /// White tilt measurement noise at rest, rad (per update, see `noise_interval_s`). Default 0.02.
    pub tilt_noise_rest: f64,
    /// The tilt and rest-bias noise figures hold for updates this far apart, s; at other intervals
    /// h their variance is scaled by this / h, so that the information per second does not depend
    /// on how often the filter runs. Default 1/15.
    pub noise_interval_s: f64,
    /// Extra white tilt noise per unit of disturbance (| |a| − g₀ | / g, g₀ = |a| as this
    /// accelerometer reads it at rest), rad. Default 3.
    pub tilt_disturbance_gain: f64,
    /// Extra white tilt noise per unit of turn rate (the largest since the last update), rad per
    /// rad/s: a turning phone's accelerometer also reads the lever arm's centripetal and
    /// tangential accelerations, and its own bias turning with it. Default 0.02.
    pub tilt_rate_noise: f64,
    /// Time constant of the disturbance low-pass, s. Default 0.5.
    pub disturbance_tau_s: f64,
    /// Time constant of g₀'s low-pass (at rest), s. Default 2.
    pub gravity_tau_s: f64,
    /// Slow tilt measurement error: standard deviation, rad. Default 0.015.
    pub tilt_error_sigma: f64,
    /// Slow tilt measurement error: correlation time, s. Default 20.
    pub tilt_error_tau_s: f64,
    /// For `turn_hold_s` after the rate exceeded this, rad/s (and for `settle_s` after
    /// initialisation), tilt residuals correct the attitude only, not the tilt-error state: a fresh
    /// residual then is mostly integration error (scale factor, bias, the start), and the error
    /// state would hold it back for `tilt_error_tau_s`. Default 0.5.
    pub turn_rate: f64,
    /// How long after a turn faster than `turn_rate` tilt residuals leave the tilt-error state
    /// alone, s. Default 2.
    pub turn_hold_s: f64,
    /// Tilt updates are rejected beyond this Mahalanobis distance² (χ², 2 dof). Default 16.
    pub tilt_gate: f64,
    /// After this long without an accepted tilt update, the tilt is taken from the slow
    /// world-frame accelerometer mean (see `recover_tau_s`) once that is near 1 g; the same when
    /// the slow mean stays more than `recover_angle` off the vertical this long, s. Default 3.
    pub tilt_recover_s: f64,
    /// Time constant of the slow world-frame accelerometer mean, s: in a run or a swing its mean
    /// is still gravity (its direction; a saturating accelerometer shortens it). Default 1.5.
    pub recover_tau_s: f64,
    /// A slow mean this far off the vertical for `tilt_recover_s` snaps the tilt to it, rad.
    /// Default 20°.
    pub recover_angle: f64,
    /// Beyond this disturbance the slow mean is the tilt measurement, m/s² (acceleration
    /// rejection: a run, a swing). Default 3.
    pub disturbed_m_s2: f64,
    /// White noise of the slow mean as a tilt measurement, rad per `recover_tau_s`. Default 0.2.
    pub slow_tilt_noise: f64,
    /// Tilt noise of a stall (a sample interval over 1.5× the usual one: a janky page), rad per
    /// (rad/s · s) of rate × excess interval. Default 0.3 (set a priori, not tuned).
    pub stall_noise: f64,
    /// Tilt corrections within this after a stall are not watched for a large bias, s. Default 0
    /// (off): under `panowalk accuracy --degrade`'s jank (samples dropped one by one, so nearly
    /// every filter run follows a "stall") a hold of 1 s kept the large-bias mode off for good,
    /// and raw gyros drifted: uncalibrated median 14.4 / 20.1° with no hold, 75.8 / 51.4° with it.
    pub stall_hold_s: f64,
    /// Rest time measuring a small bias (≤ 3 × `bias_init`) that leaves the large-bias mode, s.
    /// Default 3.
    pub leave_large_bias_s: f64,
    /// Noise of the at-rest bias measurement, rad/s. Default 0.002.
    pub rest_bias_noise: f64,
    /// χ² gate (3 dof) of the at-rest bias measurement when its rate is not plausible as a bias
    /// (see `rest_plausible_bias`). Default 16.
    pub rest_gate: f64,
    /// How long rests must keep disagreeing (rejected by `rest_gate`) before they count as a
    /// large bias, s. Default 5.
    pub rest_large_bias_s: f64,
    /// Rest rates up to this are taken as bias at once, rad/s (raw phone gyros reach ~6 deg/s).
    /// Default 6°/s.
    pub rest_plausible_bias: f64,
    /// Use the platform's absolute orientation as a heading reference. Default true.
    pub heading_aid: bool,
    /// Noise of the bias the platform's orientation implies over a 1-s span (see
    /// platform_rate.rs), rad/s; `None`: not used. Default 0.5°/s.
    pub platform_bias_noise: Option<f64>,
    /// Its χ² gate (3 dof). Default 16.
    pub platform_bias_gate: f64,
    /// The same while the gyro counts as calibrated, rad/s; `None`: not used then. Default 4°/s:
    /// a calibrated gyro's bias is smaller than what a span errs by where the platform's compass
    /// pulls its heading (up to 0.6°/s on the dev files' Nexus 5), and that error lasts tens of
    /// seconds, so the spans are far from independent: 0.6°/s × √45 ≈ 4°/s.
    pub platform_bias_noise_calibrated: Option<f64>,
    /// Seconds after initialisation before tilt corrections are watched (and teach the tilt
    /// error). Default 3.
    pub settle_s: f64,
    /// Time constant of the watched tilt-correction rate, s. Default 5.
    pub correction_tau_s: f64,
    /// A steady tilt-correction rate above this means a large bias, rad/s. Default 0.7°/s.
    pub large_bias_rate: f64,
    /// The attitude's process noise grows by this × `Advance::coarse_sq`: the integration's own
    /// error, which a coarse or uneven sampling of fast motion (a janky page) makes large, and
    /// which the tilt corrections should not teach the bias. Default 0.1.
    pub coarse_noise: f64,
    /// A steady heading-innovation rate above this means a large vertical bias, rad/s; `None`:
    /// the heading innovations are not watched. Default `None` (indoor compasses swing too much).
    pub heading_watch_rate: Option<f64>,
    /// Time constant of the watched heading-innovation rate, s (longer than for tilt: indoor
    /// compasses swing). Default 20.
    pub heading_watch_tau_s: f64,
    /// Heading reference noise once a large bias is known, rad. Default 0.5.
    pub heading_noise: f64,
    /// Heading reference noise while the gyro counts as calibrated, rad. Default 3: a weak
    /// pull, which over minutes of updates bounds the gyro's drift about the vertical.
    pub heading_noise_calibrated: f64,
    /// The least time between two heading updates, s. Default 0.5.
    pub heading_interval_s: f64,
    /// While the gyro counts as calibrated, the reference is used only once its innovation has
    /// moved slower than this for `heading_steady_s` (a compass swung by a magnet moves it
    /// faster than a calibrated gyro drifts), rad/s; `None`: always. Default 5°/s, 5 s.
    pub heading_steady_rate: Option<f64>,
    pub heading_steady_s: f64,
    /// Heading innovations beyond this many σ are rejected. Default 3.
    pub heading_gate_sigma: f64,
    /// After this long of rejected heading innovations the reference's offset is anchored
    /// again, s. Default 30.
    pub heading_reanchor_s: f64,
}

impl Default for FusedParams {
    fn default() -> Self {
        FusedParams {
            filter_interval_s: 0.09,
            gyro_noise: 0.003,
            gyro_scale_noise: 0.01,
            bias_walk: 3e-4,
            bias_init: 0.15f64.to_radians(),
            large_bias_init: 2f64.to_radians(),
            bias_max: 0.6,
            accel_tau_s: 0.1,
            tilt_noise: 0.01,
            tilt_noise_rest: 0.02,
            noise_interval_s: 1.0 / 15.0,
            tilt_disturbance_gain: 3.0,
            tilt_rate_noise: 0.02,
            disturbance_tau_s: 0.5,
            gravity_tau_s: 2.0,
            tilt_error_sigma: 0.015,
            tilt_error_tau_s: 20.0,
            turn_rate: 0.5,
            turn_hold_s: 2.0,
            tilt_gate: 16.0,
            tilt_recover_s: 3.0,
            recover_tau_s: 1.5,
            recover_angle: 20f64.to_radians(),
            disturbed_m_s2: 3.0,
            slow_tilt_noise: 0.2,
            stall_noise: 0.3,
            stall_hold_s: 0.0,
            leave_large_bias_s: 3.0,
            rest_bias_noise: 0.002,
            rest_gate: 16.0,
            rest_large_bias_s: 5.0,
            rest_plausible_bias: 6f64.to_radians(),
            heading_aid: true,
            platform_bias_noise: Some(0.5f64.to_radians()),
            platform_bias_gate: 16.0,
            platform_bias_noise_calibrated: Some(4f64.to_radians()),
            settle_s: 3.0,
            correction_tau_s: 5.0,
            large_bias_rate: 0.7f64.to_radians(),
            coarse_noise: 0.1,
            heading_watch_rate: None,
            heading_watch_tau_s: 20.0,
            heading_noise: 0.5,
            heading_noise_calibrated: 3.0,
            heading_interval_s: 0.5,
            heading_steady_rate: Some(5f64.to_radians()),
            heading_steady_s: 5.0,
            heading_gate_sigma: 3.0,
            heading_reanchor_s: 30.0,
        }
    }
}

/// The `fused` estimator (see the module's notes): its parameters, coefficients and state.
#[derive(Clone, Debug)]
pub struct FusedFilter {
    params: FusedParams,
    coeffs: Coefficients,
    state: State,
}

/// Derived from the parameters once: the first-order low-passes' decays, one per time constant
/// (each caches its value for the last interval).
#[derive(Clone, Copy, Debug)]
struct Coefficients {
    tilt_error: Decay,
    disturbance: Decay,
    gravity: Decay,
    accel: Decay,
    /// Of the slow world-frame accelerometer mean (`recover_tau_s`).
    slow: Decay,
    correction: Decay,
    /// Of the at-rest gyro mean.
    rest: Decay,
    /// The at-rest gyro mean is a measurement once it has averaged this long, s.
    rest_tau_s: f64,
    /// cos(`recover_angle`).
    recover_cos: f64,
}

/// What the filter learns and remembers.
#[derive(Clone, Debug)]
struct State {
    p: Mn,
    bias: Vector3<f64>,
    /// Estimated slow error of the tilt measurement (world x/y components of u).
    tilt_error: Vector2<f64>,
    accel_world_lp: Option<Vector3<f64>>,
    /// The same over `recover_tau_s` (the tilt measurement when shaken, and what a lost tilt
    /// recovers to), and the seconds of readings in it.
    accel_world_slow: Option<Vector3<f64>>,
    slow_s: f64,
    accel_trusted: bool,
    /// Low-passed | |a| − g₀ |, m/s²: how much the accelerometer is disturbed by motion.
    disturbance: f64,
    /// g₀: |a| at rest, m/s². Accelerometer bias and scale make it differ from 9.81 by up to
    /// ~0.2 m/s²; against 9.81 that offset would count as disturbance for good.
    gravity: f64,
    tilt_rejected_s: f64,
    /// Seconds the slow mean has been more than `recover_angle` off the vertical.
    tilt_off_s: f64,
    heading_offset: Option<f64>,
    heading_rejected_s: f64,
    since_heading_s: f64,
    since_init_s: f64,
    /// Seconds since the rate last exceeded `turn_rate`.
    since_turn_s: f64,
    /// The largest rate over the interval last predicted, rad/s.
    rate: f64,
    correction_rate: Vector2<f64>,
    /// Σ `Advance::coarse_sq` since the filter last ran, rad².
    filter_coarse_sq: f64,
    /// Seconds the heading innovation has moved slower than `heading_steady_rate`.
    heading_steady_s: f64,
    last_heading_innovation: Option<f64>,
    heading_rate: f64,
    large_bias: bool,
    rest_rejected_s: f64,
    /// Seconds since the last stall.
    since_stall_s: f64,
    /// Seconds of confirmed rest measuring a small bias while in the large-bias mode.
    small_rest_s: f64,
    /// Low-passed raw gyro over confirmed rest samples (the bias measurement), and for how long.
    rest_mean: Option<Vector3<f64>>,
    rest_mean_s: f64,
    /// The newest released sample confirmed rest with a settled mean.
    rest_confirmed: bool,
    /// Integration time and largest squared rate since the filter last ran.
    filter_h: f64,
    filter_rate_sq: f64,
    /// The longest sample interval since the filter last ran beyond 1.5× the usual one (a
    /// low-pass of the intervals), s: a janky page's stalls.
    filter_excess_s: f64,
    usual_dt: Option<f64>,
    /// The newest heading reference: (time, device → its own z-up world).
    heading_ref: Option<(f64, UnitQuaternion<f64>)>,
}

impl FusedFilter {
    /// A filter with these parameters; `rest_tau_s` is the rest detector's low-pass time constant,
    /// which the at-rest gyro mean shares.
    pub fn new(params: FusedParams, rest_tau_s: f64) -> Self {
        let coeffs = Coefficients {
            tilt_error: Decay::new(params.tilt_error_tau_s),
            disturbance: Decay::new(params.disturbance_tau_s),
            gravity: Decay::new(params.gravity_tau_s),
            accel: Decay::new(params.accel_tau_s),
            slow: Decay::new(params.recover_tau_s),
            correction: Decay::new(params.correction_tau_s),
            rest: Decay::new(rest_tau_s),
            rest_tau_s,
            recover_cos: params.recover_angle.cos(),
        };
        let state = State {
            p: Mn::zeros(),
            bias: Vector3::zeros(),
            tilt_error: Vector2::zeros(),
            accel_world_lp: None,
            accel_world_slow: None,
            slow_s: 0.0,
            accel_trusted: false,
            disturbance: 0.0,
            gravity: G,
            tilt_rejected_s: 0.0,
            tilt_off_s: 0.0,
            heading_offset: None,
            heading_rejected_s: 0.0,
            since_heading_s: f64::INFINITY,
            since_init_s: 0.0,
            since_turn_s: f64::INFINITY,
            rate: 0.0,
            correction_rate: Vector2::zeros(),
            filter_coarse_sq: 0.0,
            heading_steady_s: 0.0,
            last_heading_innovation: None,
            heading_rate: 0.0,
            large_bias: false,
            rest_rejected_s: 0.0,
            since_stall_s: f64::INFINITY,
            small_rest_s: 0.0,
            rest_mean: None,
            rest_mean_s: 0.0,
            rest_confirmed: false,
            filter_h: 0.0,
            filter_rate_sq: 0.0,
            filter_excess_s: 0.0,
            usual_dt: None,
            heading_ref: None,
        };
        let mut f = FusedFilter { params, coeffs, state };
        f.reset_covariance();
        f
    }

    /// Takes the gyro samples `delay` lets through by `t` (once per gyro sample, before
    /// [`FusedFilter::after_step`]): confirmed rest feeds the at-rest mean, anything else
    /// forgets it.
    pub fn take_still(&mut self, delay: &mut StillDelay, t: f64, calibrating: bool) {
        let s = &mut self.state;
        s.rest_confirmed = false;
        while let Some(r) = delay.pop(t, calibrating) {
            if r.rest {
                low_pass(&mut s.rest_mean, &r.gyro, r.dt, &mut self.coeffs.rest);
                s.rest_mean_s += r.dt;
            } else {
                s.rest_mean = None;
                s.rest_mean_s = 0.0;
            }
            // The mean is a measurement once it has averaged over its own time constant.
            s.rest_confirmed = r.rest && s.rest_mean_s >= self.coeffs.rest_tau_s;
        }
    }

    /// The platform's absolute orientation at `t` (device → its own z-up world), a heading reference.
    pub fn set_heading_reference(&mut self, t: f64, q: UnitQuaternion<f64>) {
        self.state.heading_ref = Some((t, q));
    }

    /// After the RK4 step `adv` ending at attitude `q` (at time `t`, `dt` s after the last sample,
    /// raw rate `gyro`): runs the filter on the steps since its last run once they span
    /// `filter_interval_s` (or after a gap): a stall's extra tilt noise, prediction, then, once
    /// `initialized`, the tilt, rest-bias and heading corrections.
    /// `rest`: the phone is at rest (or held still); `calibrating`: held still on request.
    #[allow(clippy::too_many_arguments)] // one call per RK4 step, each argument a fact of it
    pub fn after_step(
        &mut self,
        q: &mut UnitQuaternion<f64>,
        t: f64,
        dt: f64,
        gyro: &Vector3<f64>,
        adv: Advance,
        initialized: bool,
        rest: bool,
        calibrating: bool,
    ) {
        let s = &mut self.state;
        s.filter_h += adv.h;
        s.filter_coarse_sq += adv.coarse_sq;
        s.filter_rate_sq = s.filter_rate_sq.max((gyro - s.bias).norm_squared());
        if dt > 0.0 {
            let usual = *s.usual_dt.get_or_insert(dt);
            s.filter_excess_s = s.filter_excess_s.max(dt - 1.5 * usual);
            // Slow enough that stalls (a few per second at most) do not move it much.
            s.usual_dt = Some(usual + (dt.min(4.0 * usual) - usual) * 0.02);
        }
        if s.filter_h < self.params.filter_interval_s && !adv.gap {
            return;
        }
        let (h, rate, excess) = (s.filter_h, s.filter_rate_sq.sqrt(), s.filter_excess_s);
        s.filter_h = 0.0;
        s.filter_rate_sq = 0.0;
        s.filter_excess_s = 0.0;
        let coarse_sq = s.filter_coarse_sq;
        s.filter_coarse_sq = 0.0;
        if excess > 0.0 {
            self.on_stall(excess, rate);
        }
        self.predict(q, h, rate, coarse_sq);
        if !initialized {
            return;
        }
        self.correct_tilt(q, h, rest);
        if let (true, Some(mean)) = (self.state.rest_confirmed, self.state.rest_mean) {
            self.correct_rest_bias(q, &mean, h, calibrating);
        }
        if let Some((t_ref, q_ref)) = self.state.heading_ref {
            if (t - t_ref).abs() < HEADING_REF_FRESH_S {
                self.correct_heading(q, &q_ref);
            }
        }
    }

    fn reset_covariance(&mut self) {
        let tilt = 0.2f64.powi(2);
        let b = self.params.bias_init.powi(2);
        let e = self.params.tilt_error_sigma.powi(2);
        self.state.p = Mn::from_diagonal(&Vn::from_column_slice(&[tilt, tilt, 1e-6, b, b, b, e, e]));
    }

    /// A new attitude (re-initialised from the accelerometer): forget attitude errors, keep the bias.
    pub fn reset_attitude(&mut self) {
        let bias_p = block::<3, 3>(&self.state.p, 3, 3);
        self.reset_covariance();
        self.state.p.fixed_view_mut::<3, 3>(3, 3).copy_from(&bias_p);
        self.state.accel_world_lp = None;
        self.state.accel_world_slow = None;
        self.state.slow_s = 0.0;
        self.state.tilt_error = Vector2::zeros();
        self.state.heading_offset = None;
        self.state.since_init_s = 0.0;
        self.state.correction_rate = Vector2::zeros();
    }

    pub fn bias(&self) -> Vector3<f64> {
        self.state.bias
    }

    pub fn accel_trusted(&self) -> bool {
        self.state.accel_trusted
    }

    /// Covariance propagation after an RK4 step of `h` s ending at `q`, at rate magnitude `rate`,
    /// the integration's own error variance `coarse_sq` (rad², see `coarse_noise`) added.
    /// F = I except F_θb = −R·h and F_ee = φ·I; written out by blocks (8×8 products cost 4× more).
    fn predict(&mut self, q: &UnitQuaternion<f64>, h: f64, rate: f64, coarse_sq: f64) {
        let p = &self.params;
        let a = q.to_rotation_matrix().into_inner() * -h;
        let phi = self.coeffs.tilt_error.at(h);
        let m = &mut self.state.p;
        let p_bt = block::<3, 3>(m, 3, 0);
        let p_bb = block::<3, 3>(m, 3, 3);
        let p_be = block::<3, 2>(m, 3, 6);
        // P'bθ = Pbθ + Pbb Aᵀ, and P'θθ = Pθθ + A Pbθ + Pθb Aᵀ + A Pbb Aᵀ = Pθθ + A Pbθ + (A P'bθ)ᵀ.
        // (P is kept exactly symmetric, so each block is read from whichever side is cheaper.)
        let at = a.transpose();
        let bt = p_bt + p_bb * at;
        let x = a * p_bt;
        let y = a * bt;
        let tt = block::<3, 3>(m, 0, 0) + x + y.transpose();
        let tt = (tt + tt.transpose()) * 0.5; // symmetric to the last bit
        let et = (block::<2, 3>(m, 6, 0) + p_be.transpose() * at) * phi;
        let be = p_be * phi;
        let ee = block::<2, 2>(m, 6, 6) * (phi * phi);
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&tt);
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&bt);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&bt.transpose());
        m.fixed_view_mut::<2, 3>(6, 0).copy_from(&et);
        m.fixed_view_mut::<3, 2>(0, 6).copy_from(&et.transpose());
        m.fixed_view_mut::<3, 2>(3, 6).copy_from(&be);
        m.fixed_view_mut::<2, 3>(6, 3).copy_from(&be.transpose());
        m.fixed_view_mut::<2, 2>(6, 6).copy_from(&ee);
        let rate_var = (p.gyro_noise.powi(2) + (p.gyro_scale_noise * rate).powi(2)) * h + p.coarse_noise * coarse_sq;
        let walk = p.bias_walk.powi(2) * h;
        let e = p.tilt_error_sigma.powi(2) * (1.0 - phi * phi);
        for (i, v) in [rate_var, rate_var, rate_var, walk, walk, walk, e, e].into_iter().enumerate() {
            m[(i, i)] += v;
        }
        self.state.tilt_error *= phi;
        self.state.since_heading_s += h;
        self.state.since_stall_s += h;
        self.state.since_turn_s = if rate > self.params.turn_rate { 0.0 } else { self.state.since_turn_s + h };
        self.state.rate = rate;
    }

    /// Feeds one accelerometer reading (device frame) seen at attitude `q`, `dt` s after the last.
    pub fn feed_accel(&mut self, q: &UnitQuaternion<f64>, accel: &Vector3<f64>, dt: f64, rest: bool) {
        let world = rotate(q, accel);
        let dt = dt.clamp(0.0, 1.0);
        let n = accel.norm();
        if rest && (0.9 * G..=1.1 * G).contains(&n) {
            self.state.gravity += (n - self.state.gravity) * self.coeffs.gravity.gain(dt);
        }
        let k = self.coeffs.disturbance.gain(dt);
        self.state.disturbance += ((n - self.state.gravity).abs() - self.state.disturbance) * k;
        low_pass(&mut self.state.accel_world_lp, &world, dt, &mut self.coeffs.accel);
        // A plain mean until it spans its time constant, then a low-pass: its first reading (one
        // stride of a run) must not weigh 37 % of it.
        self.state.slow_s += dt;
        let mut k = self.coeffs.slow.gain(dt);
        if self.state.slow_s < self.params.recover_tau_s {
            k = k.max(dt / self.state.slow_s.max(1e-3));
        }
        self.state.accel_world_slow = Some(match self.state.accel_world_slow {
            Some(y) => y + (world - y) * k,
            None => world,
        });
    }

    /// Tilt correction from the low-passed world-frame accelerometer; its white noise grows with
    /// the recent disturbance. Shaken hard, from the slow mean instead.
    fn correct_tilt(&mut self, q: &mut UnitQuaternion<f64>, h: f64, rest: bool) {
        if self.watch_slow_mean(q, h) {
            return;
        }
        let p = &self.params;
        // Shaken hard (a run, a swing), the short low-pass is mostly motion: the slow mean, whose
        // errors last about its time constant, measures the tilt instead.
        let slow = self.state.disturbance > p.disturbed_m_s2 && self.state.slow_s >= p.recover_tau_s;
        let (a, lo) = if slow { (self.state.accel_world_slow, 0.4) } else { (self.state.accel_world_lp, 0.5) };
        let Some(a) = a else { return };
        let n = a.norm();
        if !(lo * G..=1.5 * G).contains(&n) {
            self.reject_tilt(h);
            return;
        }
        let u = a * (1.0 / n);
        if u.z < 0.5 {
            // Over 60° off (upside down looks like no error at all to the linear model).
            self.reject_tilt(h);
            return;
        }
        // u ≈ e_z + e_z × δθ + e = (−δθy + e_x, δθx + e_y, 0).
        let r = Vector2::new(u.x, u.y) - self.state.tilt_error;
        let mut hm = SMatrix::<f64, 2, N>::zeros();
        hm[(0, 1)] = -1.0;
        hm[(1, 0)] = 1.0;
        hm[(0, 6)] = 1.0;
        hm[(1, 7)] = 1.0;
        let base = if rest { p.tilt_noise_rest } else { p.tilt_noise };
        let var = if slow {
            p.slow_tilt_noise.powi(2) * (p.recover_tau_s / h.max(1e-3)).max(1.0)
        } else {
            (base * base
                + (p.tilt_disturbance_gain * self.state.disturbance * (1.0 / G)).powi(2)
                + (p.tilt_rate_noise * self.state.rate).powi(2))
                * self.per_update(h)
        };
        let rm = SMatrix::<f64, 2, 2>::identity() * var;
        // Tilt never corrects the heading through correlations, and teaches the bias only once the
        // bias is known to be large (see `watch_corrections`): measured on real phones, either one
        // otherwise turns the accelerometer's slow errors into heading drift.
        let learn = self.state.large_bias || rest;
        let e_learn = self.state.since_turn_s > p.turn_hold_s && self.state.since_init_s > p.settle_s;
        let mask = [true, true, false, learn, learn, learn, e_learn, e_learn];
        if let Some(dtheta) = self.update(q, r, hm, rm, p.tilt_gate, mask) {
            self.watch_corrections(&dtheta, h);
            self.state.accel_trusted = true;
            self.state.tilt_rejected_s = 0.0;
        } else {
            self.reject_tilt(h);
        }
    }

    /// The factor on a measurement variance for an update `h` s after the last (see `noise_interval_s`).
    fn per_update(&self, h: f64) -> f64 {
        self.params.noise_interval_s / h.max(1e-3)
    }

    /// A bias of several deg/s shows as a steady tilt correction of that rate; the accelerometer's
    /// own slow errors stay well below it. Past `large_bias_rate` for a while, learn the bias from tilt.
    fn watch_corrections(&mut self, dtheta: &Vector3<f64>, h: f64) {
        self.state.since_init_s += h;
        if self.state.large_bias
            || self.state.since_init_s < self.params.settle_s
            || h <= 0.0
            || self.state.since_stall_s < self.params.stall_hold_s
        {
            return;
        }
        let k = self.coeffs.correction.gain(h);
        self.state.correction_rate += (Vector2::new(dtheta.x, dtheta.y) * (1.0 / h) - self.state.correction_rate) * k;
        if self.state.correction_rate.norm_squared() > self.params.large_bias_rate.powi(2) {
            self.enter_large_bias();
        }
    }

    /// From now on the bias may be large: open its uncertainty and let tilt teach it.
    fn enter_large_bias(&mut self) {
        if self.state.large_bias {
            return;
        }
        self.state.large_bias = true;
        let extra = self.params.large_bias_init.powi(2) - self.params.bias_init.powi(2);
        for i in 3..6 {
            self.state.p[(i, i)] += extra.max(0.0);
        }
    }

    /// True once the gyro is known to have a large bias (raw, uncalibrated gyros).
    pub fn large_bias(&self) -> bool {
        self.state.large_bias
    }

    fn reject_tilt(&mut self, h: f64) {
        self.state.accel_trusted = false;
        self.state.tilt_rejected_s += h;
    }

    /// Long rejection, or a slow mean that stays off the vertical: we, not the accelerometer, are
    /// probably wrong (a start in a run, a divergence, a stretch of garbage). Once the slow mean
    /// looks like gravity alone (near 1 g), snap the tilt to it, keeping the heading. True when
    /// it snapped.
    fn watch_slow_mean(&mut self, q: &mut UnitQuaternion<f64>, h: f64) -> bool {
        let s = &mut self.state;
        let Some(a) = s.accel_world_slow else { return false };
        let n = a.norm();
        // Phone accelerometers saturate at 2 g in a run, which shortens the mean (to 0.5-0.8 g
        // measured on RunningHand trials); its direction stays within ~10° of the vertical.
        if s.slow_s < self.params.recover_tau_s || !(0.4 * G..=1.3 * G).contains(&n) {
            return false;
        }
        let off = a.z < n * self.coeffs.recover_cos;
        s.tilt_off_s = if off { s.tilt_off_s + h } else { 0.0 };
        // Right after a start the attitude came from one reading: a mean that disagrees then is
        // believed at once.
        let recover = self.params.tilt_recover_s;
        let fresh = s.slow_s < self.params.recover_tau_s + h;
        if !(off && fresh) && s.tilt_rejected_s <= recover && s.tilt_off_s <= recover {
            return false;
        }
        s.tilt_rejected_s = 0.0;
        s.tilt_off_s = 0.0;
        let fix =
            UnitQuaternion::rotation_between(&a, &Vector3::z()).unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), PI));
        *q = fix * *q;
        s.accel_world_slow = Some(fix * a);
        s.accel_world_lp = s.accel_world_lp.map(|v| fix * v);
        s.tilt_error = Vector2::zeros();
        let tilt = 0.05f64.powi(2);
        for i in [0, 1] {
            s.p.row_mut(i).fill(0.0);
            s.p.column_mut(i).fill(0.0);
            s.p[(i, i)] = tilt;
        }
        true
    }

    /// At rest the low-passed raw gyro is the bias. A steady slow turn also looks like rest to the
    /// detector: a rest rate within what phone gyros' biases reach (`rest_plausible_bias`) is
    /// believed at once (opening the large-bias mode if needed); a faster one only after rests
    /// keep saying so for `rest_large_bias_s`. `known_still` (the app's "hold still") skips this.
    fn correct_rest_bias(&mut self, q: &mut UnitQuaternion<f64>, gyro_mean: &Vector3<f64>, h: f64, known_still: bool) {
        let r = gyro_mean - self.state.bias;
        let mut hm = SMatrix::<f64, 3, N>::zeros();
        hm.fixed_view_mut::<3, 3>(0, 3).fill_with_identity();
        let rm = SMatrix::<f64, 3, 3>::identity() * (self.params.rest_bias_noise.powi(2) * self.per_update(h));
        let plausible = known_still || gyro_mean.norm() <= self.params.rest_plausible_bias;
        if plausible && r.norm() > 3.0 * self.params.bias_init {
            self.enter_large_bias();
        }
        let gate = if plausible { f64::INFINITY } else { self.params.rest_gate };
        if self.update(q, r, hm, rm, gate, [true; N]).is_some() {
            self.state.rest_rejected_s = 0.0;
            self.watch_small_bias(gyro_mean, h);
            return;
        }
        self.state.rest_rejected_s += h;
        if self.state.rest_rejected_s > self.params.rest_large_bias_s {
            self.enter_large_bias();
            self.state.rest_rejected_s = 0.0;
        }
    }

    /// The large-bias mode can be wrong (a janky page's timing errors look like a bias to the
    /// tilt): a rest that measures the bias within what a calibrated gyro has, for
    /// `leave_large_bias_s`, leaves it (the bias itself was just measured).
    fn watch_small_bias(&mut self, gyro_mean: &Vector3<f64>, h: f64) {
        let s = &mut self.state;
        let small = gyro_mean.norm() <= 3.0 * self.params.bias_init;
        s.small_rest_s = if small && s.large_bias { s.small_rest_s + h } else { 0.0 };
        if s.small_rest_s <= self.params.leave_large_bias_s {
            return;
        }
        s.large_bias = false;
        s.small_rest_s = 0.0;
        s.correction_rate = Vector2::zeros();
        let b = self.params.bias_init.powi(2);
        for i in 3..6 {
            s.p[(i, i)] = s.p[(i, i)].min(b);
        }
    }

    /// The bias a span between two platform orientations implies (see platform_rate.rs).
    pub fn correct_platform_bias(&mut self, q: &mut UnitQuaternion<f64>, w: &BiasWitness) {
        let p = &self.params;
        // A compass that swings the platform's heading (see `heading_steady_rate`) makes its
        // spans err as much: a calibrated gyro waits for it to settle.
        if !self.state.large_bias && self.state.heading_ref.is_some() && !self.heading_steady() {
            return;
        }
        let noise = if self.state.large_bias { p.platform_bias_noise } else { p.platform_bias_noise_calibrated };
        let Some(noise) = noise else { return };
        let r = w.bias - self.state.bias;
        let mut hm = SMatrix::<f64, 3, N>::zeros();
        hm.fixed_view_mut::<3, 3>(0, 3).fill_with_identity();
        let rm = SMatrix::<f64, 3, 3>::identity() * (noise.powi(2) / w.span_s.max(0.1));
        self.update(q, r, hm, rm, self.params.platform_bias_gate, [true; N]);
    }

    /// The platform's heading has moved steadily against ours for `heading_steady_s` (or
    /// steadiness is not asked for).
    fn heading_steady(&self) -> bool {
        self.params.heading_steady_rate.is_none() || self.state.heading_steady_s >= self.params.heading_steady_s
    }

    /// Heading correction from the platform's absolute orientation (device → its own z-up world).
    fn correct_heading(&mut self, q: &mut UnitQuaternion<f64>, q_ref: &UnitQuaternion<f64>) {
        if !self.params.heading_aid || self.state.since_heading_s < self.params.heading_interval_s {
            return;
        }
        let interval = self.state.since_heading_s.min(60.0);
        self.state.since_heading_s = 0.0;
        let d = q_ref * q.inverse();
        let yaw = 2.0 * d.k.atan2(d.w);
        let Some(offset) = self.state.heading_offset else {
            self.state.heading_offset = Some(yaw);
            self.state.last_heading_innovation = None;
            return;
        };
        let r = wrap(yaw - offset);
        // A heading that runs away from the reference at a steady rate is a large vertical bias.
        if let (Some(watch), Some(prev)) = (self.params.heading_watch_rate, self.state.last_heading_innovation) {
            let k = 1.0 - (-interval / self.params.heading_watch_tau_s).exp();
            self.state.heading_rate += (wrap(r - prev) / interval - self.state.heading_rate) * k;
            if self.state.since_init_s > self.params.settle_s && self.state.heading_rate.abs() > watch {
                self.enter_large_bias();
            }
        }
        if let Some(limit) = self.params.heading_steady_rate {
            let steady = self.state.last_heading_innovation.is_some_and(|prev| wrap(r - prev).abs() <= limit * interval);
            self.state.heading_steady_s = if steady { self.state.heading_steady_s + interval } else { 0.0 };
        }
        self.state.last_heading_innovation = Some(r);
        // (With a large bias the gyro itself drifts that fast: the reference is its witness.)
        if !self.state.large_bias && !self.heading_steady() {
            return;
        }
        // With a calibrated gyro, a minute of gyro heading beats an indoor compass: the steady
        // reference only bounds long-term drift. With a large bias it is the bias's best witness.
        let noise = if self.state.large_bias { self.params.heading_noise } else { self.params.heading_noise_calibrated };
        let s = self.state.p[(2, 2)] + noise.powi(2);
        if r * r > self.params.heading_gate_sigma.powi(2) * s {
            self.state.heading_rejected_s += interval;
            if self.state.heading_rejected_s > self.params.heading_reanchor_s {
                self.state.heading_offset = Some(yaw);
                self.state.heading_rejected_s = 0.0;
                self.state.last_heading_innovation = None;
            }
            return;
        }
        self.state.heading_rejected_s = 0.0;
        let mut hm = SMatrix::<f64, 1, N>::zeros();
        hm[(0, 2)] = 1.0;
        let rm = SMatrix::<f64, 1, 1>::new(noise.powi(2));
        self.update(q, SVector::<f64, 1>::new(r), hm, rm, f64::INFINITY, [true; N]);
    }

    /// A sample interval `excess` s longer than usual at rates up to `rate` (a janky page's
    /// stall): the rate was interpolated across it, so the tilt is that much less certain, and
    /// the tilt corrections that follow say nothing about the bias.
    fn on_stall(&mut self, excess: f64, rate: f64) {
        // Tilt only: the accelerometer corrects it. A heading made as uncertain would be handed
        // to the platform's compass, its only other witness (indoor compasses swing).
        let v = (self.params.stall_noise * rate * excess).powi(2);
        for i in 0..2 {
            self.state.p[(i, i)] += v;
        }
        self.state.since_stall_s = 0.0;
    }

    /// After a gap of `seconds` without samples: the attitude may be anything the user did
    /// meanwhile, and the rest mean is forgotten.
    pub fn on_gap(&mut self, seconds: f64) {
        self.state.rest_mean = None;
        self.state.rest_mean_s = 0.0;
        for i in 0..3 {
            self.state.p[(i, i)] += 0.25;
        }
        let b = (self.params.bias_walk.powi(2) * seconds.min(3600.0)).min(self.params.bias_init.powi(2));
        for i in 3..6 {
            self.state.p[(i, i)] += b;
        }
        self.state.accel_world_lp = None;
        self.state.accel_world_slow = None;
        self.state.slow_s = 0.0;
    }

    /// Kalman update with residual `r`, model `hm` and noise `rm`; rejected (None) when the
    /// Mahalanobis distance² exceeds `gate`, else the attitude correction applied (rad, world
    /// frame). The error state is injected into q, the bias and the tilt error. P follows the
    /// Joseph form, which holds for the masked gain too (exact in exact arithmetic; symmetry by
    /// mirroring; a P with a non-positive diagonal is reset).
    fn update<const D: usize>(
        &mut self,
        q: &mut UnitQuaternion<f64>,
        r: SVector<f64, D>,
        hm: SMatrix<f64, D, N>,
        rm: SMatrix<f64, D, D>,
        gate: f64,
        mask: [bool; N],
    ) -> Option<Vector3<f64>> {
        // P Hᵀ from H's few non-zero entries (each row picks one or two states).
        let mut c = SMatrix::<f64, N, D>::zeros();
        for d in 0..D {
            for k in 0..N {
                let h = hm[(d, k)];
                if h != 0.0 {
                    c.column_mut(d).axpy(h, &self.state.p.column(k), 1.0);
                }
            }
        }
        let s = hm * c + rm;
        let s_inv = s.try_inverse()?;
        if !((r.transpose() * s_inv * r)[0] <= gate) {
            return None;
        }
        let k_opt = c * s_inv;
        // P is finite (every change to it keeps it so), hence PHᵀ is; with a finite gain so is
        // P − K_opt(PHᵀ)ᵀ, and P needs no check of its own (its 64 checks were 6 % of the
        // core's instructions in WASM).
        if !all_finite(k_opt.as_slice()) {
            return None;
        }
        let mut k = k_opt;
        for (i, keep) in mask.iter().enumerate() {
            if !keep {
                k.row_mut(i).fill(0.0);
            }
        }
        let dx = k * r;
        if !all_finite(dx.as_slice()) {
            return None;
        }
        let dtheta: Vector3<f64> = dx.fixed_rows::<3>(0).into();
        if dtheta.norm_squared() > PI * PI {
            return None;
        }
        let rot = rotation(&dtheta);
        *q = normalized(rot.into_inner() * q.into_inner());
        if let Some(a) = &mut self.state.accel_world_lp {
            *a = rotate(&rot, a);
        }
        if let Some(a) = &mut self.state.accel_world_slow {
            *a = rotate(&rot, a);
        }
        let b = self.state.bias + Vector3::from(dx.fixed_rows::<3>(3));
        let max = self.params.bias_max;
        self.state.bias = if b.norm_squared() > max * max { b * (max / b.norm()) } else { b };
        self.state.tilt_error += Vector2::from(dx.fixed_rows::<2>(6));
        // Joseph form P' = (I − KH) P (I − KH)ᵀ + K R Kᵀ, valid for any (also masked) K. With
        // K = M·K_opt (M zeroes the masked rows) and G = K_opt·(PHᵀ)ᵀ it is P − MG − GM + MGM:
        // G is subtracted wherever row or column is kept; its upper triangle, mirrored, in place
        // (a P that lost its positive diagonal is replaced anyway).
        let g = k_opt * c.transpose();
        let p = &mut self.state.p;
        for j in 0..N {
            for i in 0..j + 1 {
                if mask[i] || mask[j] {
                    p[(i, j)] -= g[(i, j)];
                }
                p[(j, i)] = p[(i, j)];
            }
        }
        if !(0..N).all(|i| p[(i, i)] > 0.0) {
            self.reset_covariance();
        }
        Some(dtheta)
    }
}

/// A copy of the R×C block of `m` at (r, c). (In WebAssembly a view's `into_owned` and view
/// arithmetic became calls to an out-of-line iterator loop; this is inlined.)
fn block<const R: usize, const C: usize>(m: &Mn, r: usize, c: usize) -> SMatrix<f64, R, C> {
    SMatrix::from_fn(|i, j| m[(r + i, c + j)])
}

/// Wraps an angle to (−π, π].
pub fn wrap(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(2.0 * PI) - PI;
    if w == -PI {
        PI
    } else {
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masked_update_is_the_joseph_form() {
        // A full positive definite P, the tilt model, and a gain with rows masked out: the update's
        // P equals (I − KH) P (I − KH)ᵀ + K R Kᵀ computed directly.
        let mut f = FusedFilter::new(FusedParams::default(), 0.5);
        let a = Mn::from_fn(|i, j| ((i * 7 + j * 3) % 11) as f64 * 1e-3 + if i == j { 0.02 } else { 0.0 });
        f.state.p = a * a.transpose() + Mn::identity() * 1e-4;
        let mut hm = SMatrix::<f64, 2, N>::zeros();
        hm[(0, 1)] = -1.0;
        hm[(1, 0)] = 1.0;
        hm[(0, 6)] = 1.0;
        hm[(1, 7)] = 1.0;
        let rm = SMatrix::<f64, 2, 2>::identity() * 1e-4;
        let mask = [true, true, false, false, true, false, true, false];
        let p0 = f.state.p;
        let mut k = p0 * hm.transpose() * (hm * p0 * hm.transpose() + rm).try_inverse().unwrap();
        for (i, keep) in mask.iter().enumerate() {
            if !keep {
                k.row_mut(i).fill(0.0);
            }
        }
        let ikh = Mn::identity() - k * hm;
        let want = ikh * p0 * ikh.transpose() + k * rm * k.transpose();
        let mut q = UnitQuaternion::identity();
        assert!(f.update(&mut q, Vector2::new(0.001, -0.002), hm, rm, f64::INFINITY, mask).is_some());
        let err = (f.state.p - want).abs().max();
        assert!(err < 1e-15, "largest difference {err:e}");
        assert!((q.norm() - 1.0).abs() < 1e-12);
    }

    /// Calibrated: a reference that moves away slowly pulls the heading; one that swings (a
    /// compass by a magnet) is not used.
    #[test]
    fn a_calibrated_gyro_takes_only_a_steady_heading_reference() {
        let yaw_of = |q: &UnitQuaternion<f64>| 2.0 * q.k.atan2(q.w);
        let run = |reference: &dyn Fn(usize) -> f64| {
            let mut f = FusedFilter::new(FusedParams::default(), 0.5);
            let mut q = UnitQuaternion::identity();
            for k in 0..240 {
                f.predict(&q, 0.5, 0.0, 0.0);
                let q_ref = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), reference(k));
                f.correct_heading(&mut q, &q_ref);
            }
            assert!(!f.large_bias());
            yaw_of(&q)
        };
        // 0.5°/s away from the gyro for two minutes: pulled part of the 60°.
        let steady = run(&|k| (0.25 * k as f64).to_radians());
        assert!(steady > 5f64.to_radians(), "steady: {}", steady.to_degrees());
        // ±20° every half second: never used.
        let swinging = run(&|k| if k % 2 == 0 { 0.35 } else { -0.35 });
        assert!(swinging.abs() < 1e-9, "swinging: {}", swinging.to_degrees());
    }

    /// Calibrated, one span barely moves the bias; minutes of spans that agree do teach it.
    #[test]
    fn platform_spans_teach_a_calibrated_gyro_slowly() {
        let mut f = FusedFilter::new(FusedParams::default(), 0.5);
        let mut q = UnitQuaternion::identity();
        let b = Vector3::new(0.6f64.to_radians(), 0.0, -0.3f64.to_radians());
        let w = BiasWitness { bias: b, span_s: 1.0 };
        f.correct_platform_bias(&mut q, &w);
        assert!(!f.large_bias());
        assert!(f.bias().norm() < 0.02 * b.norm(), "one span: {:?}", f.bias());
        for _ in 0..300 {
            f.predict(&q, 1.0, 0.0, 0.0);
            f.correct_platform_bias(&mut q, &w);
        }
        assert!((f.bias() - b).norm() < 0.5 * b.norm(), "five minutes of spans: {:?}", f.bias());
        assert!(!f.large_bias());
    }

    #[test]
    fn a_rest_with_a_small_bias_leaves_the_large_bias_mode() {
        let mut f = FusedFilter::new(FusedParams::default(), 0.5);
        let mut q = UnitQuaternion::identity();
        f.enter_large_bias();
        let small = Vector3::new(0.002, -0.001, 0.003); // 0.2 deg/s
        let h = 0.09;
        for _ in 0..(2.5 / h) as usize {
            f.correct_rest_bias(&mut q, &small, h, false);
        }
        assert!(f.large_bias(), "not after 2.5 s");
        for _ in 0..(1.0 / h) as usize {
            f.correct_rest_bias(&mut q, &small, h, false);
        }
        assert!(!f.large_bias());
        assert!((f.bias() - small).norm() < 1e-3);
        // A large one keeps it.
        f.enter_large_bias();
        for _ in 0..(10.0 / h) as usize {
            f.correct_rest_bias(&mut q, &(small * 20.0), h, false);
        }
        assert!(f.large_bias());
    }

    #[test]
    fn predict_is_f_p_ft_plus_q() {
        // The block-wise propagation equals F P Fᵀ + Q with the full 8×8 F.
        let mut f = FusedFilter::new(FusedParams::default(), 0.5);
        let a = Mn::from_fn(|i, j| ((i * 5 + j * 7) % 13) as f64 * 1e-3 + if i == j { 0.03 } else { 0.0 });
        f.state.p = a * a.transpose();
        let p0 = f.state.p;
        let q = UnitQuaternion::from_euler_angles(0.3, -0.7, 2.0);
        let (h, rate) = (1.0 / 15.0, 1.2);
        let phi = { f.coeffs }.tilt_error.at(h); // the series the filter uses (Decay)
        let mut fm = Mn::identity();
        fm.fixed_view_mut::<3, 3>(0, 3).copy_from(&(q.to_rotation_matrix().into_inner() * -h));
        fm[(6, 6)] = phi;
        fm[(7, 7)] = phi;
        let mut want = fm * p0 * fm.transpose();
        let pp = &f.params;
        let rate_var = (pp.gyro_noise.powi(2) + (pp.gyro_scale_noise * rate).powi(2)) * h;
        let e = pp.tilt_error_sigma.powi(2) * (1.0 - phi * phi);
        for (i, v) in [rate_var, rate_var, rate_var, pp.bias_walk.powi(2) * h, pp.bias_walk.powi(2) * h, pp.bias_walk.powi(2) * h, e, e]
            .into_iter()
            .enumerate()
        {
            want[(i, i)] += v;
        }
        f.predict(&q, h, rate, 0.0);
        let err = (f.state.p - want).abs().max();
        assert!(err < 1e-15, "largest difference {err:e}");
        assert_eq!(f.state.p, f.state.p.transpose());
    }
}
