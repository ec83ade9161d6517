//! Property tests: random and adversarial sample sequences never panic the core, every output
//! quaternion is finite and unit, the bias stays bounded, and after the bad stretch the estimate
//! recovers on good data. Seeded: `PROPTEST_RNG_SEED` (default below) reproduces a run;
//! `PROPTEST_CASES` overrides the number of cases per test (defaults: 10^6 hostile sequences,
//! 20 000 recoveries, 5 000 sequences with platform orientations).

use nalgebra::{UnitQuaternion, Vector3};
use panowalk_core::frames::G;
use panowalk_core::{Method, MotionCore, MotionSample, Params};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

fn nasty_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -40.0..40.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1e308),
        1 => Just(-1e308),
        1 => Just(0.0),
        1 => Just(34.9), // a saturated gyro, 2000 deg/s
    ]
}

/// Time steps: normal, repeated, backwards, huge gaps, non-finite.
fn nasty_dt() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => Just(1.0 / 60.0),
        2 => 0.0..0.2f64,
        1 => Just(0.0),
        1 => -5.0..0.0f64,
        1 => Just(600.0),
        1 => Just(f64::NAN),
        1 => Just(1e12),
    ]
}

fn nasty_sample() -> impl Strategy<Value = (f64, [f64; 6])> {
    (nasty_dt(), proptest::array::uniform6(nasty_f64()))
}

fn runner(cases: u32) -> TestRunner {
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(cases);
    let seed: u64 = std::env::var("PROPTEST_RNG_SEED").ok().and_then(|v| v.parse().ok()).unwrap_or(20261213);
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    TestRunner::new_with_rng(
        Config { cases, failure_persistence: None, ..Config::default() },
        TestRng::from_seed(RngAlgorithm::ChaCha, &key),
    )
}

fn check_unit(q: &UnitQuaternion<f64>) -> Result<(), TestCaseError> {
    let n = q.coords.norm();
    prop_assert!(q.coords.iter().all(|c| c.is_finite()), "non-finite {:?}", q);
    prop_assert!((n - 1.0).abs() <= 1e-9, "norm {}", n);
    Ok(())
}

fn feed(core: &mut MotionCore, t: &mut f64, samples: &[(f64, [f64; 6])]) -> Result<(), TestCaseError> {
    for (dt, v) in samples {
        *t += dt;
        let row = [*t, v[0], v[1], v[2], v[3], v[4], v[5]];
        let e = core.push(&MotionSample::from_row(&row));
        check_unit(&e.q)?;
        prop_assert!(e.bias.iter().all(|b| b.is_finite()) && e.bias.norm() <= 0.61, "bias {:?}", e.bias);
        if !t.is_finite() {
            *t = 0.0;
        }
    }
    Ok(())
}

#[test]
fn hostile_sequences_keep_every_method_sane() {
    // 4 methods × 250 000 cases of up to 24 samples: 10^6 cases per run.
    for method in [Method::Gyro, Method::Static, Method::Seed, Method::Fused] {
        runner(250_000)
            .run(&proptest::collection::vec(nasty_sample(), 1..24), |samples| {
                let mut core = MotionCore::new(Params::with_method(method));
                let mut t = 0.0;
                feed(&mut core, &mut t, &samples)
            })
            .unwrap();
    }
}

/// After any bad stretch, 30 s of a still phone (screen up, gyro bias 1 deg/s) bring the fused
/// estimate back: inclination within 2° (the slow tilt-error state lets go over ~20 s), bias
/// within 0.1 deg/s.
#[test]
fn fused_recovers_after_a_bad_stretch() {
    let bias = Vector3::new(1.0, -0.5, 0.3).map(f64::to_radians);
    // Each case replays 30 s of good data after the bad stretch: 20 000 cases.
    runner(20_000)
        .run(&proptest::collection::vec(nasty_sample(), 1..40), |bad| {
            let mut core = MotionCore::new(Params::default());
            let mut t = 0.0;
            feed(&mut core, &mut t, &bad)?;
            let start = t.max(0.0) + 1.0;
            let mut e = *core.estimate();
            for i in 0..1800 {
                let s = MotionSample { t: start + i as f64 / 60.0, gyro: Some(bias), accel: Some(Vector3::new(0.0, 0.0, G)) };
                e = *core.push(&s);
            }
            check_unit(&e.q)?;
            let up_in_device = e.q.inverse() * Vector3::z();
            let incl = up_in_device.angle(&Vector3::z()).to_degrees();
            prop_assert!(incl < 2.0, "inclination {incl:.3} deg after recovery");
            let err = (e.bias - bias).norm().to_degrees();
            prop_assert!(err < 0.1, "bias error {err:.3} deg/s after recovery");
            Ok(())
        })
        .unwrap();
}

/// A platform orientation: near the primed one (so spans end and witnesses run, on hostile
/// gyro samples), or garbage (non-finite, zero, huge, anywhere).
fn nasty_orientation() -> impl Strategy<Value = (f64, [f64; 4], bool)> {
    let near = proptest::array::uniform3(-0.05..0.05f64).prop_map(|[x, y, z]| [1.0, x, y, z]);
    let q = prop_oneof![3 => near, 1 => proptest::array::uniform4(nasty_f64())];
    (nasty_dt(), q, any::<bool>())
}

/// The platform's orientations are a measurement of the bias once the bias is large
/// (platform_rate.rs): interleaved at any times and of any value with hostile samples, they keep
/// the estimate finite and unit and the bias bounded.
#[test]
fn hostile_platform_orientations_keep_fused_sane() {
    // In the large-bias mode first (a still phone whose gyro reads 3 deg/s), with platform
    // readings that agree, so the bias witnesses run.
    let mut primed = MotionCore::new(Params::default());
    let bias = Vector3::new(3.0, -2.0, 1.0).map(f64::to_radians);
    for i in 0..600 {
        let t = i as f64 / 60.0;
        primed.push(&MotionSample { t, gyro: Some(bias), accel: Some(Vector3::new(0.0, 0.0, G)) });
        primed.push_heading_reference(t, [1.0, 0.0, 0.0, 0.0], i % 2 == 0);
    }
    assert!(primed.estimate().large_bias, "the primed core is in the large-bias mode");
    // Up to 150 events: long enough for the 1-s spans to end.
    runner(5_000)
        .run(&proptest::collection::vec((nasty_sample(), nasty_orientation()), 1..150), |events| {
            let mut core = primed.clone();
            let mut t = 10.0;
            for (sample, (dt, q, absolute)) in &events {
                feed(&mut core, &mut t, std::slice::from_ref(sample))?;
                let tq = t + dt;
                core.push_heading_reference(tq, *q, *absolute);
            }
            Ok(())
        })
        .unwrap();
}
