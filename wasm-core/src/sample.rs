//! One motion sample as the core sees it: time, gyro and accelerometer in device axes.

use nalgebra::Vector3;

/// Columns of one batch row: `[t, gx, gy, gz, ax, ay, az]`, NaN = missing.
pub const INPUT_STRIDE: usize = 7;

/// A DeviceMotion sample in SI units and W3C device axes (x right, y up the screen, z out of it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionSample {
    /// Seconds on one monotonic clock.
    pub t: f64,
    /// Angular rate in rad/s, `None` when any component is missing or not finite.
    pub gyro: Option<Vector3<f64>>,
    /// Acceleration including gravity in m/s² (proper acceleration: +9.8 up at rest).
    pub accel: Option<Vector3<f64>>,
}

/// True when every value is finite. Branch-free (x·0 is 0 for a finite x, NaN otherwise): on the
/// per-sample path nalgebra's element iterator cost more than the arithmetic it guarded.
pub fn all_finite(v: &[f64]) -> bool {
    v.iter().fold(0.0, |s, x| s + x * 0.0) == 0.0
}

impl MotionSample {
    /// Reads one row of [`INPUT_STRIDE`] numbers. A vector with any non-finite component is missing.
    pub fn from_row(row: &[f64]) -> Self {
        let vec = |i: usize| {
            let v = Vector3::new(row[i], row[i + 1], row[i + 2]);
            all_finite(v.as_slice()).then_some(v)
        };
        MotionSample { t: row[0], gyro: vec(1), accel: vec(4) }
    }
}
