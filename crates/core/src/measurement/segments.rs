//! Logs that hold many runs: each distinct value of one column (`--segment-by window`) is a run of
//! its own, read like a whole log ([`super::read`]) with its own time origin (its first row) and
//! the file's own line numbers in every error.

use alloc::{borrow::Cow, format, string::String, vec::Vec};

use super::{
    columns::{name_and_unit, ColumnChoice},
    read, Measurement, ReadError,
};
use crate::text_table::{data_lines, quote, split};

/// Column names that tell a log's runs apart (after [`name_and_unit`]'s normalisation): what a
/// segmented log is opened by unless the user picks another column.
pub const SEGMENT_NAMES: [&str; 10] = [
    "window",
    "segment",
    "run",
    "run_id",
    "episode",
    "trial",
    "lap",
    "experiment",
    "sequence",
    "bag",
];

/// The first header name that [`SEGMENT_NAMES`] knows, as written in the header.
pub fn segment_column(header: &[String]) -> Option<String> {
    header
        .iter()
        .find(|h| SEGMENT_NAMES.contains(&name_and_unit(h).0.as_str()))
        .map(|h| String::from(h.trim()))
}

/// The most segments one log may be split into.
pub const MAX_SEGMENTS: usize = 100_000;

/// One run of a segmented log.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// The segment column's value, as written in the file.
    pub id: String,
    /// Its rows, times from its first row.
    pub measurement: Measurement,
}

/// What the reader says of the rows left out for a missing value over all of a log's
/// segments, `logs` (how many, the first one's file line, how many segments had any); `None`
/// when there are none.
pub fn left_out_over<'a>(logs: impl IntoIterator<Item = &'a Measurement>) -> Option<String> {
    let (mut lines, mut with_gaps, mut n) = (Vec::new(), 0, 0);
    for m in logs {
        n += 1;
        if !m.left_out_lines.is_empty() {
            with_gaps += 1;
            lines.extend_from_slice(&m.left_out_lines);
        }
    }
    lines.sort_unstable();
    super::left_out_note(&lines).map(|note| format!("{note} ({with_gaps} of the {n} segments)"))
}

/// Split `text` by the values of `column` (named as in the header, case-insensitive, with or
/// without its unit) and read each part as a log. Segments come in the order their first rows
/// appear; the rows of one segment need not be contiguous.
pub fn read_segments(
    text: &str,
    choice: &ColumnChoice,
    column: &str,
) -> Result<Vec<Segment>, ReadError> {
    let at = |line: usize, what: String| ReadError::At {
        line,
        column: None,
        what,
    };
    let mut lines = data_lines(text);
    // the log's own header, read as the reader reads it
    let (header, delim, names) = super::read::header_of(&mut lines)?;
    let want = column.trim();
    let index = names
        .iter()
        .position(|h| {
            h.trim().eq_ignore_ascii_case(want) || name_and_unit(h).0 == want.to_ascii_lowercase()
        })
        .ok_or_else(|| {
            at(
                header.number,
                format!(
                    "the segment column `{}` is not in the header ({})",
                    quote(want),
                    quote(&names.join(", "))
                ),
            )
        })?;
    // each segment's rows: its text (the header first) and the file line of each of its lines
    let mut cells: Vec<Cow<str>> = Vec::new();
    let mut ids: Vec<String> = Vec::new();
    let mut parts: Vec<(String, Vec<usize>)> = Vec::new();
    for line in lines {
        split(line.text, delim, &mut cells).map_err(|e| at(line.number, e))?;
        let Some(cell) = cells.get(index) else {
            return Err(at(
                line.number,
                format!(
                    "{} cells, but the segment column `{}` is column {}",
                    cells.len(),
                    quote(want),
                    index + 1
                ),
            ));
        };
        let id = cell.trim();
        let k = match ids.iter().rposition(|i| i == id) {
            Some(k) => k,
            None => {
                if ids.len() >= MAX_SEGMENTS {
                    return Err(at(
                        line.number,
                        format!("more than {MAX_SEGMENTS} segments, the most a log may hold"),
                    ));
                }
                ids.push(String::from(id));
                parts.push((format!("{}\n", header.text), alloc::vec![header.number]));
                ids.len() - 1
            }
        };
        parts[k].0.push_str(line.text);
        parts[k].0.push('\n');
        parts[k].1.push(line.number);
    }
    if ids.is_empty() {
        return Err(at(
            header.number,
            "the header has no data rows after it".into(),
        ));
    }
    ids.into_iter()
        .zip(parts)
        .map(|(id, (part, file_lines))| read_segment(id, &part, &file_lines, choice))
        .collect()
}

