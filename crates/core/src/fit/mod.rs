//! Calibration: fit chosen parameters of a scenario to a measured path or a slip table, and the
//! sensitivity of the path to each parameter. `problem.rs` holds what is fitted (residuals,
//! Jacobian), `lm.rs` the bounded Levenberg-Marquardt job (`iteration.rs` its single step,
//! `uncertainty.rs` the standard errors and notes of its result), `sensitivity.rs` the study.
//!
//! The fitter minimises the time-aligned position residuals (docs/cli.md, Calibration), or the
//! path-aligned ones (each measured point to the nearest point of the predicted path) for logs whose
//! clocks do not line up, with a bounded
//! Levenberg-Marquardt from several starts (the given values, then points spread through the bounds),
//! optionally with a free clock offset between the log and the run. Parameters are moved in a
//! scaled space where each bound maps to [0, 1] and steps are clamped to it. The uncertainty is
//! the usual linearised one, `cov = s^2 (J^T J)^-1` with `s^2 = SSR / (n - p)` (`J` the
//! converged start's last Jacobian, at most a step gaining less than `min_gain` of the sum from
//! the result; a parameter whose
//! relative standard error exceeds [`IDENTIFIABLE_REL_SE`] (or whose column of `J` vanishes) is
//! reported as not identifiable from this path instead of with a confident number.

use alloc::{string::String, vec::Vec};

use crate::{error::SimError, metrics::PathPoint, scenario::Scenario};

mod iteration;
mod lm;
mod problem;
pub mod segments;
mod sensitivity;
mod uncertainty;

pub use lm::FitJob;
pub use segments::SegmentRun;
pub use sensitivity::{
    sensitivity, Sensitivity, DEFAULT_PERCENT as DEFAULT_SENSITIVITY_PERCENT, SENSITIVITY_KEYS,
};

/// Relative standard error above which a fitted parameter is called not identifiable.
pub const IDENTIFIABLE_REL_SE: f64 = 0.25;

/// A parameter to fit: a key of [`crate::config::PARAMS`] with bounds.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FreeParam {
    /// The key.
    pub key: String,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

impl FreeParam {
    /// The default bounds of a key around its value in `config`: a quarter to four times the
    /// value, within the key's valid range; a value of zero or below (cohesion 0, a negative
    /// speed) gets the key's whole valid range. The one rule the CLI and the app both use.
    ///
    /// Offsets along the body, which may be 0 or negative, are bounded by the vehicle instead:
    /// the centre of pressure `e_cp` within `+-l/3` (the model's own limit), the measurement
    /// reference point `x_ref` within `+-l` and `y_ref` within `+-b` (on the vehicle).
    pub fn around(key: &str, config: &crate::Config) -> Option<FreeParam> {
        let spec = crate::config::spec(key)?;
        let v = (spec.get)(config);
        let l = config.params.vehicle.half_length_m;
        let (lo, hi) = match key {
            "e_cp" => (-l / 3.0, l / 3.0),
            "x_ref" => (-l, l),
            "y_ref" => {
                let b = config.params.vehicle.half_track_m;
                (-b, b)
            }
            _ if v > 0.0 => ((v * 0.25).max(spec.min), (v * 4.0).min(spec.max)),
            _ => (spec.min, spec.max),
        };
        Some(FreeParam {
            key: key.into(),
            lo,
            hi,
        })
    }
}

/// Fitter settings.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FitOptions {
    /// Also fit a clock offset (s) added to the measured times, within `[-max, max]`.
    pub max_time_offset_s: Option<f64>,
    /// Number of starts (the first is the scenario's own values).
    pub starts: usize,
    /// Levenberg-Marquardt iterations per start.
    pub iterations: usize,
    /// Minimise the path-aligned error (each measured point to the nearest point of the predicted
    /// path, whatever the clocks say) instead of the time-aligned one.
    #[cfg_attr(feature = "serde", serde(default))]
    pub path_aligned: bool,
    /// A start stops when an iteration lowers the sum of squared residuals by less than this
    /// fraction of it.
    #[cfg_attr(feature = "serde", serde(default = "default_min_gain"))]
    pub min_gain: f64,
}

