//! The JavaScript face of the step detector: a thin wasm-bindgen layer over `crate::steps`.
//! Separate from `wasm.rs` until the detector moves inside `MotionCore`.

use crate::sample::{MotionSample, INPUT_STRIDE};
use crate::steps::{StepDetector, StepParams};
use nalgebra::{Quaternion, UnitQuaternion};
use wasm_bindgen::prelude::*;

/// Numbers per event returned by `pushBatch`: `[t, cadence_spm, heading_deg (NaN = none), row]`,
/// `row` being the index of the input row after which the event was reported.
pub const EVENT_STRIDE: usize = 4;

#[wasm_bindgen]
pub struct StepCounter {
    params: StepParams,
    inner: StepDetector,
}

#[wasm_bindgen]
impl StepCounter {
    #[wasm_bindgen(constructor)]
    pub fn new() -> StepCounter {
        let params = StepParams::default();
        StepCounter { params, inner: StepDetector::new(params) }
    }

    #[wasm_bindgen(js_name = eventStride)]
    pub fn event_stride() -> usize {
        EVENT_STRIDE
    }

    /// Sets one `StepParams` field by its Rust name (e.g. "confirm_steps") and starts afresh.
    /// (Errors avoid `format!` of floats and `{:?}`: they cost ~20 KiB of WASM.)
    #[wasm_bindgen(js_name = setParam)]
    pub fn set_param(&mut self, name: &str, value: f64) -> Result<(), JsError> {
        let p = &mut self.params;
        if !value.is_finite() {
            return Err(JsError::new("step parameter values must be finite numbers"));
        }
        match name {
            "grid_hz" => p.grid_hz = value,
            "lowpass_hz" => p.lowpass_hz = value,
            "baseline_tau_s" => p.baseline_tau_s = value,
            "min_peak_m_s2" => p.min_peak_m_s2 = value,
            "min_swing_m_s2" => p.min_swing_m_s2 = value,
            "rel_peak" => p.rel_peak = value,
            "min_interval_s" => p.min_interval_s = value,
            "rel_interval" => p.rel_interval = value,
            "max_interval_s" => p.max_interval_s = value,
            "confirm_steps" => p.confirm_steps = value.max(1.0) as usize,
            "confirm_ratio" => p.confirm_ratio = value,
            "stride_ratio" => p.stride_ratio = value,
            "fill_ratio" => p.fill_ratio = value,
            "end_ratio" => p.end_ratio = value,
            "handling_deg" => p.handling_deg = value,
            "max_gap_s" => p.max_gap_s = value,
            _ => return Err(JsError::new(&["unknown step parameter ", name].concat())),
        }
        self.inner = StepDetector::new(self.params);
        Ok(())
    }

    /// Runs rows `[t, gx, gy, gz, ax, ay, az]` (the core's input) with one attitude `[w, x, y, z]`
    /// per row in `quats` (empty: identity); returns the steps reported, `EVENT_STRIDE` numbers each.
    #[wasm_bindgen(js_name = pushBatch)]
    pub fn push_batch(&mut self, rows: &[f64], quats: &[f64]) -> Vec<f64> {
        let mut out = Vec::new();
        for (i, row) in rows.chunks_exact(INPUT_STRIDE).enumerate() {
            let s = MotionSample::from_row(row);
            let q = quats.get(4 * i..4 * i + 4).map_or_else(UnitQuaternion::identity, |c| {
                let v = Quaternion::new(c[0], c[1], c[2], c[3]);
                let n = v.norm();
                if n.is_finite() && n > 0.5 { UnitQuaternion::new_unchecked(v / n) } else { UnitQuaternion::identity() }
            });
            let mut ev = self.inner.update(s.t, s.accel.as_ref(), &q);
            while let Some(e) = ev {
                out.extend_from_slice(&[e.t, e.cadence_spm, e.heading_deg.unwrap_or(f64::NAN), i as f64]);
                ev = self.inner.next_event();
            }
        }
        out
    }

    /// `steps::heading_of_travel` of an attitude `[w, x, y, z]`: degrees clockwise from world +Y,
    /// NaN when the pose has no forward direction.
    #[wasm_bindgen(js_name = headingOfTravel)]
    pub fn heading_of_travel(w: f64, x: f64, y: f64, z: f64) -> f64 {
        let v = Quaternion::new(w, x, y, z);
        let n = v.norm();
        if !(n.is_finite() && n > 0.5) {
            return f64::NAN;
        }
        crate::steps::heading_of_travel(&UnitQuaternion::new_unchecked(v / n)).unwrap_or(f64::NAN)
    }

    /// Steps reported so far.
    pub fn count(&self) -> f64 {
        self.inner.count() as f64
    }

    /// Inside a confirmed walking bout.
    pub fn walking(&self) -> bool {
        self.inner.walking()
    }

    /// Current cadence in steps/min, NaN when not walking.
    pub fn cadence(&self) -> f64 {
        self.inner.cadence_spm().unwrap_or(f64::NAN)
    }
}

impl Default for StepCounter {
    fn default() -> Self {
        Self::new()
    }
}
