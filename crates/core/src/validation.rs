//! Paper A's validation method, run in simulation: characterise the drive, check the forward
//! model, check the open-loop controller, and compare trajectories, each by RMS percentage error.
//!
//! In paper A the "actual" values are measurements on the real vehicle. Here they are runs of the
//! full model (motors, soil, slip) at bytes the table has not seen, so each figure measures what the
//! method itself loses: interpolation between table points, and the gap between the no-slip
//! kinematics the controller assumes and the slipping tracks.

use crate::input_keys::NEUTRAL_BYTE;
use alloc::vec::Vec;

use crate::{
    config::{Config, IntegratorKind},
    controller::{characterise::steady_response, CharTable, InverseDatabase, Sweep},
    drive::{ByteSchedule, SprocketSchedule},
    error::SimError,
    kinematics,
    metrics::{rms_percentage_error, trajectory_error, PathPoint},
    scenario::{Input, Scenario},
};

/// One line of the validation table.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ValidationRow {
    /// What is compared.
    pub what: &'static str,
    /// Our RMS percentage error; `None` where no point could be compared (every request clamped,
    /// or every measured value near zero).
    pub ours_percent: Option<f64>,
    /// Paper A's figure for the same comparison.
    pub paper_percent: f64,
    /// Number of points compared.
    pub points: usize,
}

/// The whole validation.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Validation {
    /// The rows, in paper A's order.
    pub rows: Vec<ValidationRow>,
    /// The characterisation used.
    pub table: CharTable,
    /// Bytes `(ch2, ch4)` the inverse database gives for paper A's two manoeuvres (right turn
    /// first), rounded to whole bytes, and whether the request had to be clamped.
    pub manoeuvre_bytes: [(f64, f64, bool); 2],
}

/// Paper A's two manoeuvres as sprocket speeds `(w_L, w_R)`: our right turn (its "left"), our left
/// turn (its "right").
pub const MANOEUVRES: [(f64, f64); 2] = [(7.65, 2.83), (3.07, 7.47)];

fn midpoints(v: &[f64]) -> Vec<f64> {
    v.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect()
}

/// Bytes for paper A's manoeuvre `k` (0: right turn, 1: left turn) from the inverse database,
/// rounded to whole bytes, with the clamp flag.
pub fn manoeuvre_bytes(config: &Config, db: &InverseDatabase, k: usize) -> (f64, f64, bool) {
    let (wl, wr) = MANOEUVRES[k];
    let v = &config.params.vehicle;
    let r = db.lookup(
        kinematics::speed_m_s(v.sprocket_radius_m, wl, wr),
        kinematics::radius_m(v.half_track_m, wl, wr),
    );
    (libm::round(r.ch2), libm::round(r.ch4), r.clamped)
}

/// Rows in a validation (for the progress fraction).
const ROWS: f64 = 9.0;

fn push_row(rows: &mut Vec<ValidationRow>, progress: &mut dyn FnMut(f64), row: ValidationRow) {
    rows.push(row);
    progress((0.5 + 0.5 * rows.len() as f64 / ROWS).min(1.0));
}

fn path(run: &crate::Run) -> Vec<PathPoint> {
    run.samples.iter().map(|s| [s.t, s.x, s.y]).collect()
}

/// Run the whole validation on `config` (its vehicle, soil and drive train).
pub fn validate(config: &Config) -> Result<Validation, SimError> {
    validate_with(config, &mut |_| {})
}

/// [`validate`], telling `progress` the fraction done (the characterisation is about half the
/// work, the checks against full runs the rest).
pub fn validate_with(
    config: &Config,
    progress: &mut dyn FnMut(f64),
) -> Result<Validation, SimError> {
    config.validate()?;
    let sweep = Sweep::default();
    let table = crate::controller::characterise::characterise_with(config, &sweep, &mut |f| {
        progress(0.5 * f)
    })?;
    let db = InverseDatabase::new(&table);
    let mut rows = Vec::new();
    forward_rows(config, &sweep, &table, &mut rows, progress)?;
    controller_rows(config, &sweep, &db, &mut rows, progress)?;
    let manoeuvre = trajectory_rows(config, &db, &mut rows, progress)?;
    Ok(Validation {
        rows,
        table,
        manoeuvre_bytes: manoeuvre,
    })
}

