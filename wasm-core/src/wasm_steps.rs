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
        self.params.set(name, value).map_err(JsError::new)?;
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
