//! Measured steady-state slip of a real tracked robot, and the model's prediction of it.
//!
//! A slip table holds rows of commanded sprocket speeds with the measured slip velocity of each
//! track `beta = r w - (u -/+ b w)` (m/s) and the side-slip angle `alpha = atan2(v, u)` at the
//! measurement's reference point (rad; reversing rows near pi, so angles are compared wrapped).
//! Its layout is the MAXXII data set's (`shared/data/maxxii-indoor/README.md`): columns
//! `omega_l, omega_r` (sprocket rad/s; `w_l, w_r` also accepted), `beta_l, beta_r`, `alpha`, found
//! by name. A table with motor speeds instead (`wheel_l, wheel_r`, the layout of the data set's
//! source) is read with them divided by the gear ratio `N`.

use alloc::{format, string::String, vec::Vec};

use crate::{config::Config, error::SimError, steady::steady_state};

/// One measured steady state.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SlipRow {
    /// Commanded left and right sprocket speeds, rad/s.
    pub omega_rad_s: [f64; 2],
    /// Measured slip velocities of the left and right track, m/s.
    pub beta_m_s: [f64; 2],
    /// Measured side-slip angle, rad.
    pub alpha_rad: f64,
    /// File line.
    pub line: usize,
}

/// A table of measured steady states.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SlipTable {
    /// The rows, in file order.
    pub rows: Vec<SlipRow>,
    /// Where the table gave motor speeds ([`MOTOR_SPEED_COLUMNS`]) instead of sprocket speeds,
    /// the gear ratio they were divided by.
    pub motor_gear_ratio: Option<f64>,
}

/// The columns of sprocket speeds (rad/s), left and right.
const SPROCKET_SPEED_COLUMNS: [&[&str]; 2] = [&["omega_l", "w_l"], &["omega_r", "w_r"]];

/// The columns of motor speeds (rad/s at the motor) a slip table may give instead of sprocket
/// speeds, left and right: the MAXXII source's `wheel_l`, `wheel_r`. (In a measured log the name
/// `wheel_l` is a wheel's own speed, [`crate::measurement::columns`]: a wheeled robot's wheel is
/// its sprocket; the slip table follows its data set's README, which reads them at the motor.)
pub const MOTOR_SPEED_COLUMNS: [&[&str]; 2] = [&["wheel_l", "motor_l"], &["wheel_r", "motor_r"]];

/// Rows whose commanded speed is below this do not count for the side-slip angle (it is
/// undefined at rest), in m/s (the data set's own threshold).
pub const ALPHA_MIN_SPEED_M_S: f64 = 0.05;

/// The most rows a slip table may have.
pub const MAX_ROWS: usize = 100_000;

impl SlipTable {
    /// Whether `text`'s header names a slip table's measured columns (`beta_l`, `beta_r`,
    /// `alpha`): how the app tells a slip table from a measured path.
    pub fn looks_like(text: &str) -> bool {
        let names = crate::text_table::header_names(text);
        ["beta_l", "beta_r", "alpha"]
            .iter()
            .all(|k| names.iter().any(|n| n == k))
    }

    /// Read CSV text (the delimited-text rules of [`crate::text_table`]). Sprocket speeds come
    /// from `omega_l, omega_r` (or `w_l, w_r`); a table with only motor speeds
    /// ([`MOTOR_SPEED_COLUMNS`]) has them divided by `gear_ratio` (motor turns per sprocket turn,
    /// the key `N`), which [`SlipTable::note`] then says.
    pub fn from_csv(text: &str, gear_ratio: f64) -> Result<Self, SimError> {
        let c = crate::csv::NumericCsv::parse_limited(text, MAX_ROWS)?;
        let sprocket = (
            c.column(SPROCKET_SPEED_COLUMNS[0]),
            c.column(SPROCKET_SPEED_COLUMNS[1]),
        );
        let motor = (
            c.column(MOTOR_SPEED_COLUMNS[0]),
            c.column(MOTOR_SPEED_COLUMNS[1]),
        );
        let ((l, r), divisor) = match (sprocket, motor) {
            ((Some(l), Some(r)), _) => ((l, r), None),
            ((None, None), (Some(l), Some(r))) if usable_gear_ratio(gear_ratio) => {
                ((l, r), Some(gear_ratio))
            }
            _ => (
                (
                    c.require(
                        SPROCKET_SPEED_COLUMNS[0],
                        "left sprocket speed in rad/s, or `wheel_l` at the motor",
                    )?,
                    c.require(
                        SPROCKET_SPEED_COLUMNS[1],
                        "right sprocket speed in rad/s, or `wheel_r` at the motor",
                    )?,
                ),
                None,
            ),
        };
        let (bl, br) = (
            c.require(&["beta_l"], "left slip velocity in m/s")?,
            c.require(&["beta_r"], "right slip velocity in m/s")?,
        );
        let a = c.require(&["alpha"], "side-slip angle in rad")?;
        let rows: Vec<SlipRow> = c
            .rows
            .iter()
            .zip(&c.lines)
            .map(|(row, &line)| SlipRow {
                omega_rad_s: [row[l], row[r]].map(|w| w / divisor.unwrap_or(1.0)),
                beta_m_s: [row[bl], row[br]],
                alpha_rad: row[a],
                line,
            })
            .collect();
        if rows.is_empty() {
            return Err(SimError::Input {
                what: "the slip table has no rows".into(),
            });
        }
        for row in &rows {
            for w in row.omega_rad_s {
                if w.abs() > crate::drive::schedule::MAX_SPROCKET_RAD_S {
                    return Err(SimError::Input {
                        what: format!(
                            "line {}: sprocket speed {} rad/s is out of range",
                            row.line,
                            crate::config::num(w)
                        ),
                    });
                }
            }
        }
        Ok(Self {
            rows,
            motor_gear_ratio: divisor,
        })
    }

