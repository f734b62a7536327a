//! Comparing a prediction with a measurement (paper A's RMS percentage error and the time- and path-aligned errors, docs/model.md section 10).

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
    (n > 0).then(|| 100.0 * crate::float::sqrt(sum / n as f64))
}

/// A point of a path: `[t (s), x (m), y (m)]`.
pub type PathPoint = [f64; 3];

/// Trajectory errors of a prediction against a measured path.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TrajectoryError {
    /// Time-aligned RMS distance: the prediction interpolated at each measured time, in m.
    pub rms_m: f64,
    /// `rms_m` divided by the measured path's extent (its bounding-box diagonal), in percent;
    /// `None` for a log without extent (a vehicle turning on the spot).
    pub rms_percent: Option<f64>,
    /// Path-aligned RMS distance: each measured point to the nearest point of the predicted
    /// polyline, whatever the clocks say, in m.
    pub path_rms_m: f64,
    /// `path_rms_m` over the extent, in percent (`None` without extent).
    pub path_rms_percent: Option<f64>,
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
    crate::float::sqrt(segment_distance2(p, a, b))
}

/// Distance from a point to the nearest point of a polyline, in m (a linear scan; see
/// [`PathIndex`] for many queries).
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

/// A bounding-box hierarchy over a polyline's segments (consecutive segments grouped, as a path
/// is spatially coherent), for nearest-point queries in about logarithmic time whether the point
/// is near the path or far from it: the path-aligned error of a million-row log against a run
/// costs a million short queries instead of 1e9 segment distances.
pub struct PathIndex<'a> {
    path: &'a [PathPoint],
    /// `levels[0][k]`: bounding box `[x0, y0, x1, y1]` of segments `k B .. (k + 1) B`; each next
    /// level merges pairs.
    levels: Vec<Vec<[f64; 4]>>,
}

/// Segments per leaf of [`PathIndex`].
const LEAF: usize = 8;

/// Squared distance from a point to a box `[x0, y0, x1, y1]`.
fn box_distance2(b: &[f64; 4], p: [f64; 2]) -> f64 {
    let dx = (b[0] - p[0]).max(p[0] - b[2]).max(0.0);
    let dy = (b[1] - p[1]).max(p[1] - b[3]).max(0.0);
    dx * dx + dy * dy
}

/// Squared distance from `p` to the segment `a b`.
fn segment_distance2(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let s = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (ex, ey) = (p[0] - (a[0] + s * dx), p[1] - (a[1] + s * dy));
    ex * ex + ey * ey
}

impl<'a> PathIndex<'a> {
    /// Index the segments of `path` (`[t, x, y]` points).
    pub fn new(path: &'a [PathPoint]) -> Self {
        let segs = path.len().saturating_sub(1);
        let mut leaves = Vec::with_capacity(segs / LEAF + 1);
        let mut k = 0;
        while k < segs {
            let end = (k + LEAF).min(segs);
            let mut b = [f64::MAX, f64::MAX, f64::MIN, f64::MIN];
            for p in &path[k..=end] {
                b[0] = b[0].min(p[1]);
                b[1] = b[1].min(p[2]);
                b[2] = b[2].max(p[1]);
                b[3] = b[3].max(p[2]);
            }
            leaves.push(b);
            k = end;
        }
        let mut levels = alloc::vec![leaves];
        while levels[levels.len() - 1].len() > 1 {
            let below = &levels[levels.len() - 1];
            let up: Vec<[f64; 4]> = below
                .chunks(2)
                .map(|c| {
                    let mut b = c[0];
                    if let Some(d) = c.get(1) {
                        b = [
                            b[0].min(d[0]),
                            b[1].min(d[1]),
                            b[2].max(d[2]),
                            b[3].max(d[3]),
                        ];
                    }
                    b
                })
                .collect();
            levels.push(up);
        }
        Self { path, levels }
    }

    /// Distance from `p` to the nearest point of the polyline, in m (as [`distance_to_path`]).
    pub fn distance(&self, p: [f64; 2]) -> f64 {
        self.nearest(p, None).0
    }

    /// Distance from `p` to the polyline and the segment where it is nearest; `hint` (the
    /// segment of a nearby point, such as the previous point of a log) starts the search with a
    /// good bound, so a sequence of points costs a few box tests each.
    pub fn nearest(&self, p: [f64; 2], hint: Option<usize>) -> (f64, usize) {
        match self.path {
            [] => return (f64::INFINITY, 0),
            [only] => return (libm::hypot(p[0] - only[1], p[1] - only[2]), 0),
            _ => {}
        }
        let segs = self.path.len() - 1;
        let top = self.levels.len() - 1;
        // squared distances until the end
        let mut best = f64::INFINITY;
        let mut best_seg = 0;
        if let Some(h) = hint {
            for s in h.saturating_sub(2)..(h + 3).min(segs) {
                let (a, b) = (self.path[s], self.path[s + 1]);
                let d = segment_distance2(p, [a[1], a[2]], [b[1], b[2]]);
                if d < best {
                    best = d;
                    best_seg = s;
                }
            }
        }
        // depth-first, nearer child first, pruning boxes no nearer than the best so far
        let mut stack: [(usize, usize); 128] = [(0, 0); 128];
        let mut n = 0;
        stack[n] = (top, 0);
        n += 1;
        while n > 0 {
            n -= 1;
            let (level, k) = stack[n];
            if box_distance2(&self.levels[level][k], p) >= best {
                continue;
            }
            if level == 0 {
                for s in k * LEAF..((k + 1) * LEAF).min(segs) {
                    let (a, b) = (self.path[s], self.path[s + 1]);
                    let d = segment_distance2(p, [a[1], a[2]], [b[1], b[2]]);
                    if d < best {
                        best = d;
                        best_seg = s;
                    }
                }
                continue;
            }
            let below = &self.levels[level - 1];
            let (c0, c1) = (2 * k, 2 * k + 1);
            if c1 < below.len() {
                let (d0, d1) = (box_distance2(&below[c0], p), box_distance2(&below[c1], p));
                let (near, far) = if d0 <= d1 { (c0, c1) } else { (c1, c0) };
                if n + 2 <= stack.len() {
                    stack[n] = (level - 1, far);
                    stack[n + 1] = (level - 1, near);
                    n += 2;
                }
            } else if n < stack.len() {
                stack[n] = (level - 1, c0);
                n += 1;
            }
        }
        (crate::float::sqrt(best), best_seg)
    }
}

