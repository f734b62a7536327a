//! Prescribed sprocket speeds: a piecewise-linear schedule in time (paper A's validation runs).

use alloc::{format, vec::Vec};

use super::{knot_cursor::KnotCursor, Drive};
use crate::error::SimError;

/// The largest sprocket speed a schedule may ask for, in rad/s (a 5 mm sprocket at 50 m/s).
pub const MAX_SPROCKET_RAD_S: f64 = 1.0e4;

/// One knot of a schedule.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SchedulePoint {
    /// Time, in s.
    pub t_s: f64,
    /// Left sprocket speed `w_L`, in rad/s.
    pub omega_l_rad_s: f64,
    /// Right sprocket speed `w_R`, in rad/s.
    pub omega_r_rad_s: f64,
}

/// Sprocket speeds, linear between knots, held constant before the first and after the last.
///
/// Lookups start where the last one ended ([`KnotCursor`]; a binary search when the time jumped),
/// so a schedule of a million rows costs the integrator no more per step than one of ten.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "SprocketScheduleData", into = "SprocketScheduleData")
)]
pub struct SprocketSchedule {
    points: Vec<SchedulePoint>,
    /// Whether any two knots differ (computed once).
    ramps: bool,
    /// Where the last lookup ended.
    cursor: KnotCursor,
}

/// The serialised form of a [`SprocketSchedule`] (`{"points": [...]}`), checked on the way in.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SprocketScheduleData {
    /// The knots.
    pub points: Vec<SchedulePoint>,
}

impl TryFrom<SprocketScheduleData> for SprocketSchedule {
    type Error = SimError;
    fn try_from(d: SprocketScheduleData) -> Result<Self, SimError> {
        Self::new(d.points)
    }
}

impl From<SprocketSchedule> for SprocketScheduleData {
    fn from(s: SprocketSchedule) -> Self {
        Self { points: s.points }
    }
}

fn has_ramps(points: &[SchedulePoint]) -> bool {
    points.windows(2).any(|w| {
        w[0].omega_l_rad_s != w[1].omega_l_rad_s || w[0].omega_r_rad_s != w[1].omega_r_rad_s
    })
}

impl SprocketSchedule {
    /// Constant speeds.
    pub fn constant(omega_l_rad_s: f64, omega_r_rad_s: f64) -> Self {
        Self {
            points: alloc::vec![SchedulePoint {
                t_s: 0.0,
                omega_l_rad_s,
                omega_r_rad_s
            }],
            ramps: false,
            cursor: KnotCursor::default(),
        }
    }

    /// A schedule from knots; times must be finite and strictly increasing, speeds finite and at
    /// most [`MAX_SPROCKET_RAD_S`] in size.
    pub fn new(points: Vec<SchedulePoint>) -> Result<Self, SimError> {
        Self::new_at_lines(points, None)
    }

    /// [`SprocketSchedule::new`], naming `lines[k]` (the file line of knot `k`) in errors.
    fn new_at_lines(points: Vec<SchedulePoint>, lines: Option<&[usize]>) -> Result<Self, SimError> {
        let place = |k: usize| match lines {
            Some(l) => format!("line {}", l[k]),
            None => format!("point {}", k + 1),
        };
        if points.is_empty() {
            return Err(SimError::Input {
                what: "sprocket schedule has no points".into(),
            });
        }
        for (k, p) in points.iter().enumerate() {
            if !(p.t_s.is_finite() && p.omega_l_rad_s.is_finite() && p.omega_r_rad_s.is_finite()) {
                return Err(SimError::Input {
                    what: format!("sprocket schedule {} has a non-finite value", place(k)),
                });
            }
            for (name, w) in [("w_l", p.omega_l_rad_s), ("w_r", p.omega_r_rad_s)] {
                if w.abs() > MAX_SPROCKET_RAD_S {
                    return Err(SimError::Input {
                        what: format!(
                            "sprocket schedule {}: {name} = {} rad/s is out of range; valid range [-{MAX_SPROCKET_RAD_S:e}, {MAX_SPROCKET_RAD_S:e}] rad/s",
                            place(k),
                            crate::config::num(w)
                        ),
                    });
                }
            }
            if k > 0 && p.t_s <= points[k - 1].t_s {
                return Err(SimError::Input {
                    what: format!(
                        "sprocket schedule {}: time {} s is not after {} s",
                        place(k),
                        p.t_s,
                        points[k - 1].t_s
                    ),
                });
            }
        }
        let ramps = has_ramps(&points);
        Ok(Self {
            points,
            ramps,
            cursor: KnotCursor::default(),
        })
    }

