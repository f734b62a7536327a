//! A run made from a log: started at the log's state and driven by the log's own wheel or track
//! speeds. The one rule the command-line tool, the app and the fit over many segments share.
//!
//! - The start ([`Placement`]): with [`Placement::RunFromLog`] the run begins at the log's first
//!   pose and body velocity ([`placement::start_state`]: `X0, Y0, psi0, V0, Vy0, w0`).
//! - The drive ([`DriveFromLog`]): the scenario's own input, the log's measured speeds as a
//!   sprocket-speed schedule (linear between rows), or its commanded speeds through the
//!   wheel-speed loop of `params.speed_loop` ([`crate::drive::speed_loop`]), started at the
//!   measured speeds where the log has them.
//! - The comparison: a log that holds its poses between updates is compared at the rows where
//!   each pose first appears ([`held`]); wheel speeds are taken linear between the rows where
//!   they change.
//! - The length: a segment's run lasts to its last row ([`LogRun::new`] with `own_length`).

mod runs;

pub use runs::{free_keys, run_defaults, LogRuns};

use alloc::{format, string::String, vec::Vec};

use crate::{
    drive::{Commanded, SchedulePoint, SprocketSchedule},
    measurement::{
        held,
        placement::{self, Placement},
        Measurement,
    },
    scenario::{Input, Scenario},
};

/// Where a run started from `m` begins: its first pose and body velocity, estimated from the
/// rows where each pose first appears ([`held`], [`placement::start_state`]); `None` if its
/// first heading cannot be told. The one rule `--align run-from-log`, the app's "start the run
/// at the log" and the fits share.
pub fn start_of(m: &Measurement) -> Option<placement::StartState> {
    match held::without_held_poses(m) {
        Some(h) => placement::start_state(&h),
        None => placement::start_state(m),
    }
}

/// A left and a right series of a log, rad/s per row.
pub type Sides = (Vec<f64>, Vec<f64>);

/// What drives a run made from a log.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum DriveFromLog {
    /// The scenario's own input.
    #[default]
    Scenario,
    /// The log's measured wheel or track speeds (`w_l`, `w_r`) as the sprocket speeds.
    Measured,
    /// The log's commanded speeds (`cmd_l`, `cmd_r`) through the wheel-speed loop.
    Commanded,
}

impl DriveFromLog {
    /// What drives the runs of a log of many runs where the user did not say: its measured
    /// wheel or track speeds where `first` (its first segment) has them, else its commanded
    /// ones, else the scenario's input (the app's segments view and `--segment-by` alike).
    pub fn for_log_of_runs(first: &Measurement) -> Self {
        if first.omega.is_some() {
            Self::Measured
        } else if first.commanded.is_some() {
            Self::Commanded
        } else {
            Self::Scenario
        }
    }

    /// The drive asked for: the one named, else the scenario's input where an input is given
    /// (`input_given`: constant speeds, bytes, a schedule), else none ([`run_defaults`] chooses).
    pub fn asked(named: Option<Self>, input_given: bool) -> Option<Self> {
        named.or(input_given.then_some(Self::Scenario))
    }

    /// Parse `measured`, `commanded` or `scenario` (the scenario's own input; `none` and
    /// `preset` say the same); the error names the choices.
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "scenario" | "none" | "preset" => Ok(Self::Scenario),
            "measured" => Ok(Self::Measured),
            "commanded" => Ok(Self::Commanded),
            _ => Err(crate::text_table::not_one_of(
                s,
                &["measured", "commanded", "scenario"],
            )),
        }
    }

    /// The left and right series of `m` this drive reads, as sprocket speeds in rad/s (surface
    /// speeds divided by `sprocket_radius_m`, [`Measurement::sprocket_speeds`]; `None` for the
    /// scenario's own input); the error says which columns to name.
    pub fn series(
        self,
        m: &Measurement,
        sprocket_radius_m: f64,
    ) -> Result<Option<Sides>, &'static str> {
        match self {
            Self::Scenario => Ok(None),
            Self::Measured => m.sprocket_speeds(false, sprocket_radius_m).map(Some).ok_or(
                "--drive-from-log measured: the log has no measured wheel or track speeds (name them: --columns w_l=COLUMN,w_r=COLUMN)",
            ),
            Self::Commanded => m.sprocket_speeds(true, sprocket_radius_m).map(Some).ok_or(
                "--drive-from-log commanded: the log has no commanded wheel or track speeds (name them: --columns cmd_l=COLUMN,cmd_r=COLUMN)",
            ),
        }
    }

    /// The name [`DriveFromLog::parse`] takes.
    pub fn name(self) -> &'static str {
        match self {
            Self::Scenario => "scenario",
            Self::Measured => "measured",
            Self::Commanded => "commanded",
        }
    }
}

