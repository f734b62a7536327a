//! Measured logs, as robots, ROS and GPS receivers write them: one reader for the command-line
//! tool and the app.
//!
//! [`read`] takes the text of a delimited file ([`crate::text_table`]: comma, semicolon, tab or
//! whitespace; BOM, CRLF, `#` comments, quoted cells, decimal commas outside comma files) and
//! finds by name ([`columns`]) time, position, heading and speeds, with units in the header:
//! - plain `t,x,y[,psi]` logs (time s, ms, us, ns; length m, cm, mm; angle rad, deg);
//! - ROS odometry exports (`rostopic echo -p`, rosbag-to-CSV, ROS 2 split stamps): the header
//!   stamp (nanoseconds since the epoch), `pose.pose.position.x/y`, the orientation quaternion
//!   turned into yaw `atan2(2 (w z + x y), 1 - 2 (y^2 + z^2))`, `twist.twist.angular.z`;
//! - GPS fixes (`lat`, `lon` in degrees), projected to east-north metres about the first fix
//!   ([`geo`]; the projection and its error over the log's extent are stated in the notes);
//! - IMU yaw-rate columns, track or wheel speeds (rad/s, deg/s, rpm).
//!
//! Absolute times (epoch seconds or nanoseconds) are made relative to the first row; other
//! times are kept as logged. Headings are
//! unwrapped. Times must increase strictly; every error names the file line and the column.

pub mod columns;
pub mod geo;
pub mod held;
pub mod placement;
pub mod segments;

use alloc::{borrow::Cow, format, string::String, vec::Vec};

use crate::{
    metrics::PathPoint,
    text_table::{data_lines, detect_delimiter, number, quote, split},
};
use columns::{factor, name_and_unit, role_of, ColumnChoice, Role, ROLES};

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
    /// Left and right track or wheel speeds per row, rad/s, where the log has them.
    pub omega: Option<(Vec<f64>, Vec<f64>)>,
    /// Left and right commanded track or wheel speeds per row, rad/s, where the log has them.
    pub commanded: Option<(Vec<f64>, Vec<f64>)>,
    /// File line of each row.
    pub lines: Vec<usize>,
    /// What was recognised.
    pub layout: Layout,
    /// How the log was read (columns, units, offsets, projection and its error), for the user.
    pub notes: Vec<String>,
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

fn at(line: usize, column: Option<&str>, what: String) -> ReadError {
    ReadError::At {
        line,
        column: column.map(String::from),
        what,
    }
}

/// One recognised column: its index, role, name and SI factor.
#[derive(Clone, Debug)]
struct Col {
    index: usize,
    role: Role,
    name: String,
    factor: f64,
    unit: String,
}

/// The position among the wanted columns of the column of role `r`.
fn col_of(wanted: &[Col], r: Role) -> Option<usize> {
    wanted.iter().position(|c| c.role == r)
}

