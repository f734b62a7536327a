//! The inverse database (paper A eq 18): from a desired speed and turning radius back to bytes.
//!
//! Paper A interpolates linearly between measured points, `y_a = y_i + (x_a - x_i) (y_f - y_i) /
//! (x_f - x_i)`. On a two-byte table that is linear interpolation on triangles: each grid cell is
//! split into two triangles, the forward map (bytes -> speed, curvature) is linear on each, and so
//! is its inverse. Departure: we interpolate the curvature `1 / rho` rather than `rho`, because
//! `rho` is infinite at Ch4 neutral while the curvature passes through 0 linearly.

use alloc::vec::Vec;

use super::table::CharTable;
use crate::kinematics::curvature_1_m;

/// Bytes for a request, and whether the request lay outside the table.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct InverseResult {
    /// Channel 2 byte (fractional; round for an 8-bit channel).
    pub ch2: f64,
    /// Channel 4 byte.
    pub ch4: f64,
    /// True if the request was outside the table and the nearest reachable point was used.
    pub clamped: bool,
    /// The speed the bytes give according to the table, in m/s (the request unless clamped).
    pub speed_m_s: f64,
    /// The radius the bytes give according to the table, in m.
    pub radius_m: f64,
}

#[derive(Clone, Copy, Debug)]
struct Tri {
    /// Vertices in (speed, curvature), normalised by the table's ranges.
    q: [[f64; 2]; 3],
    /// Bytes at the vertices.
    bytes: [[f64; 2]; 3],
}

/// A characterisation table prepared for inversion.
#[derive(Clone, Debug)]
pub struct InverseDatabase {
    tris: Vec<Tri>,
    scale: [f64; 2],
}

fn barycentric(p: [f64; 2], q: &[[f64; 2]; 3]) -> Option<[f64; 3]> {
    let (a, b, c) = (q[0], q[1], q[2]);
    let det = (b[1] - c[1]) * (a[0] - c[0]) + (c[0] - b[0]) * (a[1] - c[1]);
    if det.abs() < 1e-14 {
        return None;
    }
    let l0 = ((b[1] - c[1]) * (p[0] - c[0]) + (c[0] - b[0]) * (p[1] - c[1])) / det;
    let l1 = ((c[1] - a[1]) * (p[0] - c[0]) + (a[0] - c[0]) * (p[1] - c[1])) / det;
    Some([l0, l1, 1.0 - l0 - l1])
}

