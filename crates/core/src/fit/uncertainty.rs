//! The linearised uncertainty of a fitted point and what it says of each parameter:
//! `cov = s^2 (J^T J)^-1`, `s^2 = SSR / (n - p)`, in the parameters' own units, and the notes for
//! a parameter that is not identifiable or that ended on a bound.

use alloc::{format, string::String, vec::Vec};

use super::{problem::normal_matrix, IDENTIFIABLE_REL_SE};
use crate::lu::solve_dense;

/// The standard error of each of `p` parameters from the Jacobian `j` (one column per scaled
/// parameter, or none where it could not be computed) at a point with sum of squares `ssr` over
/// `n_res` residuals; `width(k)` is the width `hi - lo` of parameter `k`'s bounds, which maps the
/// scaled space back to its units. A parameter the residuals do not see gets infinity.
pub(super) fn standard_errors(
    p: usize,
    j: &[Vec<f64>],
    ssr: f64,
    n_res: usize,
    width: impl Fn(usize) -> f64,
) -> Vec<f64> {
    let dof = (n_res as f64 - p as f64).max(1.0);
    let s2 = ssr / dof;
    let a = normal_matrix(j);
    let mut se = alloc::vec![f64::INFINITY; p];
    for (k, se_k) in se.iter_mut().enumerate() {
        let mut e = alloc::vec![0.0; p];
        e[k] = 1.0;
        if let Some(col) = solve_dense(&a, &e) {
            if col[k] > 0.0 && col[k].is_finite() {
                *se_k = crate::float::sqrt(s2 * col[k]) * width(k);
            }
        }
    }
    se
}

/// Whether a value with standard error `se` is identifiable: a finite error below
/// [`IDENTIFIABLE_REL_SE`] of `scale` (the value's size, or 1 s for the clock offset).
pub(super) fn identifiable(se: f64, scale: f64) -> bool {
    se.is_finite() && se / scale < IDENTIFIABLE_REL_SE
}

/// The notes on one fitted parameter: not identifiable from `from` (what was fitted: "this
/// path", "this table", "these segments"), and ended on a bound (`scaled` its place in the unit
/// box).
pub(super) fn notes(
    key: &str,
    value: f64,
    se: f64,
    identifiable: bool,
    scaled: f64,
    from: &str,
) -> Vec<String> {
    let mut notes = Vec::new();
    if !identifiable {
        let why = if se.is_finite() {
            format!("standard error {se:.3e} against a value of {value:.3e}")
        } else {
            "the residuals do not change with it: no standard error".into()
        };
        notes.push(format!(
            "`{key}` is not identifiable from {from} ({why}): do not trust its fitted value"
        ));
    }
    if scaled <= 1e-9 || scaled >= 1.0 - 1e-9 {
        notes.push(format!(
            "`{key}` ended on a bound ({value}); widen the bounds if that is not physical"
        ));
    }
    notes
}
