//! Tuning parameters of the core, with units and documented defaults.

use crate::bias::seed::SeedParams;
use crate::fused::FusedParams;
use crate::rest::RestParams;
use crate::steps::StepParams;

/// How the gyro bias is handled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Plain RK4 integration, no bias handling (for comparison).
    Gyro,
    /// The study's classic offset: minus the mean over a still window.
    Static,
    /// The study's AR model + Kalman filter, updated whenever the phone is still.
    Seed,
    /// Gyro + gravity filter with bias estimation at rest and in motion (default).
    Fused,
}

impl Method {
    pub fn parse(name: &str) -> Option<Method> {
        match name {
            "gyro" => Some(Method::Gyro),
            "static" => Some(Method::Static),
            "seed" => Some(Method::Seed),
            "fused" => Some(Method::Fused),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Method::Gyro => "gyro",
            Method::Static => "static",
            Method::Seed => "seed",
            Method::Fused => "fused",
        }
    }
}

#[derive(Clone, Copy, Debug)]
pub struct Params {
    /// Default: `Fused`.
    pub method: Method,
    /// Longest interval between gyro samples that is integrated, s. Default 0.35 (Firefox's
    /// 100 ms events pass; a hidden tab's minutes do not).
    pub max_gap_s: f64,
    /// Gyro readings are clipped to this magnitude, rad/s. Default 40 (phones saturate at 35).
    pub max_rate_rad_s: f64,
    /// Accelerometer readings above this magnitude are ignored, m/s². Default 400.
    pub max_accel_m_s2: f64,
    /// Window over which gyro-only methods refine the initial tilt, s. Default 0.5.
    pub init_window_s: f64,
    /// Automatic still window at the start of a log for `Static`, s. Default 2.
    pub static_window_s: f64,
    /// Accelerometer sign: 0 = decide from the data (default), +1 or −1 = fixed.
    pub accel_sign: f64,
    /// Gyro samples reach the bias estimators this late, and count as still only if the phone
    /// stayed still that long after them, s. Default 0.3.
    pub rest_lag_s: f64,
    /// The published attitude is carried forward by this fraction of the last gyro interval at
    /// the last rate. Data sets differ in what a sample's time means: TyrEx's are means over a
    /// window centred on the stamp (no lead is right), BROAD's over the interval ending at it and
    /// Chrome's readings are up to one period older than their dispatch stamp (half an interval
    /// is right). A quarter halves the worse of the two errors. Default 0.25 (docs/FUSED-NOTES.md).
    pub lead: f64,
    pub rest: RestParams,
    pub seed: SeedParams,
    pub fused: FusedParams,
    pub steps: StepParams,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            method: Method::Fused,
            max_gap_s: 0.35,
            max_rate_rad_s: 40.0,
            max_accel_m_s2: 400.0,
            init_window_s: 0.5,
            static_window_s: 2.0,
            accel_sign: 0.0,
            rest_lag_s: 0.3,
            lead: 0.25,
            rest: RestParams::default(),
            seed: SeedParams::default(),
            fused: FusedParams::default(),
            steps: StepParams::default(),
        }
    }
}

impl Params {
    pub fn with_method(method: Method) -> Self {
        Params { method, ..Params::default() }
    }
}
