//! Native speed of the core on a synthetic 60 Hz stream: `cargo run --release --example speed`.
use panowalk_core::{Method, MotionCore, Params, INPUT_STRIDE};
use std::time::Instant;

fn main() {
    let n = 200_000;
    let mut rows = Vec::with_capacity(n * INPUT_STRIDE);
    for i in 0..n {
        let t = i as f64 / 60.0;
        rows.extend_from_slice(&[t, 0.3 * (t * 0.7).sin(), 0.1, -0.2 * (t * 0.3).cos(), 0.5, 9.7, 1.1 + 0.3 * (t * 11.0).sin()]);
    }
    let mut out = Vec::new();
    for m in [Method::Gyro, Method::Fused] {
        let mut best = f64::INFINITY;
        for _ in 0..5 {
            let mut core = MotionCore::new(Params::with_method(m));
            let t0 = Instant::now();
            core.push_batch(&rows, &mut out);
            best = best.min(t0.elapsed().as_nanos() as f64 / n as f64);
        }
        println!("{} {:.0} ns/sample native", m.name(), best);
    }
}
