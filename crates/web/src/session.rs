//! The app's state and every operation on it, free of UI: the UI, the scripting hook and the
//! tests all call these same functions.

use serde::Serialize;
use tracksim_core::{
    config,
    controller::{characterise::steady_response, CharPoint, CharTable, Sweep},
    Config, Run,
};

use crate::{
    measured::{Measured, MeasuredError},
    settings::{Settings, INPUT_KEYS},
};

/// A characterisation table being computed a few points per frame.
#[derive(Clone, Debug)]
pub struct TableJob {
    key: Config,
    sweep: Sweep,
    points: Vec<CharPoint>,
}

/// The characterisation runs done per frame (each is a 15 s run of the motor model).
pub const TABLE_POINTS_PER_FRAME: usize = 6;

/// A loaded measurement with its error figures against the current run.
#[derive(Clone, Debug)]
pub struct Overlay {
    /// The measurement.
    pub measured: Measured,
    /// Errors against the run on screen.
    pub error: MeasuredError,
}

/// A log whose columns the user is asked to name.
#[derive(Clone, Debug, PartialEq)]
pub struct PendingColumns {
    /// File name.
    pub name: String,
    /// Its text.
    pub text: String,
    /// The header's column names.
    pub header: Vec<String>,
    /// The choice so far.
    pub choice: tracksim_core::measurement::columns::ColumnChoice,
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

/// Measured points scored per frame by [`Session::end_frame`] (about 1 ms natively, a few in wasm).
pub const ERROR_POINTS_PER_FRAME: usize = 10_000;

/// The app's state.
#[derive(Debug)]
pub struct Session {
    /// The overlays' error figures are for an older run.
    errors_dirty: bool,
    /// A run was computed since the last [`Session::end_frame`].
    recomputed: bool,
    /// The error figures being computed across frames: overlay, next point, sums so far.
    error_job: Option<(usize, usize, tracksim_core::metrics::ErrorSums)>,
    /// A log waiting for the user to say which column is time, x and y.
    pub pending_columns: Option<PendingColumns>,
    /// Column choices remembered by header (persisted with the settings).
    pub column_memory: Vec<(String, tracksim_core::measurement::columns::ColumnChoice)>,
    /// What the user has set.
    pub settings: Settings,
    /// The last run that succeeded (what is on screen).
    pub run: Option<Run>,
    /// The settings that produced `run`.
    pub run_settings: Option<Settings>,
    /// The last error message (bad input, failed run), shown inline.
    pub last_error: Option<String>,
    /// Loaded measurements.
    pub overlays: Vec<Overlay>,
    /// The table for mode (c), with the key it was computed for.
    pub table: Option<(Config, CharTable)>,
    /// A table being computed.
    pub table_job: Option<TableJob>,
    /// Playback time, s.
    pub playback_t: f64,
    /// Wall time of the last recompute, ms.
    pub recompute_ms: f64,
    /// CPU time of the last UI frame (layout and tessellation), ms, as eframe reports it.
    pub frame_ms: f64,
    /// Screen rectangles (CSS pixels: x, y, width, height) of a few controls, for automation.
    pub ui_rects: std::collections::BTreeMap<String, [f32; 4]>,
    /// Inputs of paper B's drive-motor sizing form.
    pub sizing: tracksim_core::sizing::SizingInputs,
    /// A long run being computed a slice per frame, with the settings it is for.
    pub pending: Option<(Settings, tracksim_core::sim::Simulation)>,
    /// A fit being computed a few iterations per frame, with the overlay it fits.
    pub fit_job: Option<(usize, tracksim_core::fit::FitJob)>,
    /// The last finished fit: result, the overlay, and the fitted run's path `[t, x, y]`.
    pub fit_result: Option<(tracksim_core::fit::FitResult, usize, Vec<[f64; 3]>)>,
    /// The last sensitivity study (`+-percent`, rows largest first).
    pub sensitivity: Option<(f64, Vec<tracksim_core::fit::Sensitivity>)>,
    /// A loaded slip table (measured steady states of a real robot), its prediction and fit.
    slip: Option<crate::slip_study::SlipStudy>,
    /// The pinned runs, computed from `settings.pins` (the settings each is for, the run or why
    /// it failed).
    pin_runs: Vec<(Settings, Result<Run, String>)>,
    /// The path-following study (its reference and last result).
    pub follow: crate::follow_study::FollowStudy,
    /// Driving live from the keyboard or the on-screen stick.
    pub drive: crate::drive_study::DriveStudy,
}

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

/// What `window.tracksim.state()` returns.
#[derive(Serialize)]
pub struct StateView<'a> {
    /// The preset the settings started from.
    pub preset: &'a str,
    /// Input mode.
    pub mode: &'a str,
    /// Every key and its value.
    pub params: serde_json::Map<String, serde_json::Value>,
    /// End point of the run on screen.
    pub end: Option<EndPoint>,
    /// Error figures of each loaded measurement.
    pub errors: Vec<NamedError<'a>>,
    /// Error figures being computed across frames (a big log after a run change).
    pub errors_pending: bool,
    /// The last error message.
    pub last_error: Option<&'a str>,
    /// Fraction of the characterisation table done, when one is being computed.
    pub table_progress: Option<f64>,
    /// Fraction of a sliced (long) run done, when one is being computed.
    pub run_progress: Option<f64>,
    /// Wall time of the last recompute, ms.
    pub recompute_ms: f64,
    /// CPU time of the last UI frame, ms.
    pub frame_ms: f64,
    /// Screen rectangles of a few controls (CSS pixels `[x, y, w, h]`).
    pub ui_rects: &'a std::collections::BTreeMap<String, [f32; 4]>,
    /// The loaded slip table, if any.
    pub slip: Option<SlipView>,
    /// Live driving, once started.
    pub drive: Option<DriveView>,
}