/// Read a measured log (see the module docs). `choice` names columns the names alone do not
/// give away.
pub fn read(text: &str, choice: &ColumnChoice) -> Result<Measurement, ReadError> {
    let mut lines = data_lines(text);
    let header = lines.next().ok_or_else(|| {
        at(
            0,
            None,
            "the file is empty: expected a header row such as `t,x,y`".into(),
        )
    })?;
    crate::text_table::check_header(&header).map_err(|e| at(header.number, None, e))?;
    let delim = detect_delimiter(header.text);
    let mut cells: Vec<Cow<str>> = Vec::new();
    split(header.text, delim, &mut cells).map_err(|e| at(header.number, None, e))?;
    let raw: Vec<String> = cells.iter().map(|c| String::from(c.as_ref())).collect();
    if raw.iter().any(|n| n.trim().parse::<f64>().is_ok()) {
        return Err(at(
            header.number,
            None,
            format!(
                "expected a header row of column names, found numbers: `{}`",
                quote(header.text)
            ),
        ));
    }
    // columns: the user's picks first, then by name
    let cols = find_columns(&raw, choice, header.number)?;
    let has = |r: Role| cols.iter().any(|c| c.role == r);
    let gps = has(Role::Lat) && has(Role::Lon) && !(has(Role::X) && has(Role::Y));
    let split_stamp = !has(Role::Time) && has(Role::StampSec);
    let mut missing = Vec::new();
    if !has(Role::Time) && !split_stamp {
        missing.push("t");
    }
    if !gps {
        if !has(Role::X) {
            missing.push("x");
        }
        if !has(Role::Y) {
            missing.push("y");
        }
    }
    if !missing.is_empty() {
        return Err(ReadError::MissingColumns {
            missing,
            header: raw,
            line: header.number,
        });
    }
    // a yaw-only quaternion (`orientation.z`, `orientation.w`: planar robots' exports) is enough
    let quat = has(Role::Qz) && has(Role::Qw);
    let layout = if gps {
        Layout::Gps
    } else if quat || cols.iter().any(|c| c.name.contains("pose.")) {
        Layout::RosOdometry
    } else {
        Layout::Plain
    };
    let wanted: Vec<Col> = cols
        .iter()
        .filter(|c| match c.role {
            Role::X | Role::Y => !gps,
            Role::Lat | Role::Lon => gps,
            Role::Qx | Role::Qy | Role::Qz | Role::Qw => quat && !has(Role::Psi),
            Role::StampSec | Role::StampNanosec => split_stamp,
            _ => true,
        })
        .cloned()
        .collect();
    // columns read by name whose name another column shares: both must hold the same values
    let twins: Vec<(usize, usize)> = wanted
        .iter()
        .filter(|c| choice.get(c.role).is_none())
        .flat_map(|c| {
            let name = name_and_unit(&raw[c.index]).0;
            raw.iter()
                .enumerate()
                .filter(move |(k, h)| *k != c.index && name_and_unit(h).0 == name)
                .map(move |(k, _)| (c.index.min(k), c.index.max(k)))
                .collect::<Vec<_>>()
        })
        .collect();
    // the rows: only the wanted columns are parsed
    let (data, line_nos) = parse_rows(lines, delim, &raw, &wanted, &twins, &mut cells)?;
    if line_nos.is_empty() {
        return Err(at(
            header.number,
            None,
            "the header has no data rows after it".into(),
        ));
    }
    let col = |r: Role| col_of(&wanted, r);
    let mut notes = Vec::new();
    // time: split stamps, units, absolute -> relative
    let mut path = times(
        &wanted,
        &data,
        split_stamp,
        header.number,
        &line_nos,
        &mut notes,
    )?;
    // position
    if gps {
        let (la, lo) = (
            col(Role::Lat).map(|k| &data[k]),
            col(Role::Lon).map(|k| &data[k]),
        );
        let (Some(la), Some(lo)) = (la, lo) else {
            return Err(at(header.number, None, "no latitude or longitude".into()));
        };
        for (i, (&a, &o)) in la.iter().zip(lo).enumerate() {
            if !(-90.0..=90.0).contains(&a) || !(-180.0..=360.0).contains(&o) {
                return Err(at(
                    line_nos[i],
                    None,
                    format!("latitude {a} / longitude {o} is not a position on Earth (degrees)"),
                ));
            }
        }
        let frame = geo::LocalFrame::at_deg(la[0], lo[0]);
        let mut far: f64 = 0.0;
        for (i, p) in path.iter_mut().enumerate() {
            let e = frame.project_deg(la[i], lo[i]);
            p[1] = e[0];
            p[2] = e[1];
            far = far.max(libm::hypot(e[0], e[1]));
        }
        notes.push(format!(
            "GPS fixes projected to east (x) and north (y) in metres about the first fix ({:.7} deg, {:.7} deg), local tangent plane with WGS-84 radii; projection error below {:.1e} m over this log's {far:.1} m",
            la[0],
            lo[0],
            geo::projection_error_m(&frame, far).max(1e-6)
        ));
    } else {
        for (role, j) in [(Role::X, 1), (Role::Y, 2)] {
            let k = col(role).ok_or_else(|| at(header.number, None, "no x or y".into()))?;
            let f = wanted[k].factor;
            for (p, v) in path.iter_mut().zip(&data[k]) {
                p[j] = v * f;
            }
        }
    }
    // heading: a psi column, or the quaternion; unwrapped
    let psi = heading(&wanted, &data, path.len(), &mut notes);
    let scaled = |r: Role| {
        col(r).map(|k| {
            let f = wanted[k].factor;
            data[k].iter().map(|v| v * f).collect::<Vec<f64>>()
        })
    };
    let yaw_rate = scaled(Role::YawRate);
    let omega = match (scaled(Role::OmegaL), scaled(Role::OmegaR)) {
        (Some(l), Some(r)) => Some((l, r)),
        _ => None,
    };
    let commanded = match (scaled(Role::CmdL), scaled(Role::CmdR)) {
        (Some(l), Some(r)) => Some((l, r)),
        _ => None,
    };
    let used: Vec<String> = wanted
        .iter()
        .map(|c| {
            format!(
                "{} = `{}`{}",
                c.role.key(),
                quote(&c.name),
                if c.unit.is_empty() {
                    String::new()
                } else {
                    format!(" [{}]", c.unit)
                }
            )
        })
        .collect();
    notes.insert(
        0,
        format!(
            "{} rows read as {} from columns {}",
            path.len(),
            match layout {
                Layout::Plain => "a plain log",
                Layout::RosOdometry => "a ROS odometry export",
                Layout::Gps => "GPS fixes",
            },
            used.join(", ")
        ),
    );
    Ok(Measurement {
        path,
        psi,
        yaw_rate,
        omega,
        commanded,
        lines: line_nos,
        layout,
        notes,
    })
}

