//! `MotionCore`: one stateful estimator per session. Samples in, attitude and bias out.
//! No I/O and no clock: time comes with the samples.

use crate::bias::{SeedBias, StaticOffset};
use crate::frames::AccelSign;
use crate::fused::FusedFilter;
use crate::integration::{rotation, Rk4Stepper};
use crate::layout::{EstimateFlag, EstimateRow, INPUT_STRIDE, OUTPUT_STRIDE};
use crate::params::{Method, Params};
use crate::platform_rate::{PlatformRate, PlatformRateParams};
use crate::rest::{RestDetector, StillDelay};
use crate::sample::{all_finite, MotionSample};
use crate::steps::{StepDetector, StepEvent};
use nalgebra::{UnitQuaternion, Vector3};

/// The attitude starts from an accelerometer reading only with |a| in this range, m/s²: about
/// 0.5-1.5 g (of `frames::G`, rounded; the bounds the core has always used), so mostly gravity.
const START_ACCEL_M_S2: std::ops::RangeInclusive<f64> = 4.9..=14.7;
/// The platform's up is evidence for the accelerometer sign only at readings within this of its
/// time, s.
const PLATFORM_UP_FRESH_S: f64 = 0.25;
/// Steps detected but not yet taken with `take_steps` are kept up to this many (oldest dropped).
pub const MAX_PENDING_STEPS: usize = 1024;

/// What the core believes after a sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Device frame → z-up world frame; always finite and unit.
    pub q: UnitQuaternion<f64>,
    /// Gyro bias, rad/s.
    pub bias: Vector3<f64>,
    pub rest: bool,
    pub accel_trusted: bool,
    pub initialized: bool,
    pub large_bias: bool,
    /// Steps detected so far.
    pub steps: u64,
}

impl Estimate {
    /// Writes this estimate into `out` as one row of [`EstimateRow`] columns.
    pub fn write(&self, out: &mut [f64]) {
        use EstimateRow as E;
        let q = self.q.quaternion();
        let mut row = [0.0; OUTPUT_STRIDE];
        row[E::Qw as usize] = q.w;
        row[E::Qx as usize] = q.i;
        row[E::Qy as usize] = q.j;
        row[E::Qz as usize] = q.k;
        row[E::Bx as usize] = self.bias.x;
        row[E::By as usize] = self.bias.y;
        row[E::Bz as usize] = self.bias.z;
        row[E::Flags as usize] = self.flags() as f64;
        row[E::Steps as usize] = self.steps as f64;
        out[..OUTPUT_STRIDE].copy_from_slice(&row);
    }

    /// The [`EstimateFlag`] bits.
    pub fn flags(&self) -> u32 {
        (self.rest as u32) * EstimateFlag::Rest as u32
            + (self.accel_trusted as u32) * EstimateFlag::AccelTrusted as u32
            + (self.initialized as u32) * EstimateFlag::Initialized as u32
            + (self.large_bias as u32) * EstimateFlag::LargeBias as u32
    }
}

/// Counts of what came in, for debugging and for the HUD.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counters {
    pub samples: u64,
    /// Samples not used at all: non-finite or non-increasing time.
    pub ignored: u64,
    /// Gyro or accelerometer readings clipped or dropped as implausible.
    pub clipped: u64,
    /// Gaps over `max_gap_s` (integration restarted).
    pub gaps: u64,
    pub heading_refs: u64,
}

// One per core, matched on every sample: held inline, not boxed (fused is most of its size).
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
enum Estimator {
    Gyro,
    Static(StaticOffset),
    Seed(SeedBias),
    Fused(FusedFilter),
}

#[derive(Clone, Debug)]
pub struct MotionCore {
    params: Params,
    sign: AccelSign,
    stepper: Rk4Stepper,
    rest: RestDetector,
    /// Gyro samples on their way to the bias estimators, confirmed still or not.
    still_delay: StillDelay,
    estimator: Estimator,
    /// Committed attitude (the stepper may hold one more interval).
    q: UnitQuaternion<f64>,
    initialized: bool,
    /// Gyro-only methods: world-frame accelerometer sum over the first `init_window_s`.
    init_sum: Vector3<f64>,
    init_until: f64,
    last_t: Option<f64>,
    /// The "hold still" window asked for: its end and its length, s.
    calibrate_until: f64,
    calibrate_s: f64,
    /// The platform's up direction in the device frame and its time (any orientation, absolute
    /// or not): the accelerometer sign's strong evidence.
    platform_up: Option<(f64, Vector3<f64>)>,
    backwards_run: u32,
    platform_rate: PlatformRate,
    steps: StepDetector,
    step_events: Vec<StepEvent>,
    counters: Counters,
    latest: Estimate,
}