#[cfg(feature = "serde")]
fn default_min_gain() -> f64 {
    1e-10
}

impl FitOptions {
    /// The settings of a fit over many segments: one start (the preset's values; the sum over
    /// many runs is a smoother surface than one run's, and every start costs every run), at most
    /// 20 iterations, stopping once an iteration gains less than 1e-5 of the sum (the runs'
    /// tolerance makes smaller gains noise).
    pub fn for_segments() -> Self {
        Self {
            starts: 1,
            iterations: 20,
            min_gain: 1e-5,
            ..Self::default()
        }
    }
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            max_time_offset_s: None,
            starts: 3,
            iterations: 25,
            path_aligned: false,
            min_gain: 1e-10,
        }
    }
}

/// The largest clock offset a fit may search, in s.
pub const MAX_TIME_OFFSET_S: f64 = 60.0;

/// One fitted value.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Fitted {
    /// The key ([`TIME_OFFSET_KEY`] for the clock offset).
    pub key: String,
    /// The value before the fit.
    pub initial: f64,
    /// The fitted value.
    pub value: f64,
    /// Linearised standard error (infinite when not identifiable).
    pub std_error: f64,
    /// Whether the path determines it (relative standard error below [`IDENTIFIABLE_REL_SE`]).
    pub identifiable: bool,
}

impl Fitted {
    /// The headings of a table of fitted values ([`Fitted::cells`]), the CLI's and the app's.
    pub const HEADINGS: [&'static str; 5] =
        ["key", "initial", "fitted", "std error", "identifiable"];

    /// This value's cells under [`Fitted::HEADINGS`]: a standard error that cannot be computed
    /// (a flat direction) says so in words.
    pub fn cells(&self) -> [String; 5] {
        [
            self.key.clone(),
            alloc::format!("{:.6}", self.initial),
            alloc::format!("{:.6}", self.value),
            if self.std_error.is_finite() {
                alloc::format!("{:.3e}", self.std_error)
            } else {
                "n/a".into()
            },
            (if self.identifiable { "yes" } else { "NO" }).into(),
        ]
    }
}

/// The key of a fit's clock offset between the log and the run ([`Fitted::key`]), s: a property
/// of the log, not of the model.
pub const TIME_OFFSET_KEY: &str = "t_offset";

/// The result of a fit.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FitResult {
    /// The fitted values.
    pub params: Vec<Fitted>,
    /// RMS position error before the fit (time- or path-aligned, as fitted), m.
    pub rms_before_m: f64,
    /// RMS position error after the fit, m.
    pub rms_after_m: f64,
    /// Levenberg-Marquardt iterations over all starts.
    pub iterations: usize,
    /// Simulations run.
    pub simulations: usize,
    /// Warnings (parameters not identifiable, bounds reached).
    pub notes: Vec<String>,
}

impl FitResult {
    /// The fitted values of the model's keys (the clock offset left out): what a fit puts on the
    /// model.
    pub fn model_values(&self) -> Vec<(String, f64)> {
        self.params
            .iter()
            .filter(|p| p.key != TIME_OFFSET_KEY)
            .map(|p| (p.key.clone(), p.value))
            .collect()
    }

    /// The fitted clock offset of the log against the run, s (0 when it was not fitted).
    pub fn time_offset_s(&self) -> f64 {
        self.params
            .iter()
            .find(|p| p.key == TIME_OFFSET_KEY)
            .map_or(0.0, |p| p.value)
    }
}

/// Fit `free` (and the clock offset if asked) of `base` to the measured path `meas` (`[t, x, y]`).
pub fn fit(
    base: &Scenario,
    free: &[FreeParam],
    meas: &[PathPoint],
    opt: &FitOptions,
) -> Result<FitResult, SimError> {
    let mut job = FitJob::new(base, free, meas, opt)?;
    while !job.step() {}
    Ok(job.result())
}
