//! A measured run (model.md section 6): a CSV with a header row, columns found by name (`t` or
//! `time` in s; `x`, `y` in m; optional `psi` in rad or deg, `w_l`, `w_r` in rad/s, `ch2`, `ch4`,
//! `v` in m/s), common aliases and unit suffixes, comma, semicolon or tab delimited, `#` comments.

use tracksim_core::{
    csv::NumericCsv,
    metrics::{rms_percentage_error, trajectory_error, PathPoint, TrajectoryError},
    Run,
};

/// A loaded measurement.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// Shown name (the file name).
    pub name: String,
    /// `[t, x, y]` sorted by time.
    pub path: Vec<PathPoint>,
    /// Heading, rad, where the file has it.
    pub psi: Option<Vec<f64>>,
    /// Left and right sprocket speeds, rad/s, where the file has them.
    pub omega: Option<(Vec<f64>, Vec<f64>)>,
}

/// Error figures of a prediction against a measurement.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct MeasuredError {
    /// Trajectory errors (time- and path-aligned).
    pub trajectory: Option<TrajectoryError>,
    /// RMS percentage error of the left and right sprocket speeds, where measured.
    pub omega_percent: Option<(f64, f64)>,
}

/// The message of a CSV error without the "invalid input" prefix.
fn message(e: tracksim_core::SimError) -> String {
    match e {
        tracksim_core::SimError::Input { what } => what,
        other => other.to_string(),
    }
}

fn unit_factor(unit: &str, column: &str, line: usize) -> Result<f64, String> {
    Ok(match unit {
        "" | "s" | "m" | "rad" | "rad_s" | "m_s" => 1.0,
        "ms" if column == "t" => 1e-3,
        "deg" => core::f64::consts::PI / 180.0,
        "mm" => 1e-3,
        "cm" => 1e-2,
        other => {
            return Err(format!(
                "line {line}, column `{column}`: unit `{other}` is not understood (use s, m, rad or deg)"
            ))
        }
    })
}

impl Measured {
    /// Parse CSV text. Errors name the line and column and what was expected.
    pub fn parse(name: &str, text: &str) -> Result<Self, String> {
        let c = NumericCsv::parse(text).map_err(message)?;
        let header_line = 1 + text
            .lines()
            .take_while(|l| l.trim().is_empty() || l.trim_start().starts_with('#'))
            .count();
        let col = |aliases: &[&str], what: &str| c.require(aliases, what).map_err(message);
        let t = col(&["t", "time"], "time in s")?;
        let x = col(&["x", "x_pos", "pos_x"], "x position in m")?;
        let y = col(&["y", "y_pos", "pos_y"], "y position in m")?;
        if c.rows.is_empty() {
            return Err(format!(
                "line {header_line}: the header has no data rows after it"
            ));
        }
        let f = |k: usize| unit_factor(&c.units[k], &c.names[k], header_line);
        let (ft, fx, fy) = (f(t)?, f(x)?, f(y)?);
        let mut path = Vec::with_capacity(c.rows.len());
        for (row, &line) in c.rows.iter().zip(&c.lines) {
            let p = [row[t] * ft, row[x] * fx, row[y] * fy];
            if p.iter().any(|v| !v.is_finite()) {
                return Err(format!("line {line}: t, x and y must be finite numbers"));
            }
            if let Some(last) = path.last() {
                let last: &PathPoint = last;
                if p[0] <= last[0] {
                    return Err(format!(
                        "line {line}, column `{}`: time {} s is not after the previous row's {} s",
                        c.names[t], p[0], last[0]
                    ));
                }
            }
            path.push(p);
        }
        let psi = match c.column(&["psi", "yaw", "heading"]) {
            Some(k) => {
                let fk = f(k)?;
                Some(c.values(k).into_iter().map(|v| v * fk).collect())
            }
            None => None,
        };
        let omega = match (c.column(&["w_l", "omega_l"]), c.column(&["w_r", "omega_r"])) {
            (Some(l), Some(r)) => Some((c.values(l), c.values(r))),
            _ => None,
        };
        Ok(Self {
            name: name.into(),
            path,
            psi,
            omega,
        })
    }

    /// Error figures of `run` against this measurement.
    pub fn error_against(&self, run: &Run) -> MeasuredError {
        let pred: Vec<PathPoint> = run.samples.iter().map(|s| [s.t, s.x, s.y]).collect();
        let omega_percent = self.omega.as_ref().map(|(ml, mr)| {
            let (mut pl, mut pr, mut al, mut ar) = (vec![], vec![], vec![], vec![]);
            for (k, p) in self.path.iter().enumerate() {
                if let Some(s) = nearest_sample(run, p[0]) {
                    pl.push(s.omega_l);
                    pr.push(s.omega_r);
                    al.push(ml[k]);
                    ar.push(mr[k]);
                }
            }
            (
                rms_percentage_error(&pl, &al, 1e-6).unwrap_or(f64::NAN),
                rms_percentage_error(&pr, &ar, 1e-6).unwrap_or(f64::NAN),
            )
        });
        MeasuredError {
            trajectory: trajectory_error(&pred, &self.path),
            omega_percent,
        }
    }
}

fn nearest_sample(run: &Run, t: f64) -> Option<&tracksim_core::Sample> {
    let s = &run.samples;
    if s.is_empty() || t < s[0].t || t > s[s.len() - 1].t {
        return None;
    }
    let k = s.partition_point(|x| x.t < t).min(s.len() - 1);
    Some(&s[k])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_aliases_units_and_reports_lines() {
        let m = Measured::parse(
            "a.csv",
            "# robot log\ntime_s;X [m];y (m);psi_deg\n0;0;0;0\n0,5;0.4;0;90\n",
        );
        assert!(m.unwrap_err().contains("line 4"));
        let m = Measured::parse(
            "a.csv",
            "time_s;X [m];y (m);psi_deg\n0;0;0;0\n0.5;0.4;0;90\n",
        )
        .unwrap();
        assert_eq!(m.path[1], [0.5, 0.4, 0.0]);
        assert!((m.psi.unwrap()[1] - core::f64::consts::FRAC_PI_2).abs() < 1e-12);
        let e = Measured::parse("b.csv", "t,x\n0,1\n").unwrap_err();
        assert!(e.contains("`y`"), "{e}");
        let e = Measured::parse("b.csv", "t,x,y\n0,0,0\n0,1,1\n").unwrap_err();
        assert!(e.contains("line 3") && e.contains("not after"), "{e}");
        let e = Measured::parse("b.csv", "t,x,y\n").unwrap_err();
        assert!(e.contains("no data rows"), "{e}");
    }
}
