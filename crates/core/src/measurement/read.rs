//! The reader of measured logs: the header and its columns, then the rows (`rows.rs`), each one
//! step of [`read`].

use alloc::{borrow::Cow, format, string::String, vec::Vec};

use super::{
    columns::{factor, name_and_unit, parse_unit, role_of, ColumnChoice, Role, Unit, ROLES},
    Layout, Measurement, ReadError, SpeedKind,
};
use crate::text_table::{data_lines, detect_delimiter, quote, split, Delimiter, Line};
use rows::{gps_positions, heading, parse_rows, times};

mod date_time;
mod rows;

pub(super) fn at(line: usize, column: Option<&str>, what: String) -> ReadError {
    ReadError::At {
        line,
        column: column.map(String::from),
        what,
    }
}

/// One recognised column: its index, role, name and SI factor.
#[derive(Clone, Debug)]
pub(super) struct Col {
    index: usize,
    role: Role,
    name: String,
    factor: f64,
    unit: String,
}

/// The position among the wanted columns of the column of role `r`.
pub(super) fn col_of(wanted: &[Col], r: Role) -> Option<usize> {
    wanted.iter().position(|c| c.role == r)
}

/// Read a measured log (see the module docs). `choice` names columns the names alone do not
/// give away.
pub fn read(text: &str, choice: &ColumnChoice) -> Result<Measurement, ReadError> {
    let mut lines = data_lines(text);
    let (header, delim, raw) = header_of(&mut lines)?;
    let chosen = choose_columns(&raw, choice, header.number)?;
    let wanted = &chosen.wanted;
    let twins = twin_columns(wanted, &raw, choice);
    // the rows: only the wanted columns are parsed
    let mut cells: Vec<Cow<str>> = Vec::new();
    let rows::Rows {
        data,
        lines: line_nos,
        left_out,
        stamps,
    } = parse_rows(lines, delim, &raw, wanted, &twins, &mut cells)?;
    if line_nos.is_empty() {
        let what = if left_out.is_empty() {
            "the header has no data rows after it".into()
        } else {
            "every data row has a missing value (empty or NaN) in a column that is read".into()
        };
        return Err(at(header.number, None, what));
    }
    let mut notes = Vec::new();
    notes.extend(left_out_note(&left_out));
    if stamps.dated {
        let name = col_of(wanted, Role::Time).map_or("", |k| wanted[k].name.as_str());
        notes.push(format!(
            "time column `{}` read as ISO 8601 date-times or times of day (UTC where no offset is given), made relative to the first row",
            quote(name)
        ));
    }
    // time: split stamps, units, absolute -> relative
    let mut path = times(
        wanted,
        &data,
        chosen.split_stamp,
        stamps,
        header.number,
        &line_nos,
        &mut notes,
    )?;
    if chosen.layout == Layout::Gps {
        gps_positions(
            wanted,
            &data,
            &line_nos,
            header.number,
            &mut path,
            &mut notes,
        )?;
    } else {
        for (role, j) in [(Role::X, 1), (Role::Y, 2)] {
            let k =
                col_of(wanted, role).ok_or_else(|| at(header.number, None, "no x or y".into()))?;
            let f = wanted[k].factor;
            for (p, v) in path.iter_mut().zip(&data[k]) {
                p[j] = v * f;
            }
        }
    }
    // heading: a psi column, or the quaternion; unwrapped
    let psi = heading(wanted, &data, path.len(), &mut notes);
    let scaled = |r: Role| {
        col_of(wanted, r).map(|k| {
            let f = wanted[k].factor;
            data[k].iter().map(|v| v * f).collect::<Vec<f64>>()
        })
    };
    let pair = |l: Role, r: Role| match (scaled(l), scaled(r)) {
        (Some(l), Some(r)) => Some((l, r)),
        _ => None,
    };
    let omega_kind = speed_kind(wanted, Role::OmegaL, Role::OmegaR, header.number)?;
    let commanded_kind = speed_kind(wanted, Role::CmdL, Role::CmdR, header.number)?;
    for (kind, what) in [(omega_kind, "w_l, w_r"), (commanded_kind, "cmd_l, cmd_r")] {
        if kind == SpeedKind::Surface {
            notes.push(format!(
                "{what} are surface speeds (m/s): a run is driven by them divided by its sprocket radius r"
            ));
        }
    }
    notes.insert(0, read_note(path.len(), chosen.layout, wanted));
    Ok(Measurement {
        path,
        psi,
        yaw_rate: scaled(Role::YawRate),
        omega: pair(Role::OmegaL, Role::OmegaR),
        omega_kind,
        commanded: pair(Role::CmdL, Role::CmdR),
        commanded_kind,
        lines: line_nos,
        left_out_lines: left_out,
        layout: chosen.layout,
        notes,
    })
}

