//! Dense LU with partial pivoting, in place: the one solver of the crate's small linear systems
//! (the Rosenbrock method's, the steady-state Newton iterations', the fitter's normal equations).

// Row operations read one row while writing another: index loops are the plain way here.
#![allow(clippy::needless_range_loop)]

use alloc::vec::Vec;

/// The largest system it solves (the integrator's state dimension bounds it too).
pub const MAX_DIM: usize = 24;
use MAX_DIM as MAX_STATES;

/// A square matrix buffer; only the leading `m x m` block is used.
pub(crate) type Matrix = [[f64; MAX_STATES]; MAX_STATES];

/// Factor the leading `m x m` block of `a` in place (`L` below the diagonal, unit diagonal implied;
/// `U` above it, and on it the reciprocals of `U`'s diagonal, so that [`solve`] multiplies instead
/// of dividing: its back substitution is a chain, each division waiting for the last). Returns
/// `false` if the matrix is singular or not finite.
pub(crate) fn factor(a: &mut Matrix, m: usize, piv: &mut [usize; MAX_STATES]) -> bool {
    // (rows and columns as slices of the leading block: the loops then run without bounds checks)
    let a = &mut a[..m];
    for k in 0..m {
        let mut p = k;
        let mut best = a[k][k].abs();
        for (i, row) in a.iter().enumerate().skip(k + 1) {
            if row[k].abs() > best {
                best = row[k].abs();
                p = i;
            }
        }
        if best == 0.0 || !best.is_finite() {
            return false;
        }
        piv[k] = p;
        if p != k {
            a.swap(p, k);
        }
        let (top, below) = a.split_at_mut(k + 1);
        let pivot = &top[k][..m];
        let inv = 1.0 / pivot[k];
        for row in below.iter_mut() {
            let row = &mut row[..m];
            let f = row[k] * inv;
            row[k] = f;
            if f != 0.0 {
                for (x, &u) in row[k + 1..].iter_mut().zip(&pivot[k + 1..]) {
                    *x -= f * u;
                }
            }
        }
        top[k][k] = inv;
    }
    true
}

/// Solve `A x = b` in place with the factors from [`factor`] (`x_i = (b_i - sum_j u_ij x_j) / u_ii`
/// by the reciprocal [`factor`] keeps).
pub(crate) fn solve(a: &Matrix, m: usize, piv: &[usize; MAX_STATES], b: &mut [f64]) {
    let b = &mut b[..m];
    for k in 0..m {
        b.swap(k, piv[k]);
    }
    for i in 0..m {
        let (done, rest) = b.split_at_mut(i);
        rest[0] = a[i][..i]
            .iter()
            .zip(done.iter())
            .fold(rest[0], |s, (l, x)| s - l * x);
    }
    for i in (0..m).rev() {
        let (head, done) = b.split_at_mut(i + 1);
        let s = a[i][i + 1..m]
            .iter()
            .zip(done.iter())
            .fold(head[i], |s, (u, x)| s - u * x);
        head[i] = s * a[i][i];
    }
}

/// Solve `a x = b` for a small dense `a` (rows of `b.len()` values, at most [`MAX_DIM`]); `None`
/// if it is larger, singular or not finite.
pub(crate) fn solve_dense(a: &[Vec<f64>], b: &[f64]) -> Option<Vec<f64>> {
    let n = b.len();
    if n > MAX_DIM || a.len() != n {
        return None;
    }
    let mut m: Matrix = [[0.0; MAX_DIM]; MAX_DIM];
    for (row, src) in m.iter_mut().zip(a) {
        if src.len() != n {
            return None;
        }
        row[..n].copy_from_slice(src);
    }
    let mut piv = [0usize; MAX_DIM];
    if !factor(&mut m, n, &mut piv) {
        return None;
    }
    let mut x = b.to_vec();
    solve(&m, n, &piv, &mut x);
    x.iter().all(|v| v.is_finite()).then_some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_pivoting_system() {
        let mut a = [[0.0; MAX_STATES]; MAX_STATES];
        a[0][..3].copy_from_slice(&[0.0, 2.0, 1.0]);
        a[1][..3].copy_from_slice(&[1.0, 1.0, 0.0]);
        a[2][..3].copy_from_slice(&[3.0, 0.0, 1.0]);
        let mut piv = [0; MAX_STATES];
        assert!(factor(&mut a, 3, &mut piv));
        // x = (1, 2, 3): b = A x
        let mut b = [7.0, 3.0, 6.0];
        solve(&a, 3, &piv, &mut b);
        for (x, e) in b.iter().zip([1.0, 2.0, 3.0]) {
            assert!((x - e).abs() < 1e-12);
        }
        let mut z = [[0.0; MAX_STATES]; MAX_STATES];
        assert!(!factor(&mut z, 2, &mut piv));
    }
}