/// Running sums of the trajectory errors, so that a long log can be scored a chunk at a time
/// (the app spreads a million-row log over frames).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ErrorSums {
    /// Sum of squared time-aligned distances, m^2.
    pub time_d2: f64,
    /// Points inside the prediction's time span.
    pub time_points: usize,
    /// Sum of squared path-aligned distances, m^2.
    pub path_d2: f64,
    /// Points scored.
    pub points: usize,
    /// The segment nearest the last point (the next query's start).
    pub hint: Option<usize>,
}

impl ErrorSums {
    /// Add the measured points `meas` against the prediction `pred` (indexed by `index`).
    pub fn add(&mut self, pred: &[PathPoint], index: &PathIndex<'_>, meas: &[PathPoint]) {
        for m in meas {
            if let Some(p) = position_at(pred, m[0]) {
                let (dx, dy) = (p[0] - m[1], p[1] - m[2]);
                self.time_d2 += dx * dx + dy * dy;
                self.time_points += 1;
            }
            let (d, seg) = index.nearest([m[1], m[2]], self.hint);
            self.hint = Some(seg);
            self.path_d2 += d * d;
            self.points += 1;
        }
    }

    /// The figures, with the measured path's extent; `None` if no measured time fell inside the
    /// prediction.
    pub fn finish(&self, extent_m: f64) -> Option<TrajectoryError> {
        if self.time_points == 0 || self.points == 0 {
            return None;
        }
        let rms_m = crate::float::sqrt(self.time_d2 / self.time_points as f64);
        let path_rms_m = crate::float::sqrt(self.path_d2 / self.points as f64);
        let pct = |v: f64| (extent_m > 0.0).then(|| 100.0 * v / extent_m);
        Some(TrajectoryError {
            rms_m,
            rms_percent: pct(rms_m),
            path_rms_m,
            path_rms_percent: pct(path_rms_m),
            points: self.time_points,
            extent_m,
        })
    }
}

/// Both trajectory errors of `pred` against `meas` (both sorted by time). `None` if either is empty
/// or no measured time falls inside the prediction.
pub fn trajectory_error(pred: &[PathPoint], meas: &[PathPoint]) -> Option<TrajectoryError> {
    if pred.is_empty() || meas.is_empty() {
        return None;
    }
    let index = PathIndex::new(pred);
    let mut sums = ErrorSums::default();
    sums.add(pred, &index, meas);
    sums.finish(extent_m(meas))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn path_index_agrees_with_the_linear_scan() {
        let mut rng = crate::rng::Rng::new(2);
        let mut rnd = move || rng.unit();
        for case in 0..6 {
            let n = [1, 2, 5, 50, 400, 2000][case];
            let path: Vec<PathPoint> = (0..n)
                .map(|k| {
                    let t = k as f64 * 0.1;
                    match case % 3 {
                        0 => [t, libm::cos(t) * 3.0, libm::sin(t) * 2.0],
                        1 => [t, t, 0.0],
                        _ => [t, rnd() * 10.0, rnd() * 0.01],
                    }
                })
                .collect();
            let idx = PathIndex::new(&path);
            for _ in 0..300 {
                let p = [rnd() * 30.0 - 10.0, rnd() * 30.0 - 10.0];
                let (a, b) = (idx.distance(p), distance_to_path(p, &path));
                assert!(
                    (a - b).abs() <= 1e-12 * b.max(1.0),
                    "case {case}: {a} vs {b}"
                );
            }
        }
    }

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
        assert!((e.rms_m - crate::float::sqrt(1.09)).abs() < 1e-12);
        // path-aligned: only the 0.3 m offset
        assert!((e.path_rms_m - 0.3).abs() < 1e-12);
        // extent of the measured path: hypot(3, 0) = 3
        assert!((e.extent_m - 3.0).abs() < 1e-12);
        assert!((e.path_rms_percent.unwrap() - 10.0).abs() < 1e-9);
        let still = [[0.0, 1.0, 1.0], [1.0, 1.0, 1.0]];
        assert_eq!(trajectory_error(&pred, &still).unwrap().rms_percent, None);
        assert_eq!(e.points, 4);
        assert_eq!(position_at(&pred, 2.5), Some([2.5, 0.0]));
        assert_eq!(position_at(&pred, 5.0), None);
    }
}
