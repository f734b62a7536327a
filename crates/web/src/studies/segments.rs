//! The segment study: a log of many runs (one per value of a segment column, the Warthog's 2 s
//! windows), each run started at its segment's state and driven by its own wheel speeds unless
//! the user chose another start or drive ([`tracksim_core::log_run::run_defaults`]), their error
//! figures computed a few segments per frame, one segment chosen to overlay with its
//! prediction, and a fit over all segments advanced a few iterations per frame. No UI here (`views/segments.rs` draws it) and no physics (the core does).

use super::fit_task::{FitTask, Slice};
use crate::log_text::LogText;
use tracksim_core::{
    fit::{FitJob, FitOptions, FitResult, FreeParam},
    log_run::{run_defaults, DriveFromLog, LogRun},
    measurement::{
        columns::ColumnChoice, placement::Placement, segments::read_segments, Measurement,
        ReadError,
    },
    segment_errors::{summarise, SegmentErrors, SegmentSummary},
    Run, Scenario,
};

/// The figures of every segment for one scenario, filled a few segments per frame.
#[derive(Debug)]
struct Figures {
    /// The scenario they are for.
    scenario: Scenario,
    /// One entry per segment computed so far: its figures, or why its run failed.
    rows: Vec<Result<SegmentErrors, String>>,
}

/// The shown segment's run and log, and what they were computed for: the base scenario, the
/// segment, its drive and its placement (a view and the playback bar ask for it each frame).
#[derive(Debug)]
struct ShownRun {
    key: (Scenario, usize, DriveFromLog, Placement),
    out: Result<(Run, Measurement), String>,
}

/// A loaded segmented log.
#[derive(Debug)]
pub struct SegmentStudy {
    /// File name.
    pub name: String,
    /// The file's text (split again when the segment column changes; shared with the column
    /// picker when its columns are chosen again).
    text: std::sync::Arc<str>,
    /// The header's column names (the choices for the segment column).
    pub header: Vec<String>,
    /// The column the log is split by.
    pub column: String,
    /// The columns named by the user where the reader does not know their names (the picks of
    /// the app's column picker; kept when the log is split by another column).
    columns: ColumnChoice,
    /// The segments: id and rows.
    segments: Vec<(String, Measurement)>,
    /// What drives each run.
    pub drive: DriveFromLog,
    /// Where each run starts and how its log is placed against it.
    pub placement: Placement,
    /// The segment shown with its prediction.
    pub selected: usize,
    figures: Option<Figures>,
    /// The shown segment's run, computed once for what it depends on.
    shown_run: std::cell::RefCell<Option<ShownRun>>,
    task: FitTask,
    /// The last finished fit over all segments.
    pub result: Option<FitResult>,
}

impl SegmentStudy {
    /// Split `text` by `column`, the columns read by name or as `columns` picks them (a shared
    /// text is kept by sharing it); the error names the line and column (or the columns the
    /// reader could not find).
    pub fn read(
        name: &str,
        text: LogText<'_>,
        columns: &ColumnChoice,
        column: &str,
    ) -> Result<Self, ReadError> {
        let segments = read_segments(text.as_str(), columns, column)?
            .into_iter()
            .map(|s| (s.id, s.measurement))
            .collect::<Vec<_>>();
        let (placement, drive, _) = run_defaults(None, None, &segments[0].1, true);
        Ok(Self {
            name: name.into(),
            text: text.share(),
            header: tracksim_core::text_table::header_names(text.as_str()),
            column: column.into(),
            columns: ColumnChoice {
                segment_by: None,
                ..columns.clone()
            },
            segments,
            drive,
            placement,
            selected: 0,
            figures: None,
            shown_run: std::cell::RefCell::new(None),
            task: FitTask::default(),
            result: None,
        })
    }

    /// Split the log by another column (nothing changes if it does not split).
    pub fn set_column(&mut self, column: &str) -> Result<(), String> {
        let mut next = Self::read(
            &self.name,
            LogText::Shared(&self.text),
            &self.columns,
            column,
        )
        .map_err(|e| format!("{}: {e}", self.name))?;
        next.drive = self.drive;
        next.placement = self.placement;
        *self = next;
        Ok(())
    }

    /// Drive the runs as `drive` says (refused, nothing changed, if the log lacks its columns).
    pub fn set_drive(&mut self, drive: DriveFromLog) -> Result<(), String> {
        // whether the log has the columns (the radius scales them and does not matter here)
        drive.series(&self.segments[0].1, 1.0)?;
        self.drive = drive;
        self.figures = None;
        Ok(())
    }

    /// Start each run and place its log as `placement` says.
    pub fn set_placement(&mut self, placement: Placement) {
        self.placement = placement;
        self.figures = None;
    }

    /// The file's text.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The file's text, shared (not copied).
    pub fn shared_text(&self) -> std::sync::Arc<str> {
        self.text.clone()
    }

    /// The columns named for it (empty: every one by its name), without the segment column.
    pub fn columns(&self) -> &ColumnChoice {
        &self.columns
    }

    /// What the reader says of the rows left out for a missing value over all segments.
    pub fn left_out_note(&self) -> Option<String> {
        tracksim_core::measurement::segments::left_out_over(self.segments.iter().map(|(_, m)| m))
    }