impl MotionCore {
    /// Consecutive samples with an earlier time than the last that restart the timeline.
    const BACKWARDS_RESTART: u32 = 30;

    pub fn new(params: Params) -> Self {
        let estimator = match params.method {
            Method::Gyro => Estimator::Gyro,
            Method::Static => Estimator::Static(StaticOffset::new(params.static_window_s)),
            Method::Seed => Estimator::Seed(SeedBias::new(params.seed)),
            Method::Fused => Estimator::Fused(FusedFilter::new(params.fused, params.rest.lp_tau_s)),
        };
        let sign = if params.accel_sign == 0.0 { AccelSign::default() } else { AccelSign::fixed(params.accel_sign) };
        MotionCore {
            params,
            sign,
            stepper: Rk4Stepper::new(params.max_gap_s),
            rest: RestDetector::new(params.rest),
            still_delay: StillDelay::new(params.rest_lag_s),
            estimator,
            q: UnitQuaternion::identity(),
            initialized: false,
            init_sum: Vector3::zeros(),
            init_until: f64::NEG_INFINITY,
            last_t: None,
            calibrate_until: f64::NEG_INFINITY,
            calibrate_s: 0.0,
            platform_up: None,
            backwards_run: 0,
            platform_rate: PlatformRate::new(PlatformRateParams::default()),
            steps: StepDetector::new(params.steps),
            step_events: Vec::new(),
            counters: Counters::default(),
            latest: Estimate {
                q: UnitQuaternion::identity(),
                bias: Vector3::zeros(),
                rest: false,
                accel_trusted: false,
                initialized: false,
                large_bias: false,
                steps: 0,
            },
        }
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    pub fn estimate(&self) -> &Estimate {
        &self.latest
    }

    pub fn counters(&self) -> Counters {
        self.counters
    }

    pub fn accel_sign(&self) -> f64 {
        self.sign.sign()
    }

    /// Starts a "hold still" window of `duration_s` (seconds of sample time from the next sample):
    /// `static` takes its offset from it; `seed` and `fused` treat it as rest.
    pub fn calibrate(&mut self, duration_s: f64) {
        let d = if duration_s.is_finite() { duration_s.clamp(0.5, 120.0) } else { 5.0 };
        self.calibrate_until = self.last_t.unwrap_or(0.0) + d;
        self.calibrate_s = d;
        if let Estimator::Static(s) = &mut self.estimator {
            s.calibrate(d);
        }
    }

    /// Progress of the current calibration, 0..1 (1 when none is running).
    pub fn calibration_progress(&self) -> f64 {
        match &self.estimator {
            Estimator::Static(s) => s.progress(),
            _ => {
                let Some(t) = self.last_t else { return 0.0 };
                if t >= self.calibrate_until {
                    1.0
                } else {
                    0.0f64.max(1.0 - (self.calibrate_until - t) / self.calibrate_s)
                }
            }
        }
    }

    /// The platform's orientation at time `t` (device → z-up world, its heading absolute when
    /// `absolute`): its tilt is the accelerometer sign's strong evidence (absolute or not); an
    /// absolute one is a heading reference for `fused`.
    pub fn push_heading_reference(&mut self, t: f64, q: [f64; 4], absolute: bool) {
        let v = nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]);
        let n = v.norm();
        if !(t.is_finite() && n.is_finite() && n > 0.5 && n < 2.0) {
            return;
        }
        let q = UnitQuaternion::new_unchecked(v / n);
        if !self.sign.strong() {
            self.platform_up = Some((t, q.inverse_transform_vector(&Vector3::z())));
        }
        if let (Estimator::Fused(f), true) = (&mut self.estimator, self.initialized) {
            if let Some(w) = self.platform_rate.reference(t, q, &f.bias()) {
                f.correct_platform_bias(&mut self.q, &w);
            }
        }
        if !absolute {
            return;
        }
        self.counters.heading_refs += 1;
        if let Estimator::Fused(f) = &mut self.estimator {
            f.set_heading_reference(t, q);
        }
    }

    /// Runs a batch of rows `[t, gx, gy, gz, ax, ay, az]` and writes one estimate per row into
    /// `out` (`OUTPUT_STRIDE` numbers each). A trailing partial row is ignored and counted.
    pub fn push_batch(&mut self, rows: &[f64], out: &mut Vec<f64>) {
        let chunks = rows.chunks_exact(INPUT_STRIDE);
        if !chunks.remainder().is_empty() {
            self.counters.ignored += 1;
        }
        // Every number is written below: what `out` held is kept, not zeroed first (batches of
        // one size, as the app's, then fill nothing).
        let n = rows.len() / INPUT_STRIDE * OUTPUT_STRIDE;
        out.truncate(n);
        out.resize(n, 0.0);
        for (row, est) in chunks.zip(out.chunks_exact_mut(OUTPUT_STRIDE)) {
            self.push(&MotionSample::from_row(row)).write(est);
        }
    }

    /// Takes one sample and returns the estimate at its time.
    pub fn push(&mut self, s: &MotionSample) -> &Estimate {
        self.counters.samples += 1;
        let t = s.t;
        if !t.is_finite() || self.last_t.is_some_and(|last| t <= last) {
            self.counters.ignored += 1;
            // A clock that went back for good (one bogus huge timestamp, a restarted recorder):
            // after a run of such samples, follow the new timeline instead of ignoring it forever.
            if t.is_finite() && self.last_t.is_some_and(|last| t < last) {
                self.backwards_run += 1;
                if self.backwards_run >= Self::BACKWARDS_RESTART {
                    self.last_t = None;
                    self.stepper.reset();
                    self.on_gap(f64::INFINITY);
                }
            }
            return &self.latest;
        }
        self.backwards_run = 0;
        let dt = self.last_t.map_or(0.0, |last| t - last);
        self.last_t = Some(t);
        if dt > self.params.max_gap_s {
            self.on_gap(dt);
        }
        let gyro = s.gyro.map(|g| self.clip_rate(g));
        let accel = s.accel.and_then(|a| self.accept_accel(a, t, dt));

        self.rest.update(dt, gyro.as_ref(), accel.as_ref());
        let calibrating = t <= self.calibrate_until;
        let rest = self.rest.rest() || calibrating;
        if let Some(a) = accel {
            if !self.initialized && START_ACCEL_M_S2.contains(&a.norm()) {
                self.initialize(&a, t);
            }
        }
        if let Some(g) = gyro {
            self.integrate(t, dt, g, rest, calibrating);
        }
        let bias = self.bias();
        let mut shown = self.stepper.provisional(&self.q, &bias);
        if let (Some(a), true) = (accel, self.initialized) {
            match &mut self.estimator {
                Estimator::Fused(f) => f.feed_accel(&shown, &a, dt, self.rest.rest()),
                _ if t <= self.init_until => self.init_sum += shown * a,
                _ => {}
            }
        }
        if self.initialized && t > self.init_until && self.init_sum != Vector3::zeros() {
            self.q = tilt_fix(&self.init_sum) * self.q;
            self.init_sum = Vector3::zeros();
            shown = self.stepper.provisional(&self.q, &bias);
        }
        let lead = match gyro {
            Some(g) if dt > 0.0 && dt <= self.params.max_gap_s => shown * rotation(&((g - bias) * (self.params.lead * dt))),
            _ => shown,
        };
        self.publish(&lead, &bias, rest);
        self.detect_steps(t, accel.as_ref(), &shown);
        &self.latest
    }

    /// Steps detected since the last call, oldest first (each with its time, cadence and heading).
    pub fn take_steps(&mut self) -> Vec<StepEvent> {
        std::mem::take(&mut self.step_events)
    }

    /// Up to `max` of the steps not yet taken, oldest first.
    pub fn drain_steps(&mut self, max: usize) -> std::vec::Drain<'_, StepEvent> {
        let n = max.min(self.step_events.len());
        self.step_events.drain(..n)
    }

    /// Sets one step-detector parameter by name and starts the detector afresh (the count stays 0).
    pub fn set_step_param(&mut self, name: &str, value: f64) -> Result<(), &'static str> {
        self.params.steps.set(name, value)?;
        self.steps = StepDetector::new(self.params.steps);
        Ok(())
    }

    /// The step detector (count, cadence, whether a walk is going on).
    pub fn step_detector(&self) -> &StepDetector {
        &self.steps
    }

    fn detect_steps(&mut self, t: f64, accel: Option<&Vector3<f64>>, q: &UnitQuaternion<f64>) {
        let mut ev = self.steps.update(t, accel, q);
        while let Some(e) = ev {
            if self.step_events.len() >= MAX_PENDING_STEPS {
                self.step_events.remove(0);
            }
            self.step_events.push(e);
            ev = self.steps.next_event();
        }
        self.latest.steps = self.steps.count();
    }

    fn clip_rate(&mut self, g: Vector3<f64>) -> Vector3<f64> {
        let max = self.params.max_rate_rad_s;
        let n2 = g.norm_squared();
        if n2 > max * max {
            self.counters.clipped += 1;
            g * (max / n2.sqrt())
        } else {
            g
        }
    }

    /// Applies the sign (decided from the data) and drops implausible readings.
    fn accept_accel(&mut self, a: Vector3<f64>, t: f64, dt: f64) -> Option<Vector3<f64>> {
        if !(a.norm_squared() <= self.params.max_accel_m_s2.powi(2)) {
            self.counters.clipped += 1;
            return None;
        }
        let flipped = match self.platform_up {
            Some((t_up, up)) if !self.sign.strong() && (t - t_up).abs() < PLATFORM_UP_FRESH_S => self.sign.update_platform(&a, &up, dt),
            _ => false,
        } || self.sign.update(&a, dt);
        if self.sign.strong() {
            self.platform_up = None;
        }
        if flipped {
            // The sign changed (the platform delivers gravity inverted, or the platform's tilt
            // overruled the prior): start again with the right sign, and flip the rest detector's
            // history (it would see a 2 g jump and miss the still start).
            self.initialized = false;
            self.rest.flip_accel();
            if let Estimator::Static(s) = &mut self.estimator {
                s.calibrate(self.params.static_window_s);
            }
        }
        Some(a * self.sign.sign())
    }

    fn initialize(&mut self, a: &Vector3<f64>, t: f64) {
        let up = Vector3::z();
        self.q = UnitQuaternion::rotation_between(a, &up)
            .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
        self.stepper.reset();
        self.initialized = true;
        self.init_sum = Vector3::zeros();
        self.init_until = if matches!(self.estimator, Estimator::Fused(_)) { f64::NEG_INFINITY } else { t + self.params.init_window_s };
        if let Estimator::Fused(f) = &mut self.estimator {
            f.reset_attitude();
        }
    }

    fn integrate(&mut self, t: f64, dt: f64, g: Vector3<f64>, rest: bool, calibrating: bool) {
        if let Estimator::Fused(_) = self.estimator {
            self.platform_rate.gyro(t, g);
        }
        self.still_delay.push(t, dt, g, self.rest.still_now(), rest);
        // Two loops, not one with a match inside: in WebAssembly the other estimators' code in the
        // loop body slowed fused's (by 1-2 % of the core's time).
        if let Estimator::Fused(f) = &mut self.estimator {
            f.take_still(&mut self.still_delay, t, calibrating);
        } else {
            while let Some(r) = self.still_delay.pop(t, calibrating) {
                match &mut self.estimator {
                    Estimator::Static(s) => s.update(r.dt, &r.gyro, r.still),
                    Estimator::Seed(s) => s.update(r.dt, &r.gyro, r.rest),
                    Estimator::Gyro | Estimator::Fused(_) => {}
                }
            }
        }
        let bias = self.bias();
        let adv = self.stepper.push(t, g, &bias, &mut self.q);
        if adv.h <= 0.0 {
            return;
        }
        if let Estimator::Fused(f) = &mut self.estimator {
            f.after_step(&mut self.q, t, dt, &g, adv, self.initialized, rest, calibrating);
        }
    }

    fn on_gap(&mut self, seconds: f64) {
        self.counters.gaps += 1;
        self.rest.reset();
        self.platform_rate.reset();
        self.still_delay.clear();
        if let Estimator::Fused(f) = &mut self.estimator {
            f.on_gap(seconds);
        }
    }

    // Inlined into its two callers: as a call (a vector returned through memory) ~2 % in WebAssembly.
    #[inline(always)]
    fn bias(&self) -> Vector3<f64> {
        match &self.estimator {
            Estimator::Gyro => Vector3::zeros(),
            Estimator::Static(s) => s.bias(),
            Estimator::Seed(s) => s.bias(),
            Estimator::Fused(f) => f.bias(),
        }
    }

    fn publish(&mut self, shown: &UnitQuaternion<f64>, bias: &Vector3<f64>, rest: bool) {
        // Unit (‖q‖² within 1e-12) already, except after the provisional turn (see `provisional`);
        // one test of ‖q‖² also catches a non-finite q (never expected), which keeps the last one.
        let n2 = shown.norm_squared();
        let q = if (n2 - 1.0).abs() <= 1e-12 {
            *shown
        } else if n2 > 0.5 && n2 < 2.0 {
            crate::integration::normalized(shown.into_inner())
        } else {
            self.latest.q
        };
        let (accel_trusted, large_bias) = match &self.estimator {
            Estimator::Fused(f) => (f.accel_trusted(), f.large_bias()),
            _ => (false, false),
        };
        self.latest = Estimate {
            q,
            bias: if all_finite(bias.as_slice()) { *bias } else { Vector3::zeros() },
            rest,
            accel_trusted,
            initialized: self.initialized,
            large_bias,
            steps: self.latest.steps,
        };
    }
}