/// How the left and right speed columns of roles `l` and `r` are given (by their units); both
/// must be angular or both surface speeds.
fn speed_kind(
    wanted: &[Col],
    l: Role,
    r: Role,
    header_line: usize,
) -> Result<SpeedKind, ReadError> {
    let kind = |role: Role| {
        col_of(wanted, role).map(|k| match parse_unit(&wanted[k].unit) {
            Some(Unit::Speed(_)) => SpeedKind::Surface,
            _ => SpeedKind::Angular,
        })
    };
    match (kind(l), kind(r)) {
        (Some(a), Some(b)) if a != b => {
            let (surface, angular): (Vec<&str>, Vec<&str>) = l
                .units()
                .iter()
                .partition(|u| matches!(parse_unit(u), Some(Unit::Speed(_))));
            Err(at(
                header_line,
                None,
                format!(
                    "{} and {} must both be angular speeds ({}) or both surface speeds ({})",
                    l.key(),
                    r.key(),
                    angular.join(", "),
                    surface.join(", ")
                ),
            ))
        }
        (Some(a), _) => Ok(a),
        _ => Ok(SpeedKind::Angular),
    }
}

/// The column names of a log's header as written (`x [cm]`), as [`read`] finds them: the
/// first line that is not blank or a comment. The error names the line where there is none.
/// (`text_table::header_names` gives them lower-cased, to tell kinds of table apart.)
pub fn column_names(text: &str) -> Result<Vec<String>, ReadError> {
    header_of(&mut data_lines(text)).map(|(_, _, names)| names)
}

/// What the reader says of the rows left out for a missing value, at file lines `lines`
/// (`None` when there are none).
pub fn left_out_note(lines: &[usize]) -> Option<String> {
    let first = lines.first()?;
    let n = lines.len();
    Some(if n == 1 {
        format!("1 row with a missing value (empty or NaN) left out: line {first}")
    } else {
        format!("{n} rows with a missing value (empty or NaN) left out, the first at line {first}")
    })
}

/// The header line (checked: not over-long, names rather than numbers), its delimiter and its
/// column names as written.
pub(super) fn header_of<'a>(
    lines: &mut impl Iterator<Item = Line<'a>>,
) -> Result<(Line<'a>, Delimiter, Vec<String>), ReadError> {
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
    Ok((header, delim, raw))
}

/// The columns a log is read from and what kind of log they make.
struct Chosen {
    /// The columns to parse, in role order.
    wanted: Vec<Col>,
    layout: Layout,
    /// Time in two columns (ROS 2's `sec` and `nanosec`).
    split_stamp: bool,
}

/// The columns of each role, the log's kind, and the roles a log needs and lacks.
fn choose_columns(
    raw: &[String],
    choice: &ColumnChoice,
    header_line: usize,
) -> Result<Chosen, ReadError> {
    // columns: the user's picks first, then by name
    let cols = find_columns(raw, choice, header_line)?;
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
            header: raw.to_vec(),
            line: header_line,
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
    Ok(Chosen {
        wanted,
        layout,
        split_stamp,
    })
}

/// Pairs of column indices (lower first) where a column read by name shares its name with
/// another: both must hold the same values.
fn twin_columns(wanted: &[Col], raw: &[String], choice: &ColumnChoice) -> Vec<(usize, usize)> {
    wanted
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
        .collect()
}

/// The first note: how many rows were read, as what, from which columns and units.
fn read_note(rows: usize, layout: Layout, wanted: &[Col]) -> String {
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
    format!(
        "{} read as {} from columns {}",
        crate::text_table::count(rows, "row"),
        match layout {
            Layout::Plain => "a plain log",
            Layout::RosOdometry => "a ROS odometry export",
            Layout::Gps => "GPS fixes",
        },
        used.join(", ")
    )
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
