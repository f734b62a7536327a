//! The app's state and every operation on it, free of UI: the UI, the scripting hook and the
//! tests all call these same functions. One concept per file: the run and the parameters here,
//! what the views read and the small changes they ask for (`access.rs`), typed errors (`error.rs`),
//! the measured logs laid over the run (`overlays.rs`), the ground map (`ground.rs`), Session's
//! side of the studies (`studies.rs`, `segments.rs`; the studies themselves are
//! [`crate::studies`]), the tab, theme, tour and lessons (`lessons.rs`), what the page's hook
//! reads (`state.rs`).

mod access;
mod error;
mod ground;
mod lessons;
mod overlays;
mod playback;
mod segments;
mod state;
mod studies;
#[cfg(test)]
mod tests;

pub use error::SessionError;
pub use lessons::TOUR;
pub use state::{DriveView, NamedError, SlipView, StateView};

use serde::Serialize;
use tracksim_core::{
    config,
    controller::{CharTable, Sweep},
    Config, Run,
};

use crate::{
    log_text::LogText,
    measured::{Measured, MeasuredError},
    settings::Settings,
};

/// The characterisation runs done per frame (each is a 15 s run of the motor model).
pub const TABLE_POINTS_PER_FRAME: usize = 6;

/// A loaded measurement with its error figures against the current run.
#[derive(Clone, Debug)]
pub struct Overlay {
    /// The measurement.
    pub measured: Measured,
    /// Errors against the run on screen.
    pub error: MeasuredError,
    /// The file's text and the columns it was read with, kept for a log of up to
    /// [`KEEP_TEXT_BYTES`] so that its columns can be chosen again
    /// ([`Session::choose_columns_again`]).
    pub source: Option<LogSource>,
}

/// A log's file text and the column choice it was read with.
#[derive(Clone, Debug, PartialEq)]
pub struct LogSource {
    /// The file's text (shared with the column picker, never copied while kept).
    pub text: std::sync::Arc<str>,
    /// The columns named for it (empty: every one by its name).
    pub choice: tracksim_core::measurement::columns::ColumnChoice,
}

/// The largest log whose text an overlay keeps to choose its columns again, bytes: 16 MiB,
/// about half a million rows of `t,x,y,psi` (a bigger one is opened again from its file).
pub const KEEP_TEXT_BYTES: usize = 16 << 20;

/// Why a log over [`KEEP_TEXT_BYTES`] cannot have its columns chosen again, and what to do.
pub fn no_text_kept() -> String {
    format!(
        "a log over {} MiB keeps no text: open its file again to choose its columns",
        KEEP_TEXT_BYTES >> 20
    )
}

/// What "Columns…" does, for its hover text wherever it is offered.
pub const COLUMNS_AGAIN_HINT: &str =
    "choose which columns are read (time, position, heading, speeds)";

/// A log whose columns the user is asked to name.
#[derive(Clone, Debug, PartialEq)]
pub struct PendingColumns {
    /// File name.
    pub name: String,
    /// Its text.
    pub text: std::sync::Arc<str>,
    /// The header's column names.
    pub header: Vec<String>,
    /// The choice so far.
    pub choice: tracksim_core::measurement::columns::ColumnChoice,
    /// The roles the reader found no column for by name (`t`, `x`, `y`): the ones the user
    /// must choose.
    pub missing: Vec<String>,
    /// What it reads again, whose place the log takes once read
    /// ([`Session::choose_columns_again`], [`Session::choose_segment_columns_again`]); `None`
    /// for a log being opened.
    pub rereads: Option<Rereads>,
}

/// What a log waiting in the column picker reads again.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rereads {
    /// The measured overlay of this index.
    Overlay(usize),
    /// The segmented log on the segments view.
    Segments,
}

/// A log's header line (its first line that is not blank or a comment), to remember a column
/// choice by.
pub fn header_signature(text: &str) -> String {
    tracksim_core::text_table::data_lines(text)
        .next()
        .map(|l| l.text.trim().to_string())
        .unwrap_or_default()
}

/// Above this many measured points on screen, error figures are computed across frames after a
/// run change instead of at once.
pub const DEFER_ERRORS_ABOVE_POINTS: usize = 50_000;

/// Measured points [`Session::end_frame`] scores between two looks at the clock (about 1 ms in
/// wasm); it scores at least this many a frame.
pub const ERROR_POINTS_PER_CHUNK: usize = 2_000;