    /// Number of segments.
    pub fn len(&self) -> usize {
        self.segments.len()
    }

    /// Whether the log has no segment (never: reading refuses an empty log).
    pub fn is_empty(&self) -> bool {
        self.segments.is_empty()
    }

    /// The id of segment `k`.
    pub fn id(&self, k: usize) -> &str {
        &self.segments[k].0
    }

    fn log_run(&self, base: &Scenario, k: usize) -> Result<LogRun, String> {
        LogRun::new(base, &self.segments[k].1, self.placement, self.drive, true)
    }

    /// Compute the figures for `base` until `now_ms()` passes `budget_ms` from the call (they
    /// start afresh when `base` changes); true while some are left.
    pub fn step_figures(&mut self, base: &Scenario, budget_ms: f64, now_ms: fn() -> f64) -> bool {
        if self.figures.as_ref().is_none_or(|f| f.scenario != *base) {
            self.figures = Some(Figures {
                scenario: base.clone(),
                rows: Vec::new(),
            });
        }
        let t0 = now_ms();
        loop {
            let k = self.figures.as_ref().map_or(0, |f| f.rows.len());
            if k >= self.segments.len() {
                return false;
            }
            let row = self
                .log_run(base, k)
                .and_then(|lr| lr.figures(&self.segments[k].0));
            if let Some(f) = self.figures.as_mut() {
                f.rows.push(row);
            }
            if now_ms() - t0 > budget_ms {
                return true;
            }
        }
    }

    /// The figures computed so far (one per segment from the first).
    pub fn rows(&self) -> &[Result<SegmentErrors, String>] {
        self.figures.as_ref().map_or(&[], |f| &f.rows)
    }

    /// Fraction of the segments whose figures are computed.
    pub fn figures_done(&self) -> f64 {
        self.rows().len() as f64 / self.segments.len().max(1) as f64
    }

    /// Every segment's figures computed so far as CSV
    /// ([`tracksim_core::segment_errors::figures_csv`]: a failed run's message in `error`).
    pub fn figures_csv(&self) -> String {
        tracksim_core::segment_errors::figures_csv(
            self.rows()
                .iter()
                .enumerate()
                .map(|(k, r)| (self.id(k), r.as_ref().map_err(String::as_str))),
        )
    }

    /// The file name the figures are exported under: the log's name with `-segments.csv`
    /// in place of its extension.
    pub fn figures_file_name(&self) -> String {
        super::export_file_name(&self.name, "-segments.csv")
    }

    /// The summary of the figures computed so far.
    pub fn summary(&self) -> Option<SegmentSummary> {
        let ok: Vec<SegmentErrors> = self.rows().iter().filter_map(|r| r.clone().ok()).collect();
        summarise(&ok)
    }

    /// The index of the segment shown: `selected`, within the segments (a new segment column
    /// may leave fewer of them).
    fn shown(&self) -> usize {
        self.selected.min(self.segments.len() - 1)
    }

    /// The id of the segment shown with its prediction.
    pub fn selected_id(&self) -> &str {
        self.id(self.shown())
    }

    /// The selected segment's run for `base` and its log as compared.
    pub fn selected_run(&self, base: &Scenario) -> Result<(Run, Measurement), String> {
        let (k, drive, placement) = (self.shown(), self.drive, self.placement);
        let mut cached = self.shown_run.borrow_mut();
        if let Some(c) = cached.as_ref().filter(|c| {
            let (b, ck, cd, cp) = &c.key;
            (b, *ck, *cd, *cp) == (base, k, drive, placement)
        }) {
            return c.out.clone();
        }
        let key = (base.clone(), k, drive, placement);
        let out = self.log_run(base, k).and_then(|lr| {
            let run = lr.scenario.simulate().map_err(|e| e.to_string())?;
            Ok((run, lr.measurement))
        });
        *cached = Some(ShownRun {
            key,
            out: out.clone(),
        });
        out
    }

    /// Start a fit of `free` over all segments from `base`.
    pub fn start_fit(&mut self, base: &Scenario, free: &[FreeParam]) -> Result<(), String> {
        let runs = (0..self.segments.len())
            .map(|k| self.log_run(base, k).map(|lr| lr.segment_run()))
            .collect::<Result<Vec<_>, String>>()?;
        let job = FitJob::new_segments(runs, free, &FitOptions::for_segments())
            .map_err(|e| e.to_string())?;
        self.task.start((), job);
        self.result = None;
        Ok(())
    }

    /// Advance the fit until `now_ms()` passes `budget_ms` from the call; true while it runs.
    pub fn step_fit(&mut self, budget_ms: f64, now_ms: fn() -> f64) -> bool {
        match self.task.step(budget_ms, now_ms) {
            Slice::Idle => false,
            Slice::Running => true,
            Slice::Done((), job) => {
                self.result = Some(job.result());
                false
            }
        }
    }

    /// Fraction of the fit done, while one runs.
    pub fn fit_progress(&self) -> Option<f64> {
        self.task.progress()
    }

    /// Stop the fit (nothing changes).
    pub fn cancel_fit(&mut self) {
        self.task.cancel();
    }

    /// The fitted keys and values of the last fit.
    pub fn fitted_values(&self) -> Option<Vec<(String, f64)>> {
        self.result.as_ref().map(FitResult::model_values)
    }
}
