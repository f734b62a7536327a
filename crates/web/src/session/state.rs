//! What `window.tracksim.state()` says: the settings, the end point, error figures, progress,
//! timings, the slip and driving states.

use super::*;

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
    /// Its kind: `parameter`, `file`, `run` or `missing`.
    pub last_error_kind: Option<&'static str>,
    /// Fraction of the characterisation table done, when one is being computed.
    pub table_progress: Option<f64>,
    /// Fraction of a sliced (long) run done, when one is being computed.
    pub run_progress: Option<f64>,
    /// Wall time of the last recompute, ms.
    pub recompute_ms: f64,
    /// CPU time of the last UI frame, ms.
    pub frame_ms: f64,
    /// Of `frame_ms`, the time spent on big logs' error figures, ms (a quarter of the interval
    /// between frames at most, within 4 and 50 ms).
    pub frame_figures_ms: f64,
    /// Screen rectangles of a few controls (CSS pixels `[x, y, w, h]`).
    pub ui_rects: &'a std::collections::BTreeMap<String, [f32; 4]>,
    /// The loaded slip table, if any.
    pub slip: Option<SlipView>,
    /// The loaded segmented log, if any.
    pub segments: Option<SegmentsView>,
    /// A log waiting for its columns to be named (`chooseColumns`), if any.
    pub pending_columns: Option<PendingView<'a>>,
    /// Live driving, once started.
    pub drive: Option<DriveView>,
    /// The tab shown ([`crate::ui_state::Tab::name`]).
    pub tab: &'static str,
    /// The lesson in progress.
    pub lesson: Option<LessonView<'a>>,
    /// Presenter mode.
    pub presenter: bool,
    /// `light` or `dark`.
    pub theme: &'static str,
    /// The body text's size in CSS pixels.
    pub text_px: f32,
    /// `[r, g, b]` of what the plots draw, by name: the prediction, the teaching overlays, each
    /// pin and measured run by its name, and the plot's `background`.
    pub colours: std::collections::BTreeMap<String, [u8; 3]>,
}

/// What `state()` says of a log waiting for its columns to be named.
#[derive(Serialize, Clone, Debug, PartialEq)]
pub struct PendingView<'a> {
    /// Its file name.
    pub name: &'a str,
    /// Its header's column names.
    pub header: &'a [String],
    /// The column that splits it into runs, if it is a log of many.
    pub segment_by: Option<&'a str>,
    /// The loaded measurement it reads again in its place (`columnsAgain`), if any.
    pub replaces: Option<usize>,
    /// Whether it is the segmented log read again (`segmentColumnsAgain`), replacing the study.
    pub replaces_segments: bool,
}

/// What `state()` says of the lesson in progress.
#[derive(Serialize, Clone, Debug, PartialEq)]
pub struct LessonView<'a> {
    /// Its name.
    pub name: &'a str,
    /// The step shown, 0-based.
    pub step: usize,
    /// How many steps it has.
    pub steps: usize,
    /// The key of the control the step asks to move.
    pub control: &'a str,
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

/// What `state()` says of the loaded segmented log.
#[derive(Serialize, Clone, Debug, PartialEq)]
pub struct SegmentsView {
    /// File name.
    pub name: String,
    /// The column it is split by.
    pub column: String,
    /// How many segments (runs) it holds.
    pub segments: usize,
    /// What drives each run (`measured`, `commanded` or `scenario`).
    pub drive: tracksim_core::log_run::DriveFromLog,
    /// Where each run starts (`run-from-log`, `align-start` or `as-logged`).
    pub placement: tracksim_core::measurement::placement::Placement,
    /// The id of the segment shown with its prediction.
    pub selected: String,
    /// Fraction of the segments whose error figures are computed.
    pub figures_done: f64,
    /// The median and mean of the figures computed so far.
    pub summary: Option<tracksim_core::segment_errors::SegmentSummary>,
    /// Fraction of a running fit over all segments done.
    pub fit_progress: Option<f64>,
    /// The fitted keys and values of the last fit over all segments.
    pub fitted: Option<Vec<(String, f64)>>,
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

impl Session {
    /// What the plots draw in, by name (see [`StateView::colours`]).
    pub fn colours(&self) -> std::collections::BTreeMap<String, [u8; 3]> {
        use crate::palette;
        let mut out = std::collections::BTreeMap::new();
        for (name, c) in palette::named() {
            if !name.starts_with("pin ") && !name.starts_with("measured ") {
                out.insert(name.to_string(), palette::rgb(c));
            }
        }
        for (k, p) in self.settings.pins.iter().enumerate() {
            out.insert(p.name.clone(), palette::rgb(palette::pin(k)));
        }
        for (k, o) in self.logs.overlays.iter().enumerate() {
            out.insert(o.measured.name.clone(), palette::rgb(palette::measured(k)));
        }
        let bg = match self.ui.remembered.theme {
            crate::ui_state::Theme::Dark => egui::Visuals::dark().extreme_bg_color,
            crate::ui_state::Theme::Light => egui::Visuals::light().extreme_bg_color,
        };
        out.insert("background".into(), palette::rgb(bg));
        out
    }