/// The time [`Session::end_frame`] may spend on error figures in a frame, ms, for frames
/// `frame_interval_ms` apart: a quarter of the interval, within 4 and 50 ms. Where the page draws
/// at 60 Hz the figures take 4 ms a frame and the page stays smooth; where drawing is slow (a
/// software renderer: a few frames a second) they take a share of the time the frame takes
/// anyway, instead of hundreds of frames.
pub fn error_budget_ms(frame_interval_ms: f64) -> f64 {
    if frame_interval_ms.is_finite() {
        (0.25 * frame_interval_ms).clamp(4.0, 50.0)
    } else {
        4.0
    }
}

/// The app's state.
#[derive(Debug)]
pub struct Session {
    /// A run was computed since the last [`Session::end_frame`].
    recomputed: bool,
    /// The measured logs over the run, their error figures and the column choices.
    logs: overlays::Logs,
    /// What the user has set.
    settings: Settings,
    /// The last run that succeeded (what is on screen).
    run: Option<Run>,
    /// The settings that produced `run`.
    run_settings: Option<Settings>,
    /// The last error message (bad input, failed run), shown inline.
    last_error: Option<SessionError>,
    /// The inverse database of the target mode: its table and the one being computed.
    inverse: InverseTable,
    /// Playback time, s.
    playback_t: f64,
    /// How long the last run and frame took, and where a few controls are on screen.
    metrics: FrameMetrics,
    /// Inputs of paper B's drive-motor sizing form.
    sizing: tracksim_core::sizing::SizingInputs,
    /// A long run being computed a slice per frame, with the settings it is for.
    pending: Option<(Settings, tracksim_core::sim::Simulation)>,
    /// The fit to a measured run and the sensitivity study.
    path_fit: crate::studies::path_fit::PathFitStudy,
    /// A loaded slip table (measured steady states of a real robot), its prediction and fit.
    slip: Option<crate::studies::slip::SlipStudy>,
    /// The pinned runs, computed from `settings.pins` (the settings each is for, the run or why
    /// it failed).
    pin_runs: Vec<(Settings, Result<Run, String>)>,
    /// The path-following study (its reference and last result).
    follow: crate::studies::follow::FollowStudy,
    /// Driving live from the keyboard or the on-screen stick.
    drive: crate::studies::drive::DriveStudy,
    /// A loaded log of many runs, its figures and its fit.
    segments: Option<crate::studies::segments::SegmentStudy>,
    /// The page's state: tab, theme, presenter mode, the tour.
    ui: crate::ui_state::UiState,
    /// Lessons loaded from files or links (the bundled ones are always there).
    lessons: Vec<crate::lesson::Lesson>,
    /// The lesson being followed.
    lesson: Option<crate::lesson::LessonProgress>,
}

pub use crate::studies::path_fit::{PathFit, SensitivityStudy};

/// A pinned run compared with the run on screen.
#[derive(Clone, Debug)]
pub struct PinView<'a> {
    /// Its name.
    pub name: &'a str,
    /// Its run.
    pub run: &'a Run,
    /// Distance between the two end points, m.
    pub end_gap_m: f64,
    /// Time-aligned RMS distance between the two paths, m.
    pub rms_m: f64,
}

/// Wall-clock budget of fit work per frame, ms.
pub const FIT_BUDGET_MS: f64 = 8.0;
/// The keys offered for fitting and for the sensitivity study.
pub const FIT_KEYS: &[&str] = &["mu_x", "mu_y", "K", "c", "phi", "V0"];

/// Runs longer than this many seconds of simulated time, and every induction-motor run, are
/// computed in slices across frames.
pub const SLICED_ABOVE_S: f64 = 30.0;
/// Simulated seconds per slice for induction-motor runs: paper B's 10 s presets in one slice
/// (5-35 ms of work natively, about twice that in wasm), so they appear at once; longer runs
/// keep the page responsive.
pub const INDUCTION_SLICE_S: f64 = 10.0;
/// Simulated seconds per slice for other long runs.
pub const LONG_SLICE_S: f64 = 5.0;

/// End point of a run.
#[derive(Serialize, Clone, Copy, Debug, PartialEq)]
pub struct EndPoint {
    /// s.
    pub t: f64,
    /// m.
    pub x: f64,
    /// m.
    pub y: f64,
    /// rad.
    pub psi: f64,
}

/// The inverse database of the target mode (paper A's characterisation table), with the
/// configuration it was computed for, and the one being computed a few points per frame.
#[derive(Debug, Default)]
struct InverseTable {
    table: Option<(Config, CharTable)>,
    job: Option<tracksim_core::controller::TableJob>,
}

