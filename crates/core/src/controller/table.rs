//! The characterisation table: a full Ch2 x Ch4 grid of steady responses, with CSV text in and out.

use alloc::{format, string::String, vec::Vec};
use core::fmt::Write;

use crate::{error::SimError, kinematics::curvature_1_m};

/// The steady response to one pair of bytes.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CharPoint {
    /// Channel 2 byte.
    pub ch2: f64,
    /// Channel 4 byte.
    pub ch4: f64,
    /// Steady speed of the centre of gravity, in m/s.
    pub speed_m_s: f64,
    /// Steady turning radius, in m: positive turning right, infinite going straight.
    pub radius_m: f64,
    /// Steady left sprocket speed, in rad/s (NaN where a measured table lacks it).
    pub omega_l_rad_s: f64,
    /// Steady right sprocket speed, in rad/s (NaN where a measured table lacks it).
    pub omega_r_rad_s: f64,
}

/// A full grid: every Ch2 value with every Ch4 value.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CharTable {
    ch2: Vec<f64>,
    ch4: Vec<f64>,
    /// Row-major: index `i * ch4.len() + j` for `ch2[i]`, `ch4[j]`.
    points: Vec<CharPoint>,
}

fn input(what: String) -> SimError {
    SimError::Input { what }
}

fn sorted_unique(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// The CSV header [`CharTable::to_csv`] writes.
pub const TABLE_HEADER: &str = "ch2,ch4,v,rho,w_l,w_r";

impl CharTable {
    /// Build from points in any order; they must form a full grid of at least 2 x 2 with finite
    /// bytes and speeds and a non-NaN radius.
    pub fn from_points(points: Vec<CharPoint>) -> Result<Self, SimError> {
        check_points(&points)?;
        let ch2 = sorted_unique(points.iter().map(|p| p.ch2).collect());
        let ch4 = sorted_unique(points.iter().map(|p| p.ch4).collect());
        // a full grid has exactly ch2 x ch4 points: check before allocating it (points on a
        // diagonal would otherwise ask for n^2 cells)
        if ch2.len().saturating_mul(ch4.len()) != points.len() {
            return Err(input(format!(
                "table is not a full Ch2 x Ch4 grid: {} points, but {} Ch2 and {} Ch4 values need {}",
                points.len(),
                ch2.len(),
                ch4.len(),
                ch2.len().saturating_mul(ch4.len())
            )));
        }
        if ch2.len() < 2 || ch4.len() < 2 {
            return Err(input(format!(
                "table needs at least 2 Ch2 and 2 Ch4 values, has {} and {}",
                ch2.len(),
                ch4.len()
            )));
        }
        let points = full_grid(&points, &ch2, &ch4)?;
        Ok(Self { ch2, ch4, points })
    }

    /// The Ch2 values, ascending.
    pub fn ch2_values(&self) -> &[f64] {
        &self.ch2
    }

    /// The Ch4 values, ascending.
    pub fn ch4_values(&self) -> &[f64] {
        &self.ch4
    }

    /// All points, row-major by Ch2 then Ch4.
    pub fn points(&self) -> &[CharPoint] {
        &self.points
    }

    /// The point at grid indices `(i, j)`.
    pub fn at(&self, i: usize, j: usize) -> &CharPoint {
        &self.points[i * self.ch4.len() + j]
    }

    /// Whether cell column `j` splits along the diagonal from `(i, j)` to `(i+1, j+1)`; the lower
    /// half of the Ch4 columns uses the other diagonal, so a grid symmetric about Ch4 neutral is
    /// triangulated symmetrically and left and right turns are interpolated alike.
    fn rising_diagonal(&self, j: usize) -> bool {
        2 * j + 1 >= self.ch4.len() - 1
    }

    /// The two triangles of every grid cell, as grid index triples (see `rising_diagonal`).
    pub fn triangles(&self) -> impl Iterator<Item = [(usize, usize); 3]> + '_ {
        let (n2, n4) = (self.ch2.len(), self.ch4.len());
        (0..n2 - 1).flat_map(move |i| {
            (0..n4 - 1).flat_map(move |j| {
                if self.rising_diagonal(j) {
                    [
                        [(i, j), (i + 1, j), (i + 1, j + 1)],
                        [(i, j), (i + 1, j + 1), (i, j + 1)],
                    ]
                } else {
                    [
                        [(i, j), (i + 1, j), (i, j + 1)],
                        [(i + 1, j), (i + 1, j + 1), (i, j + 1)],
                    ]
                }
            })
        })
    }

    /// The forward model: speed and radius predicted for bytes `(ch2, ch4)` by linear interpolation
    /// on the same triangles the inverse uses (so inverse then forward returns the request).
    /// Interpolates speed and curvature `1 / rho` (finite at Ch4 neutral); `None` outside the grid.
    pub fn forward(&self, ch2: f64, ch4: f64) -> Option<(f64, f64)> {
        let (c2, c4) = (&self.ch2, &self.ch4);
        if !(ch2 >= c2[0] && ch2 <= c2[c2.len() - 1] && ch4 >= c4[0] && ch4 <= c4[c4.len() - 1]) {
            return None;
        }
        let i = (c2.partition_point(|&c| c <= ch2).max(1) - 1).min(c2.len() - 2);
        let j = (c4.partition_point(|&c| c <= ch4).max(1) - 1).min(c4.len() - 2);
        let sx = (ch2 - c2[i]) / (c2[i + 1] - c2[i]);
        let sy = (ch4 - c4[j]) / (c4[j + 1] - c4[j]);
        let (p00, p10, p11, p01) = (
            self.at(i, j),
            self.at(i + 1, j),
            self.at(i + 1, j + 1),
            self.at(i, j + 1),
        );
        // barycentric weights on the cell's triangle containing (sx, sy)
        let (w, pts) = if self.rising_diagonal(j) {
            if sx >= sy {
                ([1.0 - sx, sx - sy, sy], [p00, p10, p11])
            } else {
                ([1.0 - sy, sx, sy - sx], [p00, p11, p01])
            }
        } else if sx + sy <= 1.0 {
            ([1.0 - sx - sy, sx, sy], [p00, p10, p01])
        } else {
            ([1.0 - sy, sx + sy - 1.0, 1.0 - sx], [p10, p11, p01])
        };
        let v: f64 = (0..3).map(|k| w[k] * pts[k].speed_m_s).sum();
        let kappa: f64 = (0..3).map(|k| w[k] * curvature_1_m(pts[k].radius_m)).sum();
        let radius = if kappa == 0.0 {
            f64::INFINITY
        } else {
            1.0 / kappa
        };
        Some((v, radius))
    }

    /// CSV text with the header [`TABLE_HEADER`]; `inf` for a straight line's radius, an empty
    /// cell for a sprocket speed the table does not have.
    pub fn to_csv(&self) -> String {
        let mut s = String::from(TABLE_HEADER);
        s.push('\n');
        let opt = |v: f64| {
            if v.is_finite() {
                alloc::format!("{v}")
            } else {
                String::new()
            }
        };
        for p in &self.points {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{}",
                p.ch2,
                p.ch4,
                p.speed_m_s,
                p.radius_m,
                opt(p.omega_l_rad_s),
                opt(p.omega_r_rad_s)
            );
        }
        s
    }

    /// Parse CSV text: a header naming at least `ch2, ch4, v, rho` (`w_l, w_r` optional, any
    /// order; `speed` accepted for `v`, `radius` for `rho`), rows of as many cells as the header,
    /// `#` comments (the delimited-text rules of [`crate::text_table`]). At most
    /// [`MAX_TABLE_POINTS`] points. Errors name the file line and the column.
    pub fn from_csv(text: &str) -> Result<Self, SimError> {
        use crate::text_table::{data_lines, detect_delimiter, quote, split};
        let mut lines = data_lines(text);
        let header = lines.next().ok_or_else(|| input("table is empty".into()))?;
        crate::text_table::check_header(&header)
            .map_err(|e| input(format!("table line {}: {e}", header.number)))?;
        let delim = detect_delimiter(header.text);
        let mut cells = Vec::new();
        split(header.text, delim, &mut cells)
            .map_err(|e| input(format!("table line {}: {e}", header.number)))?;
        let names: Vec<String> = cells
            .iter()
            .map(|h| crate::measurement::columns::name_and_unit(h).0)
            .collect();
        for (a, n) in names.iter().enumerate() {
            if let Some(b) = names[a + 1..].iter().position(|m| m == n) {
                return Err(input(format!(
                    "table line {}: columns {} and {} are both `{}`: rename one",
                    header.number,
                    a + 1,
                    a + b + 2,
                    quote(n)
                )));
            }
        }
        let find = |alias: &[&str]| names.iter().position(|n| alias.contains(&n.as_str()));
        let hline = header.number;
        let col = |alias: &[&str], name: &str| {
            find(alias).ok_or_else(|| {
                input(format!(
                    "table line {hline}: no `{name}` column in the header (`{}`)",
                    quote(header.text)
                ))
            })
        };
        let cols = TableColumns {
            ch2: col(&["ch2"], "ch2")?,
            ch4: col(&["ch4"], "ch4")?,
            v: col(&["v", "speed"], "v")?,
            rho: col(&["rho", "radius"], "rho")?,
            omega_l: find(&["w_l", "omega_l"]),
            omega_r: find(&["w_r", "omega_r"]),
        };
        let mut points = Vec::new();
        for line in lines {
            let n = line.number;
            if points.len() >= MAX_TABLE_POINTS {
                return Err(input(format!(
                    "table line {n}: more than {MAX_TABLE_POINTS} points, the most a table may have"
                )));
            }
            split(line.text, delim, &mut cells)
                .map_err(|e| input(format!("table line {n}: {e}")))?;
            if cells.len() != names.len() {
                return Err(input(format!(
                    "table line {n}: {} cells, but the header has {} columns{}",
                    cells.len(),
                    names.len(),
                    if delim == crate::text_table::Delimiter::Comma && !line.text.contains('.') {
                        " (a decimal comma? write 0.5, not 0,5)"
                    } else {
                        ""
                    }
                )));
            }
            points.push(row_point(&cells, &names, delim, n, &cols)?);
        }
        Self::from_points(points)
    }
}

