//! The rows of a measured log: each wanted column's numbers, the times, the GPS positions and the
//! heading.

use alloc::{borrow::Cow, format, string::String, vec::Vec};

use super::super::{
    columns::{name_and_unit, Role},
    geo, unwrap, ReadError, MAX_LOG_S, MAX_ROWS,
};
use super::{
    at, col_of,
    date_time::{clock_seconds, iso_seconds},
    Col,
};
use crate::{
    metrics::PathPoint,
    text_table::{number, quote, split},
};

/// Whether a cell marks a missing value as loggers and data tools write one: empty, `NaN`
/// (`nan`, `-nan`), `NA`, `N/A`, `null` or `None`, in any case.
pub(super) fn is_missing(cell: &str) -> bool {
    let c = cell.trim();
    c.is_empty()
        || ["nan", "-nan", "+nan", "na", "n/a", "null", "none"]
            .iter()
            .any(|m| c.eq_ignore_ascii_case(m))
}

/// A log's rows as [`parse_rows`] reads them.
pub(super) struct Rows {
    /// Each wanted column's numbers.
    pub(super) data: Vec<Vec<f64>>,
    /// The file line of each row.
    pub(super) lines: Vec<usize>,
    /// The file lines of the rows left out for a missing value.
    pub(super) left_out: Vec<usize>,
    /// What the time column held besides plain numbers.
    pub(super) stamps: Stamps,
}

/// What a log's time column held besides plain numbers.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) struct Stamps {
    /// ISO 8601 date-times or times of day (made relative to the first row).
    pub(super) dated: bool,
    /// Times of day without a date (a log past midnight goes on into the next day).
    pub(super) of_day: bool,
}

/// Half a day, s: times of day falling back by more than this have passed midnight.
const HALF_DAY_S: f64 = 43_200.0;