/// The columns of each role: the user's picks first, then by name (the message's own
/// `header.stamp` before a recorder's `%time`); each with its unit's factor to SI.
fn find_columns(
    raw: &[String],
    choice: &ColumnChoice,
    header_line: usize,
) -> Result<Vec<Col>, ReadError> {
    let mut cols: Vec<Col> = Vec::new();
    for role in ROLES {
        let found = if let Some((name, unit)) = choice.get(role) {
            let idx = raw
                .iter()
                .position(|h| {
                    h.trim().eq_ignore_ascii_case(name)
                        || name_and_unit(h).0 == name.to_ascii_lowercase()
                })
                .ok_or_else(|| {
                    at(
                        header_line,
                        None,
                        format!(
                            "the chosen {} column `{}` is not in the header ({})",
                            role.key(),
                            quote(name),
                            quote(&raw.join(", "))
                        ),
                    )
                })?;
            let unit = if unit.is_empty() {
                name_and_unit(&raw[idx]).1
            } else {
                String::from(unit)
            };
            Some((idx, unit))
        } else {
            let of_role = |k: &usize| {
                role_of(&name_and_unit(&raw[*k]).0) == Some(role)
                    && !cols.iter().any(|c| c.index == *k)
            };
            let mut found: Vec<usize> = (0..raw.len()).filter(of_role).collect();
            // a message's own stamp is when it was measured; a recorder's `%time` only when it
            // was written down
            if role == Role::Time {
                found.sort_by_key(|k| !name_and_unit(&raw[*k]).0.ends_with("stamp"));
            }
            found.first().map(|&k| (k, name_and_unit(&raw[k]).1))
        };
        if let Some((index, unit)) = found {
            let f = factor(role, &unit).map_err(|e| at(header_line, Some(&raw[index]), e))?;
            cols.push(Col {
                index,
                role,
                name: raw[index].clone(),
                factor: f,
                unit,
            });
        }
    }
    Ok(cols)
}

/// The rows after the header: the wanted columns' numbers (each checked: finite, within its
/// role's limit, twin columns equal) and each row's line number.
fn parse_rows<'a>(
    lines: impl Iterator<Item = crate::text_table::Line<'a>>,
    delim: crate::text_table::Delimiter,
    raw: &[String],
    wanted: &[Col],
    twins: &[(usize, usize)],
    cells: &mut Vec<Cow<'a, str>>,
) -> Result<(Vec<Vec<f64>>, Vec<usize>), ReadError> {
    let ncols = raw.len();
    let mut data: Vec<Vec<f64>> = wanted.iter().map(|_| Vec::new()).collect();
    let mut line_nos = Vec::new();
    for line in lines {
        let n = line.number;
        if line_nos.len() >= MAX_ROWS {
            return Err(at(
                n,
                None,
                format!("more than {MAX_ROWS} rows, the most a measured log may have"),
            ));
        }
        split(line.text, delim, cells).map_err(|e| at(n, None, e))?;
        if cells.len() != ncols {
            return Err(at(
                n,
                None,
                format!("{} cells, but the header has {ncols} columns", cells.len()),
            ));
        }
        for (c, out) in wanted.iter().zip(data.iter_mut()) {
            let cell = &cells[c.index];
            let v = number(cell, delim)
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    at(
                        n,
                        Some(&c.name),
                        format!("expected a finite number, got `{}`", quote(cell)),
                    )
                })?;
            if let Some((limit, unit)) = c.role.limit() {
                if (v * c.factor).abs() > limit {
                    return Err(at(
                        n,
                        Some(&c.name),
                        format!(
                            "{} is out of range for {}: at most {limit:e} {unit} in size",
                            quote(cell),
                            c.role.key()
                        ),
                    ));
                }
            }
            out.push(v);
        }
        for (a, b) in twins {
            let (x, y) = (number(&cells[*a], delim), number(&cells[*b], delim));
            if x != y {
                return Err(at(
                    n,
                    None,
                    format!(
                        "columns {} and {} are both `{}` but hold different values ({} and {}): rename one, or choose with --columns",
                        a + 1,
                        b + 1,
                        quote(&name_and_unit(&raw[*a]).0),
                        quote(&cells[*a]),
                        quote(&cells[*b])
                    ),
                ));
            }
        }
        line_nos.push(n);
    }
    Ok((data, line_nos))
}

