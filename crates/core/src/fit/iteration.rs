//! One Levenberg-Marquardt iteration in the unit box of scaled parameters, and where each start
//! of a fit begins.

use alloc::vec::Vec;

use super::problem::{jacobian, normal_matrix, ssr, Problem};
use crate::lu::solve_dense;

/// The `start`-th starting point in the unit box: the given one first, then a fixed
/// golden-ratio sequence per axis spread through the box.
pub(super) fn start_point(s0: &[f64], start: usize) -> Vec<f64> {
    if start == 0 {
        return s0.to_vec();
    }
    (0..s0.len())
        .map(|k| libm::fmod(0.5 + (start as f64) * 0.618_034 * (k as f64 + 1.0), 1.0))
        .collect()
}

/// One Levenberg-Marquardt iteration from `s` (residuals `r`, damping `lambda`): up to 8 damped
/// Gauss-Newton steps `(J^T J + lambda diag(J^T J)) d = -J^T r`, clamped to the unit box, the
/// damping ten times larger after each that does not lower the sum of squares and 0.3 times
/// after the one that does.
pub(super) fn iteration(
    pb: &mut Problem<'_>,
    mut s: Vec<f64>,
    mut r: Vec<f64>,
    mut lambda: f64,
    min_gain: f64,
) -> Iterated {
    let p = s.len();
    let mut improved = false;
    let jac = jacobian(pb, &s, &r);
    if let Some(j) = &jac {
        let a = normal_matrix(j);
        let g: Vec<f64> = j
            .iter()
            .map(|c| c.iter().zip(&r).map(|(x, y)| x * y).sum())
            .collect();
        for _ in 0..8 {
            let mut damped = a.clone();
            for k in 0..p {
                damped[k][k] += lambda * (a[k][k] + 1e-12);
            }
            let minus_g: Vec<f64> = g.iter().map(|v| -v).collect();
            let Some(step) = solve_dense(&damped, &minus_g) else {
                break;
            };
            let t: Vec<f64> = s
                .iter()
                .zip(&step)
                .map(|(x, d)| (x + d).clamp(0.0, 1.0))
                .collect();
            if let Some(rt) = pb.residuals(&t) {
                if ssr(&rt) < ssr(&r) {
                    let gain = (ssr(&r) - ssr(&rt)) / ssr(&r).max(1e-300);
                    s = t;
                    r = rt;
                    lambda = (lambda * 0.3).max(1e-9);
                    improved = gain > min_gain;
                    break;
                }
            }
            lambda *= 10.0;
        }
    }
    Iterated {
        s,
        r,
        lambda,
        improved,
        jacobian: jac,
    }
}

/// What one iteration reached.
pub(super) struct Iterated {
    /// The point and its residuals.
    pub(super) s: Vec<f64>,
    pub(super) r: Vec<f64>,
    /// The next damping.
    pub(super) lambda: f64,
    /// Whether the sum of squares fell by more than `min_gain` of itself.
    pub(super) improved: bool,
    /// The Jacobian at the point the iteration started from.
    pub(super) jacobian: Option<Vec<Vec<f64>>>,
}
