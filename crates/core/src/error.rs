//! Errors: bad parameters and failed runs. Every message names what and where.

use alloc::string::String;
use core::fmt;

/// A parameter that cannot be used.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamError {
    /// No parameter has this key.
    UnknownKey {
        /// The key given.
        key: String,
    },
    /// The value is NaN or infinite.
    NotFinite {
        /// The parameter's key.
        key: &'static str,
        /// Its valid range, as text with the unit.
        range: String,
    },
    /// The value lies outside the valid range.
    OutOfRange {
        /// The parameter's key.
        key: &'static str,
        /// The value given.
        value: f64,
        /// Its valid range, as text with the unit.
        range: String,
    },
    /// Values that are valid one by one but not together.
    Inconsistent {
        /// What is wrong.
        what: String,
    },
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamError::UnknownKey { key } => {
                write!(f, "unknown parameter `{}`", crate::text_table::quote(key))
            }
            ParamError::NotFinite { key, range } => {
                write!(
                    f,
                    "parameter `{key}` must be a finite number; valid range {range}"
                )
            }
            ParamError::OutOfRange { key, value, range } => write!(
                f,
                "parameter `{key}` = {} is out of range; valid range {range}",
                crate::text_table::num(*value)
            ),
            ParamError::Inconsistent { what } => write!(f, "{what}"),
        }
    }
}

/// The state at the moment a run failed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FailedState {
    /// Global position X, in m.
    pub x: f64,
    /// Global position Y, in m.
    pub y: f64,
    /// Heading, in rad.
    pub psi: f64,
    /// Body-frame forward speed, in m/s.
    pub u: f64,
    /// Body-frame lateral speed, in m/s.
    pub v: f64,
    /// Yaw rate, in rad/s.
    pub w: f64,
}

/// A run that could not be completed.
#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    /// A parameter is invalid.
    Param(ParamError),
    /// The input (schedule, bytes, table) is invalid.
    Input {
        /// What is wrong and where.
        what: String,
    },
    /// The state became non-finite or ran away.
    Diverged {
        /// Simulated time of the failure, in s.
        t_s: f64,
        /// The state then.
        state: FailedState,
        /// Why the run was stopped.
        reason: &'static str,
    },
    /// Where the samples were going failed (a streamed run's writer: disk full, closed pipe).
    Output {
        /// What failed.
        what: String,
    },
    /// One run of a study (a characterisation, a validation, a fit) failed; says which.
    Study {
        /// Which run and why.
        what: String,
    },
}

impl From<ParamError> for SimError {
    fn from(e: ParamError) -> Self {
        SimError::Param(e)
    }
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Param(e) => write!(f, "{e}"),
            SimError::Input { what } => write!(f, "invalid input: {what}"),
            SimError::Diverged { t_s, state, reason } => write!(
                f,
                "run stopped at t = {t_s:.6} s ({reason}): x = {:.6} m, y = {:.6} m, psi = {:.6} rad, \
                 u = {:.6} m/s, v = {:.6} m/s, w = {:.6} rad/s",
                state.x, state.y, state.psi, state.u, state.v, state.w
            ),
            SimError::Study { what } => write!(f, "{what}"),
            SimError::Output { what } => write!(f, "the output failed: {what}"),
        }
    }
}

impl core::error::Error for ParamError {}
impl core::error::Error for SimError {}