    /// A schedule from CSV text with columns `t` (or `time`, s), `w_l`, `w_r` (rad/s; `omega_l`,
    /// `omega_r` also accepted).
    pub fn from_csv(text: &str) -> Result<Self, SimError> {
        let c = crate::csv::NumericCsv::parse(text)?;
        let (t, l, r) = (
            c.require(&["t", "time"], "time in s")?,
            c.require(&["w_l", "omega_l"], "left sprocket speed in rad/s")?,
            c.require(&["w_r", "omega_r"], "right sprocket speed in rad/s")?,
        );
        Self::new_at_lines(
            c.rows
                .iter()
                .map(|row| SchedulePoint {
                    t_s: row[t],
                    omega_l_rad_s: row[l],
                    omega_r_rad_s: row[r],
                })
                .collect(),
            Some(&c.lines),
        )
    }

    /// The knots.
    pub fn points(&self) -> &[SchedulePoint] {
        &self.points
    }

    /// The same schedule with left and right swapped (the mirror manoeuvre).
    pub fn mirrored(&self) -> Self {
        Self {
            ramps: self.ramps,
            cursor: KnotCursor::default(),
            points: self
                .points
                .iter()
                .map(|p| SchedulePoint {
                    t_s: p.t_s,
                    omega_l_rad_s: p.omega_r_rad_s,
                    omega_r_rad_s: p.omega_l_rad_s,
                })
                .collect(),
        }
    }

    /// Sprocket speeds `[w_L, w_R]` at time `t_s`, in rad/s.
    pub fn at(&self, t_s: f64) -> [f64; 2] {
        let p = &self.points;
        let first = p[0];
        if t_s <= first.t_s || p.len() == 1 {
            return [first.omega_l_rad_s, first.omega_r_rad_s];
        }
        let k = self.cursor.after(p, |q| q.t_s, t_s);
        if k >= p.len() {
            let last = p[p.len() - 1];
            return [last.omega_l_rad_s, last.omega_r_rad_s];
        }
        let (a, b) = (p[k - 1], p[k]);
        let s = (t_s - a.t_s) / (b.t_s - a.t_s);
        [
            a.omega_l_rad_s + s * (b.omega_l_rad_s - a.omega_l_rad_s),
            a.omega_r_rad_s + s * (b.omega_r_rad_s - a.omega_r_rad_s),
        ]
    }
}

impl Drive for SprocketSchedule {
    fn sprocket_speeds(&self, t_s: f64, _z: &[f64]) -> [f64; 2] {
        self.at(t_s)
    }

    fn output_units(&self) -> &'static [&'static str] {
        &[]
    }

    fn time_dependent(&self) -> bool {
        self.ramps
    }

    fn next_breakpoint(&self, t_s: f64) -> Option<f64> {
        let k = self.cursor.after(&self.points, |p| p.t_s, t_s);
        self.points.get(k).map(|p| p.t_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_holds() {
        let s = SprocketSchedule::new(alloc::vec![
            SchedulePoint {
                t_s: 1.0,
                omega_l_rad_s: 0.0,
                omega_r_rad_s: 2.0
            },
            SchedulePoint {
                t_s: 3.0,
                omega_l_rad_s: 4.0,
                omega_r_rad_s: 2.0
            },
        ])
        .unwrap();
        assert_eq!(s.at(0.0), [0.0, 2.0]);
        assert_eq!(s.at(2.0), [2.0, 2.0]);
        assert_eq!(s.at(9.0), [4.0, 2.0]);
        assert_eq!(s.next_breakpoint(1.0), Some(3.0));
        assert!(s.time_dependent());
        assert!(!SprocketSchedule::constant(1.0, 1.0).time_dependent());
    }

    #[test]
    fn rejects_bad_knots() {
        let p = |t| SchedulePoint {
            t_s: t,
            omega_l_rad_s: 0.0,
            omega_r_rad_s: 0.0,
        };
        assert!(SprocketSchedule::new(alloc::vec![p(1.0), p(1.0)]).is_err());
        assert!(SprocketSchedule::new(alloc::vec![p(f64::NAN)]).is_err());
        assert!(SprocketSchedule::new(alloc::vec![]).is_err());
    }
}
