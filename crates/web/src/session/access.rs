//! What the views and the hook read of the session, and the small changes they ask for (the
//! input mode, the integrator, the soil, the column choice, the error).

use super::*;

impl Session {
    /// The settings (parameters, input, schedule, ground map, pins): change them through the
    /// operations below, which recompute the run.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The run on screen (the last good one), if any.
    pub fn run(&self) -> Option<&Run> {
        self.run.as_ref()
    }

    /// The loaded measurements with their error figures.
    pub fn overlays(&self) -> &[Overlay] {
        &self.logs.overlays
    }

    /// Wall time of the last recompute, ms.
    pub fn recompute_ms(&self) -> f64 {
        self.metrics.recompute_ms
    }

    /// Note the CPU time of the last UI frame, ms (the hook's `state()` reports it).
    pub fn set_frame_ms(&mut self, ms: f64) {
        self.metrics.frame_ms = ms;
        self.metrics.frame_figures_ms = self.metrics.figures_ms;
    }

    /// Note the time this frame spent on big logs' error figures, ms (the hook's `state()`
    /// reports it beside the frame's CPU time, the share of the frame that grows with the
    /// interval between frames: [`super::error_budget_ms`]).
    pub fn note_figures_ms(&mut self, ms: f64) {
        self.metrics.figures_ms = ms;
    }

    /// Note where a control is on screen (CSS pixels `[x, y, w, h]`; the hook's `state()` reports
    /// them so that a test can click them).
    pub fn record_rect(&mut self, name: &str, rect: [f32; 4]) {
        self.metrics.ui_rects.insert(name.into(), rect);
    }

    /// Forget every recorded rectangle (the start of a frame: what a frame does not draw is not
    /// on screen).
    pub fn clear_rects(&mut self) {
        self.metrics.ui_rects.clear();
    }

    /// Where a control was last drawn (see [`Session::record_rect`]).
    pub fn ui_rect(&self, name: &str) -> Option<[f32; 4]> {
        self.metrics.ui_rects.get(name).copied()
    }

    /// Choose the input mode (sprocket speeds, channel bytes, desired speed and radius, paper
    /// B's drive) and recompute.
    pub fn set_mode(&mut self, mode: crate::settings::InputMode) {
        if self.settings.mode != mode {
            self.settings.mode = mode;
            self.update();
        }
    }

    /// Choose the integrator (the adaptive one, or RK4 as a teaching option) and recompute.
    pub fn set_integrator(&mut self, kind: tracksim_core::config::IntegratorKind) {
        if self.settings.config.run.integrator != kind {
            self.settings.config.run.integrator = kind;
            self.update();
        }
    }

    /// Put a soil preset under the vehicle and recompute; an unknown name changes nothing.
    pub fn set_soil(&mut self, preset: &str) -> Result<(), SessionError> {
        let r = self.settings.set_soil(preset).map_err(SessionError::Param);
        match &r {
            Ok(()) => {
                self.last_error = None;
                self.update();
            }
            Err(e) => self.report(e.clone()),
        }
        r
    }

    /// A log waiting for the user to name its time, x and y columns, if any.
    pub fn pending_columns(&self) -> Option<&PendingColumns> {
        self.logs.pending_columns.as_ref()
    }

    /// Load the log waiting in the column picker with the columns of `spec`, as `--columns`
    /// writes them (`t=zeit:ms,x=ost,y=nord,w_l=links`); a log of many runs stays split by its
    /// column. The error names what is wrong, and the log keeps waiting.
    pub fn load_pending_columns(&mut self, spec: &str) -> Result<(), SessionError> {
        let Some(p) = self.logs.pending_columns.as_ref() else {
            return self.fail(SessionError::Missing("no log is waiting for its columns"));
        };
        let mut choice = match tracksim_core::measurement::columns::ColumnChoice::parse(spec) {
            Ok(c) => c,
            Err(e) => {
                let e = SessionError::File(format!("{}: {e}", p.name));
                return self.fail(e);
            }
        };
        choice.segment_by = p.choice.segment_by.clone();
        self.load_pending_with(choice)
    }

