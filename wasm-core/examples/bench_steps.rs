//! Native speed of the step detector alone on the rows the WASM benchmark uses (tools/bench/run.js
//! writes them): `cargo run --release --example bench_steps -- <rows.f64> [repeats]`. The attitude
//! each sample sees is the fused core's, computed once beforehand. Prints one JSON line of
//! ns/sample, min over the repeats.
use nalgebra::{UnitQuaternion, Vector3};
use panowalk_core::steps::{StepDetector, StepParams};
use panowalk_core::{Method, MotionCore, Params, INPUT_STRIDE, OUTPUT_STRIDE};
use std::time::Instant;

#[path = "common/rows.rs"]
mod rows;

fn main() {
    let (rows, repeats) = rows::rows_and_repeats("bench_steps");
    let mut out = Vec::new();
    MotionCore::new(Params::with_method(Method::Fused)).push_batch(&rows, &mut out);
    let input: Vec<(f64, Option<Vector3<f64>>, UnitQuaternion<f64>)> = rows
        .chunks_exact(INPUT_STRIDE)
        .zip(out.chunks_exact(OUTPUT_STRIDE))
        .map(|(r, e)| {
            let a = Vector3::new(r[4], r[5], r[6]);
            let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(e[0], e[1], e[2], e[3]));
            (r[0], a.iter().all(|x| x.is_finite()).then_some(a), q)
        })
        .collect();
    let (mut best, mut steps) = (f64::INFINITY, 0);
    for _ in 0..repeats {
        let mut d = StepDetector::new(StepParams::default());
        let t0 = Instant::now();
        for (t, a, q) in &input {
            let mut ev = d.update(*t, a.as_ref(), q);
            while ev.is_some() {
                ev = d.next_event();
            }
        }
        best = best.min(t0.elapsed().as_nanos() as f64 / input.len() as f64);
        steps = d.count();
    }
    println!("{{\"samples\":{},\"steps_ns\":{best:.1},\"steps\":{steps}}}", input.len());
}
