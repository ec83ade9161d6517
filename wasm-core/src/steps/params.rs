//! The step detector's tuning: [`StepParams`], their defaults, setting one by name, and the
//! ranges outside which a value falls back to its default.

/// Tuning of [`StepDetector`]. Values out of a sane range (or not finite) fall back to the default.
#[derive(Clone, Copy, Debug)]
pub struct StepParams {
    /// Rate of the internal grid, Hz. Default 50 (the slowest input the core accepts).
    pub grid_hz: f64,
    /// Cut-off of the 2nd-order Butterworth low-pass on |a|, Hz. Default 3 (walking is 1-2.5 steps/s).
    pub lowpass_hz: f64,
    /// Time constant of the baseline (≈ g) subtracted from |a|, s. Default 1.
    pub baseline_tau_s: f64,
    /// Least peak height above the baseline, m/s². Default 0.5.
    pub min_peak_m_s2: f64,
    /// Least rise from the preceding valley to the peak, m/s². Default 1.0.
    pub min_swing_m_s2: f64,
    /// A peak must reach this fraction of the median of recent step peaks. Default 0.3.
    pub rel_peak: f64,
    /// Least time between two steps, s. Default 0.25 (240 steps/min).
    pub min_interval_s: f64,
    /// Inside a bout, least time between two steps as a fraction of the current period. Default 0.6.
    pub rel_interval: f64,
    /// Inside a bout, the spacing is also at most this fraction of the shortest of the last 4
    /// intervals: in an asymmetric gait (short and long intervals alternating, in a pocket or a
    /// bag) the period lies between the two and `rel_interval` of it can reach the short one,
    /// which then merges into the next step and locks the bout at half its cadence. 0 = off.
    /// Default 0.85.
    pub short_ratio: f64,
    /// Longest time between two steps of one bout, s. Default 1.5.
    pub max_interval_s: f64,
    /// Regular candidates needed to open a bout. Default 4.
    pub confirm_steps: usize,
    /// Largest ratio between the longest and shortest interval among the confirming candidates.
    /// Default 1.7 (left and right steps may differ, e.g. in a pocket).
    pub confirm_ratio: f64,
    /// Largest ratio between the longest and shortest stride (two steps) among them. Default 1.3.
    pub stride_ratio: f64,
    /// Inside a bout, an interval between `fill_ratio` and `end_ratio` times the period is taken
    /// as one missed (weak) step, reported half-way. 0 = off. Default 1.8.
    pub fill_ratio: f64,
    /// An interval of `end_ratio` times the period or more ends the bout (the next steps must
    /// confirm a new one). Default 2.6.
    pub end_ratio: f64,
    /// A turn of the low-passed gravity direction by more than this over two steps (or across the
    /// confirming candidates) is handling the phone, not walking (putting it into a bag, taking it
    /// out): it ends or blocks a bout, degrees. 0 = off. Default 45.
    pub handling_deg: f64,
    /// Inside a bout, when no step comes within 1.8 periods, the largest weaker peak 0.6-1.4
    /// periods after the last step is the step if it reaches this fraction of the median recent
    /// peak (and half `min_peak_m_s2`): a soft step, or the closing step that ends a walk (the
    /// trailing foot set down), which a fill cannot find. Not twice in a row. 0 = off. Default 0.06.
    pub weak_rel: f64,
    /// A gap in the input longer than this restarts the detector, s. Default 0.5.
    pub max_gap_s: f64,
    /// Least periodicity of the signal over a bout's last `confirm_steps` steps for them to be
    /// reported: the normalized correlation of the band-limited |a| with itself one step and one
    /// stride earlier, the larger. Below it steps are held back, reported once the signal is
    /// periodic again and dropped if the bout ends first (handling the phone is irregular,
    /// walking is not). 0 = off. Default 0.25.
    pub periodicity: f64,
    /// A faint peak, below the weak-step thresholds (`weak_rel`, half `min_peak_m_s2`) but above
    /// half of each, is the weak step only if the signal around it (±0.4 periods) correlates with
    /// the signal one stride earlier, the same foot's step, by at least this: the closing step of
    /// a walk often has a peak that small (the phone on the other leg, in a bag), a stray bump
    /// does not repeat the step's waveform. 0 = off. Default 0.4.
    pub weak_similarity: f64,
    /// When a bout opens, the largest peak 0.95-1.4 periods before its first step (above the
    /// faint floor of `weak_similarity`) is the walk's first step if the signal around it
    /// (±0.4 periods) correlates with the signal one stride later (the same foot's step) by at
    /// least this: the first step from standing is often too weak or too slow to confirm the
    /// bout. 0 = off. Default 0.7.
    pub start_similarity: f64,
    /// No bout opens across a candidate at which the phone turns to and fro (the attitude's
    /// rotation rate less its mean over about a second: a steady turn is not counted) faster
    /// than 100 deg/s and faster than this many deg/s per m/s² of the band-limited |a| (rms over
    /// the same second): a phone turned by hand makes |a| periodic too (the hand's bounce, the
    /// lever arm), while carrying it, even swinging in the hand or in a pocket, turns it less
    /// for the |a| that walking makes. An open bout goes on. From the attitude: without a
    /// gyroscope only the tilt corrections turn it, so it seldom acts (once in the Oxford runs,
    /// docs/STEPS-NOTES.md §13). deg/s per m/s², 0 = off. Default 120.
    pub turn_ratio: f64,
    /// While the phone turns to and fro faster than 50 deg/s (the rate of `turn_ratio`), the
    /// periodicity a bout's steps need is at least this: a sensor swept about by hand with weak
    /// bumps in |a| can reach `periodicity` by chance, walking with the phone swinging or in a
    /// pocket is more regular. Without a gyroscope it seldom acts (see `turn_ratio`). 0 = off.
    /// Default 0.3.
    pub turn_periodicity: f64,
}

