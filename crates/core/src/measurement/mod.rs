//! Measured logs, as robots, ROS and GPS receivers write them: one reader for the command-line
//! tool and the app.
//!
//! [`read`] takes the text of a delimited file ([`crate::text_table`]: comma, semicolon, tab or
//! whitespace; BOM, CRLF, `#` comments, quoted cells, decimal commas outside comma files) and
//! finds by name ([`columns`]) time, position, heading and speeds, with units in the header:
//! - plain `t,x,y[,psi]` logs (time s, ms, us, ns; length m, cm, mm, km; angle rad, deg);
//! - ROS odometry exports (`rostopic echo -p`, rosbag-to-CSV, ROS 2 split stamps): the header
//!   stamp (nanoseconds since the epoch), `pose.pose.position.x/y`, the orientation quaternion
//!   turned into yaw `atan2(2 (w z + x y), 1 - 2 (y^2 + z^2))`, `twist.twist.angular.z`;
//! - GPS fixes (`lat`, `lon` in degrees), projected to east-north metres about the first fix
//!   ([`geo`]; the projection and its error over the log's extent are stated in the notes);
//! - IMU yaw-rate columns, track or wheel speeds (rad/s, deg/s, rpm; or surface speeds in m/s,
//!   cm/s, mm/s, km/h, [`SpeedKind::Surface`]).
//!
//! Absolute times (epoch seconds or nanoseconds) are made relative to the first row; other
//! times are kept as logged. Headings are
//! unwrapped. Times must increase strictly; a row with a missing value (empty, `NaN`, `NA`,
//! `null`) in a column that is read is left out and counted in the notes; every error names the
//! file line and the column.

pub mod columns;
pub mod geo;
pub mod held;
pub mod placement;
mod read;
pub mod segments;

use alloc::{string::String, vec::Vec};

use crate::{metrics::PathPoint, text_table::quote};
pub use read::{column_names, left_out_note, read};

/// The longest span of a log's times, in s (thirty years; epoch stamps are made relative first).
pub const MAX_LOG_S: f64 = 1.0e9;

/// The most rows a measured log may have (about 240 MB of path in memory).
pub const MAX_ROWS: usize = 10_000_000;

/// Which kind of log was recognised.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Layout {
    /// Plain columns `t, x, y[, psi]`.
    Plain,
    /// A ROS odometry export.
    RosOdometry,
    /// GPS fixes projected to a local frame.
    Gps,
}

/// A measured log in SI units, relative time, in the log's own frame (see [`placement`] to
/// place it against a run).
#[derive(Clone, Debug, PartialEq)]
pub struct Measurement {
    /// `[t, x, y]` per row: s from the first row, m.
    pub path: Vec<PathPoint>,
    /// Heading per row, rad, unwrapped, where the log has one (or a quaternion).
    pub psi: Option<Vec<f64>>,
    /// Yaw rate per row, rad/s, where the log has one.
    pub yaw_rate: Option<Vec<f64>>,
    /// Left and right track or wheel speeds per row, where the log has them: rad/s, or m/s
    /// where `omega_kind` says so ([`Measurement::sprocket_speeds`] gives them in rad/s).
    pub omega: Option<(Vec<f64>, Vec<f64>)>,
    /// How `omega` is given.
    pub omega_kind: SpeedKind,
    /// Left and right commanded track or wheel speeds per row, where the log has them: rad/s,
    /// or m/s where `commanded_kind` says so.
    pub commanded: Option<(Vec<f64>, Vec<f64>)>,
    /// How `commanded` is given.
    pub commanded_kind: SpeedKind,
    /// File line of each row.
    pub lines: Vec<usize>,
    /// File lines of the rows left out for a missing value (empty, `NaN`, `NA`, `null`) in a
    /// column that is read: a logger's dropouts, a merged table's gaps.
    pub left_out_lines: Vec<usize>,
    /// What was recognised.
    pub layout: Layout,
    /// How the log was read (columns, units, offsets, projection and its error), for the user.
    pub notes: Vec<String>,
}

