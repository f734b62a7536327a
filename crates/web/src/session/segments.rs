//! Segmented logs: loading one (its segment column found by name, or the one remembered for its
//! header), choosing the column and the drive, the figures a few segments per frame, and the fit
//! over all segments with "apply".

use super::*;
use crate::studies::segments::SegmentStudy;
use tracksim_core::measurement::{columns::ColumnChoice, ReadError};

impl Session {
    /// The segment column of a log: the one remembered for its header, else the first the core
    /// knows by name ([`tracksim_core::measurement::segments::segment_column`]); `None` for a log
    /// of one run.
    pub fn segment_column_of(&self, text: &str) -> Option<String> {
        match self.remembered_columns(text).and_then(|c| c.segment_by) {
            Some(c) if c.is_empty() => None,
            Some(c) => Some(c),
            None => tracksim_core::measurement::segments::segment_column(
                &tracksim_core::text_table::header_names(text),
            ),
        }
    }

    /// Load a segmented log split by `column`, with the columns remembered for its header (it
    /// replaces the one loaded before only if it reads; where its time or position columns are
    /// not recognised the user is asked, as for a log of one run).
    pub fn load_segments(
        &mut self,
        name: &str,
        text: &str,
        column: &str,
    ) -> Result<(), SessionError> {
        let mut choice = self.remembered_columns(text).unwrap_or_default();
        choice.segment_by = Some(column.into());
        self.load_csv_with(name, text, &choice)
    }

    /// [`Session::load_segments`] with the columns chosen (`columns.segment_by` names the
    /// segment column).
    pub(super) fn read_segmented(
        &mut self,
        name: &str,
        text: LogText<'_>,
        columns: &ColumnChoice,
        column: &str,
    ) -> Result<(), SessionError> {
        match SegmentStudy::read(name, text, columns, column) {
            Ok(st) => {
                if !columns.picks.is_empty() {
                    self.remember_columns(text.as_str(), columns);
                }
                self.logs.pending_columns = None;
                self.segments = Some(st);
                self.last_error = None;
                self.ui.tab = crate::ui_state::Tab::Segments;
                Ok(())
            }
            Err(ReadError::MissingColumns {
                missing, header, ..
            }) => self.ask_for_columns(name, text, header, columns, &missing),
            Err(e) => self.fail(SessionError::File(format!("{name}: {e}"))),
        }
    }

    /// The loaded segmented log's study, if any.
    pub fn segments(&self) -> Option<&SegmentStudy> {
        self.segments.as_ref()
    }

    /// Split the loaded log by another column, remembered for logs with its header; an empty
    /// name loads it as one run. A column that does not split the log (or a log that does not
    /// read as one run) is refused with the reader's message; the split shown and the choice
    /// remembered stay as they were.
    pub fn set_segment_column(&mut self, column: &str) -> Result<(), SessionError> {
        let Some(st) = self.segments.as_ref() else {
            return self.fail(SessionError::Missing("load a segmented log first"));
        };
        let (name, text) = (st.name.clone(), st.shared_text());
        let mut choice = self.remembered_columns(&text).unwrap_or_default();
        choice.segment_by = Some(column.into());
        if column.is_empty() {
            // one run: the study goes only once the log has read as one
            self.read_log(&name, LogText::Shared(&text), &choice)?;
            self.segments = None;
            self.remember_columns(&text, &choice);
            return Ok(());
        }
        let r = self
            .segments
            .as_mut()
            .map(|st| st.set_column(column))
            .unwrap_or(Ok(()));
        match r {
            Ok(()) => {
                self.remember_columns(&text, &choice);
                self.last_error = None;
                Ok(())
            }
            Err(e) => self.fail(SessionError::File(e)),
        }
    }

    /// Drive the segments' runs as `drive` says.
    pub fn set_segment_drive(
        &mut self,
        drive: tracksim_core::log_run::DriveFromLog,
    ) -> Result<(), SessionError> {
        let r = match self.segments.as_mut() {
            Some(st) => st.set_drive(drive),
            None => return self.fail(SessionError::Missing("load a segmented log first")),
        };
        r.map_err(|e| SessionError::File(e.to_string()))
            .or_else(|e| self.fail(e))
    }