    /// Load the log waiting in the column picker with `choice` (read with
    /// [`Session::load_csv_with`]). On an error the log keeps waiting, with `choice` as its
    /// choice so far.
    pub fn load_pending_with(
        &mut self,
        choice: tracksim_core::measurement::columns::ColumnChoice,
    ) -> Result<(), SessionError> {
        let Some(mut p) = self.logs.pending_columns.take() else {
            return self.fail(SessionError::Missing("no log is waiting for its columns"));
        };
        let before = self.logs.overlays.len();
        let r = self.read_log(&p.name, LogText::Shared(&p.text), &choice);
        match (&r, p.rereads) {
            // read again: the new overlay takes the old one's place, placed as it was (a
            // segmented log read again replaces its study as it is read)
            (Ok(()), Some(Rereads::Overlay(i)))
                if i < before && self.logs.overlays.len() == before + 1 =>
            {
                let placement = self.logs.overlays[i].measured.placement;
                if let Some(new) = self.logs.overlays.pop() {
                    self.logs.overlays[i] = new;
                    self.path_fit.overlay_replaced(i);
                }
                if placement != self.logs.overlays[i].measured.placement {
                    let _ = self.set_placement(i, placement);
                }
            }
            (Ok(()), _) => {}
            // asked again (other columns missing), that request stands, for the same overlay
            (Err(_), rereads) => match self.logs.pending_columns.as_mut() {
                Some(q) => q.rereads = rereads,
                // any other error leaves the log waiting
                None => {
                    p.choice = choice;
                    self.logs.pending_columns = Some(p);
                }
            },
        }
        r
    }

    /// Choose again which columns of overlay `i` are read: its log waits in the column picker
    /// with the columns it was read with, and once read it takes the overlay's place (placed
    /// as it was); cancelling leaves the overlay as it is. A log over [`KEEP_TEXT_BYTES`] keeps
    /// no text: the error says to open its file again.
    pub fn choose_columns_again(&mut self, i: usize) -> Result<(), SessionError> {
        self.no_other_waiting(Rereads::Overlay(i))?;
        let Some(o) = self.logs.overlays.get(i) else {
            return self.fail(SessionError::Missing("no such measured run"));
        };
        let Some(src) = &o.source else {
            let e = SessionError::File(format!("{}: {}", o.measured.name, no_text_kept()));
            return self.fail(e);
        };
        let header = match tracksim_core::measurement::column_names(&src.text) {
            Ok(h) => h,
            Err(e) => {
                let e = SessionError::File(format!("{}: {e}", o.measured.name));
                return self.fail(e);
            }
        };
        self.logs.pending_columns = Some(PendingColumns {
            name: o.measured.name.clone(),
            text: src.text.clone(),
            header,
            choice: src.choice.clone(),
            missing: Vec::new(),
            rereads: Some(Rereads::Overlay(i)),
        });
        self.last_error = None;
        Ok(())
    }

    /// Choose again which columns of the segmented log are read: it waits in the column picker
    /// (the segments view is shown, the picker drawn there) with the columns it was read with and
    /// its segment column, and once read it replaces the study; cancelling leaves the study as
    /// it is.
    pub fn choose_segment_columns_again(&mut self) -> Result<(), SessionError> {
        self.no_other_waiting(Rereads::Segments)?;
        let Some(st) = self.segments.as_ref() else {
            return self.fail(SessionError::Missing("load a segmented log first"));
        };
        let text = st.shared_text();
        let header = match tracksim_core::measurement::column_names(&text) {
            Ok(h) => h,
            Err(e) => {
                let e = SessionError::File(format!("{}: {e}", st.name));
                return self.fail(e);
            }
        };
        let mut choice = st.columns().clone();
        choice.segment_by = Some(st.column.clone());
        self.logs.pending_columns = Some(PendingColumns {
            name: st.name.clone(),
            text,
            header,
            choice,
            missing: Vec::new(),
            rereads: Some(Rereads::Segments),
        });
        self.last_error = None;
        self.ui.tab = crate::ui_state::Tab::Segments;
        Ok(())
    }

