//! A small reader for numeric CSV text (no files: the caller reads them): a header row, then rows
//! of numbers. Comma, semicolon or tab delimited (detected from the header), `#` comments and blank
//! lines skipped, columns found by name with common aliases and unit suffixes (`t_s`, `x [m]`,
//! `time (s)`, `psi_deg`). Every error names the line and the column.

use alloc::{format, string::String, vec::Vec};

use crate::{
    error::SimError,
    measurement::columns::name_and_unit,
    text_table::{data_lines, detect_delimiter, number, quote, split},
};

/// The most data rows [`NumericCsv::parse`] takes (tables and schedules).
pub const MAX_ROWS: usize = 10_000_000;

/// A parsed numeric table.
#[derive(Clone, Debug, PartialEq)]
pub struct NumericCsv {
    /// Header names, normalised (lower case, unit removed).
    pub names: Vec<String>,
    /// Units found in the header (`s`, `m`, `deg`, ...), empty where none.
    pub units: Vec<String>,
    /// Rows of values, each as long as `names`.
    pub rows: Vec<Vec<f64>>,
    /// The 1-based line number of each row in the text.
    pub lines: Vec<usize>,
}

impl NumericCsv {
    /// Parse `text` (at most [`MAX_ROWS`] rows).
    pub fn parse(text: &str) -> Result<Self, SimError> {
        Self::parse_limited(text, MAX_ROWS)
    }

    /// Parse `text`, refusing more than `max_rows` data rows (the bound is in the message).
    pub fn parse_limited(text: &str, max_rows: usize) -> Result<Self, SimError> {
        let err = |what: String| SimError::Input { what };
        let mut lines = data_lines(text);
        let header = lines.next().ok_or_else(|| {
            err("the file is empty: expected a header row such as `t,x,y`".into())
        })?;
        crate::text_table::check_header(&header)
            .map_err(|e| err(format!("line {}: {e}", header.number)))?;
        let delim = detect_delimiter(header.text);
        let mut cells = Vec::new();
        split(header.text, delim, &mut cells)
            .map_err(|e| err(format!("line {}: {e}", header.number)))?;
        let (names, units): (Vec<String>, Vec<String>) =
            cells.iter().map(|c| name_and_unit(c)).unzip();
        if names.iter().any(|n| n.parse::<f64>().is_ok()) {
            return Err(err(format!(
                "line {}: expected a header row of column names, found numbers: `{}`",
                header.number,
                quote(header.text)
            )));
        }
        let mut rows = Vec::new();
        let mut nums = Vec::new();
        for line in lines {
            let n = line.number;
            if rows.len() >= max_rows {
                return Err(err(format!(
                    "line {n}: more than {max_rows} data rows, the most this reader takes"
                )));
            }
            split(line.text, delim, &mut cells).map_err(|e| err(format!("line {n}: {e}")))?;
            if cells.len() != names.len() {
                return Err(err(format!(
                    "line {n}: {} values, but the header has {} columns",
                    cells.len(),
                    names.len()
                )));
            }
            let mut row = Vec::with_capacity(cells.len());
            for (k, cell) in cells.iter().enumerate() {
                match number(cell, delim) {
                    Some(v) if v.is_finite() => row.push(v),
                    _ => {
                        return Err(err(format!(
                            "line {n}, column {} (`{}`): expected a finite number, got `{}`",
                            k + 1,
                            quote(&names[k]),
                            quote(cell)
                        )))
                    }
                }
            }
            rows.push(row);
            nums.push(n);
        }
        // two columns of one name must say the same: which one a reader took would be a guess
        for a in 0..names.len() {
            for b in a + 1..names.len() {
                if names[a].is_empty() || names[a] != names[b] {
                    continue;
                }
                if let Some((row, line)) = rows.iter().zip(&nums).find(|(r, _)| r[a] != r[b]) {
                    return Err(err(format!(
                        "line {line}: columns {} and {} are both `{}` but hold different values ({} and {}): rename one",
                        a + 1,
                        b + 1,
                        quote(&names[a]),
                        row[a],
                        row[b]
                    )));
                }
            }
        }
        Ok(Self {
            names,
            units,
            rows,
            lines: nums,
        })
    }

    /// The first column whose name is one of `aliases`.
    pub fn column(&self, aliases: &[&str]) -> Option<usize> {
        self.names
            .iter()
            .position(|n| aliases.contains(&n.as_str()))
    }

    /// Like [`NumericCsv::column`], or an error naming the column that is needed.
    pub fn require(&self, aliases: &[&str], what: &str) -> Result<usize, SimError> {
        self.column(aliases).ok_or_else(|| SimError::Input {
            what: format!(
                "no `{}` column ({what}); the header has: {}",
                aliases[0],
                quote(&self.names.join(", "))
            ),
        })
    }

    /// Column `c` of every row.
    pub fn values(&self, c: usize) -> Vec<f64> {
        self.rows.iter().map(|r| r[c]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::string::ToString;

    #[test]
    fn delimiters_units_comments() {
        let c = NumericCsv::parse(
            "# log\ntime (s);X [m];y_m;psi_deg;w_l\n0;0;0;0;1\n\n0.1;0,5;1;2;3\n",
        )
        .unwrap();
        assert_eq!(c.rows[1][1], 0.5, "a decimal comma in a semicolon file");
        assert_eq!(c.lines, [3, 5]);
        let e = NumericCsv::parse("t,x\n0,1\n0.1,abc\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 3, column 2 (`x`)") && e.contains("`abc`"),
            "{e}"
        );
        let c = NumericCsv::parse("time (s)\tX [m]\ty_m\tpsi_deg\tw_l\n0\t0\t0\t0\t1\n").unwrap();
        assert_eq!(c.names, ["time", "x", "y", "psi", "w_l"]);
        assert_eq!(c.units, ["s", "m", "m", "deg", ""]);
        assert_eq!(c.column(&["t", "time"]), Some(0));
        assert!(c
            .require(&["ch2"], "throttle byte")
            .unwrap_err()
            .to_string()
            .contains("`ch2`"));
    }

    #[test]
    fn ragged_rows_and_empty_files_are_errors() {
        assert!(NumericCsv::parse("").is_err());
        assert!(NumericCsv::parse("1,2\n3,4\n")
            .unwrap_err()
            .to_string()
            .contains("header"));
        let e = NumericCsv::parse("t,x\n0,1,2\n").unwrap_err().to_string();
        assert!(e.contains("line 2: 3 values"), "{e}");
        assert!(NumericCsv::parse("t,x\n0,nan\n").is_err());
    }
}