/// Where a characterisation table's columns are (the sprocket speeds optional).
struct TableColumns {
    ch2: usize,
    ch4: usize,
    v: usize,
    rho: usize,
    omega_l: Option<usize>,
    omega_r: Option<usize>,
}

/// One row's point: the bytes (each a byte), the speed finite, the radius any number (infinite:
/// straight) and the optional sprocket speeds (an empty cell: not measured); errors name the
/// line `n` and the column.
fn row_point(
    cells: &[alloc::borrow::Cow<'_, str>],
    names: &[String],
    delim: crate::text_table::Delimiter,
    n: usize,
    cols: &TableColumns,
) -> Result<CharPoint, SimError> {
    use crate::text_table::{number, quote};
    let get = |c: usize| -> Result<f64, SimError> {
        let cell = &cells[c];
        number(cell, delim).ok_or_else(|| {
            input(format!(
                "table line {n}, column `{}`: expected a number, got `{}`",
                quote(&names[c]),
                quote(cell)
            ))
        })
    };
    let byte = |c: usize| -> Result<f64, SimError> {
        let v = get(c)?;
        match crate::input_keys::not_a_byte(&names[c], v) {
            None => Ok(v),
            Some(e) => Err(input(format!("table line {n}, column `{}`: {e}", names[c]))),
        }
    };
    let finite = |c: usize| -> Result<f64, SimError> {
        let v = get(c)?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(input(format!(
                "table line {n}, column `{}`: expected a finite number",
                names[c]
            )))
        }
    };
    // optional sprocket speeds: an empty cell is "not measured"
    let opt = |c: Option<usize>| match c {
        Some(c) if !cells[c].trim().is_empty() => finite(c),
        _ => Ok(f64::NAN),
    };
    Ok(CharPoint {
        ch2: byte(cols.ch2)?,
        ch4: byte(cols.ch4)?,
        speed_m_s: finite(cols.v)?,
        radius_m: get(cols.rho)?,
        omega_l_rad_s: opt(cols.omega_l)?,
        omega_r_rad_s: opt(cols.omega_r)?,
    })
}