    /// What reading the table assumed, where it assumed anything: motor speeds divided by the
    /// gear ratio.
    pub fn note(&self) -> Option<String> {
        self.motor_gear_ratio.map(|n| {
            format!(
                "the slip table gives motor speeds (`{}`, `{}`), read as rad/s at the motor and \
                 divided by the gear ratio N = {} to sprocket speeds",
                MOTOR_SPEED_COLUMNS[0][0],
                MOTOR_SPEED_COLUMNS[1][0],
                crate::config::num(n)
            )
        })
    }

    /// The table with its motor speeds divided by `gear_ratio` instead of the ratio they were read
    /// with (a table of sprocket speeds, or a ratio that is not positive, as it is).
    pub fn regeared(&self, gear_ratio: f64) -> Self {
        let mut t = self.clone();
        if let Some(old) = self.motor_gear_ratio {
            if usable_gear_ratio(gear_ratio) {
                for row in &mut t.rows {
                    row.omega_rad_s = row.omega_rad_s.map(|w| w * old / gear_ratio);
                }
                t.motor_gear_ratio = Some(gear_ratio);
            }
        }
        t
    }

    /// The rows at `indices`.
    pub fn subset(&self, indices: &[usize]) -> Self {
        Self {
            rows: indices
                .iter()
                .filter_map(|&k| self.rows.get(k).copied())
                .collect(),
            motor_gear_ratio: self.motor_gear_ratio,
        }
    }
}

/// Whether motor speeds can be divided by `gear_ratio`: finite and positive.
fn usable_gear_ratio(gear_ratio: f64) -> bool {
    gear_ratio.is_finite() && gear_ratio > 0.0
}

/// `a - b` wrapped into `(-pi, pi]`.
pub fn angle_diff(a: f64, b: f64) -> f64 {
    use core::f64::consts::PI;
    let mut d = libm::fmod(a - b, 2.0 * PI);
    if d > PI {
        d -= 2.0 * PI;
    } else if d <= -PI {
        d += 2.0 * PI;
    }
    d
}

/// Whether a row counts for the side-slip angle: its commanded speed `r (w_L + w_R) / 2` is at
/// least [`ALPHA_MIN_SPEED_M_S`] in size.
pub fn alpha_counts(config: &Config, row: &SlipRow) -> bool {
    let r = config.params.vehicle.sprocket_radius_m;
    (r * (row.omega_rad_s[0] + row.omega_rad_s[1]) / 2.0).abs() >= ALPHA_MIN_SPEED_M_S
}

/// The steady states predicted for a table's rows as CSV ([`crate::steady::states_csv`]) with
/// the RMS errors against the table as a closing `#` comment: what `tracksim steady --slip`
/// prints and the app's slip view exports.
pub fn prediction_csv(pred: &[crate::steady::SteadyState], score: &SlipScore) -> String {
    let mut s = crate::steady::states_csv(pred);
    s.push_str(&format!("# against the table: {}\n", describe(score)));
    s
}

/// The model's steady states for every row (each Newton solve warm-started from the previous).
pub fn predict(
    config: &Config,
    table: &SlipTable,
) -> Result<Vec<crate::steady::SteadyState>, SimError> {
    predict_from(config, table, &mut alloc::vec![None; table.rows.len()])
}