/// The rows after the header: the wanted columns' numbers (each checked: finite, within its
/// role's limit, twin columns equal), each row's line number and the lines of the rows left
/// out: a row with a missing value ([`is_missing`]) in a wanted column (a logger's dropout, a
/// merged table's gap). A time cell may be an ISO 8601 date-time ([`iso_seconds`]: seconds
/// since the epoch whatever the column's unit) or a time of day ([`clock_seconds`]). Any other cell that is not a finite number is an
/// error.
pub(super) fn parse_rows<'a>(
    lines: impl Iterator<Item = crate::text_table::Line<'a>>,
    delim: crate::text_table::Delimiter,
    raw: &[String],
    wanted: &[Col],
    twins: &[(usize, usize)],
    cells: &mut Vec<Cow<'a, str>>,
) -> Result<Rows, ReadError> {
    let ncols = raw.len();
    let mut data: Vec<Vec<f64>> = wanted.iter().map(|_| Vec::new()).collect();
    let mut line_nos = Vec::new();
    let mut left_out = Vec::new();
    let mut stamps = Stamps::default();
    for line in lines {
        let n = line.number;
        if line_nos.len() + left_out.len() >= MAX_ROWS {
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
        if wanted.iter().any(|c| is_missing(&cells[c.index])) {
            left_out.push(n);
            continue;
        }
        for (c, out) in wanted.iter().zip(data.iter_mut()) {
            out.push(cell_value(&cells[c.index], c, delim, n, &mut stamps)?);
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
    Ok(Rows {
        data,
        lines: line_nos,
        left_out,
        stamps,
    })
}

/// The number of one cell of wanted column `c` at file line `n`: finite and within its role's
/// limit; a time cell may also be a date-time or a time of day (`stamps` says which were seen).
fn cell_value(
    cell: &str,
    c: &Col,
    delim: crate::text_table::Delimiter,
    n: usize,
    stamps: &mut Stamps,
) -> Result<f64, ReadError> {
    let v = number(cell, delim)
        .filter(|v| v.is_finite())
        .or_else(|| {
            if c.role != Role::Time {
                return None;
            }
            let s = iso_seconds(cell).or_else(|| {
                let s = clock_seconds(cell)?;
                stamps.of_day = true;
                Some(s)
            })?;
            stamps.dated = true;
            Some(s / c.factor)
        })
        .ok_or_else(|| {
            at(
                n,
                Some(&c.name),
                format!(
                    "expected a finite number{}, got `{}`",
                    if c.role == Role::Time {
                        " or an ISO 8601 date-time or time of day (2024-05-01T12:00:00.25Z, 12:00:00.25)"
                    } else {
                        ""
                    },
                    quote(cell)
                ),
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
    Ok(v)
}

/// Each row's time, s from the log's own origin (split stamps joined, a unit inferred for bare
/// epoch stamps, absolute times and date-times made relative to the first row, times of day
/// carried past midnight), checked to increase and to stay within a log's span; the path's
/// points with their times and no position yet.
pub(super) fn times(
    wanted: &[Col],
    data: &[Vec<f64>],
    split_stamp: bool,
    stamps: Stamps,
    header_line: usize,
    line_nos: &[usize],
    notes: &mut Vec<String>,
) -> Result<Vec<PathPoint>, ReadError> {
    let col = |r: Role| col_of(wanted, r);
    let dated = stamps.dated;
    let mut t_raw: Vec<f64> = if split_stamp {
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
    if stamps.of_day {
        let days = past_midnight(&mut t_raw);
        if days > 0 {
            notes.push(format!(
                "times of day pass midnight {}: read as the next day's",
                crate::text_table::count(days, "time")
            ));
        }
    }
    // absolute times (epoch stamps: over 1e8 s, three years) are made relative to the first
    // row; times on a clock of their own are kept (a log may start at 2 s)
    let t0 = if t_raw[0].abs() > 1e8 || dated {
        t_raw[0]
    } else {
        0.0
    };
    // (date-times and times of day say so in their own note)
    if t0 != 0.0 && !dated {
        notes.push(format!(
            "absolute times (from {t0:.3} s since the epoch) made relative to the first row"
        ));
    }
    let mut path: Vec<PathPoint> = Vec::with_capacity(t_raw.len());
    // the column a time error names
    let time_name = wanted
        .iter()
        .find(|c| matches!(c.role, Role::Time | Role::StampSec))
        .map(|c| c.name.as_str());
    for (i, &t) in t_raw.iter().enumerate() {
        let rel = t - t0;
        if i > 0 && rel <= path[i - 1usize][0] {
            return Err(at(
                line_nos[i],
                time_name,
                format!(
                    "time {rel} s is not after the previous row's {} s (times must increase)",
                    path[i - 1usize][0]
                ),
            ));
        }
        if rel.abs() > MAX_LOG_S {
            return Err(at(
                line_nos[i],
                time_name,
                format!("time {rel} s is out of range: a log spans at most {MAX_LOG_S:e} s from its first row"),
            ));
        }
        path.push([rel, 0.0, 0.0]);
    }
    Ok(path)
}

/// Times of day (s since midnight) carried past midnight: where one falls back by more than
/// half a day from the row before, the log has gone on into the next day and a day is added
/// from that row on (a smaller step back stays one, refused as times that do not increase).
/// Returns how many midnights were passed.
fn past_midnight(t: &mut [f64]) -> usize {
    let (mut days, mut added) = (0, 0.0);
    for i in 1..t.len() {
        if t[i] + added < t[i - 1] - HALF_DAY_S {
            days += 1;
            added += 2.0 * HALF_DAY_S;
        }
        t[i] += added;
    }
    days
}

/// The heading of every row, unwrapped: from a psi column, or from the orientation quaternion
/// (or its z and w alone); `None` when the log has neither.
pub(super) fn heading(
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

/// GPS fixes, checked to be positions on Earth, projected to east (x) and north (y) about the
/// first fix, with a note of the projection and its error over the log's extent.
pub(super) fn gps_positions(
    wanted: &[Col],
    data: &[Vec<f64>],
    line_nos: &[usize],
    header_line: usize,
    path: &mut [PathPoint],
    notes: &mut Vec<String>,
) -> Result<(), ReadError> {
    let (Some(la), Some(lo)) = (
        col_of(wanted, Role::Lat).map(|k| &data[k]),
        col_of(wanted, Role::Lon).map(|k| &data[k]),
    ) else {
        return Err(at(header_line, None, "no latitude or longitude".into()));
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
    Ok(())
}
