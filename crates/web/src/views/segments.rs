//! The segments view: a log of many runs (the Warthog's 2 s windows), each run started at its
//! segment's state and driven by its own wheel speeds; every segment's error figures with their
//! summary and a histogram of the end errors, one segment overlaid with its prediction, and the
//! fit over all segments with "apply".

use egui::{Color32, RichText};
use egui_plot::{Bar, BarChart, Line, Plot, PlotPoints, Points};
use tracksim_core::{log_run::DriveFromLog, measurement::placement::Placement};

use crate::{plot_axes::readable, session::Session};

/// The view's own state: which keys are free.
#[derive(Clone, Debug, Default)]
pub struct SegmentsViewState {
    /// Keys offered and whether each is free (filled from the preset on first use).
    pub free: Vec<(String, bool)>,
}

const MEASURED: Color32 = crate::palette::MEASURED[0];
const PREDICTED: Color32 = crate::palette::PREDICTION;

/// Keys offered for a fit over the segments: the preset's calibration for this drive, else the
/// ground's.
fn offered(preset: &str, drive: DriveFromLog) -> Vec<(String, bool)> {
    match tracksim_core::presets::find(preset).filter(|p| !p.calibrate.is_empty()) {
        Some(p) => p
            .calibration_for(drive)
            .into_iter()
            .map(|f| (f.key, true))
            .collect(),
        None => ["phi", "K", "mu_x", "mu_y"]
            .iter()
            .map(|k| (k.to_string(), true))
            .collect(),
    }
}

/// The bars of a histogram of `values` in bins of `width` from 0.
fn histogram(values: &[f64], width: f64) -> Vec<Bar> {
    let top = values.iter().copied().fold(0.0f64, f64::max);
    let n = ((top / width).floor() as usize + 1).min(200);
    let mut counts = vec![0usize; n];
    for v in values {
        counts[((v / width).floor() as usize).min(n - 1)] += 1;
    }
    counts
        .iter()
        .enumerate()
        .map(|(k, &c)| Bar::new((k as f64 + 0.5) * width, c as f64).width(width * 0.9))
        .collect()
}

/// The button that saves every segment's figures as CSV.
fn export(ui: &mut egui::Ui, session: &mut Session) {
    let Some(st) = session.segments() else {
        return;
    };
    if ui
        .button("Export the figures (CSV)")
        .on_hover_text("every segment's end errors and RMS, one row a segment")
        .clicked()
    {
        let (name, text) = (st.figures_file_name(), st.figures_csv());
        if let Err(e) = crate::platform::save_file(&name, &text) {
            session.report(crate::session::SessionError::File(e));
        }
    }
}

/// Draw the view.
pub fn show(ui: &mut egui::Ui, session: &mut Session, state: &mut SegmentsViewState) {
    egui::ScrollArea::both().show(ui, |ui| {
        if session.segments().is_none() {
            ui.label(
                "Load a log of many runs (Open CSV… or drop a file) with a column that tells them apart \
                 (window, segment, run, episode, trial, lap, ...), as in data/warthog-drive/windows-train.csv. \
                 Each run is started at its own first pose and velocity and driven by its own wheel speeds \
                 unless you choose another start or drive; \
                 the preset warthog is that robot.",
            );
            return;
        }
        if session.picker_on_segments_view() {
            crate::panels::measurements::column_picker(ui, session);
        }
        if !choices(ui, session, state) {
            return;
        }
        if session.update_segment_figures() {
            ui.ctx().request_repaint();
        }
        let width = ui.available_width();
        if let Some(pick) = figures(ui, session, width) {
            session.select_segment(pick);
        }
        overlay(ui, session, width);
        fit(ui, session, state);
    });
}

