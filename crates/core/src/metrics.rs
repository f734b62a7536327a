//! Comparing a prediction with a measurement (model.md section 6).

use alloc::vec::Vec;

/// RMS percentage error `100 sqrt(mean(((pred - meas) / meas)^2))` over the pairs whose
/// measurement is not near zero (`|meas| > min_abs`), as paper A reports its motor checks.
/// `None` if no pair qualifies or the slices differ in length.
pub fn rms_percentage_error(pred: &[f64], meas: &[f64], min_abs: f64) -> Option<f64> {
    if pred.len() != meas.len() {
        return None;
    }
    let (mut sum, mut n) = (0.0, 0usize);
    for (&p, &m) in pred.iter().zip(meas) {
        if m.abs() > min_abs && p.is_finite() && m.is_finite() {
            let e = (p - m) / m;
            sum += e * e;
            n += 1;
        }
    }
    (n > 0).then(|| 100.0 * libm::sqrt(sum / n as f64))
}

/// A point of a path: `[t (s), x (m), y (m)]`.
pub type PathPoint = [f64; 3];

/// Trajectory errors of a prediction against a measured path.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TrajectoryError {
    /// Time-aligned RMS distance: the prediction interpolated at each measured time, in m.
    pub rms_m: f64,
    /// `rms_m` divided by the measured path's extent (its bounding-box diagonal), in percent.
    pub rms_percent: f64,
    /// Path-aligned RMS distance: each measured point to the nearest point of the predicted
    /// polyline, whatever the clocks say, in m.
    pub path_rms_m: f64,
    /// `path_rms_m` over the extent, in percent.
    pub path_rms_percent: f64,
    /// Measured points used by the time-aligned figure (those inside the prediction's time span).
    pub points: usize,
    /// Extent of the measured path, in m.
    pub extent_m: f64,
}

/// The bounding-box diagonal of a path, in m.
pub fn extent_m(path: &[PathPoint]) -> f64 {
    if path.is_empty() {
        return 0.0;
    }
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for p in path {
        x0 = x0.min(p[1]);
        x1 = x1.max(p[1]);
        y0 = y0.min(p[2]);
        y1 = y1.max(p[2]);
    }
    libm::hypot(x1 - x0, y1 - y0)
}

/// The prediction's position at time `t` (linear between samples; `None` outside its span).
/// `pred` must be sorted by time.
pub fn position_at(pred: &[PathPoint], t: f64) -> Option<[f64; 2]> {
    let first = pred.first()?;
    let last = pred.last()?;
    if t < first[0] || t > last[0] {
        return None;
    }
    let k = pred.partition_point(|p| p[0] < t);
    if k == 0 {
        return Some([first[1], first[2]]);
    }
    let (a, b) = (pred[k - 1], pred[k.min(pred.len() - 1)]);
    let s = if b[0] > a[0] {
        (t - a[0]) / (b[0] - a[0])
    } else {
        0.0
    };
    Some([a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2])])
}

fn segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let s = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    libm::hypot(p[0] - (a[0] + s * dx), p[1] - (a[1] + s * dy))
}

/// Distance from a point to the nearest point of a polyline, in m.
pub fn distance_to_path(p: [f64; 2], path: &[PathPoint]) -> f64 {
    match path {
        [] => f64::INFINITY,
        [only] => libm::hypot(p[0] - only[1], p[1] - only[2]),
        _ => path
            .windows(2)
            .map(|w| segment_distance(p, [w[0][1], w[0][2]], [w[1][1], w[1][2]]))
            .fold(f64::INFINITY, f64::min),
    }
}

/// Both trajectory errors of `pred` against `meas` (both sorted by time). `None` if either is empty
/// or no measured time falls inside the prediction.
pub fn trajectory_error(pred: &[PathPoint], meas: &[PathPoint]) -> Option<TrajectoryError> {
    if pred.is_empty() || meas.is_empty() {
        return None;
    }
    let d2: Vec<f64> = meas
        .iter()
        .filter_map(|m| {
            position_at(pred, m[0]).map(|p| {
                let (dx, dy) = (p[0] - m[1], p[1] - m[2]);
                dx * dx + dy * dy
            })
        })
        .collect();
    if d2.is_empty() {
        return None;
    }
    let rms_m = libm::sqrt(d2.iter().sum::<f64>() / d2.len() as f64);
    let path2: f64 = meas
        .iter()
        .map(|m| {
            let d = distance_to_path([m[1], m[2]], pred);
            d * d
        })
        .sum();
    let path_rms_m = libm::sqrt(path2 / meas.len() as f64);
    let extent = extent_m(meas);
    let pct = |v: f64| {
        if extent > 0.0 {
            100.0 * v / extent
        } else {
            f64::INFINITY
        }
    };
    Some(TrajectoryError {
        rms_m,
        rms_percent: pct(rms_m),
        path_rms_m,
        path_rms_percent: pct(path_rms_m),
        points: d2.len(),
        extent_m: extent,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rms_percentage_by_hand() {
        // errors +10 %, -20 %, skipped (meas 0): sqrt((0.01 + 0.04) / 2) = 0.158114
        let e = rms_percentage_error(&[1.1, 1.6, 5.0], &[1.0, 2.0, 0.0], 1e-9).unwrap();
        assert!((e - 15.811_388).abs() < 1e-5, "{e}");
        assert_eq!(rms_percentage_error(&[1.0], &[0.0], 1e-9), None);
        assert_eq!(rms_percentage_error(&[1.0], &[1.0, 2.0], 1e-9), None);
    }

    #[test]
    fn trajectory_by_hand() {
        // prediction along y = 0 from x = 0 to 4 over 4 s; measurement 0.3 m to the side, 1 s late
        let pred: Vec<PathPoint> = (0..=4).map(|k| [k as f64, k as f64, 0.0]).collect();
        let meas: Vec<PathPoint> = (0..=3).map(|k| [k as f64 + 1.0, k as f64, 0.3]).collect();
        let e = trajectory_error(&pred, &meas).unwrap();
        // time-aligned: each point is 1 m behind and 0.3 m aside -> sqrt(1.09)
        assert!((e.rms_m - libm::sqrt(1.09)).abs() < 1e-12);
        // path-aligned: only the 0.3 m offset
        assert!((e.path_rms_m - 0.3).abs() < 1e-12);
        // extent of the measured path: hypot(3, 0) = 3
        assert!((e.extent_m - 3.0).abs() < 1e-12);
        assert!((e.path_rms_percent - 10.0).abs() < 1e-9);
        assert_eq!(e.points, 4);
        assert_eq!(position_at(&pred, 2.5), Some([2.5, 0.0]));
        assert_eq!(position_at(&pred, 5.0), None);
    }
}