/// [`predict`], each row's Newton solve started from `warm[row]` (`[u, v, w]` of a nearby
/// steady state, a fit's previous evaluation) or else from the previous row's; `warm` is
/// updated with the new states.
pub fn predict_from(
    config: &Config,
    table: &SlipTable,
    warm: &mut [Option<[f64; 3]>],
) -> Result<Vec<crate::steady::SteadyState>, SimError> {
    let mut out = Vec::with_capacity(table.rows.len());
    let mut previous = None;
    for (k, row) in table.rows.iter().enumerate() {
        let start = warm.get(k).copied().flatten().or(previous);
        let s = steady_state(config, row.omega_rad_s[0], row.omega_rad_s[1], start)?;
        previous = Some([s.u_m_s, s.v_m_s, s.w_rad_s]);
        if let Some(w) = warm.get_mut(k) {
            *w = previous;
        }
        out.push(s);
    }
    Ok(out)
}

/// RMS errors of a prediction against a table.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SlipScore {
    /// RMS of the left slip velocity error, m/s.
    pub beta_l_m_s: f64,
    /// RMS of the right slip velocity error, m/s.
    pub beta_r_m_s: f64,
    /// RMS of the wrapped side-slip angle error over the moving rows, rad (`None`: no such row).
    pub alpha_rad: Option<f64>,
    /// Rows compared.
    pub rows: usize,
    /// Rows that counted for the angle.
    pub alpha_rows: usize,
}

/// Score `config`'s steady states against `table`.
pub fn score(config: &Config, table: &SlipTable) -> Result<SlipScore, SimError> {
    Ok(score_of(config, table, &predict(config, table)?))
}

/// Score a prediction `pred` (one steady state per row, [`predict`]) against `table`.
pub fn score_of(
    config: &Config,
    table: &SlipTable,
    pred: &[crate::steady::SteadyState],
) -> SlipScore {
    let (mut l, mut r, mut a, mut na) = (0.0, 0.0, 0.0, 0usize);
    for (row, p) in table.rows.iter().zip(pred) {
        let (dl, dr) = (
            p.beta_m_s[0] - row.beta_m_s[0],
            p.beta_m_s[1] - row.beta_m_s[1],
        );
        l += dl * dl;
        r += dr * dr;
        if alpha_counts(config, row) {
            let da = angle_diff(p.alpha_rad, row.alpha_rad);
            a += da * da;
            na += 1;
        }
    }
    let n = table.rows.len().max(1) as f64;
    SlipScore {
        beta_l_m_s: crate::float::sqrt(l / n),
        beta_r_m_s: crate::float::sqrt(r / n),
        alpha_rad: (na > 0).then(|| crate::float::sqrt(a / na as f64)),
        rows: table.rows.len(),
        alpha_rows: na,
    }
}

/// Which quantities a slip fit counts, and their weights (residuals are `weight * error`, so a
/// weight of 0.1 m/s per rad makes 0.1 rad of angle count like 0.01 m/s of slip velocity).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SlipWeights {
    /// Weight of each slip velocity error (dimensionless: residual in m/s).
    pub beta: f64,
    /// Weight of the side-slip angle error, m/s per rad.
    pub alpha_m_s_per_rad: f64,
    /// Weight of the common part of the two slip velocities against their difference: the pair
    /// of errors `(e_l, e_r)` counts as `(e_r - e_l) / sqrt 2` and `common (e_l + e_r) / sqrt 2`
    /// (times `beta`). At 1 this is `e_l^2 + e_r^2`; below 1 the fit trusts the difference more, as
    /// a data set whose common part is noisier asks (the MAXXII's README says so of its sweep).
    #[cfg_attr(feature = "serde", serde(default = "one"))]
    pub common: f64,
}

#[cfg(feature = "serde")]
fn one() -> f64 {
    1.0
}

impl SlipWeights {
    /// Set the weight named `key` (`beta`, `alpha`, `common`: `--weights`' and the Python
    /// package's names); the error says which names there are.
    pub fn set(&mut self, key: &str, value: f64) -> Result<(), String> {
        match key.trim() {
            "beta" => self.beta = value,
            "alpha" => self.alpha_m_s_per_rad = value,
            "common" => self.common = value,
            other => {
                return Err(alloc::format!(
                    "`{}` is not beta, alpha or common",
                    crate::text_table::quote(other)
                ))
            }
        }
        Ok(())
    }
}

impl Default for SlipWeights {
    /// Both slip velocities at 1, the angle at 0.1 m/s per rad (0.1 rad weighs like 1 cm/s).
    fn default() -> Self {
        Self {
            beta: 1.0,
            alpha_m_s_per_rad: 0.1,
            common: 1.0,
        }
    }
}

/// Weighted residuals `[w_b dbeta_l, w_b dbeta_r, w_a dalpha]` per row (with a common weight
/// other than 1, the first two are the weighted difference and common part, [`SlipWeights`]) (the angle 0 for rows that
/// do not count); `None` if a steady state cannot be found.
pub fn residuals(config: &Config, table: &SlipTable, weights: &SlipWeights) -> Option<Vec<f64>> {
    residuals_from(
        config,
        table,
        weights,
        &mut alloc::vec![None; table.rows.len()],
    )
}

