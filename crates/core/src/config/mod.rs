//! A run's configuration (physical parameters + solver settings) and the registry of settable keys.
//!
//! Keys are the symbols of docs/model.md (`m`, `I`, `b`, `l`, `r`, `A`, `c`, `phi`, `K`, `mu_x`,
//! `mu_y`, `V0`, `grade`, ...). Each has a unit, a default and a valid range; [`Config::set`] and
//! [`Config::validate`] return an error naming the key, never panic.

mod keys;

pub use keys::{check_value, spec, ParamSpec, PARAMS};

use alloc::format;

use crate::{error::ParamError, params::Params};

/// Largest amount of work one run may ask for, in steps or output samples (each is about a
/// microsecond): a run whose settings imply more is refused before it starts, naming the knob.
/// `tracksim params` prints this limit with the keys.
pub const MAX_WORK: f64 = 1.0e8;

/// Estimate (a lower bound for turns and transients; a steady straight run takes fewer) of the
/// adaptive integrator's steps per second of simulated time at relative tolerance `rtol` (an
/// order-4 method: the step scales as `rtol^(1/4)`; at the default `1e-6` this says 3 steps per
/// second, where paper A's turn takes 25 and its straight run 2), never fewer than `1 / h_max`.
pub fn adaptive_steps_per_s(rtol: f64, h_max_s: f64) -> f64 {
    (1.0 / (libm::sqrt(libm::sqrt(rtol)) * 10.0)).max(1.0 / h_max_s)
}

/// Which time integrator runs the model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum IntegratorKind {
    /// Classical fixed-step Runge-Kutta 4 with step `dt`: a teaching option (it shows what a fixed
    /// step does to a stiff model); a run it cannot resolve is refused, never silently wrong.
    Rk4,
    /// Adaptive stiffly accurate, L-stable Rosenbrock 4(3) (RODAS4) with error control `rtol`/`atol` on
    /// every state, the pose included, step at most `h_max` (the default for every input mode).
    #[default]
    Adaptive,
}

impl IntegratorKind {
    /// Parse `rk4` or `adaptive`; the error names the choices.
    pub fn parse(s: &str) -> Result<Self, alloc::string::String> {
        match s {
            "rk4" => Ok(Self::Rk4),
            "adaptive" => Ok(Self::Adaptive),
            _ => Err(crate::text_table::not_one_of(s, &["adaptive", "rk4"])),
        }
    }

    /// The name `parse` accepts.
    pub fn name(self) -> &'static str {
        match self {
            Self::Rk4 => "rk4",
            Self::Adaptive => "adaptive",
        }
    }
}

/// Solver and output settings.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RunSettings {
    /// Duration, in s.
    pub t_end_s: f64,
    /// Fixed step of RK4, and the first step of the adaptive integrator, in s.
    pub dt_s: f64,
    /// Output sample interval, in s.
    pub out_dt_s: f64,
    /// Integrator.
    pub integrator: IntegratorKind,
    /// Relative tolerance of the adaptive integrator.
    pub rtol: f64,
    /// Absolute tolerance of the adaptive integrator (in the states' own units: m/s, rad, A).
    pub atol: f64,
    /// Largest step of the adaptive integrator, in s.
    pub h_max_s: f64,
    /// Most steps (accepted and rejected) the adaptive integrator may take in one run before it
    /// stops with the time reached: a model so stiff that the steps collapse is refused in
    /// seconds instead of running for an hour.
    #[cfg_attr(feature = "serde", serde(default = "default_max_steps"))]
    pub max_steps: f64,
}

/// Default of [`RunSettings::max_steps`]: 2e7 steps, about 20 s of computing.
pub const DEFAULT_MAX_STEPS: f64 = 2.0e7;

#[cfg(feature = "serde")]
fn default_max_steps() -> f64 {
    DEFAULT_MAX_STEPS
}

impl Default for RunSettings {
    fn default() -> Self {
        Self {
            t_end_s: 10.0,
            dt_s: 1e-3,
            out_dt_s: 0.01,
            integrator: IntegratorKind::Adaptive,
            rtol: 1e-6,
            atol: 1e-7,
            h_max_s: 1.0,
            max_steps: DEFAULT_MAX_STEPS,
        }
    }
}

/// Physical parameters and solver settings together: what the keys of [`PARAMS`] address.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Config {
    /// The physics.
    pub params: Params,
    /// The solver.
    pub run: RunSettings,
}

pub use crate::text_table::num;

impl Config {
    /// Set a key to a value, checked against its range; on error nothing changes.
    pub fn set(&mut self, key: &str, value: f64) -> Result<(), ParamError> {
        let s = spec(key).ok_or_else(|| ParamError::UnknownKey { key: key.into() })?;
        s.check(value)?;
        (s.put)(self, value);
        Ok(())
    }

    /// Read a key.
    pub fn get(&self, key: &str) -> Option<f64> {
        spec(key).map(|s| (s.get)(self))
    }

    /// Check every key and the limits on run size.
    pub fn validate(&self) -> Result<(), ParamError> {
        for s in PARAMS {
            s.check((s.get)(self))?;
        }
        let r = &self.run;
        let samples = r.t_end_s / r.out_dt_s;
        if samples > MAX_WORK {
            return Err(ParamError::Inconsistent {
                what: format!(
                    "t_end / out_dt = {samples:.3e} output samples is more than the limit of {MAX_WORK:.0e}; raise `out_dt`"
                ),
            });
        }
        let steps = match r.integrator {
            IntegratorKind::Rk4 => r.t_end_s / r.dt_s,
            IntegratorKind::Adaptive => r.t_end_s * adaptive_steps_per_s(r.rtol, r.h_max_s),
        };
        if steps > MAX_WORK {
            let knob = match r.integrator {
                IntegratorKind::Rk4 => "raise `dt` or use the adaptive integrator",
                IntegratorKind::Adaptive => "raise `rtol` or shorten `t_end`",
            };
            return Err(ParamError::Inconsistent {
                what: format!(
                    "about {steps:.3e} integration steps ({} over {} s) is more than the limit of {MAX_WORK:.0e}; {knob}",
                    r.integrator.name(),
                    r.t_end_s
                ),
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_keys_unique() {
        Config::default().validate().unwrap();
        for (i, s) in PARAMS.iter().enumerate() {
            assert!(PARAMS[i + 1..].iter().all(|t| t.key != s.key), "{}", s.key);
        }
    }

    #[test]
    fn set_checks_and_names_the_key() {
        let mut c = Config::default();
        let e = c.set("m", -1.0).unwrap_err();
        assert!(alloc::format!("{e}").contains("`m`"));
        assert!(alloc::format!("{e}").contains("kg"));
        assert!(c.set("mu_y", f64::NAN).is_err());
        assert!(c.set("nope", 1.0).is_err());
        assert_eq!(c, Config::default());
        c.set("as_printed", 1.0).unwrap();
        assert!(!c.params.velocity_coupling);
        assert!(c.set("as_printed", 0.5).is_err());
        c.set("m", 200.0).unwrap();
        assert_eq!(c.get("m"), Some(200.0));
    }
}
