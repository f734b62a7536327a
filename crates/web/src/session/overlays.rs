//! Measured logs: loading (with the column choice and its memory), placement, schedules, and their
//! error figures against the run (at once, or across frames for big logs).

use super::*;

/// The measured logs laid over the run, their error figures and the column choices.
#[derive(Debug, Default)]
pub(super) struct Logs {
    /// Loaded measurements.
    pub(super) overlays: Vec<Overlay>,
    /// The overlays' error figures are for an older run.
    pub(super) errors_dirty: bool,
    /// The error figures being computed across frames: overlay, next point, sums so far.
    pub(super) error_job: Option<(usize, usize, tracksim_core::metrics::ErrorSums)>,
    /// A log waiting for the user to say which column is time, x and y.
    pub(super) pending_columns: Option<PendingColumns>,
    /// Column choices remembered by header (persisted with the settings).
    pub(super) column_memory: Vec<(String, tracksim_core::measurement::columns::ColumnChoice)>,
}

impl Session {
    /// Load a measured run from CSV text; on error the message names the line and column and
    /// every overlay already loaded stays. A log whose time or position columns are not
    /// recognised by name is kept in [`Session::pending_columns`] so the user can say which
    /// they are (a choice remembered for logs with the same header).
    pub fn load_csv(&mut self, name: &str, text: &str) -> Result<(), SessionError> {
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
                    self.ui.tab = crate::ui_state::Tab::Follow;
                    Ok(())
                }
                Err(e) => {
                    let e = SessionError::File(format!("{name}: {e}"));
                    self.fail(e)
                }
            };
        }
        if let Some(column) = self.segment_column_of(text) {
            return self.load_segments(name, text, &column);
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
    ) -> Result<(), SessionError> {
        self.read_log(name, LogText::Borrowed(text), columns)
    }

    /// [`Session::load_csv_with`] of a text borrowed or shared: what keeps it (the overlay, the
    /// column picker, the segmented log) shares a shared text instead of copying it.
    pub(super) fn read_log(
        &mut self,
        name: &str,
        text: LogText<'_>,
        columns: &tracksim_core::measurement::columns::ColumnChoice,
    ) -> Result<(), SessionError> {
        if let Some(column) = columns.segment_by.as_deref().filter(|c| !c.is_empty()) {
            return self.read_segmented(name, text, columns, column);
        }
        match Measured::read(name, text.as_str(), columns) {
            Err(tracksim_core::measurement::ReadError::MissingColumns {
                missing, header, ..
            }) => self.ask_for_columns(name, text, header, columns, &missing),
            Err(e) => {
                let e = SessionError::File(format!("{name}: {e}"));
                self.fail(e)
            }
            Ok(m) => {
                if !columns.picks.is_empty() {
                    self.remember_columns(text.as_str(), columns);
                }
                self.logs.pending_columns = None;
                let big = m.path.len() + self.overlay_points() > DEFER_ERRORS_ABOVE_POINTS;
                let error = match &self.run {
                    Some(r) if !big => m.error_against(r),
                    _ => MeasuredError {
                        trajectory: None,
                        omega_percent: None,
                    },
                };
                let source = (text.as_str().len() <= KEEP_TEXT_BYTES).then(|| LogSource {
                    text: text.share(),
                    choice: columns.clone(),
                });
                self.logs.overlays.push(Overlay {
                    measured: m,
                    error,
                    source,
                });
                if big && self.run.is_some() {
                    // a big log's figures are computed across the next frames
                    self.logs.errors_dirty = true;
                    self.logs.error_job = None;
                }
                self.last_error = None;
                Ok(())
            }
        }
    }

    /// Keep a log waiting for the user to name the columns the reader did not find (`missing`),
    /// with the choice so far; the message says so.
    pub(super) fn ask_for_columns(
        &mut self,
        name: &str,
        text: LogText<'_>,
        header: Vec<String>,
        columns: &tracksim_core::measurement::columns::ColumnChoice,
        missing: &[&str],
    ) -> Result<(), SessionError> {
        let e = SessionError::File(format!(
            "{name}: no column recognised as {}: choose them below",
            missing.join(", ")
        ));
        self.logs.pending_columns = Some(PendingColumns {
            name: name.into(),
            text: text.share(),
            header,
            choice: columns.clone(),
            missing: missing.iter().map(|k| k.to_string()).collect(),
            rereads: None,
        });
        self.fail(e)
    }

    /// Remember a column choice for logs with the header of `text` (one choice a header).
    pub(super) fn remember_columns(
        &mut self,
        text: &str,
        columns: &tracksim_core::measurement::columns::ColumnChoice,
    ) {
        let sig = header_signature(text);
        self.logs.column_memory.retain(|(h, _)| *h != sig);
        self.logs.column_memory.push((sig, columns.clone()));
    }

    /// Load an input schedule (`t,ch2,ch4` or `t,w_l,w_r`): it drives the run in its mode, the
    /// duration lengthened to cover it; on error nothing changes and the message names the line.
    pub fn load_schedule(&mut self, name: &str, text: &str) -> Result<(), SessionError> {
        match tracksim_core::drive::TimedInput::from_csv(text) {
            Ok(t) => {
                self.settings.set_schedule(t);
                self.last_error = None;
                self.update();
                Ok(())
            }
            Err(e) => {
                let e = SessionError::File(format!("{name}: {e}"));
                self.fail(e)
            }
        }
    }

    /// Stop driving the run by a schedule: the slider values drive it again.
    pub fn clear_schedule(&mut self) {
        self.settings.schedule = None;
        self.update();
    }

    /// Measured points on screen, all overlays together.
    pub fn overlay_points(&self) -> usize {
        self.logs
            .overlays
            .iter()
            .map(|o| o.measured.path.len())
            .sum()
    }

    /// Compute the overlays' error figures against the run on screen now, if the run has changed
    /// since (all at once: for tests and small logs).
    pub fn refresh_errors(&mut self) {
        if !self.logs.errors_dirty {
            return;
        }
        if let Some(run) = &self.run {
            for o in &mut self.logs.overlays {
                o.error = o.measured.error_against(run);
            }
        }
        self.logs.errors_dirty = false;
        self.logs.error_job = None;
    }

    /// Whether error figures are being computed across frames.
    pub fn errors_pending(&self) -> bool {
        self.logs.errors_dirty
    }

    /// Called once per frame after the UI. Big overlays' error figures are computed across
    /// frames, for about `budget_ms` a frame ([`error_budget_ms`]; at least
    /// [`ERROR_POINTS_PER_CHUNK`] measured points), starting in the first frame without a new
    /// run: once per run change, and every frame stays short. True while figures wait (ask for
    /// another frame).
    pub fn end_frame(&mut self, budget_ms: f64) -> bool {
        if std::mem::take(&mut self.recomputed) || !self.logs.errors_dirty {
            return self.logs.errors_dirty;
        }
        let Some(run) = &self.run else {
            self.logs.errors_dirty = false;
            return false;
        };
        let pred = run.path();
        let index = tracksim_core::metrics::PathIndex::new(&pred);
        let (mut i, mut at, mut sums) = self.logs.error_job.take().unwrap_or_default();
        let t0 = crate::platform::now_ms();
        let mut first = true;
        while i < self.logs.overlays.len()
            && (std::mem::take(&mut first) || crate::platform::now_ms() - t0 < budget_ms)
        {
            let path = &self.logs.overlays[i].measured.path;
            let end = (at + ERROR_POINTS_PER_CHUNK).min(path.len());
            sums.add(&pred, &index, &path[at..end]);
            at = end;
            if at >= path.len() {
                let o = &mut self.logs.overlays[i];
                let mut e = o.measured.error_against_without_path(run);
                e.trajectory = sums.finish(tracksim_core::metrics::extent_m(&o.measured.path));
                o.error = e;
                i += 1;
                at = 0;
                sums = Default::default();
            }
        }
        if i >= self.logs.overlays.len() {
            self.logs.errors_dirty = false;
        } else {
            self.logs.error_job = Some((i, at, sums));
        }
        self.logs.errors_dirty
    }

    /// The column choice remembered for a log with this text's header, if any.
    pub fn remembered_columns(
        &self,
        text: &str,
    ) -> Option<tracksim_core::measurement::columns::ColumnChoice> {
        let sig = header_signature(text);
        self.logs
            .column_memory
            .iter()
            .find(|(h, _)| *h == sig)
            .map(|(_, c)| c.clone())
    }

    /// Place overlay `i` as logged or moved to the run's start pose; the error figures follow.
    pub fn set_placement(
        &mut self,
        i: usize,
        how: tracksim_core::measurement::placement::Placement,
    ) -> Result<(), SessionError> {
        let start = self.settings.config.params.initial_pose;
        let run = self.run.as_ref();
        let Some(o) = self.logs.overlays.get_mut(i) else {
            return Err(SessionError::Missing("no such measured run"));
        };
        o.measured
            .set_placement(how, start)
            .map_err(SessionError::File)?;
        if let Some(r) = run {
            o.error = o.measured.error_against(r);
        }
        // figures being summed for it across frames start again on its new place
        if let Some(job) = self.logs.error_job.as_mut().filter(|j| j.0 == i) {
            *job = (i, 0, Default::default());
        }
        Ok(())
    }

    /// Start the run at overlay `i`'s first pose and body velocity (sets `X0`, `Y0`, `psi0`, `V0`,
    /// `Vy0`, `w0`; [`tracksim_core::log_run::start_of`]).
    pub fn start_run_at_log(&mut self, i: usize) -> Result<(), SessionError> {
        let Some(o) = self.logs.overlays.get(i) else {
            return Err(SessionError::Missing("no such measured run"));
        };
        let start =
            tracksim_core::log_run::start_of(&o.measured.raw).ok_or(SessionError::Missing(
                "the log's first heading cannot be told (no heading column and it barely moves)",
            ))?;
        let mut c = self.settings.config;
        for (k, val) in start.keys() {
            c.set(k, val)
                .map_err(|e| SessionError::Param(e.to_string()))?;
        }
        self.settings.config = c;
        for o in &mut self.logs.overlays {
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

    /// Remove overlay `i`. Figures being summed across frames go on with the overlays after it
    /// (the one being summed, if it is `i`, gives way to the next).
    pub fn remove_overlay(&mut self, i: usize) {
        if i < self.logs.overlays.len() {
            self.logs.overlays.remove(i);
            self.path_fit.overlay_removed(i);
            // a log waiting to be read again in its place goes with it; one after it moves up
            let after = |k| crate::studies::index_after_removal(k, i);
            if let Some(p) = self.logs.pending_columns.as_mut() {
                if let Some(Rereads::Overlay(r)) = p.rereads {
                    match after(r) {
                        Some(k) => p.rereads = Some(Rereads::Overlay(k)),
                        None => self.cancel_columns(),
                    }
                }
            }
            // the one being summed removed, the next (now at its index) is summed from its start
            if let Some(job) = self.logs.error_job.as_mut() {
                match after(job.0) {
                    Some(k) => job.0 = k,
                    None => *job = (i, 0, Default::default()),
                }
            }
        }
    }

    /// Remove every loaded measurement.
    pub fn clear_overlays(&mut self) {
        self.path_fit.overlays_cleared();
        self.logs.overlays.clear();
        self.logs.error_job = None;
        if self
            .logs
            .pending_columns
            .as_ref()
            .is_some_and(|p| matches!(p.rereads, Some(Rereads::Overlay(_))))
        {
            self.cancel_columns();
        }
    }
}