/// How a log gives its wheel or track speeds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SpeedKind {
    /// Angular speeds of the sprockets or wheels, rad/s.
    #[default]
    Angular,
    /// Surface speeds of the tracks' belts or the wheels' rims, m/s (a unit of speed in the
    /// header: `v_l [m/s]`): a run is driven by them divided by the sprocket radius.
    Surface,
}

impl Measurement {
    /// The measured left and right speeds (with `commanded`, the commanded ones) as sprocket
    /// speeds in rad/s: as logged, or surface speeds divided by `sprocket_radius_m`; `None`
    /// where the log has none.
    pub fn sprocket_speeds(
        &self,
        commanded: bool,
        sprocket_radius_m: f64,
    ) -> Option<(Vec<f64>, Vec<f64>)> {
        let (l, r, per) = self.speeds_and_divisor(commanded, sprocket_radius_m)?;
        let to = |v: &[f64]| v.iter().map(|x| x / per).collect();
        Some((to(l), to(r)))
    }

    /// [`Measurement::sprocket_speeds`] at one row; `None` where the log has none or no such row.
    pub fn sprocket_speeds_at(
        &self,
        commanded: bool,
        sprocket_radius_m: f64,
        row: usize,
    ) -> Option<[f64; 2]> {
        let (l, r, per) = self.speeds_and_divisor(commanded, sprocket_radius_m)?;
        Some([l.get(row)? / per, r.get(row)? / per])
    }

    /// The speed columns asked for and what divides them into sprocket speeds in rad/s (1 for
    /// angular speeds, exact in floating point; the radius for surface speeds).
    fn speeds_and_divisor(
        &self,
        commanded: bool,
        sprocket_radius_m: f64,
    ) -> Option<(&[f64], &[f64], f64)> {
        let ((l, r), kind) = if commanded {
            (self.commanded.as_ref()?, self.commanded_kind)
        } else {
            (self.omega.as_ref()?, self.omega_kind)
        };
        let per = match kind {
            SpeedKind::Angular => 1.0,
            SpeedKind::Surface => sprocket_radius_m,
        };
        Some((l, r, per))
    }
}

/// Why a log could not be read.
#[derive(Clone, Debug, PartialEq)]
pub enum ReadError {
    /// Something at a place in the file.
    At {
        /// 1-based file line (0: the file as a whole).
        line: usize,
        /// The column, where one is concerned.
        column: Option<String>,
        /// What is wrong.
        what: String,
    },
    /// Columns needed but not recognised by name: the app asks which they are.
    MissingColumns {
        /// The roles not found (`t`, `x`, `y`).
        missing: Vec<&'static str>,
        /// The header's column names as written.
        header: Vec<String>,
        /// Line of the header.
        line: usize,
    },
}

impl core::fmt::Display for ReadError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ReadError::At { line, column, what } => {
                if *line > 0 {
                    write!(f, "line {line}")?;
                    if let Some(c) = column {
                        write!(f, ", column `{}`", quote(c))?;
                    }
                    write!(f, ": ")?;
                }
                write!(f, "{what}")
            }
            ReadError::MissingColumns {
                missing,
                header,
                line,
            } => write!(
                f,
                "line {line}: no column recognised as {} (the header has: {}); name them, e.g. `t=COLUMN,x=COLUMN,y=COLUMN`",
                missing.join(", "),
                quote(&header.join(", "))
            ),
        }
    }
}

impl core::error::Error for ReadError {}

/// Remove the 2 pi jumps of an angle series.
pub fn unwrap(mut a: Vec<f64>) -> Vec<f64> {
    use core::f64::consts::PI;
    let mut offset = 0.0;
    for i in 1..a.len() {
        let raw = a[i] + offset;
        let d = raw - a[i - 1];
        if d > PI {
            offset -= 2.0 * PI * libm::round(d / (2.0 * PI));
        } else if d < -PI {
            offset += 2.0 * PI * libm::round(-d / (2.0 * PI));
        }
        a[i] += offset;
    }
    a
}

#[cfg(test)]
mod tests;
