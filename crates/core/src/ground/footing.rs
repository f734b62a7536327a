//! A ground map resolved for one vehicle: each region's terrain constants, and at each instant
//! what the vehicle stands on (each track's terrain at its centre, the pieces of each contact
//! patch on each soil, the slope under the centre of gravity).

use alloc::vec::Vec;

use super::Ground;
use crate::{
    dynamics::{Footing, Model, Piece, Terrain},
    slope::Slope,
};

/// The most pieces a track's contact patch is cut into by region boundaries.
pub const MAX_PIECES: usize = 16;

/// Room for the resolved footing of one instant (what [`GroundModel::footing`] fills).
#[derive(Clone, Copy, Debug)]
pub struct FootingStore<'a> {
    tracks: [Terrain; 2],
    pieces: [[Piece<'a>; MAX_PIECES]; 2],
    counts: [usize; 2],
    slope: Slope,
    normal_load_n: f64,
}

impl<'a> FootingStore<'a> {
    /// The footing it holds.
    pub fn footing(&self) -> Footing<'_> {
        Footing {
            tracks: [&self.tracks[0], &self.tracks[1]],
            pieces: [
                &self.pieces[0][..self.counts[0]],
                &self.pieces[1][..self.counts[1]],
            ],
            slope: &self.slope,
            normal_load_n: self.normal_load_n,
        }
    }
}

/// A ground map with each region's terrain constants for one vehicle (what the run loop uses).
#[derive(Clone, Debug)]
pub struct GroundModel {
    ground: Ground,
    model: Model,
    /// Each region's soil on the configuration's slope (none for a region without a soil).
    terrain: Vec<Option<Terrain>>,
    /// Each region's bounding box `[x0, y0, x1, y1]`.
    bbox: Vec<[f64; 4]>,
    /// Each region's vertices.
    vertices: Vec<Vec<[f64; 2]>>,
}

/// The largest adaptive step with a ground map, s: a lumped track's soil and the slope under the
/// centre of gravity jump at a region's edge, and a step this long finds the jump at most 2 cm
/// late at 1 m/s.
pub const GROUND_H_MAX_S: f64 = 0.02;

impl GroundModel {
    /// The terrain of each region for `model`'s vehicle and friction.
    pub fn new(ground: &Ground, model: &Model) -> Self {
        let f = model.params.friction;
        let terrain = ground
            .regions
            .iter()
            .map(|r| {
                r.soil.map(|s| {
                    model.terrain_of(
                        &s,
                        r.mu_x.unwrap_or(f.mu_x),
                        r.mu_y.unwrap_or(f.mu_y),
                        model.normal_load_n,
                    )
                })
            })
            .collect();
        let vertices: Vec<Vec<[f64; 2]>> =
            ground.regions.iter().map(|r| r.shape.vertices()).collect();
        let bbox = vertices
            .iter()
            .map(|v| {
                v.iter().fold(
                    [
                        f64::INFINITY,
                        f64::INFINITY,
                        f64::NEG_INFINITY,
                        f64::NEG_INFINITY,
                    ],
                    |b, p| {
                        [
                            b[0].min(p[0]),
                            b[1].min(p[1]),
                            b[2].max(p[0]),
                            b[3].max(p[1]),
                        ]
                    },
                )
            })
            .collect();
        Self {
            ground: ground.clone(),
            model: *model,
            terrain,
            bbox,
            vertices,
        }
    }

    /// The terrain of the top soil region under `p`, if any (on the configuration's slope).
    pub fn terrain_at(&self, p: [f64; 2]) -> Option<&Terrain> {
        self.ground
            .soil_region_at(p)
            .and_then(|k| self.terrain[k].as_ref())
    }

