//! Native speed of the core on the rows the WASM benchmark uses (tools/bench/run.js writes them):
//! `cargo run --release --example bench_rows -- <rows.f64> [repeats]`. The file holds little-endian
//! f64 rows `[t, gx, gy, gz, ax, ay, az]`. Prints one JSON line of ns/sample, min over the repeats.
//! The core runs its step detector inside, so every figure includes steps.
use panowalk_core::{Method, MotionCore, Params, INPUT_STRIDE};
use std::time::Instant;

#[path = "common/rows.rs"]
mod rows;

/// Rows per `push_batch`, as tools/bench/run.js feeds the WASM core.
const BATCH: usize = 1024;

fn main() {
    let (rows, repeats) = rows::rows_and_repeats("bench_rows");
    let n = rows.len() / INPUT_STRIDE;
    let mut out = Vec::new();
    let mut steps = 0;
    let mut run = |method: Method| {
        let mut best = f64::INFINITY;
        for _ in 0..repeats {
            let mut core = MotionCore::new(Params::with_method(method));
            steps = 0;
            let t0 = Instant::now();
            for chunk in rows.chunks(BATCH * INPUT_STRIDE) {
                core.push_batch(chunk, &mut out);
                steps += core.take_steps().len();
            }
            best = best.min(t0.elapsed().as_nanos() as f64 / n as f64);
        }
        best
    };
    let gyro = run(Method::Gyro);
    let full = run(Method::Fused);
    println!("{{\"samples\":{n},\"gyro_ns\":{gyro:.1},\"full_ns\":{full:.1},\"steps\":{steps}}}");
}
