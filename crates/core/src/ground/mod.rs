//! A ground map: regions of other soil or another slope on the ground (a split strip of clay and
//! sand, a mud patch, a 1:10 ramp), each a rectangle or a polygon with a soil preset or its own
//! `c`, `phi`, `K`, optionally its own `mu_x`, `mu_y`, and optionally its own plane slope.
//! Outside every region the configuration's soil and slope hold; where regions overlap the later
//! one is on top (for the soil among those with a soil, for the slope among those with a slope).
//!
//! Paper A's lumped track runs on the soil under the track's centre (the point `(0, +-b)` of the
//! body); the contact-patch model integrates each piece of a patch on the soil under it (the
//! track's line cut where it crosses region boundaries). The slope under the centre of gravity
//! gives the gravity and the normal load of both tracks.
//!
//! Departures: X and Y stay coordinates of one developed plane (a ramp region tilts the gravity,
//! it does not lift the vehicle: no pitch or transition between planes); the motion resistance
//! of the contact-patch model is the soil's at the track's centre; a track line crossing more
//! than [`MAX_PIECES`]` - 1` region boundaries at once keeps the first pieces and runs the rest on
//! the last one.

mod footing;

pub use footing::{FootingStore, GroundModel, GROUND_H_MAX_S, MAX_PIECES};

use alloc::{format, string::String, vec::Vec};

use crate::{error::SimError, slope::Slope, soil::Soil};

/// Where a region is, in global metres.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Shape {
    /// The rectangle `[x0, x1] x [y0, y1]`.
    Rect {
        /// Low X, m.
        x0: f64,
        /// Low Y, m.
        y0: f64,
        /// High X, m.
        x1: f64,
        /// High Y, m.
        y1: f64,
    },
    /// A simple polygon (vertices in order, at least three).
    Polygon {
        /// Vertices `[X, Y]`, m.
        points: Vec<[f64; 2]>,
    },
}

impl Shape {
    /// Whether `p` is inside (the boundary counts as inside for rectangles).
    pub fn contains(&self, p: [f64; 2]) -> bool {
        match self {
            Shape::Rect { x0, y0, x1, y1 } => {
                p[0] >= *x0 && p[0] <= *x1 && p[1] >= *y0 && p[1] <= *y1
            }
            Shape::Polygon { points } => {
                // even-odd rule
                let mut inside = false;
                let n = points.len();
                for k in 0..n {
                    let (a, b) = (points[k], points[(k + n - 1) % n]);
                    if (a[1] > p[1]) != (b[1] > p[1])
                        && p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0]
                    {
                        inside = !inside;
                    }
                }
                inside
            }
        }
    }

    /// The corners in order.
    pub fn vertices(&self) -> Vec<[f64; 2]> {
        match self {
            Shape::Rect { x0, y0, x1, y1 } => {
                alloc::vec![[*x0, *y0], [*x1, *y0], [*x1, *y1], [*x0, *y1]]
            }
            Shape::Polygon { points } => points.clone(),
        }
    }
}

/// One region of the map.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Region {
    /// A name for messages and the legend.
    pub name: String,
    /// Where it is.
    pub shape: Shape,
    /// Its soil (in a file: a soil preset's name, or `{"cohesion_pa", "friction_angle_rad",
    /// "shear_modulus_m"}`); none: the soil below it (a ramp of the same ground).
    #[cfg_attr(
        feature = "serde",
        serde(
            default,
            deserialize_with = "soil_or_preset",
            skip_serializing_if = "Option::is_none"
        )
    )]
    pub soil: Option<Soil>,
    /// Its motion-resistance coefficient, if not the configuration's.
    #[cfg_attr(feature = "serde", serde(default))]
    pub mu_x: Option<f64>,
    /// Its lateral friction coefficient, if not the configuration's.
    #[cfg_attr(feature = "serde", serde(default))]
    pub mu_y: Option<f64>,
    /// Its plane slope (`{"grade": 0.1, "uphill_dir_rad": 0}`: a 1:10 ramp rising along +X), if
    /// not the one below it.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub slope: Option<Slope>,
}