    /// What the vehicle at `(X, Y, psi)` stands on: the slope under its centre of gravity, each
    /// track's terrain at its centre `(X, Y) + R(psi) (0, +-b)` and, when `pieces`, each
    /// patch's line `s` in `[-l, l]` cut where it crosses a soil region's boundary.
    pub fn footing<'g>(&'g self, pose: [f64; 3], pieces: bool) -> FootingStore<'g> {
        let m = &self.model;
        let base = &m.terrain;
        let slope = *self
            .ground
            .slope_at([pose[0], pose[1]])
            .unwrap_or(&m.params.slope);
        let same_slope = slope == m.params.slope;
        let normal_load_n = if same_slope {
            m.normal_load_n
        } else {
            m.normal_load_on(&slope)
        };
        let b = m.params.vehicle.half_track_m;
        let l = m.params.vehicle.half_length_m;
        let (sn, cs) = libm::sincos(pose[2]);
        let centres = [
            [pose[0] - b * sn, pose[1] + b * cs],
            [pose[0] + b * sn, pose[1] - b * cs],
        ];
        let f = m.params.friction;
        // the terrain of region k (or the base with k = None) under this slope's normal load
        let terrain_of = |k: Option<usize>| -> Terrain {
            let t = k.and_then(|k| self.terrain[k]).unwrap_or(*base);
            if same_slope {
                return t;
            }
            let (soil, mu_x, mu_y) = match k {
                Some(k) => {
                    let r = &self.ground.regions[k];
                    (
                        r.soil.unwrap_or(m.params.soil),
                        r.mu_x.unwrap_or(f.mu_x),
                        r.mu_y.unwrap_or(f.mu_y),
                    )
                }
                None => (m.params.soil, f.mu_x, f.mu_y),
            };
            m.terrain_of(&soil, mu_x, mu_y, normal_load_n)
        };
        let empty = Piece {
            from_m: 0.0,
            to_m: 0.0,
            patch: &base.patch,
        };
        let mut store = FootingStore {
            tracks: [
                terrain_of(self.ground.soil_region_at(centres[0])),
                terrain_of(self.ground.soil_region_at(centres[1])),
            ],
            pieces: [[empty; MAX_PIECES]; 2],
            counts: [0, 0],
            slope,
            normal_load_n,
        };
        if pieces {
            for (k, c) in centres.iter().enumerate() {
                store.counts[k] = self.pieces_along(*c, [cs, sn], l, &mut store.pieces[k]);
            }
        }
        store
    }

    /// The pieces of the line `c + s d`, `s` in `[-l, l]`, on each soil (0 when it does not cross
    /// a soil region's boundary: all on the soil at `c`).
    fn pieces_along<'g>(
        &'g self,
        c: [f64; 2],
        d: [f64; 2],
        l: f64,
        out: &mut [Piece<'g>; MAX_PIECES],
    ) -> usize {
        let ends = [
            [c[0] - l * d[0], c[1] - l * d[1]],
            [c[0] + l * d[0], c[1] + l * d[1]],
        ];
        let lo = [ends[0][0].min(ends[1][0]), ends[0][1].min(ends[1][1])];
        let hi = [ends[0][0].max(ends[1][0]), ends[0][1].max(ends[1][1])];
        let mut cuts = [0.0f64; MAX_PIECES + 1];
        let mut n = 0;
        for (k, r) in self.ground.regions.iter().enumerate() {
            let bb = self.bbox[k];
            if r.soil.is_none() || bb[0] > hi[0] || bb[2] < lo[0] || bb[1] > hi[1] || bb[3] < lo[1]
            {
                continue;
            }
            crossings(&self.vertices[k], c, d, -l, l, &mut |s| {
                if n < MAX_PIECES - 1 {
                    cuts[n] = s;
                    n += 1;
                }
            });
        }
        if n == 0 {
            return 0;
        }
        let cuts = &mut cuts[..n];
        cuts.sort_unstable_by(f64::total_cmp);
        let base = &self.model.terrain.patch;
        let mut count = 0;
        let mut from = -l;
        for to in cuts.iter().copied().chain(core::iter::once(l)) {
            if to <= from {
                continue;
            }
            let mid = 0.5 * (from + to);
            let patch = self
                .ground
                .soil_region_at([c[0] + mid * d[0], c[1] + mid * d[1]])
                .and_then(|r| self.terrain[r].as_ref())
                .map_or(base, |t| &t.patch);
            if count > 0 && core::ptr::eq(out[count - 1].patch, patch) {
                out[count - 1].to_m = to; // the same soil on both sides of a crossing
            } else {
                out[count] = Piece {
                    from_m: from,
                    to_m: to,
                    patch,
                };
                count += 1;
            }
            from = to;
        }
        if count == 1 {
            0
        } else {
            count
        }
    }
}

/// Where the segment `c + s d` (`|d| = 1`), `s` in `(lo, hi)`, crosses the polygon `pts`: calls
/// `hit(s)` for each crossing.
pub(super) fn crossings(
    pts: &[[f64; 2]],
    c: [f64; 2],
    d: [f64; 2],
    lo: f64,
    hi: f64,
    hit: &mut impl FnMut(f64),
) {
    let n = pts.len();
    for k in 0..n {
        let (a, b) = (pts[k], pts[(k + 1) % n]);
        let e = [b[0] - a[0], b[1] - a[1]];
        let den = d[0] * e[1] - d[1] * e[0];
        if den == 0.0 {
            continue; // parallel: no single crossing
        }
        let ac = [a[0] - c[0], a[1] - c[1]];
        let s = (ac[0] * e[1] - ac[1] * e[0]) / den;
        let t = (ac[0] * d[1] - ac[1] * d[0]) / den;
        if (0.0..1.0).contains(&t) && s > lo && s < hi {
            hit(s);
        }
    }
}
