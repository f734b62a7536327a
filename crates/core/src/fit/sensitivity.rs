//! How far a run's end point moves when each parameter changes by a percentage (the tornado
//! chart and the fan of paths).

use alloc::{format, string::String, vec::Vec};

use crate::{error::SimError, metrics::PathPoint, scenario::Scenario};

/// The parameters a sensitivity study varies (the CLI and the app both use this list): the
/// vehicle, soil and friction keys and the initial speed.
pub const SENSITIVITY_KEYS: [&str; 12] = [
    "m", "I", "b", "l", "r", "A", "c", "phi", "K", "mu_x", "mu_y", "V0",
];

/// The end-point change of a run when one parameter moves by `+-percent`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Sensitivity {
    /// The key.
    pub key: String,
    /// End-point displacement for `-percent`, m.
    pub minus_m: f64,
    /// End-point displacement for `+percent`, m.
    pub plus_m: f64,
    /// The two varied paths `[t, x, y]` (for drawing the fan), minus then plus.
    pub paths: [Vec<PathPoint>; 2],
}

/// The percentage a sensitivity study moves each parameter by unless told otherwise.
pub const DEFAULT_PERCENT: f64 = 10.0;

/// Vary each key by `+-percent` % (clamped into its valid range) and record how far the end point
/// moves; sorted by the larger change, largest first (a tornado chart's order). `percent` is
/// checked against its range ([`crate::input_keys::STUDY_KEYS`]).
pub fn sensitivity(
    base: &Scenario,
    keys: &[&str],
    percent: f64,
) -> Result<Vec<Sensitivity>, SimError> {
    if let Some(spec) = crate::input_keys::study_key("percent") {
        spec.check(percent).map_err(SimError::Param)?;
    }
    let nominal = base.simulate()?;
    let end = |r: &crate::Run| {
        let e = r.samples[r.samples.len() - 1];
        (e.x, e.y)
    };
    let (x0, y0) = end(&nominal);
    let mut out = Vec::new();
    for &key in keys {
        let spec = crate::config::spec(key).ok_or_else(|| SimError::Input {
            what: format!("unknown parameter `{key}`"),
        })?;
        let v = (spec.get)(&base.config);
        let mut moved = [0.0; 2];
        let mut paths = [Vec::new(), Vec::new()];
        for (k, sign) in [-1.0, 1.0].into_iter().enumerate() {
            let mut sc = base.clone();
            let val = (v * (1.0 + sign * percent / 100.0)).clamp(spec.min, spec.max);
            sc.config.set(key, val)?;
            let r = sc.simulate()?;
            let (x, y) = end(&r);
            moved[k] = libm::hypot(x - x0, y - y0);
            paths[k] = r.samples.iter().map(|s| [s.t, s.x, s.y]).collect();
        }
        out.push(Sensitivity {
            key: key.into(),
            minus_m: moved[0],
            plus_m: moved[1],
            paths,
        });
    }
    out.sort_by(|a, b| b.minus_m.max(b.plus_m).total_cmp(&a.minus_m.max(a.plus_m)));
    Ok(out)
}