    /// The state as JSON text (for `window.tracksim.state()`).
    pub fn state_json(&self) -> String {
        let slip = self.slip().map(|st| SlipView {
            name: st.name.clone(),
            rows: st.table.rows.len(),
            score: st.prediction().and_then(|p| st.score(p)),
            fit_progress: st.progress(),
            fit_rms: st
                .result
                .as_ref()
                .map(|(r, _)| [r.rms_before_m, r.rms_after_m]),
        });
        let segments = self.segments().map(|st| SegmentsView {
            name: st.name.clone(),
            column: st.column.clone(),
            segments: st.len(),
            drive: st.drive,
            placement: st.placement,
            selected: st.selected_id().to_string(),
            figures_done: st.figures_done(),
            summary: st.summary(),
            fit_progress: st.fit_progress(),
            fitted: st.fitted_values(),
        });
        let mut params = serde_json::Map::new();
        for s in config::PARAMS {
            params.insert(
                s.key.into(),
                serde_json::json!((s.get)(&self.settings.config)),
            );
        }
        for k in tracksim_core::input_keys::INPUT_KEYS {
            params.insert(k.key.into(), serde_json::json!(self.settings.get(k.key)));
        }
        let colours = self.colours();
        let view = StateView {
            preset: &self.settings.preset,
            mode: self.settings.mode.label(),
            params,
            end: self.end_point(),
            errors: self
                .logs
                .overlays
                .iter()
                .map(|o| NamedError {
                    name: &o.measured.name,
                    error: o.error,
                })
                .collect(),
            errors_pending: self.errors_pending(),
            last_error: self.last_error.as_ref().map(SessionError::message),
            last_error_kind: self.last_error.as_ref().map(SessionError::kind),
            table_progress: self.table_progress(),
            run_progress: self.run_progress(),
            recompute_ms: self.metrics.recompute_ms,
            frame_ms: self.metrics.frame_ms,
            frame_figures_ms: self.metrics.frame_figures_ms,
            ui_rects: &self.metrics.ui_rects,
            slip,
            segments,
            pending_columns: self.logs.pending_columns.as_ref().map(|p| PendingView {
                name: &p.name,
                header: &p.header,
                segment_by: p.choice.segment_by.as_deref().filter(|c| !c.is_empty()),
                replaces: match p.rereads {
                    Some(Rereads::Overlay(i)) => Some(i),
                    _ => None,
                },
                replaces_segments: p.rereads == Some(Rereads::Segments),
            }),
            drive: self.drive.live.as_ref().map(|live| {
                let now = live.samples().last();
                DriveView {
                    running: self.drive.running,
                    t: live.time_s(),
                    bytes: self.drive.bytes,
                    source: self.drive.source,
                    pose: now.map_or([0.0; 3], |s| [s.x, s.y, s.psi]),
                }
            }),
            tab: self.ui.tab.name(),
            lesson: self.lesson.as_ref().map(|p| LessonView {
                name: &p.lesson.name,
                step: p.step,
                steps: p.lesson.steps.len(),
                control: &p.current().control,
            }),
            presenter: self.ui.remembered.presenter,
            theme: self.ui.remembered.theme.name(),
            text_px: self.ui.text_px,
            colours,
        };

        serde_json::to_string(&view).unwrap_or_else(|e| format!("{{\"last_error\": \"{e}\"}}"))
    }
}
