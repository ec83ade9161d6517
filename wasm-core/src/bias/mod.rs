//! Gyro bias estimators for gyro-only integration, each in its own file:
//! `static_offset` (the study's classic mean offset) and `seed` (the study's AR model + Kalman
//! filter). The default method, `fused`, estimates the bias inside its filter (`crate::fused`).

pub mod ar;
pub mod seed;
pub mod static_offset;

pub use seed::SeedBias;
pub use static_offset::StaticOffset;