/// Each row's time, s from the log's own origin (split stamps joined, a unit inferred for bare
/// epoch stamps, absolute times made relative to the first row), checked to increase and to
/// stay within a log's span; the path's points with their times and no position yet.
fn times(
    wanted: &[Col],
    data: &[Vec<f64>],
    split_stamp: bool,
    header_line: usize,
    line_nos: &[usize],
    notes: &mut Vec<String>,
) -> Result<Vec<PathPoint>, ReadError> {
    let col = |r: Role| col_of(wanted, r);
    let t_raw: Vec<f64> = if split_stamp {
        let s = col(Role::StampSec).map(|k| &data[k]);
        let ns = col(Role::StampNanosec).map(|k| &data[k]);
        let s = s.ok_or_else(|| at(header_line, None, "no stamp seconds column".into()))?;
        (0..s.len())
            .map(|i| s[i] + ns.map_or(0.0, |v| v[i] * 1e-9))
            .collect()
    } else {
        let Some(k) = col(Role::Time) else {
            return Err(at(header_line, None, "no time column".into()));
        };
        let c = &wanted[k];
        let mut f = c.factor;
        if c.unit.is_empty() {
            // no unit: infer nanosecond, microsecond or millisecond epoch stamps from magnitude
            let v0 = data[k][0].abs();
            let (inferred, name) = if v0 > 1e17 {
                (1e-9, "ns")
            } else if v0 > 1e14 {
                (1e-6, "us")
            } else if v0 > 1e11 {
                (1e-3, "ms")
            } else {
                (1.0, "s")
            };
            if inferred != 1.0 {
                notes.push(format!(
                    "time column `{}` has no unit; its values ({:.4e}) read as {name} since the epoch",
                    quote(&c.name),
                    data[k][0]
                ));
            }
            f = inferred;
        }
        data[k].iter().map(|v| v * f).collect()
    };
    // absolute times (epoch stamps: over 1e8 s, three years) are made relative to the first
    // row; times on a clock of their own are kept (a log may start at 2 s)
    let t0 = if t_raw[0].abs() > 1e8 { t_raw[0] } else { 0.0 };
    if t0 != 0.0 {
        notes.push(format!(
            "absolute times (from {t0:.3} s since the epoch) made relative to the first row"
        ));
    }
    let mut path: Vec<PathPoint> = Vec::with_capacity(t_raw.len());
    for (i, &t) in t_raw.iter().enumerate() {
        let rel = t - t0;
        if i > 0 && rel <= path[i - 1usize][0] {
            let name = wanted
                .iter()
                .find(|c| matches!(c.role, Role::Time | Role::StampSec))
                .map(|c| c.name.as_str());
            return Err(at(
                line_nos[i],
                name,
                format!(
                    "time {rel} s is not after the previous row's {} s (times must increase)",
                    path[i - 1usize][0]
                ),
            ));
        }
        if rel.abs() > MAX_LOG_S {
            let name = wanted
                .iter()
                .find(|c| matches!(c.role, Role::Time | Role::StampSec))
                .map(|c| c.name.as_str());
            return Err(at(
                line_nos[i],
                name,
                format!("time {rel} s is out of range: a log spans at most {MAX_LOG_S:e} s from its first row"),
            ));
        }
        path.push([rel, 0.0, 0.0]);
    }
    Ok(path)
}

/// The heading of every row, unwrapped: from a psi column, or from the orientation quaternion
/// (or its z and w alone); `None` when the log has neither.
fn heading(
    wanted: &[Col],
    data: &[Vec<f64>],
    n: usize,
    notes: &mut Vec<String>,
) -> Option<Vec<f64>> {
    let col = |r: Role| col_of(wanted, r);
    if let Some(k) = col(Role::Psi) {
        let f = wanted[k].factor;
        Some(unwrap(data[k].iter().map(|v| v * f).collect()))
    } else if let (Some(z), Some(w)) = (col(Role::Qz), col(Role::Qw)) {
        let (x, y) = (col(Role::Qx), col(Role::Qy));
        notes.push(if x.is_some() && y.is_some() {
            "heading from the orientation quaternion (yaw about z)".into()
        } else {
            "heading from the orientation quaternion's z and w (a yaw-only quaternion: x = y = 0)"
                .into()
        });
        let part = |k: Option<usize>, i: usize| k.map_or(0.0, |k| data[k][i]);
        Some(unwrap(
            (0..n)
                .map(|i| {
                    let (qx, qy, qz, qw) = (part(x, i), part(y, i), data[z][i], data[w][i]);
                    libm::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))
                })
                .collect(),
        ))
    } else {
        None
    }
}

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