/// A soil given by a preset's name or by its values.
#[cfg(feature = "serde")]
fn soil_or_preset<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<Soil>, D::Error> {
    #[derive(serde::Deserialize)]
    #[serde(untagged)]
    enum Given {
        Name(String),
        Values(Soil),
    }
    match <Given as serde::Deserialize>::deserialize(d)? {
        Given::Name(n) => crate::soil::find(&n).map(|p| p.soil).ok_or_else(|| {
            let names: Vec<&str> = crate::soil::SOIL_PRESETS.iter().map(|p| p.name).collect();
            serde::de::Error::custom(format!(
                "unknown soil preset `{}`; soils: {}",
                crate::text_table::quote(&n),
                names.join(", ")
            ))
        }),
        Given::Values(s) => Ok(s),
    }
    .map(Some)
}

/// The ground map.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Ground {
    /// The regions, later ones on top.
    pub regions: Vec<Region>,
}

/// The most regions of a map.
pub const MAX_REGIONS: usize = 1000;

/// The most vertices of a polygon region.
pub const MAX_POLYGON_VERTICES: usize = 10_000;

impl Ground {
    /// Check every region: finite coordinates, a rectangle with `x0 < x1`, `y0 < y1`, a polygon of
    /// 3 to 10 000 vertices, a soil or a slope, soil values in their valid ranges (the `c`, `phi`,
    /// `K` keys'), friction coefficients in `mu_x`'s and `mu_y`'s, a slope in `grade`'s and
    /// `grade_dir`'s. Errors name the region.
    pub fn check(&self) -> Result<(), SimError> {
        if self.regions.len() > MAX_REGIONS {
            return Err(SimError::Input {
                what: format!(
                    "the ground map has {} regions, more than {MAX_REGIONS}",
                    self.regions.len()
                ),
            });
        }
        for (k, r) in self.regions.iter().enumerate() {
            let name = if r.name.is_empty() {
                format!("region {}", k + 1)
            } else {
                format!("region {} `{}`", k + 1, crate::text_table::quote(&r.name))
            };
            let bad = |what: String| SimError::Input {
                what: format!("ground map, {name}: {what}"),
            };
            match &r.shape {
                Shape::Rect { x0, y0, x1, y1 } => {
                    if ![x0, y0, x1, y1].iter().all(|v| v.is_finite()) || x0 >= x1 || y0 >= y1 {
                        return Err(bad("a rectangle needs finite x0 < x1 and y0 < y1".into()));
                    }
                }
                Shape::Polygon { points } => {
                    if points.len() < 3 || points.len() > MAX_POLYGON_VERTICES {
                        return Err(bad(format!(
                            "a polygon needs 3 to {MAX_POLYGON_VERTICES} vertices, not {}",
                            points.len()
                        )));
                    }
                    if !points.iter().flatten().all(|v| v.is_finite()) {
                        return Err(bad("a vertex is not finite".into()));
                    }
                }
            }
            if r.soil.is_none() && r.slope.is_none() {
                return Err(bad("a region needs a soil or a slope".into()));
            }
            let soil = r.soil.iter().flat_map(|s| {
                [
                    ("c", s.cohesion_pa),
                    ("phi", s.friction_angle_rad),
                    ("K", s.shear_modulus_m),
                ]
            });
            let slope = r
                .slope
                .iter()
                .flat_map(|s| [("grade", s.grade), ("grade_dir", s.uphill_dir_rad)]);
            for (key, v) in soil
                .chain(r.mu_x.map(|v| ("mu_x", v)))
                .chain(r.mu_y.map(|v| ("mu_y", v)))
                .chain(slope)
            {
                if let Some(spec) = crate::config::spec(key) {
                    spec.check(v).map_err(|e| bad(format!("{e}")))?;
                }
            }
        }
        Ok(())
    }

    /// The index of the top region under `p`, if any.
    pub fn region_at(&self, p: [f64; 2]) -> Option<usize> {
        self.regions.iter().rposition(|r| r.shape.contains(p))
    }

    /// The index of the top region with a soil under `p`, if any.
    pub fn soil_region_at(&self, p: [f64; 2]) -> Option<usize> {
        self.regions
            .iter()
            .rposition(|r| r.soil.is_some() && r.shape.contains(p))
    }