/// The log's name, the segment column and what drives the runs; false when a choice changed
/// (the segments are read again).
fn choices(ui: &mut egui::Ui, session: &mut Session, state: &mut SegmentsViewState) -> bool {
    let Some(st) = session.segments() else {
        return false;
    };
    let (name, n, column, header, drive, placement, left_out) = (
        st.name.clone(),
        st.len(),
        st.column.clone(),
        st.header.clone(),
        st.drive,
        st.placement,
        st.left_out_note(),
    );
    ui.label(format!("{name}: {n} segments by `{column}`"));
    if let Some(note) = left_out {
        ui.label(note);
    }
    let mut new_column = None;
    let mut new_drive = None;
    let mut again = false;
    ui.horizontal_wrapped(|ui| {
        egui::ComboBox::from_label("segment column")
            .selected_text(column.as_str())
            .show_ui(ui, |ui| {
                for h in &header {
                    if ui.selectable_label(*h == column, h.as_str()).clicked() {
                        new_column = Some(h.clone());
                    }
                }
                if ui.selectable_label(false, "none (one run)").clicked() {
                    new_column = Some(String::new());
                }
            });
        ui.label("driven by");
        for (d, label) in [
            (DriveFromLog::Measured, "measured wheel speeds"),
            (DriveFromLog::Commanded, "commanded speeds"),
            (DriveFromLog::Scenario, "the controls' input"),
        ] {
            if ui.selectable_label(drive == d, label).clicked() && drive != d {
                new_drive = Some(d);
            }
        }
        again = ui
            .button("Columns…")
            .on_hover_text(crate::session::COLUMNS_AGAIN_HINT)
            .clicked();
    });
    let new_placement = start_choice(ui, placement);
    if again {
        let _ = session.choose_segment_columns_again();
        return false;
    }
    if let Some(c) = new_column {
        if let Err(e) = session.set_segment_column(&c) {
            session.report(e);
        }
        return false;
    }
    if let Some(p) = new_placement {
        if let Err(e) = session.set_segment_placement(p) {
            session.report(e);
        }
    }
    if let Some(d) = new_drive {
        if let Err(e) = session.set_segment_drive(d) {
            session.report(e);
        }
        state.free.clear();
    }
    true
}

/// Where the runs start (a row of choices), the one clicked if it is another.
fn start_choice(ui: &mut egui::Ui, placement: Placement) -> Option<Placement> {
    let mut new_placement = None;
    ui.horizontal_wrapped(|ui| {
        ui.label("started at");
        for (p, label, hint) in [
            (
                Placement::RunFromLog,
                "each segment's state",
                "its first pose and velocity, estimated from its first 0.5 s",
            ),
            (
                Placement::AlignStart,
                "the controls' start",
                "the start pose and speed of the controls, the segment moved to it",
            ),
            (
                Placement::AsLogged,
                "as logged",
                "the controls' start, the segment in its own frame (not moved to it)",
            ),
        ] {
            if ui
                .selectable_label(placement == p, label)
                .on_hover_text(hint)
                .clicked()
                && placement != p
            {
                new_placement = Some(p);
            }
        }
    });
    new_placement
}

/// How far the figures are and their summary over the segments.
fn summary(ui: &mut egui::Ui, st: &crate::studies::segments::SegmentStudy) {
    let done = st.figures_done();
    if done < 1.0 {
        ui.label(format!(
            "error figures: {:.0} % of the segments",
            100.0 * done
        ));
    }
    if let Some(s) = st.summary() {
        ui.label(
            RichText::new(format!(
                "end error: median {:.3} m, mean {:.3} m; end heading error: {}; RMS: median {:.3} m ({} segments)",
                s.end_error_m.median,
                s.end_error_m.mean,
                s.end_yaw_error_rad.map_or("-".to_string(), |y| format!(
                    "median {:.3} rad, mean {:.3} rad",
                    y.median, y.mean
                )),
                s.rms_m.median,
                s.segments
            ))
            .strong(),
        );
        if s.single_sample > 0 {
            ui.label(format!(
                "{} segment(s) with a single sample (nothing predicted) are left out of the summary",
                s.single_sample
            ));
        }
    }
}

/// The summary of the end errors, the export, their histogram and the list of segments; the
/// segment clicked in the list, if any.
fn figures(ui: &mut egui::Ui, session: &mut Session, width: f32) -> Option<usize> {
    summary(ui, session.segments()?);
    if session.segments()?.figures_done() >= 1.0 {
        export(ui, session);
    }
    let st = session.segments()?;
    let rows = st.rows();
    let ends: Vec<f64> = rows
        .iter()
        .filter_map(|r| r.as_ref().ok().map(|e| e.end_error_m))
        .collect();
    readable(
        Plot::new("segments-histogram"),
        "end position error (m)",
        "segments",
    )
    .height(160.0)
    .width(width)
    .show(ui, |p| {
        p.bar_chart(BarChart::new("end errors", histogram(&ends, 0.05)).color(PREDICTED));
    });
    let mut pick = None;
    ui.collapsing(format!("the {} segments", rows.len()), |ui| {
        egui::ScrollArea::vertical()
            .id_salt("segments-list")
            .max_height(220.0)
            .show(ui, |ui| {
                egui::Grid::new("segments-grid")
                    .striped(true)
                    .show(ui, |ui| {
                        for h in ["id", "end error (m)", "end heading (rad)", "RMS (m)"] {
                            ui.label(RichText::new(h).strong());
                        }
                        ui.end_row();
                        for (k, r) in rows.iter().enumerate() {
                            segment_row(ui, k, r, k == st.selected, &mut pick);
                            ui.end_row();
                        }
                    });
            });
    });
    pick
}

