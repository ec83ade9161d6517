//! Fuzzes the batch entry point: any bytes, read as f64 rows of [t, gx, gy, gz, ax, ay, az],
//! through every method. The core must not panic and must emit finite unit quaternions.
//! Run: `cd wasm-core/fuzz && cargo +nightly fuzz run batch -- -max_total_time=300`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use panowalk_core::{Method, MotionCore, Params, OUTPUT_STRIDE};

fuzz_target!(|data: &[u8]| {
    let rows: Vec<f64> = data.chunks_exact(8).map(|b| f64::from_le_bytes(b.try_into().unwrap())).collect();
    let mut out = Vec::new();
    for method in [Method::Gyro, Method::Static, Method::Seed, Method::Fused] {
        let mut core = MotionCore::new(Params::with_method(method));
        core.calibrate(rows.first().copied().unwrap_or(1.0));
        core.push_heading_reference(rows.get(1).copied().unwrap_or(0.0), [1.0, 0.0, 0.0, 0.0], true);
        core.push_batch(&rows, &mut out);
        for e in out.chunks_exact(OUTPUT_STRIDE) {
            let n = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3]).sqrt();
            assert!(e[..7].iter().all(|v| v.is_finite()), "non-finite output {e:?}");
            assert!((n - 1.0).abs() <= 1e-9, "norm {n}");
        }
    }
});
