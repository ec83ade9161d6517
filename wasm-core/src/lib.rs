//! PanoWalk motion core: phone attitude, gyro bias and steps from DeviceMotion samples.
//!
//! Plain Rust types, no I/O and no clock; `wasm` is a thin wasm-bindgen facade over [`MotionCore`].

// `!(x > 0.0)` is how the core says "not positive, or NaN": a guard against bad input, which
// `x <= 0.0` is not and `partial_cmp` only spells out at length.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod allan;
pub mod bias;
pub mod core;
pub mod decay;
pub mod frames;
pub mod fused;
pub mod heading;
pub mod integration;
pub mod layout;
pub mod params;
pub mod platform_rate;
pub mod rest;
pub mod sample;
pub mod steps;
mod wasm;
mod wasm_allan;

pub use crate::core::{Estimate, MotionCore};
pub use crate::layout::{INPUT_STRIDE, OUTPUT_STRIDE};
pub use crate::params::{Method, Params};
pub use crate::sample::MotionSample;