/// One segment's row of the list: its id (a click picks it) and its figures, or why it has none.
fn segment_row(
    ui: &mut egui::Ui,
    k: usize,
    r: &Result<tracksim_core::segment_errors::SegmentErrors, String>,
    selected: bool,
    pick: &mut Option<usize>,
) {
    match r {
        Ok(e) => {
            if ui.selectable_label(selected, e.id.as_str()).clicked() {
                *pick = Some(k);
            }
            ui.label(format!("{:.3}", e.end_error_m));
            ui.label(
                e.end_yaw_error_rad
                    .map_or("-".into(), |y| format!("{y:.3}")),
            );
            ui.label(format!("{:.3}", e.rms_m));
        }
        Err(why) => {
            ui.label(format!("{}", k + 1));
            ui.colored_label(crate::palette::ERROR, why);
            ui.label("");
            ui.label("");
        }
    }
}

/// The selected segment, measured and predicted.
fn overlay(ui: &mut egui::Ui, session: &mut Session, width: f32) {
    let Some(st) = session.segments() else {
        return;
    };
    let id = st.id(st.selected.min(st.len() - 1)).to_string();
    match session.selected_segment_run() {
        Some(Ok((run, m))) => {
            ui.label(format!("segment `{id}`: measured and predicted"));
            let measured: Vec<[f64; 2]> = m.path.iter().map(|p| [p[1], p[2]]).collect();
            let predicted: Vec<[f64; 2]> = run.samples.iter().map(|s| [s.x, s.y]).collect();
            // where each is at the playback time (the bar plays this segment here)
            let t = session.playback_t();
            let at_measured = m
                .path
                .get(
                    m.path
                        .partition_point(|p| p[0] < t)
                        .min(m.path.len().saturating_sub(1)),
                )
                .map(|p| [p[1], p[2]]);
            let at_predicted = run.sample_at_or_after(t).map(|s| [s.x, s.y]);
            readable(Plot::new("segments-plot"), "X (m)", "Y (m)")
                .data_aspect(1.0)
                .height(300.0)
                .width(width)
                .legend(crate::plot_axes::legend())
                .show(ui, |p| {
                    p.line(Line::new("measured", PlotPoints::from(measured)).color(MEASURED));
                    p.line(Line::new("predicted", PlotPoints::from(predicted)).color(PREDICTED));
                    for (name, at, colour) in [
                        ("measured", at_measured, MEASURED),
                        ("predicted", at_predicted, PREDICTED),
                    ] {
                        if let Some(at) = at {
                            p.points(Points::new(name, vec![at]).radius(5.0).color(colour));
                        }
                    }
                });
        }
        Some(Err(e)) => {
            ui.colored_label(crate::palette::ERROR, format!("segment `{id}`: {e}"));
        }
        None => {}
    }
}

/// The fit over all segments (also shown in the Fit tab while a segmented log is loaded).
pub fn fit(ui: &mut egui::Ui, session: &mut Session, state: &mut SegmentsViewState) {
    let Some(st) = session.segments() else {
        return;
    };
    let drive = st.drive;
    let progress = st.fit_progress();
    let result = st.result.clone();
    if state.free.is_empty() {
        state.free = offered(&session.settings().preset, drive);
    }
    ui.separator();
    ui.label(RichText::new("Calibrate on every segment at once").strong());
    ui.horizontal_wrapped(|ui| {
        ui.label("free:");
        for (k, on) in state.free.iter_mut() {
            ui.checkbox(on, k.as_str());
        }
    });
    ui.horizontal(|ui| {
        if let Some(p) = progress {
            if super::fit_progress(ui, p) {
                session.cancel_segment_fit();
            }
        } else if ui.button("Fit over all segments").clicked() {
            let keys: Vec<&str> = state
                .free
                .iter()
                .filter(|(_, on)| *on)
                .map(|(k, _)| k.as_str())
                .collect();
            if let Err(e) = session.start_segment_fit(&keys) {
                session.report(e);
            }
        }
    });
    if progress.is_some() && session.update_segment_fit() {
        ui.ctx().request_repaint();
    }
    if let Some(res) = &result {
        super::fitted_grid(ui, "segments-fit", res);
        ui.label(format!(
            "RMS residual per sample {:.4} -> {:.4} m ({} iterations, {} runs)",
            res.rms_before_m, res.rms_after_m, res.iterations, res.simulations
        ));
        for n in &res.notes {
            ui.label(RichText::new(n).color(crate::palette::NOTE));
        }
        if ui
            .button("Apply (put the fitted values on the sliders)")
            .clicked()
        {
            if let Err(e) = session.apply_segment_fit() {
                session.report(e);
            }
        }
    }
}
