//! The range of values common in practice for each parameter, and whether it spans decades: what
//! a UI offers by default (the app's sliders), beside the valid range of [`crate::config::PARAMS`].
//! One table, so that the CLI's `params` listing, the app and the hook agree; a value outside its
//! typical range is still valid (the app widens the slider to show it, never clamps).

use crate::config::{spec, ParamSpec};

/// A typical range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TypicalRange {
    /// Low end, in the key's unit.
    pub lo: f64,
    /// High end, in the key's unit.
    pub hi: f64,
    /// Whether values spread over decades (a logarithmic scale shows them best).
    pub decades: bool,
}

/// `(key, lo, hi, decades)` for the keys with a typical range narrower than their valid one.
const TYPICAL: &[(&str, f64, f64, bool)] = &[
    // soil: cohesion from dry sand (0) to clay (70 kPa) and paper A's printed 0.69 Pa
    ("c", 0.0, 100_000.0, true),
    ("phi", 0.0, 1.2, false),
    ("K", 1e-4, 0.1, true),
    ("mu_x", 0.0, 1.0, false),
    ("mu_y", 0.0, 1.5, false),
    // vehicle: robots to small crawlers (paper B's 219 t widens the slider)
    ("m", 10.0, 2000.0, true),
    ("I", 1.0, 2000.0, true),
    ("b", 0.1, 2.0, false),
    ("l", 0.1, 3.0, false),
    ("r", 0.03, 0.5, false),
    ("A", 0.01, 2.0, true),
    ("V0", 0.0, 2.0, false),
    ("grade", -0.5, 0.5, false),
    ("grade_dir", -3.2, 3.2, false),
    // run
    ("t_end", 1.0, 100.0, true),
    ("dt", 1e-4, 5e-3, true),
    ("v_eps", 1e-4, 0.05, true),
    // DC drive train
    ("V_batt", 6.0, 96.0, false),
    ("R_a", 0.01, 2.0, true),
    ("k_e", 0.01, 1.0, true),
    ("k_t", 0.01, 1.0, true),
    ("N", 1.0, 100.0, true),
    ("eta", 0.3, 1.0, false),
    ("dead_band", 0.0, 20.0, false),
    // contact patch and measurement
    ("e_cp", -0.5, 0.5, false),
    ("k_v", 0.0, 10.0, false),
    ("x_ref", -1.0, 1.0, false),
    ("y_ref", -0.5, 0.5, false),
];

impl ParamSpec {
    /// The key's typical range (its valid range where none is listed), within the valid range.
    pub fn typical(&self) -> TypicalRange {
        match TYPICAL.iter().find(|t| t.0 == self.key) {
            Some(&(_, lo, hi, decades)) => TypicalRange {
                lo: lo.max(self.min),
                hi: hi.min(self.max),
                decades,
            },
            None => TypicalRange {
                lo: self.min,
                hi: self.max,
                decades: false,
            },
        }
    }
}

/// The typical range of `key`, if it is a key.
pub fn typical(key: &str) -> Option<TypicalRange> {
    spec(key).map(ParamSpec::typical)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::PARAMS;

    #[test]
    fn every_entry_is_a_key_inside_its_valid_range() {
        for &(key, lo, hi, decades) in TYPICAL {
            let s = spec(key).unwrap_or_else(|| panic!("`{key}` is not a key"));
            assert!(lo < hi && lo >= s.min && hi <= s.max, "{key}: [{lo}, {hi}]");
            if decades && lo > 0.0 {
                assert!(hi / lo >= 30.0, "{key} spans less than a decade and a half");
            }
        }
        for s in PARAMS {
            let t = s.typical();
            assert!(t.lo <= t.hi && t.lo >= s.min && t.hi <= s.max, "{}", s.key);
        }
    }
}