fn closest_on_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> (f64, f64) {
    let d = [b[0] - a[0], b[1] - a[1]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    let s = if len2 > 0.0 {
        (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = [a[0] + s * d[0], a[1] + s * d[1]];
    let (dx, dy) = (x[0] - p[0], x[1] - p[1]);
    (dx * dx + dy * dy, s)
}

/// The span of (normalised) speeds where the line `curvature = k` crosses a triangle.
fn speed_span_at(q: &[[f64; 2]; 3], k: f64) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (a, b) in [(0, 1), (1, 2), (2, 0)] {
        let (pa, pb) = (q[a], q[b]);
        let (k0, k1) = (pa[1].min(pb[1]), pa[1].max(pb[1]));
        if k < k0 || k > k1 {
            continue;
        }
        let v = if k1 > k0 {
            pa[0] + (k - pa[1]) / (pb[1] - pa[1]) * (pb[0] - pa[0])
        } else {
            // the edge lies on the line: both ends count
            lo = lo.min(pa[0].min(pb[0]));
            hi = hi.max(pa[0].max(pb[0]));
            continue;
        };
        lo = lo.min(v);
        hi = hi.max(v);
    }
    (lo <= hi).then_some((lo, hi))
}

impl InverseDatabase {
    /// Prepare `table`.
    pub fn new(table: &CharTable) -> Self {
        let pts = table.points();
        let (mut vmax, mut kmax) = (0.0f64, 0.0f64);
        for p in pts {
            vmax = vmax.max(p.speed_m_s.abs());
            kmax = kmax.max(curvature_1_m(p.radius_m).abs());
        }
        let scale = [vmax.max(1e-9), kmax.max(1e-9)];
        let tris = table
            .triangles()
            .map(|t| {
                let mut q = [[0.0; 2]; 3];
                let mut bytes = [[0.0; 2]; 3];
                for (k, &(i, j)) in t.iter().enumerate() {
                    let p = table.at(i, j);
                    q[k] = [p.speed_m_s / scale[0], curvature_1_m(p.radius_m) / scale[1]];
                    bytes[k] = [p.ch2, p.ch4];
                }
                Tri { q, bytes }
            })
            .collect();
        Self { tris, scale }
    }

    fn result(&self, tri: &Tri, w: [f64; 3], clamped: bool) -> InverseResult {
        let mix = |f: &dyn Fn(usize) -> f64| w[0] * f(0) + w[1] * f(1) + w[2] * f(2);
        let v = mix(&|k| tri.q[k][0]) * self.scale[0];
        let kappa = mix(&|k| tri.q[k][1]) * self.scale[1];
        InverseResult {
            ch2: mix(&|k| tri.bytes[k][0]),
            ch4: mix(&|k| tri.bytes[k][1]),
            clamped,
            speed_m_s: v,
            radius_m: if kappa == 0.0 {
                f64::INFINITY
            } else {
                1.0 / kappa
            },
        }
    }

    /// The bytes for speed `speed_m_s` and radius `radius_m` (positive right, infinite straight).
    ///
    /// Outside the table, `clamped` is set and the path's shape is kept first: if the table reaches
    /// the requested radius at some speed, the nearest such speed is used (a turn the vehicle cannot
    /// make at the requested speed is made slower); otherwise the nearest point of the table's range
    /// (speed and curvature scaled by their largest values in the table).
    pub fn lookup(&self, speed_m_s: f64, radius_m: f64) -> InverseResult {
        let p = [
            speed_m_s / self.scale[0],
            curvature_1_m(radius_m) / self.scale[1],
        ];
        for tri in &self.tris {
            if let Some(w) = barycentric(p, &tri.q) {
                if w.iter().all(|&x| x >= -1e-9) {
                    return self.result(tri, w, false);
                }
            }
        }
        // same curvature, nearest reachable speed
        let mut same_radius: Option<(f64, &Tri, [f64; 3])> = None;
        for tri in &self.tris {
            let Some((lo, hi)) = speed_span_at(&tri.q, p[1]) else {
                continue;
            };
            let v = p[0].clamp(lo, hi);
            let d = (v - p[0]).abs();
            if same_radius.is_none_or(|(bd, _, _)| d < bd) {
                if let Some(w) = barycentric([v, p[1]], &tri.q) {
                    same_radius = Some((d, tri, w.map(|x| x.clamp(0.0, 1.0))));
                }
            }
        }
        if let Some((_, tri, w)) = same_radius {
            let sum = w[0] + w[1] + w[2];
            return self.result(tri, w.map(|x| x / sum), true);
        }
        // nearest point on any triangle's edges
        let mut best: Option<(f64, &Tri, [f64; 3])> = None;
        for tri in &self.tris {
            for (a, b) in [(0, 1), (1, 2), (2, 0)] {
                let (d2, s) = closest_on_segment(p, tri.q[a], tri.q[b]);
                if best.is_none_or(|(bd, _, _)| d2 < bd) {
                    let mut w = [0.0; 3];
                    w[a] = 1.0 - s;
                    w[b] = s;
                    best = Some((d2, tri, w));
                }
            }
        }
        match best {
            Some((_, tri, w)) => self.result(tri, w, true),
            None => InverseResult {
                ch2: f64::NAN,
                ch4: f64::NAN,
                clamped: true,
                speed_m_s: f64::NAN,
                radius_m: f64::NAN,
            },
        }
    }
}