/// The most points a characterisation table may have (a 64 x 64 grid).
pub const MAX_TABLE_POINTS: usize = 4096;

/// Every point's bytes and speed finite and its radius a number other than 0, a span of speeds
/// and of curvatures (a table without one cannot be inverted: every request would divide by its
/// zero span), and at most [`MAX_TABLE_POINTS`] points.
fn check_points(points: &[CharPoint]) -> Result<(), SimError> {
    for (k, p) in points.iter().enumerate() {
        if !(p.ch2.is_finite() && p.ch4.is_finite() && p.speed_m_s.is_finite())
            || p.radius_m.is_nan()
        {
            return Err(input(format!(
                "table point {}: bytes and speed must be finite numbers",
                k + 1
            )));
        }
    }
    for (k, p) in points.iter().enumerate() {
        if p.radius_m == 0.0 {
            return Err(input(format!(
                "table point {} (ch2 = {}, ch4 = {}): a radius of 0 m has no curvature to look up (a pivot turn has a small radius; inf is straight)",
                k + 1,
                p.ch2,
                p.ch4
            )));
        }
    }
    // a table that spans no speed or no turning cannot be inverted: every request would
    // divide by its zero span
    let span = |f: &dyn Fn(&CharPoint) -> f64| {
        let (lo, hi) = points
            .iter()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        hi - lo
    };
    if !points.is_empty() && span(&|p| p.speed_m_s) <= 0.0 {
        return Err(input(format!(
            "table's speeds are all {} m/s: it spans no speed, so no request can be looked up",
            points[0].speed_m_s
        )));
    }
    if !points.is_empty() && span(&|p| crate::kinematics::curvature_1_m(p.radius_m)) <= 0.0 {
        return Err(input(
            "table's radii are all the same: it spans no turning, so no request can be looked up"
                .into(),
        ));
    }
    if points.len() > MAX_TABLE_POINTS {
        return Err(input(format!(
            "table has {} points, more than the {MAX_TABLE_POINTS} a table may have",
            points.len()
        )));
    }
    Ok(())
}