/// A scenario set up to reproduce a log, with the log placed for comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct LogRun {
    /// The run.
    pub scenario: Scenario,
    /// The log, placed as asked.
    pub measurement: Measurement,
    /// How the run was made (start, drive, placement), for the user.
    pub notes: Vec<String>,
}

/// A schedule linear between the rows where the speeds change ([`held::change_knots`]).
fn schedule(t: &[f64], l: &[f64], r: &[f64]) -> Result<SprocketSchedule, String> {
    SprocketSchedule::new(
        held::change_knots(t, l, r)
            .into_iter()
            .map(|(t_s, omega_l_rad_s, omega_r_rad_s)| SchedulePoint {
                t_s,
                omega_l_rad_s,
                omega_r_rad_s,
            })
            .collect(),
    )
    .map_err(|e| format!("{e}"))
}

impl LogRun {
    /// `base` set up to reproduce `m`: started as `placement` says, driven as `drive` says and,
    /// with `own_length`, lasting to the log's last row (at the scenario's own output interval).
    /// An error text names what the log lacks.
    pub fn new(
        base: &Scenario,
        m: &Measurement,
        placement: Placement,
        drive: DriveFromLog,
        own_length: bool,
    ) -> Result<Self, String> {
        let mut sc = base.clone();
        let mut notes = Vec::new();
        let t: Vec<f64> = m.path.iter().map(|p| p[0]).collect();
        let radius = sc.config.params.vehicle.sprocket_radius_m;
        match (drive, drive.series(m, radius)?) {
            (DriveFromLog::Measured, Some((l, r))) => {
                sc.input = Input::Sprockets(schedule(&t, &l, &r)?);
                notes.push("driven by the log's measured wheel speeds (w_l, w_r)".into());
            }
            (DriveFromLog::Commanded, Some((l, r))) => {
                let initial_rad_s = m.sprocket_speeds_at(false, radius, 0);
                sc.input = Input::Commanded(Commanded {
                    commands: schedule(&t, &l, &r)?,
                    initial_rad_s,
                });
                let lp = sc.config.params.speed_loop;
                notes.push(format!(
                    "driven by the log's commanded wheel speeds through the speed loop (tau_w = {} s, delay_w = {} s, w_max = {} rad/s), {}",
                    lp.tau_s,
                    lp.delay_s,
                    lp.limit_rad_s,
                    if initial_rad_s.is_some() {
                        "starting at the measured wheel speeds"
                    } else {
                        "starting settled on the first command"
                    }
                ));
            }
            _ => {}
        }
        let thinned = held::without_held_poses(m);
        if let Some(h) = &thinned {
            notes.push(format!(
                "{} of the log's {} rows repeat the pose before them (held between updates): compared at the {} rows where a pose first appears",
                m.path.len() - h.path.len(),
                m.path.len(),
                h.path.len()
            ));
        }
        let m_fresh = thinned.as_ref().unwrap_or(m);
        if placement == Placement::RunFromLog {
            let s = placement::start_state(m_fresh).ok_or(
                "--align run-from-log: the log's first heading cannot be told (no heading column and it barely moves)",
            )?;
            for (k, v) in s.keys() {
                sc.config
                    .set(k, v)
                    .map_err(|e| format!("--align run-from-log: {e}"))?;
            }
            notes.push(format!(
                "the run starts at the log's first pose and velocity: X0 = {:.4} m, Y0 = {:.4} m, psi0 = {:.4} rad, V0 = {:.4} m/s, Vy0 = {:.4} m/s, w0 = {:.4} rad/s",
                s.pose[0], s.pose[1], s.pose[2], s.u_m_s, s.v_m_s, s.w_rad_s
            ));
        }
        if own_length {
            let last = t.last().copied().unwrap_or(0.0);
            sc.config
                .set("t_end", last.max(1e-3))
                .map_err(|e| format!("the log's length: {e}"))?;
        }
        let start = sc.config.params.initial_pose;
        let measurement = placement::place(m_fresh, placement, start).map_err(String::from)?;
        notes.push(format!("placement: {}", placement.describe()));
        Ok(LogRun {
            scenario: sc,
            measurement,
            notes,
        })
    }

    /// The run's figures against its log, as segment `id`; the error names the segment.
    pub fn figures(&self, id: &str) -> Result<crate::segment_errors::SegmentErrors, String> {
        let id_text = crate::text_table::quote(id);
        let run = self
            .scenario
            .simulate()
            .map_err(|e| format!("segment `{id_text}`: {e}"))?;
        crate::segment_errors::segment_errors(id, &run, &self.measurement)
            .ok_or_else(|| format!("segment `{id_text}`: no measured sample falls inside its run"))
    }

    /// The run as a segment of a fit over many.
    pub fn segment_run(&self) -> crate::fit::SegmentRun {
        crate::fit::SegmentRun {
            scenario: self.scenario.clone(),
            path: self.measurement.path.clone(),
            psi: self.measurement.psi.clone(),
        }
    }
}