impl StepParams {
    /// Least height of a weak peak (see `weak_rel`) when recent step peaks are `typical` high.
    pub(super) fn weak_floor(&self, typical: f64) -> f64 {
        (0.5 * self.min_peak_m_s2).max(self.weak_rel * typical)
    }

    /// These parameters with every out-of-range (or non-finite) value replaced by its default:
    /// nothing may stall or panic later.
    pub fn sanitized(self) -> Self {
        let mut p = self;
        let d = StepParams::default();
        let fix = |x: &mut f64, lo: f64, hi: f64, default: f64| {
            if !(x.is_finite() && *x >= lo && *x <= hi) {
                *x = default;
            }
        };
        fix(&mut p.grid_hz, 10.0, 1000.0, d.grid_hz);
        fix(&mut p.lowpass_hz, 0.1, 0.45 * p.grid_hz, d.lowpass_hz);
        fix(&mut p.baseline_tau_s, 0.05, 100.0, d.baseline_tau_s);
        fix(&mut p.min_peak_m_s2, 0.0, 100.0, d.min_peak_m_s2);
        fix(&mut p.min_swing_m_s2, 0.0, 100.0, d.min_swing_m_s2);
        fix(&mut p.rel_peak, 0.0, 1.0, d.rel_peak);
        fix(&mut p.min_interval_s, 0.05, 5.0, d.min_interval_s);
        fix(&mut p.rel_interval, 0.0, 1.0, d.rel_interval);
        fix(&mut p.short_ratio, 0.0, 10.0, d.short_ratio);
        fix(&mut p.max_interval_s, p.min_interval_s, 10.0, d.max_interval_s);
        fix(&mut p.confirm_ratio, 1.0, 100.0, d.confirm_ratio);
        fix(&mut p.stride_ratio, 1.0, 100.0, d.stride_ratio);
        fix(&mut p.fill_ratio, 0.0, 100.0, d.fill_ratio);
        fix(&mut p.end_ratio, 1.0, 100.0, d.end_ratio);
        fix(&mut p.max_gap_s, 0.01, 5.0, d.max_gap_s);
        fix(&mut p.handling_deg, 0.0, 180.0, d.handling_deg);
        fix(&mut p.weak_rel, 0.0, 1.0, d.weak_rel);
        fix(&mut p.periodicity, 0.0, 1.0, d.periodicity);
        fix(&mut p.weak_similarity, 0.0, 1.0, d.weak_similarity);
        fix(&mut p.start_similarity, 0.0, 1.0, d.start_similarity);
        fix(&mut p.turn_ratio, 0.0, 1e4, d.turn_ratio);
        fix(&mut p.turn_periodicity, 0.0, 1.0, d.turn_periodicity);
        p.confirm_steps = p.confirm_steps.clamp(1, 64);
        p
    }

    /// Sets one field by its Rust name (e.g. "confirm_steps"), for tuning from JavaScript.
    /// (Messages avoid `format!`: float formatting costs ~20 KiB of WASM.)
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), &'static str> {
        if !value.is_finite() {
            return Err("step parameter values must be finite numbers");
        }
        let p = self;
        match name {
            "grid_hz" => p.grid_hz = value,
            "lowpass_hz" => p.lowpass_hz = value,
            "baseline_tau_s" => p.baseline_tau_s = value,
            "min_peak_m_s2" => p.min_peak_m_s2 = value,
            "min_swing_m_s2" => p.min_swing_m_s2 = value,
            "rel_peak" => p.rel_peak = value,
            "min_interval_s" => p.min_interval_s = value,
            "rel_interval" => p.rel_interval = value,
            "short_ratio" => p.short_ratio = value,
            "max_interval_s" => p.max_interval_s = value,
            "confirm_steps" => p.confirm_steps = value.max(1.0) as usize,
            "confirm_ratio" => p.confirm_ratio = value,
            "stride_ratio" => p.stride_ratio = value,
            "fill_ratio" => p.fill_ratio = value,
            "end_ratio" => p.end_ratio = value,
            "handling_deg" => p.handling_deg = value,
            "weak_rel" => p.weak_rel = value,
            "max_gap_s" => p.max_gap_s = value,
            "periodicity" => p.periodicity = value,
            "weak_similarity" => p.weak_similarity = value,
            "start_similarity" => p.start_similarity = value,
            "turn_ratio" => p.turn_ratio = value,
            "turn_periodicity" => p.turn_periodicity = value,
            _ => return Err("unknown step parameter"),
        }
        Ok(())
    }
}

impl Default for StepParams {
    fn default() -> Self {
        StepParams {
            grid_hz: 50.0,
            lowpass_hz: 3.0,
            baseline_tau_s: 1.0,
            min_peak_m_s2: 0.5,
            min_swing_m_s2: 1.0,
            rel_peak: 0.3,
            min_interval_s: 0.25,
            rel_interval: 0.6,
            short_ratio: 0.85,
            max_interval_s: 1.5,
            confirm_steps: 4,
            confirm_ratio: 1.7,
            stride_ratio: 1.3,
            fill_ratio: 1.8,
            end_ratio: 2.6,
            handling_deg: 45.0,
            weak_rel: 0.06,
            max_gap_s: 0.5,
            periodicity: 0.25,
            weak_similarity: 0.4,
            start_similarity: 0.7,
            turn_ratio: 120.0,
            turn_periodicity: 0.3,
        }
    }
}
