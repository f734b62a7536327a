//! A reference path for the follower: waypoints `[X, Y]` in order with their arc lengths, read
//! from a waypoint file, and the queries the follower asks of it (the point at an arc length,
//! the nearest point ahead).

use alloc::{string::String, vec::Vec};

use crate::error::SimError;

/// A reference path: waypoints `[X, Y]` in m, in order.
#[derive(Clone, Debug, PartialEq)]
pub struct Waypoints {
    points: Vec<[f64; 2]>,
    /// Arc length at each waypoint, m.
    s: Vec<f64>,
}

/// The most waypoints of a reference path.
pub const MAX_WAYPOINTS: usize = 1_000_000;

impl Waypoints {
    /// A path of at least two distinct, finite points (repeated points are dropped).
    pub fn new(points: Vec<[f64; 2]>) -> Result<Self, SimError> {
        let bad = |what: String| SimError::Input { what };
        let mut pts: Vec<[f64; 2]> = Vec::with_capacity(points.len());
        for (k, p) in points.iter().enumerate() {
            if !(p[0].is_finite() && p[1].is_finite()) {
                return Err(bad(alloc::format!("waypoint {} is not finite", k + 1)));
            }
            if pts.last() != Some(p) {
                pts.push(*p);
            }
        }
        if pts.len() < 2 {
            return Err(bad("a path needs at least two distinct waypoints".into()));
        }
        if pts.len() > MAX_WAYPOINTS {
            return Err(bad(alloc::format!(
                "{} waypoints, more than {MAX_WAYPOINTS}",
                pts.len()
            )));
        }
        let mut s = Vec::with_capacity(pts.len());
        let mut acc = 0.0;
        s.push(0.0);
        for w in pts.windows(2) {
            acc += libm::hypot(w[1][0] - w[0][0], w[1][1] - w[0][1]);
            s.push(acc);
        }
        Ok(Self { points: pts, s })
    }

    /// Whether `text`'s header is a waypoint file's: exactly the columns `x` and `y` (or `x_m`,
    /// `y_m`). A measured log has a time column too (one not recognised by name still counts, so
    /// the app asks which it is instead of taking the log for waypoints).
    pub fn looks_like(text: &str) -> bool {
        let names = crate::text_table::header_names(text);
        names.len() == 2
            && names.iter().any(|n| n == "x" || n == "x_m")
            && names.iter().any(|n| n == "y" || n == "y_m")
    }

    /// Waypoints from CSV text with columns `x` and `y` (m), found by name.
    pub fn from_csv(text: &str) -> Result<Self, SimError> {
        let c = crate::csv::NumericCsv::parse_limited(text, MAX_WAYPOINTS)?;
        let (x, y) = (
            c.require(&["x", "x_m"], "waypoint x in m")?,
            c.require(&["y", "y_m"], "waypoint y in m")?,
        );
        Self::new(c.rows.iter().map(|r| [r[x], r[y]]).collect())
    }

    /// The waypoints.
    pub fn points(&self) -> &[[f64; 2]] {
        &self.points
    }

    /// Total length, m.
    pub fn length_m(&self) -> f64 {
        self.s[self.s.len() - 1]
    }

    /// The point at arc length `s` (clamped to the path).
    pub fn at(&self, s: f64) -> [f64; 2] {
        let s = s.clamp(0.0, self.length_m());
        let k = match self.s.binary_search_by(|v| v.total_cmp(&s)) {
            Ok(k) => return self.points[k],
            Err(k) => k.clamp(1, self.s.len() - 1) - 1,
        };
        let (a, b) = (self.points[k], self.points[k + 1]);
        let f = (s - self.s[k]) / (self.s[k + 1] - self.s[k]);
        [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]
    }

    /// The nearest point to `p` on segments `from..` whose start lies within `window_m` of arc
    /// length after `s_from`: `(distance, arc length, segment)`.
    pub(super) fn nearest_ahead(
        &self,
        p: [f64; 2],
        from: usize,
        s_from: f64,
        window_m: f64,
    ) -> (f64, f64, usize) {
        let mut best = (f64::INFINITY, s_from, from);
        let mut k = from;
        while k + 1 < self.points.len() && self.s[k] <= s_from + window_m {
            let (a, b) = (self.points[k], self.points[k + 1]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len2 = dx * dx + dy * dy;
            let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0);
            let q = [a[0] + t * dx, a[1] + t * dy];
            let d = libm::hypot(p[0] - q[0], p[1] - q[1]);
            let s = self.s[k] + t * (self.s[k + 1] - self.s[k]);
            if d < best.0 && s >= s_from - 1e-9 {
                best = (d, s, k);
            }
            k += 1;
        }
        best
    }
}