    /// Whether the column picker is drawn on the segments view (a segmented log read again,
    /// that view shown) rather than in the measured runs' panel (every other case, so that a
    /// log waiting for its columns is always on screen).
    pub fn picker_on_segments_view(&self) -> bool {
        self.ui.tab == crate::ui_state::Tab::Segments
            && self.logs.pending_columns.as_ref().map(|p| p.rereads)
                == Some(Some(Rereads::Segments))
    }

    /// Refused while another log waits in the column picker (it would be dropped): the error
    /// names it.
    fn no_other_waiting(&mut self, target: Rereads) -> Result<(), SessionError> {
        match self.logs.pending_columns.as_ref() {
            Some(p) if p.rereads != Some(target) => {
                let e = SessionError::File(format!(
                    "{} waits for its columns: load it or cancel it first",
                    p.name
                ));
                self.fail(e)
            }
            _ => Ok(()),
        }
    }

    /// Change the column choice of the waiting log (read with [`Session::load_csv_with`]).
    pub fn choose_columns(&mut self, choice: tracksim_core::measurement::columns::ColumnChoice) {
        if let Some(p) = self.logs.pending_columns.as_mut() {
            p.choice = choice;
        }
    }

    /// Give up the waiting log (and its message).
    pub fn cancel_columns(&mut self) {
        self.logs.pending_columns = None;
        self.last_error = None;
    }

    /// The column choices remembered per header (kept by the app between visits).
    pub fn column_memory(&self) -> &[(String, tracksim_core::measurement::columns::ColumnChoice)] {
        &self.logs.column_memory
    }

    /// Restore remembered column choices.
    pub fn set_column_memory(
        &mut self,
        memory: Vec<(String, tracksim_core::measurement::columns::ColumnChoice)>,
    ) {
        self.logs.column_memory = memory;
    }

    /// The inputs of paper B's drive-motor sizing form.
    pub fn sizing(&self) -> &tracksim_core::sizing::SizingInputs {
        &self.sizing
    }

    /// Set one input of the sizing form, checked.
    pub fn set_sizing(&mut self, key: &str, value: f64) -> Result<(), SessionError> {
        let r = self
            .sizing
            .set(key, value)
            .map_err(|e| SessionError::Param(e.to_string()));
        self.recorded(r)
    }

    /// The last finished path fit: result, the overlay it fitted and the fitted run's path
    /// `[t, x, y]`.
    pub fn fit_result(&self) -> Option<&super::PathFit> {
        self.path_fit.result.as_ref()
    }

    /// The last sensitivity study (`+-percent`, rows largest first).
    pub fn sensitivity(&self) -> Option<&SensitivityStudy> {
        self.path_fit.sensitivity.as_ref()
    }

    /// The path-following study (its reference, settings and last result).
    pub fn follow(&self) -> &crate::studies::follow::FollowStudy {
        &self.follow
    }

    /// The path-following study, to edit its reference and settings.
    pub fn follow_mut(&mut self) -> &mut crate::studies::follow::FollowStudy {
        &mut self.follow
    }

    /// Live driving (the transmitter, the live run, pause and slow motion).
    pub fn drive(&self) -> &crate::studies::drive::DriveStudy {
        &self.drive
    }

    /// Live driving, to change the transmitter's settings, pause or reset.
    pub fn drive_mut(&mut self) -> &mut crate::studies::drive::DriveStudy {
        &mut self.drive
    }

    /// Report an error to the user (shown until an operation succeeds or it is dismissed): the
    /// one place an error is recorded.
    pub fn report(&mut self, e: SessionError) {
        self.last_error = Some(e);
    }

    /// The last error, while it stands.
    pub fn last_error(&self) -> Option<&SessionError> {
        self.last_error.as_ref()
    }

    /// Dismiss the error.
    pub fn dismiss_error(&mut self) {
        self.last_error = None;
    }
}
