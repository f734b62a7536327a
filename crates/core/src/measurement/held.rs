//! Logs that hold a value between updates. A logger that samples faster than its sources repeats
//! the last pose (a localisation at 5-10 Hz logged at 20 Hz) or the last wheel speed (encoders at
//! 4 Hz) until the next one arrives. A held row says nothing new: comparing a prediction with it
//! compares the present with a pose measured up to an update period earlier. So runs and fits
//! made from a log ([`crate::log_run`]) use each pose at the row where it first appears, and
//! wheel speeds linear between the rows where they change.

use alloc::vec::Vec;

use super::Measurement;

/// The rows where the pose (`x`, `y` and, where the log has one, the heading) differs from the
/// previous row's, always with the first; `None` when no row repeats its predecessor (nothing is
/// held) or fewer than three would be left (a log at rest is not thinned to nothing).
pub fn fresh_pose_rows(m: &Measurement) -> Option<Vec<usize>> {
    let n = m.path.len();
    let same = |i: usize| {
        let (a, b) = (m.path[i - 1], m.path[i]);
        a[1] == b[1] && a[2] == b[2] && m.psi.as_ref().is_none_or(|p| p[i - 1] == p[i])
    };
    let rows: Vec<usize> = (0..n).filter(|&i| i == 0 || !same(i)).collect();
    (rows.len() < n && rows.len() >= 3).then_some(rows)
}

/// The log with its held poses dropped ([`fresh_pose_rows`]); every per-row series is thinned
/// alike. `None` when nothing is held.
pub fn without_held_poses(m: &Measurement) -> Option<Measurement> {
    let rows = fresh_pose_rows(m)?;
    let pick = |v: &Vec<f64>| rows.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    let pair = |p: &Option<(Vec<f64>, Vec<f64>)>| p.as_ref().map(|(l, r)| (pick(l), pick(r)));
    Some(Measurement {
        path: rows.iter().map(|&i| m.path[i]).collect(),
        psi: m.psi.as_ref().map(pick),
        yaw_rate: m.yaw_rate.as_ref().map(pick),
        omega: pair(&m.omega),
        commanded: pair(&m.commanded),
        omega_kind: m.omega_kind,
        commanded_kind: m.commanded_kind,
        lines: rows.iter().map(|&i| m.lines[i]).collect(),
        left_out_lines: m.left_out_lines.clone(),
        layout: m.layout,
        notes: m.notes.clone(),
    })
}

/// The knots of a held series: `(t, value)` at the first row and at every row where either value
/// changes, and the last row; linear between them, this follows the source rather than its
/// staircase.
pub fn change_knots(t: &[f64], l: &[f64], r: &[f64]) -> Vec<(f64, f64, f64)> {
    let n = t.len().min(l.len()).min(r.len());
    let mut out = Vec::new();
    for i in 0..n {
        if i == 0 || i + 1 == n || l[i] != l[i - 1] || r[i] != r[i - 1] {
            out.push((t[i], l[i], r[i]));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn held_rows_are_dropped_and_changes_kept() {
        let text = "t,x,y,yaw,w_l,w_r\n0,0,0,0,1,1\n0.05,0,0,0,1,1\n0.1,1,0,0,2,1\n0.15,1,0,0,2,1\n0.2,2,0,0.1,2,1\n0.25,3,0,0.1,2,1\n";
        let m = super::super::read(text, &Default::default()).unwrap();
        assert_eq!(fresh_pose_rows(&m), Some(alloc::vec![0, 2, 4, 5]));
        let h = without_held_poses(&m).unwrap();
        assert_eq!(h.lines, [2, 4, 6, 7]);
        let (l, r) = m.omega.as_ref().unwrap();
        let t: Vec<f64> = m.path.iter().map(|p| p[0]).collect();
        let k = change_knots(&t, l, r);
        assert_eq!(k, [(0.0, 1.0, 1.0), (0.1, 2.0, 1.0), (0.25, 2.0, 1.0)]);
        // a log at rest keeps its rows
        let rest = super::super::read("t,x,y\n0,0,0\n1,0,0\n2,0,0\n", &Default::default()).unwrap();
        assert!(without_held_poses(&rest).is_none());
    }
}