/// One segment read from its own text `part` (the header, then its rows): errors and rows name
/// the file's lines (`file_lines[k - 1]` is the file line of the part's line `k`), and its clock
/// starts at its first row.
fn read_segment(
    id: String,
    part: &str,
    file_lines: &[usize],
    choice: &ColumnChoice,
) -> Result<Segment, ReadError> {
    let to_file = |l: usize| file_lines.get(l.wrapping_sub(1)).copied().unwrap_or(l);
    let mut m = read(part, choice).map_err(|e| match e {
        ReadError::At { line, column, what } => ReadError::At {
            line: to_file(line),
            column,
            what: format!("segment `{}`: {what}", quote(&id)),
        },
        ReadError::MissingColumns {
            missing,
            header,
            line,
        } => ReadError::MissingColumns {
            missing,
            header,
            line: to_file(line),
        },
    })?;
    for l in m.lines.iter_mut() {
        *l = to_file(*l);
    }
    // the note of rows left out names the file's lines too
    if let Some(local) = super::left_out_note(&m.left_out_lines) {
        for l in m.left_out_lines.iter_mut() {
            *l = to_file(*l);
        }
        if let (Some(k), Some(note)) = (
            m.notes.iter().position(|n| *n == local),
            super::left_out_note(&m.left_out_lines),
        ) {
            m.notes[k] = note;
        }
    }
    let t0 = m.path[0][0];
    if t0 != 0.0 {
        for p in m.path.iter_mut() {
            p[0] -= t0;
        }
    }
    Ok(Segment { id, measurement: m })
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::string::ToString;

    #[test]
    fn splits_by_value_keeps_file_lines_and_starts_each_at_zero() {
        let text = "# a comment\nrun,t,x,y\na,0,0,0\na,0.1,1,0\nb,5,0,0\nb,5.1,0,1\na,0.2,2,0\nb,5.2,0,2\n";
        let s = read_segments(text, &ColumnChoice::default(), "RUN").unwrap();
        assert_eq!(s.len(), 2);
        assert_eq!(s[0].id, "a");
        assert_eq!(s[0].measurement.lines, [3, 4, 7]);
        assert_eq!(s[1].measurement.lines, [5, 6, 8]);
        let t: Vec<f64> = s[1].measurement.path.iter().map(|p| p[0]).collect();
        assert!((t[2] - 0.2).abs() < 1e-12 && t[0] == 0.0, "{t:?}");
    }

    #[test]
    fn a_segment_column_is_found_by_name() {
        let h = |v: &[&str]| v.iter().map(|s| String::from(*s)).collect::<Vec<String>>();
        assert_eq!(
            segment_column(&h(&["Window", "t", "x"])),
            Some("Window".into())
        );
        assert_eq!(segment_column(&h(&["t", "x", "y"])), None);
    }

    #[test]
    fn errors_name_the_file_line_and_the_segment() {
        let text = "run,t,x,y\na,0,0,0\nb,0,0,0\na,1,zz,0\n";
        let e = read_segments(text, &ColumnChoice::default(), "run")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("line 4, column `x`: segment `a`"), "{e}");
        let e = read_segments(text, &ColumnChoice::default(), "lap")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("segment column `lap` is not in the header"),
            "{e}"
        );
    }
}