/// How long the work of the last run and frame took, and where a few controls are on screen.
#[derive(Debug, Default)]
struct FrameMetrics {
    /// Wall time of the last recompute, ms.
    recompute_ms: f64,
    /// CPU time of the last UI frame (layout and tessellation), ms, as eframe reports it.
    frame_ms: f64,
    /// Of `frame_ms`, the time spent on big logs' error figures ([`error_budget_ms`]), ms.
    frame_figures_ms: f64,
    /// The time the frame being drawn spent on error figures, ms (`frame_figures_ms` once
    /// eframe reports its CPU time, at the start of the next frame).
    figures_ms: f64,
    /// Screen rectangles (CSS pixels: x, y, width, height) of a few controls, for automation.
    ui_rects: std::collections::BTreeMap<String, [f32; 4]>,
}

impl Default for Session {
    fn default() -> Self {
        Self::new(Settings::default())
    }
}

impl Session {
    /// A session showing `settings` (the first run is computed by [`Session::update`]).
    pub fn new(settings: Settings) -> Self {
        let mut s = Self {
            settings,
            run: None,
            run_settings: None,
            last_error: None,
            logs: Default::default(),
            recomputed: false,
            inverse: Default::default(),
            playback_t: 0.0,
            metrics: Default::default(),
            sizing: Default::default(),
            pending: None,
            path_fit: Default::default(),
            slip: None,
            pin_runs: Vec::new(),
            follow: Default::default(),
            drive: Default::default(),
            segments: None,
            ui: Default::default(),
            lessons: Vec::new(),
            lesson: None,
        };
        s.update();
        s
    }

    /// Set a key (a [`config::PARAMS`] key or an input key); on error nothing changes and the
    /// message is kept in `last_error`.
    pub fn set_param(&mut self, key: &str, value: f64) -> Result<(), SessionError> {
        let r = self.settings.set(key, value).map_err(SessionError::Param);
        match &r {
            Ok(()) => {
                self.last_error = None;
                self.update();
            }
            Err(e) => self.report(e.clone()),
        }
        r
    }

    /// Load a preset's settings.
    pub fn load_preset(&mut self, name: &str) -> Result<(), SessionError> {
        match Settings::from_preset(name) {
            Some(s) => {
                self.settings = s;
                self.last_error = None;
                self.update();
                Ok(())
            }
            None => {
                let e = SessionError::Param(format!("unknown preset `{name}`"));
                self.fail(e)
            }
        }
    }

    /// Replace the settings (a loaded parameter file or link); checked first.
    pub fn load_settings(&mut self, settings: Settings) -> Result<(), SessionError> {
        if let Err(e) = settings.validate() {
            return self.fail(SessionError::Param(e));
        }
        self.settings = settings;
        self.last_error = None;
        self.update();
        Ok(())
    }

    /// Fraction of the characterisation table done, if one is being computed.
    pub fn table_progress(&self) -> Option<f64> {
        self.inverse.job.as_ref().map(|j| j.progress())
    }

    /// Bring the run up to date with the settings. Sprocket and byte runs are recomputed at once;
    /// a target run first needs the characterisation table, which is computed a few points per
    /// call. Returns true while work remains (call again next frame).
    pub fn update(&mut self) -> bool {
        self.update_pins();
        if let Some(st) = self.slip.as_mut() {
            st.refresh(&self.settings.config);
        }
        // pins do not change the run on screen
        if self.run_settings.as_ref().map(Settings::run_key) == Some(self.settings.run_key()) {
            self.run_settings = Some(self.settings.clone());
            return false;
        }
        let table = if self.settings.needs_table() {
            let key = self.settings.table_key();
            match &self.inverse.table {
                Some((k, t)) if *k == key => Some(t.clone()),
                _ => {
                    if self.advance_table(key) {
                        return true;
                    }
                    self.inverse.table.as_ref().map(|(_, t)| t.clone())
                }
            }
        } else {
            None
        };
        let t0 = crate::platform::now_ms();
        let sliced = self.settings.mode == crate::settings::InputMode::Induction
            || self.settings.config.run.t_end_s > SLICED_ABOVE_S;
        let result = if sliced {
            match self.advance_pending(table.as_ref()) {
                Ok(None) => return true,
                Ok(Some(run)) => Ok(run),
                Err(e) => Err(e),
            }
        } else {
            self.pending = None;
            self.settings
                .scenario(table.as_ref())
                .and_then(|sc| sc.simulate().map_err(|e| e.to_string()))
                .map_err(SessionError::Run)
        };
        self.metrics.recompute_ms = crate::platform::now_ms() - t0;
        match result {
            Ok(run) => {
                self.playback_t = self.playback_t.min(run.samples.last().map_or(0.0, |s| s.t));
                self.run = Some(run);
                self.logs.errors_dirty = true;
                self.recomputed = true;
                self.logs.error_job = None;
                if self.overlay_points() <= DEFER_ERRORS_ABOVE_POINTS {
                    self.refresh_errors();
                }
                self.last_error = None;
            }
            Err(e) => self.report(SessionError::Run(format!(
                "run failed (the last good run stays on screen): {e}"
            ))),
        }
        self.run_settings = Some(self.settings.clone());
        false
    }