/// The points in grid order (Ch2 major, both ascending), each `(ch2, ch4)` of the grid once.
fn full_grid(points: &[CharPoint], ch2: &[f64], ch4: &[f64]) -> Result<Vec<CharPoint>, SimError> {
    let mut grid: Vec<Option<CharPoint>> = alloc::vec![None; ch2.len() * ch4.len()];
    for p in points {
        let i = ch2.partition_point(|&c| c < p.ch2);
        let j = ch4.partition_point(|&c| c < p.ch4);
        let slot = &mut grid[i * ch4.len() + j];
        if slot.is_some() {
            return Err(input(format!(
                "table has (ch2 = {}, ch4 = {}) twice",
                p.ch2, p.ch4
            )));
        }
        *slot = Some(*p);
    }
    let mut out = Vec::with_capacity(grid.len());
    for (k, g) in grid.into_iter().enumerate() {
        match g {
            Some(p) => out.push(p),
            None => {
                return Err(input(format!(
                    "table is not a full Ch2 x Ch4 grid: (ch2 = {}, ch4 = {}) is missing",
                    ch2[k / ch4.len()],
                    ch4[k % ch4.len()]
                )))
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::string::ToString;

    fn p(ch2: f64, ch4: f64, v: f64, rho: f64) -> CharPoint {
        CharPoint {
            ch2,
            ch4,
            speed_m_s: v,
            radius_m: rho,
            omega_l_rad_s: f64::NAN,
            omega_r_rad_s: f64::NAN,
        }
    }

    #[test]
    fn grid_checks_and_csv_round_trip() {
        let pts = alloc::vec![
            p(150.0, 100.0, 0.2, -1.0),
            p(150.0, 128.0, 0.2, f64::INFINITY),
            p(200.0, 100.0, 0.6, -2.0),
            p(200.0, 128.0, 0.6, f64::INFINITY),
        ];
        let t = CharTable::from_points(pts.clone()).unwrap();
        let back = CharTable::from_csv(&t.to_csv()).unwrap();
        assert_eq!(back.ch2_values(), t.ch2_values());
        assert_eq!(back.at(1, 0).radius_m, -2.0);
        assert!(back.at(1, 1).radius_m.is_infinite());
        assert!(CharTable::from_points(pts[..3].to_vec())
            .unwrap_err()
            .to_string()
            .contains("not a full Ch2 x Ch4 grid"));
        // 4 points with a repeated one: the count fits, the grid does not
        let mut rep = pts.clone();
        rep[3] = rep[0];
        assert!(CharTable::from_points(rep).is_err());
        // points on a diagonal: refused before any n^2 allocation
        let diag: Vec<CharPoint> = (0..4000)
            .map(|k| p(k as f64 * 0.06, k as f64 * 0.06, 0.1, 1.0))
            .collect();
        assert!(CharTable::from_points(diag).is_err());
        let e = CharTable::from_csv("ch2,ch4,v,rho\n-300,100,0.2,-1\n").unwrap_err();
        assert!(e.to_string().contains("not a byte"), "{e}");
        let e = CharTable::from_csv("ch2,ch4,v,rho\n150,100,0,5,-1\n").unwrap_err();
        assert!(e.to_string().contains("line 2: 5 cells"), "{e}");
        let e =
            CharTable::from_csv("ch2,ch4,v,rho\n150,100,0.2,-1\n150,128,oops,inf\n").unwrap_err();
        assert!(e.to_string().contains("line 3, column `v`"), "{e}");
        let e = CharTable::from_csv("ch2,v,rho\n").unwrap_err();
        assert!(e.to_string().contains("`ch4`"), "{e}");
    }

    #[test]
    fn forward_is_exact_at_nodes_and_linear_between() {
        let t = CharTable::from_points(alloc::vec![
            p(150.0, 100.0, 0.2, -1.0),
            p(150.0, 128.0, 0.2, f64::INFINITY),
            p(200.0, 100.0, 0.6, -2.0),
            p(200.0, 128.0, 0.6, f64::INFINITY),
        ])
        .unwrap();
        assert_eq!(t.forward(200.0, 100.0), Some((0.6, -2.0)));
        assert_eq!(t.forward(150.0, 128.0).unwrap().1, f64::INFINITY);
        let (v, rho) = t.forward(175.0, 100.0).unwrap();
        assert!((v - 0.4).abs() < 1e-12);
        // curvature is linear: (-1 + -0.5) / 2 = -0.75 -> rho = -1.333
        assert!((1.0 / rho + 0.75).abs() < 1e-12);
        assert_eq!(t.forward(140.0, 110.0), None);
    }
}
