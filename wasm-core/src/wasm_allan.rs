//! The JavaScript face of `crate::allan`: free functions for a series, and `AllanCheck` for the
//! app's "hold still" sensor check. Curves come back flat: `[tau_s, adev, tau_s, adev, …]`.
//! Plain loops rather than iterator adapters: they cost less WASM (size budget).

use crate::allan::{self, AllanPoint, AllanRecorder};
use nalgebra::Vector3;
use wasm_bindgen::prelude::*;

fn flat(curve: &[AllanPoint]) -> Vec<f64> {
    let mut out = Vec::with_capacity(2 * curve.len());
    for p in curve {
        out.push(p.tau_s);
        out.push(p.adev);
    }
    out
}

/// Appends `[arw_rad_sqrt_s, bias_instability_rad_s, bias_instability_tau_s]`.
fn push_figures(out: &mut Vec<f64>, curve: &[AllanPoint]) {
    let f = allan::noise_figures(curve);
    out.extend_from_slice(&[f.arw_rad_sqrt_s, f.bias_instability_rad_s, f.bias_instability_tau_s]);
}

fn octave_curve(rates: &[f64], tau0_s: f64) -> Vec<AllanPoint> {
    allan::allan_deviation(rates, tau0_s, &allan::octave_clusters(rates.len()))
}

/// Overlapping Allan deviation of `rates` (uniformly sampled every `tau0_s` s) over octave
/// cluster sizes 1, 2, 4, … ≤ n/4: `[tau_s, adev, …]`, adev in the unit of `rates`.
#[wasm_bindgen(js_name = allanDeviation)]
pub fn allan_deviation(rates: &[f64], tau0_s: f64) -> Vec<f64> {
    flat(&octave_curve(rates, tau0_s))
}

/// Noise figures of `rates` (rad/s) sampled every `tau0_s`:
/// `[arw_rad_sqrt_s, bias_instability_rad_s, bias_instability_tau_s]` (NaN when too short).
#[wasm_bindgen(js_name = allanFigures)]
pub fn allan_figures(rates: &[f64], tau0_s: f64) -> Vec<f64> {
    let mut out = Vec::with_capacity(3);
    push_figures(&mut out, &octave_curve(rates, tau0_s));
    out
}

/// Collects `duration_s` seconds of still gyro samples, then gives per-axis curves and figures.
#[wasm_bindgen]
pub struct AllanCheck {
    inner: AllanRecorder,
}

#[wasm_bindgen]
impl AllanCheck {
    #[wasm_bindgen(constructor)]
    pub fn new(duration_s: f64) -> AllanCheck {
        AllanCheck { inner: AllanRecorder::new(duration_s) }
    }

    /// One sample: t in s, rate in rad/s (device axes; NaN = missing, skipped).
    pub fn push(&mut self, t: f64, gx: f64, gy: f64, gz: f64) {
        self.inner.push(t, &Vector3::new(gx, gy, gz));
    }

    /// 0..1 of the duration recorded.
    pub fn progress(&self) -> f64 {
        self.inner.progress()
    }

    pub fn done(&self) -> bool {
        self.inner.done()
    }

    pub fn samples(&self) -> usize {
        self.inner.samples()
    }

    /// Mean sample interval, s.
    #[wasm_bindgen(js_name = tau0)]
    pub fn tau0_s(&self) -> f64 {
        self.inner.tau0_s()
    }

    /// Curve of `axis` (0 = x, 1 = y, 2 = z): `[tau_s, adev_rad_s, …]`; empty below 64 samples.
    pub fn curve(&self, axis: usize) -> Vec<f64> {
        flat(&self.inner.curve(axis))
    }

    /// Per axis x, y, z: `[arw_rad_sqrt_s, bias_instability_rad_s, bias_instability_tau_s]`, 9 numbers.
    pub fn figures(&self) -> Vec<f64> {
        let mut out = Vec::with_capacity(9);
        for axis in 0..3 {
            push_figures(&mut out, &self.inner.curve(axis));
        }
        out
    }

    /// Mean rate per axis, rad/s: the phone's static gyro offset while it lay still.
    pub fn mean(&self) -> Vec<f64> {
        let m = self.inner.mean();
        vec![m.x, m.y, m.z]
    }
}