    /// The slope of the top region with a slope under `p`, if any.
    pub fn slope_at(&self, p: [f64; 2]) -> Option<&Slope> {
        self.regions
            .iter()
            .rev()
            .find(|r| r.slope.is_some() && r.shape.contains(p))
            .and_then(|r| r.slope.as_ref())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::Model;

    fn region(shape: Shape) -> Region {
        Region {
            name: "sand".into(),
            shape,
            soil: Some(crate::soil::find("dry-sand").unwrap().soil),
            mu_x: None,
            mu_y: None,
            slope: None,
        }
    }

    #[test]
    fn shapes_contain_points_and_later_regions_are_on_top() {
        let tri = Shape::Polygon {
            points: alloc::vec![[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]],
        };
        assert!(tri.contains([1.0, 1.0]) && !tri.contains([3.0, 3.0]));
        let g = Ground {
            regions: alloc::vec![
                region(Shape::Rect {
                    x0: 0.0,
                    y0: 0.0,
                    x1: 10.0,
                    y1: 10.0
                }),
                region(tri),
            ],
        };
        assert_eq!(g.region_at([1.0, 1.0]), Some(1));
        assert_eq!(g.region_at([5.0, 5.0]), Some(0));
        assert_eq!(g.region_at([-1.0, 5.0]), None);
        g.check().unwrap();
    }

    #[test]
    fn a_track_across_a_boundary_is_cut_there() {
        let mut params = crate::Params::default();
        params.track_model = crate::params::TrackModel::ContactPatch;
        let model = Model::new(&params);
        let l = params.vehicle.half_length_m;
        let g = Ground {
            regions: alloc::vec![region(Shape::Rect {
                x0: 0.0,
                y0: -10.0,
                x1: 10.0,
                y1: 10.0
            })],
        };
        let gm = GroundModel::new(&g, &model);
        // heading +X with the centre 0.1 m before the sand: both tracks cut at s = 0.1
        let st = gm.footing([-0.1, 0.0, 0.0], true);
        let f = st.footing();
        for k in 0..2 {
            assert_eq!(f.pieces[k].len(), 2);
            assert!((f.pieces[k][0].to_m - 0.1).abs() < 1e-12);
            assert_eq!(f.pieces[k][0].from_m, -l);
            assert_eq!(f.pieces[k][1].to_m, l);
            // clay behind the cut, sand ahead of it
            assert_eq!(f.pieces[k][0].patch.tan_phi, model.terrain.patch.tan_phi);
            let sand = libm::tan(
                crate::soil::find("dry-sand")
                    .unwrap()
                    .soil
                    .friction_angle_rad,
            );
            assert_eq!(f.pieces[k][1].patch.tan_phi, sand);
        }
        // wholly on the sand or off it: no pieces
        assert!(gm.footing([5.0, 0.0, 0.0], true).footing().pieces[0].is_empty());
        assert!(gm.footing([-5.0, 0.0, 0.0], true).footing().pieces[0].is_empty());
        // a ramp region gives its slope and normal load under the centre of gravity
        let mut g2 = g.clone();
        g2.regions[0].soil = None;
        g2.regions[0].slope = Some(Slope {
            grade: 0.1,
            uphill_dir_rad: 0.0,
        });
        let gm2 = GroundModel::new(&g2, &model);
        let st = gm2.footing([5.0, 0.0, 0.0], true);
        let f = st.footing();
        assert_eq!(f.slope.grade, 0.1);
        assert!((f.normal_load_n - model.normal_load_n * libm::cos(libm::atan(0.1))).abs() < 1e-9);
        assert!(f.pieces[0].is_empty());
    }

    #[test]
    fn bad_regions_are_named() {
        let mut g = Ground {
            regions: alloc::vec![region(Shape::Rect {
                x0: 1.0,
                y0: 0.0,
                x1: 0.0,
                y1: 1.0
            })],
        };
        let e = alloc::format!("{}", g.check().unwrap_err());
        assert!(
            e.contains("region 1 `sand`") && e.contains("x0 < x1"),
            "{e}"
        );
        g.regions[0].shape = Shape::Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 1.0,
            y1: 1.0,
        };
        g.regions[0].mu_y = Some(-1.0);
        let e = alloc::format!("{}", g.check().unwrap_err());
        assert!(e.contains("mu_y"), "{e}");
    }
}