/// [`residuals`] with each row's solve started from `warm` (see [`predict_from`]).
pub fn residuals_from(
    config: &Config,
    table: &SlipTable,
    weights: &SlipWeights,
    warm: &mut [Option<[f64; 3]>],
) -> Option<Vec<f64>> {
    let pred = predict_from(config, table, warm).ok()?;
    let mut r = Vec::with_capacity(3 * pred.len());
    for (row, p) in table.rows.iter().zip(&pred) {
        let (el, er) = (
            p.beta_m_s[0] - row.beta_m_s[0],
            p.beta_m_s[1] - row.beta_m_s[1],
        );
        if weights.common == 1.0 {
            r.push(weights.beta * el);
            r.push(weights.beta * er);
        } else {
            let k = weights.beta * core::f64::consts::FRAC_1_SQRT_2;
            r.push(k * (er - el));
            r.push(k * weights.common * (el + er));
        }
        r.push(if alpha_counts(config, row) {
            weights.alpha_m_s_per_rad * angle_diff(p.alpha_rad, row.alpha_rad)
        } else {
            0.0
        });
    }
    r.iter().all(|v| v.is_finite()).then_some(r)
}

/// A short description of a score, for notes and tables.
pub fn describe(s: &SlipScore) -> String {
    format!(
        "RMS beta_l {:.4} m/s, beta_r {:.4} m/s, alpha {} ({} rows, {} moving)",
        s.beta_l_m_s,
        s.beta_r_m_s,
        s.alpha_rad
            .map(|a| format!("{a:.3} rad"))
            .unwrap_or_else(|| "n/a".into()),
        s.rows,
        s.alpha_rows
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::string::ToString;

    #[test]
    fn slip_tables_are_told_from_paths() {
        assert!(SlipTable::looks_like(
            "# MAXXII\nomega_l,omega_r,beta_l,beta_r,alpha\n1,1,0,0,0\n"
        ));
        assert!(SlipTable::looks_like(
            "\u{feff}w_l;w_r;\"beta_l\";beta_r;alpha\n"
        ));
        assert!(!SlipTable::looks_like("t,x,y,psi\n0,0,0,0\n"));
        assert!(!SlipTable::looks_like(""));
    }

    /// The MAXXII table read from its motor-speed columns alone gives the sprocket speeds its
    /// derived columns hold (`wheel / 34.45`, printed to six digits), and says so; sprocket
    /// columns win where both are there.
    #[test]
    fn motor_speeds_are_divided_by_the_gear_ratio() {
        let text = include_str!("../../../data/maxxii-indoor/slip-train.csv");
        let both = SlipTable::from_csv(text, 34.45).unwrap();
        assert_eq!(both.motor_gear_ratio, None);
        assert!(both.note().is_none());
        let motor_only: String = text
            .lines()
            .map(|l| l.split(',').take(5).collect::<Vec<_>>().join(",") + "\n")
            .collect();
        let t = SlipTable::from_csv(&motor_only, 34.45).unwrap();
        assert_eq!(t.motor_gear_ratio, Some(34.45));
        assert!(t.note().unwrap().contains("N = 34.45"), "{:?}", t.note());
        assert_eq!(t.rows.len(), both.rows.len());
        for (a, b) in t.rows.iter().zip(&both.rows) {
            for k in 0..2 {
                assert!(
                    (a.omega_rad_s[k] - b.omega_rad_s[k]).abs() < 1e-5,
                    "{a:?} {b:?}"
                );
            }
            assert_eq!(
                (a.beta_m_s, a.alpha_rad, a.line),
                (b.beta_m_s, b.alpha_rad, b.line)
            );
        }
        // read with another ratio and regeared to the robot's, the same speeds; sprocket speeds
        // stay as they are
        let other = SlipTable::from_csv(&motor_only, 20.0)
            .unwrap()
            .regeared(34.45);
        for (a, b) in other.rows.iter().zip(&t.rows) {
            assert!(
                (a.omega_rad_s[0] - b.omega_rad_s[0]).abs() < 1e-12,
                "{a:?} {b:?}"
            );
        }
        assert_eq!(other.motor_gear_ratio, Some(34.45));
        assert_eq!(both.regeared(20.0), both);
        let e = SlipTable::from_csv("a,b,beta_l,beta_r,alpha\n1,1,0,0,0\n", 34.45).unwrap_err();
        assert!(e.to_string().contains("`wheel_l` at the motor"), "{e}");
        assert!(SlipTable::from_csv(&motor_only, f64::NAN).is_err());
    }
}