/// The rotation that brings a world-frame accelerometer mean to +z (a pure tilt).
fn tilt_fix(world_sum: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(world_sum, &Vector3::z()).unwrap_or_else(UnitQuaternion::identity)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_trailing_partial_row_is_counted_not_read() {
        let mut core = MotionCore::new(Params::default());
        let mut out = Vec::new();
        core.push_batch(&[0.0; INPUT_STRIDE + 3], &mut out);
        assert_eq!(out.len(), OUTPUT_STRIDE);
        assert_eq!(core.counters().ignored, 1);
        assert_eq!(out[EstimateRow::Qw as usize], 1.0);
    }

    #[test]
    fn the_published_attitude_leads_by_a_fraction_of_the_last_interval() {
        let run = |lead: f64| {
            let mut core = MotionCore::new(Params { lead, ..Params::with_method(Method::Gyro) });
            for k in 0..61 {
                core.push(&MotionSample::from_row(&[k as f64 / 60.0, 0.0, 0.0, 1.0, 0.0, 0.0, 9.81]));
            }
            core.estimate().q
        };
        let (plain, led) = (run(0.0), run(0.25));
        let ahead = plain.inverse() * led;
        assert!((ahead.angle() - 0.25 / 60.0).abs() < 1e-9, "lead {}", ahead.angle());
        assert!(ahead.axis().is_some_and(|a| a.z > 0.999), "about +z, the way it turns");
    }

    #[test]
    fn calibration_progress_runs_over_the_duration_asked_for() {
        for method in [Method::Fused, Method::Seed, Method::Gyro] {
            let mut core = MotionCore::new(Params::with_method(method));
            let mut t = 0.0;
            let mut feed = |core: &mut MotionCore, seconds: f64| {
                for _ in 0..(seconds * 60.0).round() as usize {
                    core.push(&MotionSample::from_row(&[t, 0.001, -0.002, 0.0, 0.1, 9.7, 0.5]));
                    t += 1.0 / 60.0;
                }
            };
            feed(&mut core, 1.0);
            assert_eq!(core.calibration_progress(), 1.0, "{method:?}: none running");
            core.calibrate(4.0);
            assert!(core.calibration_progress() < 1e-9, "{method:?}: starts at 0, not {}", core.calibration_progress());
            feed(&mut core, 2.0);
            assert!((core.calibration_progress() - 0.5).abs() < 0.01, "{method:?}: half-way {}", core.calibration_progress());
            feed(&mut core, 2.1);
            assert_eq!(core.calibration_progress(), 1.0, "{method:?}: done");
        }
    }
}