    /// A frame's work, in one call: the run (or its table, or its next slice) brought up to
    /// date, then a slice of each running study (the path fit, the slip fit). True while work
    /// remains (the UI asks for another frame).
    pub fn tick(&mut self) -> bool {
        let run = self.update();
        let fit = self.update_fit();
        let slip = self.update_slip_fit();
        run || fit || slip
    }

    /// Advance the sliced run for the current settings by one slice: `Ok(None)` while unfinished.
    fn advance_pending(&mut self, table: Option<&CharTable>) -> Result<Option<Run>, SessionError> {
        if self
            .pending
            .as_ref()
            .is_none_or(|(s, _)| *s != self.settings)
        {
            let sim = self
                .settings
                .scenario(table)
                .map_err(SessionError::Run)?
                .start()
                .map_err(|e| SessionError::Run(e.to_string()))?;
            self.pending = Some((self.settings.clone(), sim));
        }
        let slice = if self.settings.mode == crate::settings::InputMode::Induction {
            INDUCTION_SLICE_S
        } else {
            LONG_SLICE_S
        };
        let (_, sim) = self.pending.as_mut().expect("set above");
        match sim.advance(slice) {
            Ok(false) => Ok(None),
            Ok(true) => Ok(self.pending.take().map(|(_, sim)| sim.finish())),
            Err(e) => {
                self.pending = None;
                Err(SessionError::Run(e.to_string()))
            }
        }
    }

    /// Fraction of a sliced run done, if one is being computed.
    pub fn run_progress(&self) -> Option<f64> {
        self.pending.as_ref().map(|(_, sim)| sim.progress())
    }

    /// Advance the table job for `key`; true while it is unfinished.
    fn advance_table(&mut self, key: Config) -> bool {
        if self.inverse.job.as_ref().is_none_or(|j| *j.config() != key) {
            self.inverse.job = Some(tracksim_core::controller::TableJob::new(
                &key,
                Sweep::default(),
            ));
        }
        let job = self.inverse.job.as_mut().expect("set above");
        match job.step(TABLE_POINTS_PER_FRAME) {
            Ok(None) => true,
            Ok(Some(t)) => {
                self.inverse.job = None;
                self.inverse.table = Some((key, t));
                false
            }
            Err(e) => {
                self.report(SessionError::Run(e.to_string()));
                self.inverse.job = None;
                self.run_settings = Some(self.settings.clone());
                false
            }
        }
    }

    /// End point of the run on screen.
    pub fn end_point(&self) -> Option<EndPoint> {
        self.run
            .as_ref()
            .and_then(|r| r.samples.last())
            .map(|s| EndPoint {
                t: s.t,
                x: s.x,
                y: s.y,
                psi: s.psi,
            })
    }

    /// The parameters as JSON text (the export; [`Session::import_params`] reads it back).
    pub fn params_json(&self) -> String {
        serde_json::to_string_pretty(&self.settings).unwrap_or_default()
    }

    /// Load a JSON file: parameters exported by [`Session::params_json`], a ground map (it has
    /// `regions` at the top) or a lesson (it has `steps`).
    pub fn import_params(&mut self, text: &str) -> Result<(), SessionError> {
        let top = serde_json::from_str::<serde_json::Value>(text).ok();
        let has = |field: &str| top.as_ref().is_some_and(|v| v.get(field).is_some());
        if has("regions") {
            return self.load_ground(text);
        }
        if has("steps") {
            return self.load_lesson(text);
        }
        let r = serde_json::from_str::<Settings>(text)
            .map_err(|e| SessionError::File(format!("parameter file: {e}")))
            .and_then(|s| self.load_settings(s));
        self.recorded(r)
    }
}
