//! Studies over the run: pinned runs, path following, the path fit and sensitivity, the slip table
//! and its fit.

use super::*;

impl Session {
    /// Follow the reference path with the current vehicle and drive train (the follower's run and
    /// the open loop's; the characterisation is computed once per vehicle).
    pub fn run_follow(&mut self) -> Result<(), SessionError> {
        let config = self.settings.config;
        let r = self.follow.run(&config).map_err(SessionError::Run);
        self.recorded(r)
    }

    /// Take measured run `k`'s path as the follower's reference.
    pub fn follow_measured(&mut self, k: usize) -> Result<(), SessionError> {
        let o = self
            .logs
            .overlays
            .get(k)
            .ok_or(SessionError::Missing("no such measured run"))?;
        self.follow.reference = o.measured.path.iter().map(|p| [p[1], p[2]]).collect();
        self.follow.result = None;
        Ok(())
    }

    /// Pin the run on screen for comparison (named `pin N` unless given a name).
    pub fn pin_run(&mut self, name: Option<&str>) -> Result<(), SessionError> {
        if self.run.is_none() {
            return Err(SessionError::Missing("no run to pin yet"));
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
    pub(super) fn update_pins(&mut self) {
        let mut runs = Vec::with_capacity(self.settings.pins.len());
        for pin in &self.settings.pins {
            let cached = self
                .pin_runs
                .iter()
                .position(|(s, _)| *s == pin.settings)
                .map(|k| self.pin_runs.swap_remove(k));
            runs.push(cached.unwrap_or_else(|| {
                let table = self.inverse.table.as_ref().map(|(_, t)| t);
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

    /// Load a slip table (it replaces the one loaded before only if it reads).
    pub fn load_slip_table(&mut self, name: &str, text: &str) -> Result<(), SessionError> {
        match crate::studies::slip::SlipStudy::read(
            name,
            text,
            self.settings.config.params.drive_train.motor.gear_ratio,
        )
        .map_err(SessionError::File)
        {
            Ok(mut st) => {
                st.refresh(&self.settings.config);
                self.slip = Some(st);
                self.last_error = None;
                // a slip table is seen in its own view
                self.ui.tab = crate::ui_state::Tab::Slip;
                Ok(())
            }
            Err(e) => self.fail(e),
        }
    }

    /// The loaded slip table's study, if any, its prediction for the current settings (brought
    /// up to date by every [`Session::update`]).
    pub fn slip(&self) -> Option<&crate::studies::slip::SlipStudy> {
        self.slip.as_ref()
    }

    /// Start a slip fit of `keys` from the current settings.
    pub fn start_slip_fit(&mut self, keys: &[&str]) -> Result<(), SessionError> {
        let sc = self.study_scenario()?;
        let st = self
            .slip
            .as_mut()
            .ok_or(SessionError::Missing("load a slip table first"))?;
        st.start_fit(&sc, keys).map_err(SessionError::Param)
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
    pub fn apply_slip_fit(&mut self) -> Result<(), SessionError> {
        let values = self
            .slip
            .as_ref()
            .and_then(|st| st.fitted_values())
            .ok_or(SessionError::Missing("no slip fit to apply"))?;
        for (k, v) in values {
            self.settings.set(&k, v).map_err(SessionError::Param)?;
        }
        self.update();
        Ok(())
    }

    /// The scenario the fitter and the sensitivity study vary: the current settings with the
    /// adaptive integrator (hundreds of runs: the cheap scheme for the same accuracy).
    pub(super) fn study_scenario(&self) -> Result<tracksim_core::Scenario, SessionError> {
        study_scenario(&self.settings, self.inverse.table.as_ref().map(|(_, t)| t))
    }

    /// Start fitting `keys` (the core's default bounds around the current values, the CLI's
    /// too) and optionally a clock offset of up to 1 s, to overlay `overlay`; `path_aligned`
    /// fits the shape alone (no clock offset then).
    pub fn start_fit(
        &mut self,
        overlay: usize,
        keys: &[&str],
        clock_offset: bool,
        path_aligned: bool,
    ) -> Result<(), SessionError> {
        let meas = &self
            .logs
            .overlays
            .get(overlay)
            .ok_or(SessionError::Missing("no such measured run"))?
            .measured
            .path;
        let sc = self.study_scenario()?;
        self.path_fit
            .start(&sc, overlay, meas, keys, clock_offset, path_aligned)
            .map_err(SessionError::Param)
    }

    /// Advance the fit within the frame's budget; true while it runs.
    pub fn update_fit(&mut self) -> bool {
        let (settings, table) = (&self.settings, self.inverse.table.as_ref().map(|(_, t)| t));
        let base = || study_scenario(settings, table).ok();
        self.path_fit
            .step(FIT_BUDGET_MS, crate::platform::now_ms, base)
    }

    /// Fraction of the fit done, if one runs.
    pub fn fit_progress(&self) -> Option<f64> {
        self.path_fit.progress()
    }

    /// Stop the fit (nothing changes).
    pub fn cancel_fit(&mut self) {
        self.path_fit.cancel();
    }

    /// Put the fitted values on the sliders (the clock offset is a property of the log, not applied).
    pub fn apply_fit(&mut self) -> Result<(), SessionError> {
        let values = self
            .path_fit
            .fitted_values()
            .ok_or(SessionError::Missing("no fit to apply"))?;
        for (k, v) in values {
            self.settings.set(&k, v).map_err(SessionError::Param)?;
        }
        self.update();
        Ok(())
    }

    /// The sensitivity study of the current settings at `+-percent`, with its fan of paths.
    pub fn run_sensitivity(&mut self, percent: f64) -> Result<(), SessionError> {
        let sc = self.study_scenario()?;
        self.path_fit
            .run_sensitivity(&sc, percent)
            .map_err(SessionError::Run)
    }

    /// Start (or resume) driving live: the current vehicle and drive train on the ground map, if
    /// any.
    pub fn start_driving(&mut self) -> Result<(), SessionError> {
        let config = self.settings.config;
        let r = self
            .drive
            .start(&config, self.settings.ground.as_ref())
            .map_err(SessionError::Run);
        self.recorded(r)
    }

    /// Drive for `wall_dt_s` of wall-clock time with the sticks at `(throttle, steering)`; a run
    /// that fails stops driving and says why.
    pub fn drive_for(&mut self, wall_dt_s: f64, throttle: f64, steering: f64) {
        if let Err(e) = self.drive.tick(wall_dt_s, throttle, steering) {
            self.drive.running = false;
            self.report(SessionError::Run(e));
        }
    }
}

/// The scenario the studies vary: `settings` with the adaptive integrator (hundreds of runs: the
/// cheap scheme for the same accuracy).
fn study_scenario(
    settings: &Settings,
    table: Option<&tracksim_core::controller::CharTable>,
) -> Result<tracksim_core::Scenario, SessionError> {
    let mut sc = settings.scenario(table).map_err(SessionError::Run)?;
    sc.config.run.integrator = tracksim_core::config::IntegratorKind::Adaptive;
    Ok(sc)
}