/// Forward model (Fig. 5): the table interpolated at bytes between its nodes against full runs.
fn forward_rows(
    config: &Config,
    sweep: &Sweep,
    table: &CharTable,
    rows: &mut Vec<ValidationRow>,
    progress: &mut dyn FnMut(f64),
) -> Result<(), SimError> {
    let settle = sweep.settle_s;
    let ch2_mid = midpoints(&sweep.ch2);
    let ch4_mid = midpoints(&sweep.ch4);
    let (mut pv, mut mv) = (Vec::new(), Vec::new());
    for &c2 in &ch2_mid {
        let (v, _) = table
            .forward(c2, NEUTRAL_BYTE)
            .unwrap_or((f64::NAN, f64::NAN));
        pv.push(v);
        mv.push(steady_response(config, c2, NEUTRAL_BYTE, settle)?.speed_m_s);
    }
    push_row(
        rows,
        progress,
        ValidationRow {
            what: "forward model, speed, straight (Ch4 neutral)",
            ours_percent: rms_percentage_error(&pv, &mv, 1e-6),
            paper_percent: 1.8,
            points: pv.len(),
        },
    );
    for (what, right, paper) in [
        ("forward model, radius, right turns (Ch4 > 128)", true, 3.7),
        ("forward model, radius, left turns (Ch4 < 128)", false, 7.1),
    ] {
        let (mut pr, mut mr) = (Vec::new(), Vec::new());
        for &c2 in &ch2_mid {
            for &c4 in ch4_mid
                .iter()
                .filter(|&&c| (c > NEUTRAL_BYTE) == right && c != NEUTRAL_BYTE)
            {
                let (_, rho) = table.forward(c2, c4).unwrap_or((f64::NAN, f64::NAN));
                pr.push(rho);
                mr.push(steady_response(config, c2, c4, settle)?.radius_m);
            }
        }
        push_row(
            rows,
            progress,
            ValidationRow {
                what,
                ours_percent: rms_percentage_error(&pr, &mr, 1e-6),
                paper_percent: paper,
                points: pr.len(),
            },
        );
    }
    Ok(())
}

/// Controller (Fig. 8): requested `(V, rho)` -> bytes -> achieved sprocket speeds, against the
/// sprocket speeds the no-slip kinematics (eqs 19-20) predict for the request.
fn controller_rows(
    config: &Config,
    sweep: &Sweep,
    db: &InverseDatabase,
    rows: &mut Vec<ValidationRow>,
    progress: &mut dyn FnMut(f64),
) -> Result<(), SimError> {
    let settle = sweep.settle_s;
    let veh = &config.params.vehicle;
    for (side, sign, papers) in [("right", 1.0, [8.14, 5.46]), ("left", -1.0, [3.11, 7.72])] {
        let (mut pl, mut ml, mut pr, mut mr) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for &v in &[0.25, 0.4, 0.55] {
            for &rho in &[1.0, 1.5, 2.5, 4.0] {
                let r = db.lookup(v, sign * rho);
                if r.clamped {
                    continue;
                }
                let [wl, wr] = kinematics::sprocket_speeds_rad_s(
                    veh.sprocket_radius_m,
                    veh.half_track_m,
                    v,
                    sign * rho,
                );
                let got = steady_response(config, libm::round(r.ch2), libm::round(r.ch4), settle)?;
                pl.push(wl);
                pr.push(wr);
                ml.push(got.omega_l_rad_s);
                mr.push(got.omega_r_rad_s);
            }
        }
        let labels = if side == "right" {
            [
                "controller, left-track speed, right turns",
                "controller, right-track speed, right turns",
            ]
        } else {
            [
                "controller, left-track speed, left turns",
                "controller, right-track speed, left turns",
            ]
        };
        for (k, (pred, meas)) in [(&pl, &ml), (&pr, &mr)].into_iter().enumerate() {
            push_row(
                rows,
                progress,
                ValidationRow {
                    what: labels[k],
                    ours_percent: rms_percentage_error(pred, meas, 1e-6),
                    paper_percent: papers[k],
                    points: pred.len(),
                },
            );
        }
    }
    Ok(())
}

/// Trajectory (Fig. 10): the model driven by paper A's sprocket speeds against the vehicle driven
/// through the controller (bytes -> motors), 10 s from `V0`; the error relative to the byte run's
/// path. Returns each manoeuvre's bytes and whether they clamped.
fn trajectory_rows(
    config: &Config,
    db: &InverseDatabase,
    rows: &mut Vec<ValidationRow>,
    progress: &mut dyn FnMut(f64),
) -> Result<[(f64, f64, bool); 2], SimError> {
    let mut manoeuvre = [(0.0, 0.0, false); 2];
    for (k, (what, paper)) in [
        ("trajectory, right turn (paper A's left manoeuvre)", 12.66),
        ("trajectory, left turn (paper A's right manoeuvre)", 10.60),
    ]
    .into_iter()
    .enumerate()
    {
        let (ch2, ch4, clamped) = manoeuvre_bytes(config, db, k);
        manoeuvre[k] = (ch2, ch4, clamped);
        let mut c = *config;
        c.run.t_end_s = 10.0;
        c.run.out_dt_s = 0.05;
        c.run.integrator = IntegratorKind::Adaptive;
        let (wl, wr) = MANOEUVRES[k];
        let model = Scenario {
            config: c,
            input: Input::Sprockets(SprocketSchedule::constant(wl, wr)),
            ground: None,
        }
        .simulate()?;
        let actual = Scenario {
            config: c,
            input: Input::Bytes(ByteSchedule::constant(ch2, ch4)),
            ground: None,
        }
        .simulate()?;
        let e = trajectory_error(&path(&model), &path(&actual));
        push_row(
            rows,
            progress,
            ValidationRow {
                what,
                ours_percent: e.and_then(|e| e.rms_percent),
                paper_percent: paper,
                points: e.map(|e| e.points).unwrap_or(0),
            },
        );
    }
    Ok(manoeuvre)
}