    /// Start the segments' runs and place their logs as `placement` says.
    pub fn set_segment_placement(
        &mut self,
        placement: tracksim_core::measurement::placement::Placement,
    ) -> Result<(), SessionError> {
        match self.segments.as_mut() {
            Some(st) => {
                st.set_placement(placement);
                Ok(())
            }
            None => self.fail(SessionError::Missing("load a segmented log first")),
        }
    }

    /// Start the segments' runs as `name` says (`run-from-log`, `align-start` or `as-logged`,
    /// [`tracksim_core::measurement::placement::Placement::parse`]; the hook's `segmentStart`).
    pub fn set_segment_start(&mut self, name: &str) -> Result<(), SessionError> {
        match tracksim_core::measurement::placement::Placement::parse(name) {
            Ok(p) => self.set_segment_placement(p),
            Err(e) => self.fail(SessionError::Param(e)),
        }
    }

    /// Drive the segments' runs as `name` says (`measured`, `commanded` or `scenario`,
    /// [`tracksim_core::log_run::DriveFromLog::parse`]; the hook's `segmentDrive`).
    pub fn set_segment_drive_named(&mut self, name: &str) -> Result<(), SessionError> {
        match tracksim_core::log_run::DriveFromLog::parse(name) {
            Ok(d) => self.set_segment_drive(d),
            Err(e) => self.fail(SessionError::Param(e)),
        }
    }

    /// Choose the segment shown with its prediction.
    pub fn select_segment(&mut self, k: usize) {
        if let Some(st) = self.segments.as_mut() {
            st.selected = k.min(st.len().saturating_sub(1));
        }
    }

    /// Compute the segments' figures for the current settings within the frame's budget; true
    /// while some are left.
    pub fn update_segment_figures(&mut self) -> bool {
        let Ok(sc) = self.study_scenario() else {
            return false;
        };
        self.segments
            .as_mut()
            .is_some_and(|st| st.step_figures(&sc, FIT_BUDGET_MS, crate::platform::now_ms))
    }

    /// The selected segment's run for the current settings, and its log as compared.
    pub fn selected_segment_run(
        &self,
    ) -> Option<Result<(tracksim_core::Run, tracksim_core::measurement::Measurement), String>> {
        let st = self.segments.as_ref()?;
        Some(
            self.study_scenario()
                .map_err(|e| e.to_string())
                .and_then(|sc| st.selected_run(&sc)),
        )
    }

    /// Start a fit over all segments of `keys` (the preset's bounds where it names them, else the
    /// core's default bounds around the current values).
    pub fn start_segment_fit(&mut self, keys: &[&str]) -> Result<(), SessionError> {
        let sc = self.study_scenario()?;
        let preset = tracksim_core::presets::find(&self.settings.preset);
        let free: Vec<tracksim_core::fit::FreeParam> = keys
            .iter()
            .filter_map(|k| {
                preset
                    .and_then(|p| p.calibration().into_iter().find(|f| f.key == *k))
                    .or_else(|| tracksim_core::fit::FreeParam::around(k, &sc.config))
            })
            .collect();
        if free.is_empty() {
            return self.fail(SessionError::Missing("choose at least one key to fit"));
        }
        let r = match self.segments.as_mut() {
            Some(st) => st.start_fit(&sc, &free),
            None => return self.fail(SessionError::Missing("load a segmented log first")),
        };
        r.map_err(SessionError::File).or_else(|e| self.fail(e))
    }

    /// Advance the fit over the segments within the frame's budget; true while it runs.
    pub fn update_segment_fit(&mut self) -> bool {
        self.segments
            .as_mut()
            .is_some_and(|st| st.step_fit(FIT_BUDGET_MS, crate::platform::now_ms))
    }

    /// Stop the fit over the segments.
    pub fn cancel_segment_fit(&mut self) {
        if let Some(st) = self.segments.as_mut() {
            st.cancel_fit();
        }
    }

    /// Put the fit over the segments' values on the sliders.
    pub fn apply_segment_fit(&mut self) -> Result<(), SessionError> {
        let Some(values) = self.segments.as_ref().and_then(|st| st.fitted_values()) else {
            return self.fail(SessionError::Missing("no fit over the segments to apply"));
        };
        for (k, v) in values {
            if let Err(e) = self.settings.set(&k, v) {
                return self.fail(SessionError::Param(e));
            }
        }
        self.update();
        Ok(())
    }
}