/// What `state()` says of live driving.
#[derive(Serialize, Clone, Debug, PartialEq)]
pub struct DriveView {
    /// Time runs.
    pub running: bool,
    /// Simulated time, s.
    pub t: f64,
    /// The last bytes sent `[ch2, ch4]`.
    pub bytes: [f64; 2],
    /// Where the sticks came from in the last frame (`keyboard`, `stick`, `gamepad` or empty).
    pub source: &'static str,
    /// The vehicle's pose `[X, Y, psi]` now.
    pub pose: [f64; 3],
}

/// What `state()` says of the slip study.
#[derive(Serialize, Clone, Debug, PartialEq)]
pub struct SlipView {
    /// File name.
    pub name: String,
    /// Rows.
    pub rows: usize,
    /// RMS errors of the current settings' steady states (`None`: no steady state).
    pub score: Option<tracksim_core::slip::SlipScore>,
    /// Fraction of a running fit done.
    pub fit_progress: Option<f64>,
    /// RMS of the weighted residuals per row before and after the last fit, m/s.
    pub fit_rms: Option<[f64; 2]>,
}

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

/// A measurement's name with its errors.
#[derive(Serialize)]
pub struct NamedError<'a> {
    /// File name.
    pub name: &'a str,
    /// Figures.
    #[serde(flatten)]
    pub error: MeasuredError,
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
            overlays: Vec::new(),
            pending_columns: None,
            column_memory: Vec::new(),
            errors_dirty: false,
            recomputed: false,
            error_job: None,
            table: None,
            table_job: None,
            playback_t: 0.0,
            recompute_ms: 0.0,
            frame_ms: 0.0,
            ui_rects: Default::default(),
            sizing: Default::default(),
            pending: None,
            fit_job: None,
            fit_result: None,
            sensitivity: None,
            slip: None,
            pin_runs: Vec::new(),
            follow: Default::default(),
            drive: Default::default(),
        };
        s.update();
        s
    }

    /// Set a key (a [`config::PARAMS`] key or an input key); on error nothing changes and the
    /// message is kept in `last_error`.
    pub fn set_param(&mut self, key: &str, value: f64) -> Result<(), String> {
        let r = self.settings.set(key, value);
        match &r {
            Ok(()) => {
                self.last_error = None;
                self.update();
            }
            Err(e) => self.last_error = Some(e.clone()),
        }
        r
    }

    /// Load a preset's settings.
    pub fn load_preset(&mut self, name: &str) -> Result<(), String> {
        match Settings::from_preset(name) {
            Some(s) => {
                self.settings = s;
                self.last_error = None;
                self.update();
                Ok(())
            }
            None => {
                let e = format!("unknown preset `{name}`");
                self.last_error = Some(e.clone());
                Err(e)
            }
        }
    }

    /// Replace the settings (a loaded parameter file or link); checked first.
    pub fn load_settings(&mut self, settings: Settings) -> Result<(), String> {
        settings.config.validate().map_err(|e| e.to_string())?;
        self.settings = settings;
        self.last_error = None;
        self.update();
        Ok(())
    }

    /// Load a measured run from CSV text; on error the message names the line and column and
    /// every overlay already loaded stays. A log whose time or position columns are not
    /// recognised by name is kept in [`Session::pending_columns`] so the user can say which
    /// they are (a choice remembered for logs with the same header).
    pub fn load_csv(&mut self, name: &str, text: &str) -> Result<(), String> {
        if tracksim_core::slip::SlipTable::looks_like(text) {
            return self.load_slip_table(name, text);
        }
        if tracksim_core::drive::TimedInput::looks_like(text) {
            return self.load_schedule(name, text);
        }
        if tracksim_core::follower::Waypoints::looks_like(text) {
            return match tracksim_core::follower::Waypoints::from_csv(text) {
                Ok(w) => {
                    self.follow.reference = w.points().to_vec();
                    self.follow.result = None;
                    self.last_error = None;
                    Ok(())
                }
                Err(e) => {
                    let e = format!("{name}: {e}");
                    self.last_error = Some(e.clone());
                    Err(e)
                }
            };
        }
        let choice = self.remembered_columns(text).unwrap_or_default();
        self.load_csv_with(name, text, &choice)
    }

    /// [`Session::load_csv`] with the columns chosen by name.
    pub fn load_csv_with(
        &mut self,
        name: &str,
        text: &str,
        columns: &tracksim_core::measurement::columns::ColumnChoice,
    ) -> Result<(), String> {
        match Measured::read(name, text, columns) {
            Err(tracksim_core::measurement::ReadError::MissingColumns {
                missing, header, ..
            }) => {
                let e = format!(
                    "{name}: no column recognised as {}: choose them below",
                    missing.join(", ")
                );
                self.pending_columns = Some(PendingColumns {
                    name: name.into(),
                    text: text.into(),
                    header,
                    choice: columns.clone(),
                });
                self.last_error = Some(e.clone());
                Err(e)
            }
            Err(e) => {
                let e = format!("{name}: {e}");
                self.last_error = Some(e.clone());
                Err(e)
            }
            Ok(m) => {
                if !columns.picks.is_empty() {
                    let sig = header_signature(text);
                    self.column_memory.retain(|(h, _)| *h != sig);
                    self.column_memory.push((sig, columns.clone()));
                }
                self.pending_columns = None;
                let big = m.path.len() + self.overlay_points() > DEFER_ERRORS_ABOVE_POINTS;
                let error = match &self.run {
                    Some(r) if !big => m.error_against(r),
                    _ => MeasuredError {
                        trajectory: None,
                        omega_percent: None,
                    },
                };
                self.overlays.push(Overlay { measured: m, error });
                if big && self.run.is_some() {
                    // a big log's figures are computed across the next frames
                    self.errors_dirty = true;
                    self.error_job = None;
                }
                self.last_error = None;
                Ok(())
            }
        }
    }

    /// Load an input schedule (`t,ch2,ch4` or `t,w_l,w_r`): it drives the run in its mode, the
    /// duration lengthened to cover it; on error nothing changes and the message names the line.
    pub fn load_schedule(&mut self, name: &str, text: &str) -> Result<(), String> {
        match tracksim_core::drive::TimedInput::from_csv(text) {
            Ok(t) => {
                self.settings.set_schedule(t);
                self.last_error = None;
                self.update();
                Ok(())
            }
            Err(e) => {
                let e = format!("{name}: {e}");
                self.last_error = Some(e.clone());
                Err(e)
            }
        }
    }

    /// Follow the reference path with the current vehicle and drive train (the follower's run and
    /// the open loop's; the characterisation is computed once per vehicle).
    pub fn run_follow(&mut self) -> Result<(), String> {
        let config = self.settings.config;
        let r = self.follow.run(&config);
        if let Err(e) = &r {
            self.last_error = Some(e.clone());
        }
        r
    }

    /// Take measured run `k`'s path as the follower's reference.
    pub fn follow_measured(&mut self, k: usize) -> Result<(), String> {
        let o = self.overlays.get(k).ok_or("no such measured run")?;
        self.follow.reference = o.measured.path.iter().map(|p| [p[1], p[2]]).collect();
        self.follow.result = None;
        Ok(())
    }

    /// Pin the run on screen for comparison (named `pin N` unless given a name).
    pub fn pin_run(&mut self, name: Option<&str>) -> Result<(), String> {
        if self.run.is_none() {
            return Err("no run to pin yet".into());
        }
        let n = self.settings.pins.len() + 1;
        let pin = crate::settings::Pin {
            name: name.map_or_else(|| format!("pin {n}"), str::to_owned),
            settings: self
                .run_settings
                .as_ref()
                .unwrap_or(&self.settings)
                .run_key(),
        };
        self.settings.pins.push(pin);
        self.update();
        Ok(())
    }

    /// Remove pinned run `k`.
    pub fn unpin(&mut self, k: usize) {
        if k < self.settings.pins.len() {
            self.settings.pins.remove(k);
        }
        self.update();
    }

    /// Compute the pinned runs that are not yet computed (a pin's run is computed once).
    fn update_pins(&mut self) {
        let mut runs = Vec::with_capacity(self.settings.pins.len());
        for pin in &self.settings.pins {
            let cached = self
                .pin_runs
                .iter()
                .position(|(s, _)| *s == pin.settings)
                .map(|k| self.pin_runs.swap_remove(k));
            runs.push(cached.unwrap_or_else(|| {
                let table = self.table.as_ref().map(|(_, t)| t);
                let run = pin
                    .settings
                    .scenario(table)
                    .and_then(|sc| sc.simulate().map_err(|e| e.to_string()));
                (pin.settings.clone(), run)
            }));
        }
        self.pin_runs = runs;
    }

    /// The pinned runs that ran, with their differences from the run on screen.
    pub fn pins(&self) -> Vec<PinView<'_>> {
        let Some(current) = &self.run else {
            return Vec::new();
        };
        let here = current.path();
        let end = current.samples.last().map_or([0.0; 2], |s| [s.x, s.y]);
        self.settings
            .pins
            .iter()
            .zip(&self.pin_runs)
            .filter_map(|(pin, (_, r))| {
                let run = r.as_ref().ok()?;
                let e = run.samples.last()?;
                let rms_m = tracksim_core::metrics::trajectory_error(&here, &run.path())
                    .map_or(f64::NAN, |t| t.rms_m);
                Some(PinView {
                    name: &pin.name,
                    run,
                    end_gap_m: (e.x - end[0]).hypot(e.y - end[1]),
                    rms_m,
                })
            })
            .collect()
    }

    /// Lay a ground map (JSON, `docs/model.md` section 16) under the run; on error nothing changes
    /// and the message names the region or the place in the file.
    pub fn load_ground(&mut self, text: &str) -> Result<(), String> {
        let r = serde_json::from_str::<tracksim_core::ground::Ground>(text)
            .map_err(|e| format!("ground map: {e}"))
            .and_then(|g| g.check().map(|()| g).map_err(|e| e.to_string()));
        match r {
            Ok(g) => {
                self.settings.ground = Some(g);
                self.last_error = None;
                self.update();
                Ok(())
            }
            Err(e) => {
                self.last_error = Some(e.clone());
                Err(e)
            }
        }
    }

    /// Remove region `k` of the ground map (the last one removes the map).
    pub fn remove_ground_region(&mut self, k: usize) {
        if let Some(g) = self.settings.ground.as_mut() {
            if k < g.regions.len() {
                g.regions.remove(k);
            }
            if g.regions.is_empty() {
                self.settings.ground = None;
            }
        }
        self.update();
    }

    /// Give region `k` of the ground map a soil preset.
    pub fn set_ground_soil(&mut self, k: usize, preset: &str) -> Result<(), String> {
        let soil =
            tracksim_core::soil::find(preset).ok_or_else(|| format!("unknown soil `{preset}`"))?;
        self.edit_ground(|g| {
            let r = g.regions.get_mut(k).ok_or("no such region")?;
            r.soil = Some(soil.soil);
            Ok(())
        })
    }

    /// Give region `k` of the ground map its own plane slope (a ramp), or none (the slope below).
    pub fn set_ground_slope(
        &mut self,
        k: usize,
        slope: Option<tracksim_core::slope::Slope>,
    ) -> Result<(), String> {
        self.edit_ground(|g| {
            let r = g.regions.get_mut(k).ok_or("no such region")?;
            r.slope = slope;
            Ok(())
        })
    }

    /// Add a region on top of the ground map (a drawn polygon); refused, with nothing changed,
    /// when it fails the map's check (fewer than three vertices, neither soil nor slope).
    pub fn add_ground_region(
        &mut self,
        region: tracksim_core::ground::Region,
    ) -> Result<(), String> {
        if self.settings.ground.is_none() {
            self.settings.ground = Some(tracksim_core::ground::Ground::default());
        }
        let r = self.edit_ground(|g| {
            g.regions.push(region);
            Ok(())
        });
        if r.is_err()
            && self
                .settings
                .ground
                .as_ref()
                .is_some_and(|g| g.regions.is_empty())
        {
            self.settings.ground = None;
        }
        r
    }

    /// Change the ground map; kept only if the changed map passes its check, and the run
    /// recomputed.
    fn edit_ground(
        &mut self,
        edit: impl FnOnce(&mut tracksim_core::ground::Ground) -> Result<(), &'static str>,
    ) -> Result<(), String> {
        let g = self.settings.ground.as_ref().ok_or("no ground map")?;
        let mut changed = g.clone();
        edit(&mut changed)?;
        changed.check().map_err(|e| e.to_string())?;
        self.settings.ground = Some(changed);
        self.update();
        Ok(())
    }

    /// Stop driving the run by a schedule: the slider values drive it again.
    pub fn clear_schedule(&mut self) {
        self.settings.schedule = None;
        self.update();
    }

    /// Load a slip table (it replaces the one loaded before only if it reads).
    pub fn load_slip_table(&mut self, name: &str, text: &str) -> Result<(), String> {
        match crate::slip_study::SlipStudy::read(name, text) {
            Ok(st) => {
                self.slip = Some(st);
                self.last_error = None;
                Ok(())
            }
            Err(e) => {
                self.last_error = Some(e.clone());
                Err(e)
            }
        }
    }

    /// The loaded slip table's study, if any.
    pub fn slip(&self) -> Option<&crate::slip_study::SlipStudy> {
        self.slip.as_ref()
    }

    /// The slip table's study with its prediction for the current settings brought up to date.
    pub fn slip_predicted(&mut self) -> Option<&mut crate::slip_study::SlipStudy> {
        let config = self.settings.config;
        let st = self.slip.as_mut()?;
        st.prediction(&config);
        Some(st)
    }

    /// Start a slip fit of `keys` from the current settings.
    pub fn start_slip_fit(&mut self, keys: &[&str]) -> Result<(), String> {
        let sc = self.study_scenario()?;
        let st = self.slip.as_mut().ok_or("load a slip table first")?;
        st.start_fit(&sc, keys)
    }

    /// Advance the slip fit within the frame's budget; true while it runs.
    pub fn update_slip_fit(&mut self) -> bool {
        self.slip
            .as_mut()
            .is_some_and(|st| st.step(FIT_BUDGET_MS, crate::platform::now_ms))
    }

    /// Stop the slip fit.
    pub fn cancel_slip_fit(&mut self) {
        if let Some(st) = self.slip.as_mut() {
            st.cancel();
        }
    }

    /// Put the slip fit's values on the sliders.
    pub fn apply_slip_fit(&mut self) -> Result<(), String> {
        let values = self
            .slip
            .as_ref()
            .and_then(|st| st.fitted_values())
            .ok_or("no slip fit to apply")?;
        for (k, v) in values {
            self.settings.set(&k, v)?;
        }
        self.update();
        Ok(())
    }

    /// Measured points on screen, all overlays together.
    pub fn overlay_points(&self) -> usize {
        self.overlays.iter().map(|o| o.measured.path.len()).sum()
    }

    /// Compute the overlays' error figures against the run on screen now, if the run has changed
    /// since (all at once: for tests and small logs).
    pub fn refresh_errors(&mut self) {
        if !self.errors_dirty {
            return;
        }
        if let Some(run) = &self.run {
            for o in &mut self.overlays {
                o.error = o.measured.error_against(run);
            }
        }
        self.errors_dirty = false;
        self.error_job = None;
    }

    /// Whether error figures are being computed across frames.
    pub fn errors_pending(&self) -> bool {
        self.errors_dirty
    }

    /// Called once per frame after the UI. Big overlays' error figures are computed across
    /// frames, [`ERROR_POINTS_PER_FRAME`] measured points a frame, starting in the first frame
    /// without a new run: once per run change, and every frame stays short. True while figures
    /// wait (ask for another frame).
    pub fn end_frame(&mut self) -> bool {
        if std::mem::take(&mut self.recomputed) || !self.errors_dirty {
            return self.errors_dirty;
        }
        let Some(run) = &self.run else {
            self.errors_dirty = false;
            return false;
        };
        let pred = run.path();
        let index = tracksim_core::metrics::PathIndex::new(&pred);
        let (mut i, mut at, mut sums) = self.error_job.take().unwrap_or_default();
        let mut budget = ERROR_POINTS_PER_FRAME;
        while i < self.overlays.len() && budget > 0 {
            let path = &self.overlays[i].measured.path;
            let end = (at + budget).min(path.len());
            sums.add(&pred, &index, &path[at..end]);
            budget -= end - at;
            at = end;
            if at >= path.len() {
                let o = &mut self.overlays[i];
                let mut e = o.measured.error_against_without_path(run);
                e.trajectory = sums.finish(tracksim_core::metrics::extent_m(&o.measured.path));
                o.error = e;
                i += 1;
                at = 0;
                sums = Default::default();
            }
        }
        if i >= self.overlays.len() {
            self.errors_dirty = false;
        } else {
            self.error_job = Some((i, at, sums));
        }
        self.errors_dirty
    }

    /// The column choice remembered for a log with this text's header, if any.
    pub fn remembered_columns(
        &self,
        text: &str,
    ) -> Option<tracksim_core::measurement::columns::ColumnChoice> {
        let sig = header_signature(text);
        self.column_memory
            .iter()
            .find(|(h, _)| *h == sig)
            .map(|(_, c)| c.clone())
    }

    /// Place overlay `i` as logged or moved to the run's start pose; the error figures follow.
    pub fn set_placement(
        &mut self,
        i: usize,
        how: tracksim_core::measurement::placement::Placement,
    ) -> Result<(), String> {
        let start = self.settings.config.params.initial_pose;
        let run = self.run.as_ref();
        let Some(o) = self.overlays.get_mut(i) else {
            return Err(format!("no measurement {i}"));
        };
        o.measured.set_placement(how, start)?;
        if let Some(r) = run {
            o.error = o.measured.error_against(r);
        }
        Ok(())
    }

    /// Start the run at overlay `i`'s first pose and speed (sets `X0`, `Y0`, `psi0`, `V0`).
    pub fn start_run_at_log(&mut self, i: usize) -> Result<(), String> {
        let Some(o) = self.overlays.get(i) else {
            return Err(format!("no measurement {i}"));
        };
        let (x, y, psi, v) = tracksim_core::measurement::placement::start_from_log(&o.measured.raw)
            .ok_or(
                "the log's first heading cannot be told (no heading column and it barely moves)",
            )?;
        let mut c = self.settings.config;
        for (k, val) in [("X0", x), ("Y0", y), ("psi0", psi), ("V0", v)] {
            c.set(k, val).map_err(|e| e.to_string())?;
        }
        self.settings.config = c;
        for o in &mut self.overlays {
            if o.measured.placement == tracksim_core::measurement::placement::Placement::AlignStart
            {
                let _ = o.measured.set_placement(
                    tracksim_core::measurement::placement::Placement::AsLogged,
                    [0.0; 3],
                );
            }
        }
        self.update();
        Ok(())
    }

    /// Remove overlay `i`.
    pub fn remove_overlay(&mut self, i: usize) {
        if i < self.overlays.len() {
            self.overlays.remove(i);
        }
    }

    /// Fraction of the characterisation table done, if one is being computed.
    pub fn table_progress(&self) -> Option<f64> {
        self.table_job
            .as_ref()
            .map(|j| j.points.len() as f64 / (j.sweep.ch2.len() * j.sweep.ch4.len()) as f64)
    }

    /// Bring the run up to date with the settings. Sprocket and byte runs are recomputed at once;
    /// a target run first needs the characterisation table, which is computed a few points per
    /// call. Returns true while work remains (call again next frame).
    pub fn update(&mut self) -> bool {
        self.update_pins();
        // pins do not change the run on screen
        if self.run_settings.as_ref().map(Settings::run_key) == Some(self.settings.run_key()) {
            self.run_settings = Some(self.settings.clone());
            return false;
        }
        let table = if self.settings.needs_table() {
            let key = self.settings.table_key();
            match &self.table {
                Some((k, t)) if *k == key => Some(t.clone()),
                _ => {
                    if self.advance_table(key) {
                        return true;
                    }
                    self.table.as_ref().map(|(_, t)| t.clone())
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
        };
        self.recompute_ms = crate::platform::now_ms() - t0;
        match result {
            Ok(run) => {
                self.playback_t = self.playback_t.min(run.samples.last().map_or(0.0, |s| s.t));
                self.run = Some(run);
                self.errors_dirty = true;
                self.recomputed = true;
                self.error_job = None;
                if self.overlay_points() <= DEFER_ERRORS_ABOVE_POINTS {
                    self.refresh_errors();
                }
                self.last_error = None;
            }
            Err(e) => {
                self.last_error = Some(format!(
                    "run failed (the last good run stays on screen): {e}"
                ))
            }
        }
        self.run_settings = Some(self.settings.clone());
        false
    }

    /// Advance the sliced run for the current settings by one slice: `Ok(None)` while unfinished.
    fn advance_pending(&mut self, table: Option<&CharTable>) -> Result<Option<Run>, String> {
        if self
            .pending
            .as_ref()
            .is_none_or(|(s, _)| *s != self.settings)
        {
            let sim = self
                .settings
                .scenario(table)?
                .start()
                .map_err(|e| e.to_string())?;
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
                Err(e.to_string())
            }
        }
    }

    /// The scenario the fitter and the sensitivity study vary: the current settings with the
    /// adaptive integrator (hundreds of runs: the cheap scheme for the same accuracy).
    fn study_scenario(&self) -> Result<tracksim_core::Scenario, String> {
        let table = self.table.as_ref().map(|(_, t)| t);
        let mut sc = self.settings.scenario(table)?;
        sc.config.run.integrator = tracksim_core::config::IntegratorKind::Adaptive;
        Ok(sc)
    }

    /// Start fitting `keys` (bounds 1/4 to 4 times the current values, within their valid ranges)
    /// and optionally a clock offset of up to 1 s, to overlay `overlay`; `path_aligned` fits the
    /// shape alone (no clock offset then).
    pub fn start_fit(
        &mut self,
        overlay: usize,
        keys: &[&str],
        clock_offset: bool,
        path_aligned: bool,
    ) -> Result<(), String> {
        let meas = self
            .overlays
            .get(overlay)
            .ok_or("no such measured run")?
            .measured
            .path
            .clone();
        let sc = self.study_scenario()?;
        // the core's default bounds, the CLI's too
        let free = keys
            .iter()
            .map(|&key| {
                tracksim_core::fit::FreeParam::around(key, &sc.config)
                    .ok_or_else(|| format!("unknown parameter `{key}`"))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let opt = tracksim_core::fit::FitOptions {
            max_time_offset_s: clock_offset.then_some(1.0),
            path_aligned,
            ..Default::default()
        };
        let job =
            tracksim_core::fit::FitJob::new(&sc, &free, &meas, &opt).map_err(|e| e.to_string())?;
        self.fit_job = Some((overlay, job));
        self.fit_result = None;
        Ok(())
    }

    /// Advance the fit within the frame's budget; true while it runs.
    pub fn update_fit(&mut self) -> bool {
        let Some((overlay, job)) = self.fit_job.as_mut() else {
            return false;
        };
        let t0 = crate::platform::now_ms();
        while !job.step() {
            if crate::platform::now_ms() - t0 > FIT_BUDGET_MS {
                return true;
            }
        }
        let overlay = *overlay;
        let result = job.result();
        self.fit_job = None;
        // the fitted run, for the before/after comparison
        let mut path = Vec::new();
        if let Ok(mut sc) = self.study_scenario() {
            for p in result.params.iter().filter(|p| p.key != "t_offset") {
                let _ = sc.config.set(&p.key, p.value);
            }
            if let Ok(run) = sc.simulate() {
                let off = result
                    .params
                    .iter()
                    .find(|p| p.key == "t_offset")
                    .map_or(0.0, |p| p.value);
                path = run.samples.iter().map(|s| [s.t - off, s.x, s.y]).collect();
            }
        }
        self.fit_result = Some((result, overlay, path));
        false
    }

    /// Fraction of the fit done, if one runs.
    pub fn fit_progress(&self) -> Option<f64> {
        self.fit_job.as_ref().map(|(_, j)| j.progress())
    }

    /// Stop the fit (nothing changes).
    pub fn cancel_fit(&mut self) {
        self.fit_job = None;
    }

    /// Put the fitted values on the sliders (the clock offset is a property of the log, not applied).
    pub fn apply_fit(&mut self) -> Result<(), String> {
        let (result, ..) = self.fit_result.as_ref().ok_or("no fit to apply")?;
        let values: Vec<(String, f64)> = result
            .params
            .iter()
            .filter(|p| p.key != "t_offset")
            .map(|p| (p.key.clone(), p.value))
            .collect();
        for (k, v) in values {
            self.settings.set(&k, v)?;
        }
        self.update();
        Ok(())
    }

    /// Vary each of [`FIT_KEYS`] and the vehicle's m, I, b, l by `+-percent` and keep the fan of paths.
    pub fn run_sensitivity(&mut self, percent: f64) -> Result<(), String> {
        let sc = self.study_scenario()?;
        let keys = tracksim_core::fit::SENSITIVITY_KEYS;
        let rows =
            tracksim_core::fit::sensitivity(&sc, &keys, percent).map_err(|e| e.to_string())?;
        self.sensitivity = Some((percent, rows));
        Ok(())
    }

    /// Fraction of a sliced run done, if one is being computed.
    pub fn run_progress(&self) -> Option<f64> {
        self.pending.as_ref().map(|(_, sim)| sim.progress())
    }

    /// Advance the table job for `key`; true while it is unfinished.
    fn advance_table(&mut self, key: Config) -> bool {
        if self.table_job.as_ref().is_none_or(|j| j.key != key) {
            self.table_job = Some(TableJob {
                key,
                sweep: Sweep::default(),
                points: Vec::new(),
            });
        }
        let job = self.table_job.as_mut().expect("set above");
        let total = job.sweep.ch2.len() * job.sweep.ch4.len();
        for _ in 0..TABLE_POINTS_PER_FRAME {
            let k = job.points.len();
            if k == total {
                break;
            }
            let (c2, c4) = (
                job.sweep.ch2[k / job.sweep.ch4.len()],
                job.sweep.ch4[k % job.sweep.ch4.len()],
            );
            match steady_response(&job.key, c2, c4, job.sweep.settle_s) {
                Ok(p) => job.points.push(p),
                Err(e) => {
                    self.last_error = Some(format!(
                        "characterisation failed at ch2 = {c2}, ch4 = {c4}: {e}"
                    ));
                    self.table_job = None;
                    self.run_settings = Some(self.settings.clone());
                    return false;
                }
            }
        }
        if job.points.len() < total {
            return true;
        }
        let job = self.table_job.take().expect("present");
        match CharTable::from_points(job.points) {
            Ok(t) => self.table = Some((job.key, t)),
            Err(e) => self.last_error = Some(e.to_string()),
        }
        false
    }

    /// The sample nearest the playback time.
    pub fn playback_sample(&self) -> Option<&tracksim_core::Sample> {
        let run = self.run.as_ref()?;
        let k = run.samples.partition_point(|s| s.t < self.playback_t);
        run.samples.get(k.min(run.samples.len().saturating_sub(1)))
    }

    /// The state as JSON text (for `window.tracksim.state()`).
    pub fn state_json(&mut self) -> String {
        let config_now = self.settings.config;
        let slip = self.slip_predicted().map(|st| {
            let p = st.prediction(&config_now).clone();
            SlipView {
                name: st.name.clone(),
                rows: st.table.rows.len(),
                score: st.score(&p),
                fit_progress: st.progress(),
                fit_rms: st
                    .result
                    .as_ref()
                    .map(|(r, _)| [r.rms_before_m, r.rms_after_m]),
            }
        });
        let mut params = serde_json::Map::new();
        for s in config::PARAMS {
            params.insert(
                s.key.into(),
                serde_json::json!((s.get)(&self.settings.config)),
            );
        }
        for (k, ..) in INPUT_KEYS {
            params.insert((*k).into(), serde_json::json!(self.settings.get(k)));
        }
        let view = StateView {
            preset: &self.settings.preset,
            mode: self.settings.mode.label(),
            params,
            end: self.end_point(),
            errors: self
                .overlays
                .iter()
                .map(|o| NamedError {
                    name: &o.measured.name,
                    error: o.error,
                })
                .collect(),
            errors_pending: self.errors_pending(),
            last_error: self.last_error.as_deref(),
            table_progress: self.table_progress(),
            run_progress: self.run_progress(),
            recompute_ms: self.recompute_ms,
            frame_ms: self.frame_ms,
            ui_rects: &self.ui_rects,
            slip,
            drive: self.drive.live.as_ref().map(|live| {
                let now = live.samples().last();
                DriveView {
                    running: self.drive.running,
                    t: live.time_s(),
                    bytes: [self.drive.bytes.0, self.drive.bytes.1],
                    source: self.drive.source,
                    pose: now.map_or([0.0; 3], |s| [s.x, s.y, s.psi]),
                }
            }),
        };

        serde_json::to_string(&view).unwrap_or_else(|e| format!("{{\"last_error\": \"{e}\"}}"))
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

    /// Load parameters exported by [`Session::params_json`].
    pub fn import_params(&mut self, text: &str) -> Result<(), String> {
        // a ground map file has `regions` at the top
        let is_ground = serde_json::from_str::<serde_json::Value>(text)
            .ok()
            .and_then(|v| v.get("regions").map(|_| ()))
            .is_some();
        if is_ground {
            return self.load_ground(text);
        }
        let r = serde_json::from_str::<Settings>(text)
            .map_err(|e| format!("parameter file: {e}"))
            .and_then(|s| self.load_settings(s));
        if let Err(e) = &r {
            self.last_error = Some(e.clone());
        }
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pinned_runs_compare_and_travel_with_the_link() {
        let mut s = Session::new(Settings::from_preset("paper-a-right-turn").unwrap());
        s.pin_run(None).unwrap();
        s.set_param("mu_y", 0.3).unwrap();
        let pins = s.pins();
        assert_eq!(pins.len(), 1);
        assert_eq!(pins[0].name, "pin 1");
        assert!(
            pins[0].end_gap_m > 0.05 && pins[0].rms_m > 0.01,
            "{:?}",
            (pins[0].end_gap_m, pins[0].rms_m)
        );
        // the pin is the run before the change
        let pinned_mu_y = s.settings.pins[0].settings.config.params.friction.mu_y;
        assert_eq!(pinned_mu_y, 0.55);
        // pinning twice, then through the share link: recomputed from its settings
        s.pin_run(Some("soft")).unwrap();
        let back = crate::share::parse_fragment(&crate::share::fragment(&s.settings)).unwrap();
        let mut other = Session::new(back);
        other.update();
        let names: Vec<&str> = other.pins().iter().map(|p| p.name).collect();
        assert_eq!(names, ["pin 1", "soft"]);
        // the second pin is the run on screen: no difference
        assert!(other.pins()[1].end_gap_m < 1e-9);
        other.unpin(0);
        assert_eq!(other.pins().len(), 1);
    }

    #[test]
    fn a_ground_map_file_lays_soil_under_the_run_and_travels_with_the_link() {
        let mut s = Session::new(Settings::from_preset("paper-a-straight").unwrap());
        s.settings.set_soil("heavy-clay").unwrap();
        s.update();
        assert!(s.end_point().unwrap().psi.abs() < 1e-9);
        let map = r#"{"regions": [{"name": "sand", "soil": "dry-sand",
            "shape": {"rect": {"x0": -100, "y0": 0, "x1": 100, "y1": 50}}}]}"#;
        s.import_params(map).unwrap();
        let psi = s.end_point().unwrap().psi;
        assert!(psi > 0.01, "pulls toward the sand: {psi}");
        // the share link and the export carry it
        let back = crate::share::parse_fragment(&crate::share::fragment(&s.settings)).unwrap();
        assert!(back.ground == s.settings.ground && back.ground.is_some());
        // a bad map names what is wrong and changes nothing
        let e = s
            .import_params(r#"{"regions": [{"name": "x", "soil": "nope", "shape": {"rect": {"x0": 0, "y0": 0, "x1": 1, "y1": 1}}}]}"#)
            .unwrap_err();
        assert!(e.contains("unknown soil preset `nope`"), "{e}");
        assert_eq!(s.settings.ground.as_ref().unwrap().regions.len(), 1);
        // the region's soil can be changed, and the region removed
        s.set_ground_soil(0, "heavy-clay").unwrap();
        assert!(
            s.end_point().unwrap().psi.abs() < 1e-9,
            "clay on clay: straight again"
        );
        s.remove_ground_region(0);
        assert!(s.settings.ground.is_none());
    }

    #[test]
    fn a_schedule_file_drives_the_run_until_cleared() {
        let mut s = Session::new(Settings::from_preset("paper-a-bytes-right-turn").unwrap());
        let constant_end = s.end_point().unwrap();
        // straight for 4 s, then a hard left, then stop: a path no constant input gives
        s.load_csv("drive.csv", "t,ch2,ch4\n0,200,128\n4,200,60\n8,128,128\n")
            .unwrap();
        assert!(s.settings.active_schedule().is_some());
        assert!(s.settings.config.run.t_end_s >= 8.0);
        let end = s.end_point().unwrap();
        assert!((end.x - constant_end.x).abs() + (end.y - constant_end.y).abs() > 0.1);
        assert!(end.psi > 0.3, "the left turn shows: {end:?}");
        // an edit of another parameter keeps the schedule
        s.set_param("mu_y", 0.5).unwrap();
        assert!(s.settings.active_schedule().is_some());
        // a broken schedule names its line and changes nothing
        let e = s
            .load_csv("bad.csv", "t,ch2,ch4\n0,128,128\n1,999,128\n")
            .unwrap_err();
        assert!(e.starts_with("bad.csv") && e.contains("line 3"), "{e}");
        assert!(s.settings.active_schedule().is_some());
        s.clear_schedule();
        assert!(s.settings.active_schedule().is_none());
    }

    #[test]
    fn bad_csv_keeps_the_old_overlay() {
        let mut s = Session::default();
        s.load_csv("good.csv", "t,x,y\n0,0,0\n1,0.5,-0.1\n2,1,-0.4\n")
            .unwrap();
        let e = s
            .load_csv("bad.csv", "t,x,y\n0,0,0\n1,abc,0\n")
            .unwrap_err();
        assert!(e.contains("line 3, column `x`"), "{e}");
        assert_eq!(s.overlays.len(), 1);
        assert!(s.overlays[0].error.trajectory.is_some());
        assert!(s.state_json().contains("line 3"));
    }

    #[test]
    fn unknown_columns_are_asked_for_remembered_and_logs_placed() {
        let mut s = Session::default();
        let text = "zeit_ms;ost;nord\n0;5;3\n1000;5;3.5\n2000;5;4\n";
        let e = s.load_csv("robot.csv", text).unwrap_err();
        assert!(e.contains("choose them"), "{e}");
        let p = s.pending_columns.clone().unwrap();
        assert_eq!(p.header.len(), 3);
        let choice =
            tracksim_core::measurement::columns::ColumnChoice::parse("t=zeit_ms:ms,x=ost,y=nord")
                .unwrap();
        s.load_csv_with(&p.name, &p.text, &choice).unwrap();
        assert!(s.pending_columns.is_none());
        assert_eq!(s.overlays[0].measured.path[1], [1.0, 5.0, 3.5]);
        // the same header again: the choice is remembered
        s.load_csv("robot2.csv", text).unwrap();
        assert_eq!(s.overlays.len(), 2);
        // moved to the run's start: begins at the origin heading +X
        s.set_placement(
            0,
            tracksim_core::measurement::placement::Placement::AlignStart,
        )
        .unwrap();
        let m = &s.overlays[0].measured;
        assert!(m.path[0][1].abs() < 1e-12 && (m.path[2][1] - 1.0).abs() < 1e-12);
        assert!(s.overlays[0].error.trajectory.is_some());
        // or the run starts where the log starts
        s.start_run_at_log(1).unwrap();
        let c = s.settings.config;
        assert_eq!(c.params.initial_pose[0], 5.0);
        assert!((c.params.initial_pose[2] - core::f64::consts::FRAC_PI_2).abs() < 1e-12);
        let first = s.run.as_ref().unwrap().samples[0];
        assert_eq!((first.x, first.y), (5.0, 3.0));
    }

    #[test]
    fn failed_run_keeps_the_last_good_one() {
        let mut s = Session::default();
        let before = s.end_point().unwrap();
        s.settings.config.run.integrator = tracksim_core::config::IntegratorKind::Rk4;
        s.set_param("dt", 0.05).unwrap();
        s.set_param("K", 1e-4).unwrap();
        assert!(
            s.last_error.as_deref().unwrap_or("").contains("stopped at"),
            "{:?}",
            s.last_error
        );
        assert!(s.run.is_some());
        assert_ne!(s.end_point(), None);
        let _ = before;
    }

    #[test]
    fn fit_runs_across_frames_and_applies() {
        // a "measurement": the same preset with mu_y = 0.45
        let mut truth = Session::default();
        truth.set_param("mu_y", 0.45).unwrap();
        let run = truth.run.clone().unwrap();
        let mut csv = String::from("t,x,y\n");
        for smp in run.samples.iter().step_by(10) {
            csv += &format!("{},{},{}\n", smp.t, smp.x, smp.y);
        }
        let mut s = Session::default();
        s.load_csv("log.csv", &csv).unwrap();
        s.start_fit(0, &["mu_y"], false, false).unwrap();
        let mut frames = 0;
        while s.update_fit() {
            frames += 1;
            assert!(s.fit_progress().is_some());
        }
        let _ = frames;
        let (r, overlay, path) = s.fit_result.clone().unwrap();
        assert_eq!(overlay, 0);
        assert!(!path.is_empty());
        assert!((r.params[0].value - 0.45).abs() < 0.01, "{:?}", r.params);
        s.apply_fit().unwrap();
        assert!((s.settings.config.params.friction.mu_y - r.params[0].value).abs() < 1e-12);
        assert!(s.overlays[0].error.trajectory.unwrap().rms_m < 0.01);
        s.run_sensitivity(10.0).unwrap();
        assert_eq!(
            s.sensitivity.as_ref().unwrap().1.len(),
            tracksim_core::fit::SENSITIVITY_KEYS.len()
        );
    }

    #[test]
    fn induction_runs_are_computed_in_slices() {
        let mut settings = Settings::from_preset("paper-b-straight-v1").unwrap();
        settings.config.run.t_end_s = 45.0;
        let mut s = Session::new(settings);
        let mut frames = 1;
        while s.update() {
            frames += 1;
            let p = s.run_progress().unwrap();
            assert!(p > 0.0 && p < 1.0);
        }
        assert!(frames >= 4, "45 s in 10 s slices: {frames} frames");
        let e = s.end_point().unwrap();
        assert!(s.last_error.is_none(), "{:?}", s.last_error);
        // the sliced run agrees with a single call to within the adaptive tolerance
        let whole = s.settings.scenario(None).unwrap().simulate().unwrap();
        let w = whole.samples.last().unwrap();
        assert!(
            (w.x - e.x).abs() < 1e-4 && (w.t - e.t).abs() < 1e-12,
            "{} vs {}",
            w.x,
            e.x
        );
    }

    #[test]
    fn target_mode_computes_the_table_in_slices() {
        let mut s = Session::default();
        s.settings.mode = crate::settings::InputMode::Target;
        s.settings.speed = 0.4;
        s.settings.radius = 2.0;
        let mut frames = 0;
        while s.update() {
            frames += 1;
            assert!(s.table_progress().unwrap() < 1.0);
        }
        assert!(frames >= 77 / TABLE_POINTS_PER_FRAME, "{frames} frames");
        let e = s.end_point().unwrap();
        assert!(e.y < 0.0, "turns right");
        assert!(s.last_error.is_none(), "{:?}", s.last_error);
    }
}
