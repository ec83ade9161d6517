//! Native speed of the core on the rows the WASM benchmark uses (tools/bench/run.js writes them):
//! `cargo run --release --example bench_rows -- <rows.f64> [repeats]`. The file holds little-endian
//! f64 rows `[t, gx, gy, gz, ax, ay, az]`. Prints one JSON line of ns/sample, min over the repeats.
use nalgebra::{Quaternion, UnitQuaternion};
use panowalk_core::steps::{StepDetector, StepParams};
use panowalk_core::{Method, MotionCore, MotionSample, Params, INPUT_STRIDE, OUTPUT_STRIDE};
use std::time::Instant;

/// Rows per `push_batch`, as tools/bench/run.js and tools/replay.js feed the WASM core.
const BATCH: usize = 1024;

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().expect("usage: bench_rows <rows.f64> [repeats]");
    let repeats: usize = args
        .next()
        .map_or(7, |s| s.parse().expect("repeats: a number"));
    let bytes = std::fs::read(&path).expect("cannot read the rows file");
    let rows: Vec<f64> = bytes
        .chunks_exact(8)
        .map(|b| f64::from_le_bytes(b.try_into().unwrap()))
        .collect();
    let n = rows.len() / INPUT_STRIDE;
    let mut out = Vec::new();
    let best = |f: &mut dyn FnMut() -> f64| (0..repeats).map(|_| f()).fold(f64::INFINITY, f64::min);

    let gyro = best(&mut || {
        let mut core = MotionCore::new(Params::with_method(Method::Gyro));
        let t0 = Instant::now();
        for chunk in rows.chunks(BATCH * INPUT_STRIDE) {
            core.push_batch(chunk, &mut out);
        }
        t0.elapsed().as_nanos() as f64 / n as f64
    });
    let fused = best(&mut || {
        let mut core = MotionCore::new(Params::with_method(Method::Fused));
        let t0 = Instant::now();
        for chunk in rows.chunks(BATCH * INPUT_STRIDE) {
            core.push_batch(chunk, &mut out);
        }
        t0.elapsed().as_nanos() as f64 / n as f64
    });
    // The full core as the app runs it: fused, then the step detector on each row's attitude.
    let mut steps = 0;
    let full = best(&mut || {
        let mut core = MotionCore::new(Params::with_method(Method::Fused));
        let mut det = StepDetector::new(StepParams::default());
        steps = 0;
        let t0 = Instant::now();
        for chunk in rows.chunks(BATCH * INPUT_STRIDE) {
            core.push_batch(chunk, &mut out);
            for (row, est) in chunk
                .chunks_exact(INPUT_STRIDE)
                .zip(out.chunks_exact(OUTPUT_STRIDE))
            {
                let s = MotionSample::from_row(row);
                let q =
                    UnitQuaternion::new_unchecked(Quaternion::new(est[0], est[1], est[2], est[3]));
                let mut ev = det.update(s.t, s.accel.as_ref(), &q);
                while ev.is_some() {
                    steps += 1;
                    ev = det.next_event();
                }
            }
        }
        t0.elapsed().as_nanos() as f64 / n as f64
    });
    println!("{{\"samples\":{n},\"gyro_ns\":{gyro:.1},\"fused_ns\":{fused:.1},\"full_ns\":{full:.1},\"steps\":{steps}}}");
}
