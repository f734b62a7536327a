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
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let s = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    libm::hypot(p[0] - (a[0] + s * dx), p[1] - (a[1] + s * dy))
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

/// A uniform grid over a polyline's segments, for nearest-point queries in about constant time
/// (the path-aligned error of a 200 000-point log against a 1 000-point run: 2e5 queries instead
/// of 2e8 segment distances).
pub struct PathIndex<'a> {
    path: &'a [PathPoint],
    origin: [f64; 2],
    cell_m: f64,
    nx: usize,
    ny: usize,
    /// Segment indices per cell (CSR layout: `start[c]..start[c + 1]` in `items`).
    start: Vec<u32>,
    items: Vec<u32>,
}

impl<'a> PathIndex<'a> {
    /// Index the segments of `path` (`[t, x, y]` points).
    pub fn new(path: &'a [PathPoint]) -> Self {
        let n = path.len().saturating_sub(1).max(1);
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for p in path {
            x0 = x0.min(p[1]);
            x1 = x1.max(p[1]);
            y0 = y0.min(p[2]);
            y1 = y1.max(p[2]);
        }
        if path.is_empty() {
            (x0, x1, y0, y1) = (0.0, 0.0, 0.0, 0.0);
        }
        let (w, h) = ((x1 - x0).max(0.0), (y1 - y0).max(0.0));
        let nf = n as f64;
        let cell = libm::sqrt(w * h / nf).max((w + h) / nf).max(1e-9);
        let nx = ((w / cell) as usize + 1).min(4 * n + 1);
        let ny = ((h / cell) as usize + 1).min(4 * n + 1);
        let cell_of = |x: f64, y: f64| {
            (
                (((x - x0) / cell) as usize).min(nx - 1),
                (((y - y0) / cell) as usize).min(ny - 1),
            )
        };
        // count, then fill (each segment in every cell its bounding box covers)
        let mut count = alloc::vec![0u32; nx * ny + 1];
        let each = |k: usize, f: &mut dyn FnMut(usize)| {
            let (a, b) = (path[k], path[k + 1]);
            let (i0, j0) = cell_of(a[1].min(b[1]), a[2].min(b[2]));
            let (i1, j1) = cell_of(a[1].max(b[1]), a[2].max(b[2]));
            for j in j0..=j1 {
                for i in i0..=i1 {
                    f(j * nx + i);
                }
            }
        };
        let segs = path.len().saturating_sub(1);
        for k in 0..segs {
            each(k, &mut |c| count[c + 1] += 1);
        }
        for c in 0..nx * ny {
            count[c + 1] += count[c];
        }
        let mut fill = count.clone();
        let mut items = alloc::vec![0u32; count[nx * ny] as usize];
        for k in 0..segs {
            each(k, &mut |c| {
                items[fill[c] as usize] = k as u32;
                fill[c] += 1;
            });
        }
        Self {
            path,
            origin: [x0, y0],
            cell_m: cell,
            nx,
            ny,
            start: count,
            items,
        }
    }

    /// Distance from `p` to the nearest point of the polyline, in m (as [`distance_to_path`]).
    pub fn distance(&self, p: [f64; 2]) -> f64 {
        match self.path {
            [] => return f64::INFINITY,
            [only] => return libm::hypot(p[0] - only[1], p[1] - only[2]),
            _ => {}
        }
        let h = self.cell_m;
        let fx = ((p[0] - self.origin[0]) / h).clamp(0.0, (self.nx - 1) as f64);
        let fy = ((p[1] - self.origin[1]) / h).clamp(0.0, (self.ny - 1) as f64);
        let (ci, cj) = (fx as usize, fy as usize);
        // how far p lies outside its (clamped) cell
        let cx = self.origin[0] + ci as f64 * h;
        let cy = self.origin[1] + cj as f64 * h;
        let out = libm::hypot(
            (cx - p[0]).max(p[0] - (cx + h)).max(0.0),
            (cy - p[1]).max(p[1] - (cy + h)).max(0.0),
        );
        let mut best = f64::INFINITY;
        let max_r = self.nx.max(self.ny);
        for r in 0..=max_r {
            let (i0, i1) = (ci.saturating_sub(r), (ci + r).min(self.nx - 1));
            let (j0, j1) = (cj.saturating_sub(r), (cj + r).min(self.ny - 1));
            let mut visit = |i: usize, j: usize| {
                let c = j * self.nx + i;
                for &k in &self.items[self.start[c] as usize..self.start[c + 1] as usize] {
                    let (a, b) = (self.path[k as usize], self.path[k as usize + 1]);
                    best = best.min(segment_distance(p, [a[1], a[2]], [b[1], b[2]]));
                }
            };
            if r == 0 {
                visit(ci, cj);
            } else {
                // the ring's own cells: its top and bottom rows, then its side columns
                for j in [cj.checked_sub(r), Some(cj + r).filter(|&j| j < self.ny)]
                    .into_iter()
                    .flatten()
                {
                    for i in i0..=i1 {
                        visit(i, j);
                    }
                }
                for i in [ci.checked_sub(r), Some(ci + r).filter(|&i| i < self.nx)]
                    .into_iter()
                    .flatten()
                {
                    for j in j0..=j1 {
                        if j + r != cj && j != cj + r {
                            visit(i, j);
                        }
                    }
                }
            }
            // every cell of a later ring is at least hypot(out, r h) from p: r h further from
            // p's cell along one axis, and at least `out` away along the axes p lies outside
            if best <= libm::hypot(out, r as f64 * h)
                || (i0 == 0 && j0 == 0 && i1 == self.nx - 1 && j1 == self.ny - 1)
            {
                break;
            }
        }
        best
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
    let index = PathIndex::new(pred);
    let path2: f64 = meas
        .iter()
        .map(|m| {
            let d = index.distance([m[1], m[2]]);
            d * d
        })
        .sum();
    let path_rms_m = libm::sqrt(path2 / meas.len() as f64);
    let extent = extent_m(meas);
    let pct = |v: f64| (extent > 0.0).then(|| 100.0 * v / extent);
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
    fn path_index_agrees_with_the_linear_scan() {
        let mut state = 0x1234_5678_9abc_def0u64;
        let mut rnd = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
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
        assert!((e.rms_m - libm::sqrt(1.09)).abs() < 1e-12);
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
