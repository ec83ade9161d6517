//! The JavaScript face of `crate::allan`: free functions for a series, and `AllanCheck` for the
//! app's "hold still" sensor check. Curves come back flat: `[tau_s, adev, tau_s, adev, …]`.

use crate::allan::{self, AllanPoint, AllanRecorder};
use nalgebra::Vector3;
use wasm_bindgen::prelude::*;

fn flat(curve: &[AllanPoint]) -> Vec<f64> {
    curve.iter().flat_map(|p| [p.tau_s, p.adev]).collect()
}

/// `[arw_rad_sqrt_s, bias_instability_rad_s, bias_instability_tau_s]`.
fn figures(curve: &[AllanPoint]) -> Vec<f64> {
    let f = allan::noise_figures(curve);
    vec![
        f.arw_rad_sqrt_s,
        f.bias_instability_rad_s,
        f.bias_instability_tau_s,
    ]
}

/// Overlapping Allan deviation of `rates` (uniformly sampled every `tau0_s` s) over octave
/// cluster sizes 1, 2, 4, … ≤ n/4: `[tau_s, adev, …]`, adev in the unit of `rates`.
#[wasm_bindgen(js_name = allanDeviation)]
pub fn allan_deviation(rates: &[f64], tau0_s: f64) -> Vec<f64> {
    flat(&allan::allan_deviation(
        rates,
        tau0_s,
        &allan::octave_clusters(rates.len()),
    ))
}

/// Noise figures of `rates` (rad/s) sampled every `tau0_s`:
/// `[arw_rad_sqrt_s, bias_instability_rad_s, bias_instability_tau_s]` (NaN when too short).
#[wasm_bindgen(js_name = allanFigures)]
pub fn allan_figures(rates: &[f64], tau0_s: f64) -> Vec<f64> {
    figures(&allan::allan_deviation(
        rates,
        tau0_s,
        &allan::octave_clusters(rates.len()),
    ))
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
        AllanCheck {
            inner: AllanRecorder::new(duration_s),
        }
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
        (0..3).flat_map(|a| figures(&self.inner.curve(a))).collect()
    }

    /// Mean rate per axis, rad/s: the phone's static gyro offset while it lay still.
    pub fn mean(&self) -> Vec<f64> {
        self.inner.mean().as_slice().to_vec()
    }
}
