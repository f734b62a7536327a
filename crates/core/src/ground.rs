//! A ground map: regions of other soil on the ground (a split strip of clay and sand, a mud
//! patch), each a rectangle or a polygon with a soil preset or its own `c`, `phi`, `K` and
//! optionally its own `mu_x`, `mu_y`. Each track runs on the soil under its centre (the point
//! `(0, +-b)` of the body); outside every region the configuration's soil holds; where regions
//! overlap the later one is on top.
//!
//! Departures: the soil is taken at each track's centre, not per contact point (a track half on
//! a patch counts as on it or off it); slopes stay global (no ramp regions).

use alloc::{format, string::String, vec::Vec};

use crate::{error::SimError, soil::Soil};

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
    /// "shear_modulus_m"}`).
    #[cfg_attr(feature = "serde", serde(deserialize_with = "soil_or_preset"))]
    pub soil: Soil,
    /// Its motion-resistance coefficient, if not the configuration's.
    #[cfg_attr(feature = "serde", serde(default))]
    pub mu_x: Option<f64>,
    /// Its lateral friction coefficient, if not the configuration's.
    #[cfg_attr(feature = "serde", serde(default))]
    pub mu_y: Option<f64>,
}

/// A soil given by a preset's name or by its values.
#[cfg(feature = "serde")]
fn soil_or_preset<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Soil, D::Error> {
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
    /// 3 to 10 000 vertices, soil values in their valid ranges (the `c`, `phi`, `K` keys'),
    /// friction coefficients in `mu_x`'s and `mu_y`'s. Errors name the region.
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
            for (key, v) in [
                ("c", r.soil.cohesion_pa),
                ("phi", r.soil.friction_angle_rad),
                ("K", r.soil.shear_modulus_m),
            ]
            .into_iter()
            .chain(r.mu_x.map(|v| ("mu_x", v)))
            .chain(r.mu_y.map(|v| ("mu_y", v)))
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
}

/// A ground map with each region's terrain constants for one vehicle (what the run loop uses).
#[derive(Clone, Debug)]
pub struct GroundModel {
    ground: Ground,
    terrain: Vec<crate::dynamics::Terrain>,
}

/// The largest adaptive step with a ground map, s: the soil under a track is read at the start of
/// each step, so a step this long puts a boundary at most 2 cm late at 1 m/s.
pub const GROUND_H_MAX_S: f64 = 0.02;

impl GroundModel {
    /// The terrain of each region for `model`'s vehicle and friction.
    pub fn new(ground: &Ground, model: &crate::dynamics::Model) -> Self {
        let f = model.params.friction;
        let terrain = ground
            .regions
            .iter()
            .map(|r| model.terrain_of(&r.soil, r.mu_x.unwrap_or(f.mu_x), r.mu_y.unwrap_or(f.mu_y)))
            .collect();
        Self {
            ground: ground.clone(),
            terrain,
        }
    }

    /// The terrain under `p`, if a region is there.
    pub fn terrain_at(&self, p: [f64; 2]) -> Option<&crate::dynamics::Terrain> {
        self.ground.region_at(p).map(|k| &self.terrain[k])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn region(shape: Shape) -> Region {
        Region {
            name: "sand".into(),
            shape,
            soil: crate::soil::find("dry-sand").unwrap().soil,
            mu_x: None,
            mu_y: None,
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
