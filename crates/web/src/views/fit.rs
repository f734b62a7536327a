//! Fit parameters to a measured run, and the sensitivity of the path (tornado and fan).

use egui::{Color32, RichText};
use egui_plot::{Line, Plot, PlotPoints};

use super::decimate;
use crate::palette;
use crate::{plot_axes::readable, session::Session};

/// The fit view's choices.
#[derive(Clone, Debug)]
pub struct FitViewState {
    /// One flag per [`crate::session::FIT_KEYS`] key.
    pub free: Vec<bool>,
    /// Fit a clock offset too.
    pub offset: bool,
    /// Fit the shape alone (path-aligned), ignoring the clocks.
    pub path_aligned: bool,
    /// Index of the measurement to fit.
    pub overlay: usize,
    /// Sensitivity +-percent.
    pub sens_percent: f64,
}

impl Default for FitViewState {
    fn default() -> Self {
        Self {
            free: crate::session::FIT_KEYS
                .iter()
                .map(|k| matches!(*k, "mu_y" | "K"))
                .collect(),
            offset: true,
            path_aligned: false,
            overlay: 0,
            sens_percent: tracksim_core::fit::DEFAULT_SENSITIVITY_PERCENT,
        }
    }
}

/// Draw the view.
pub fn show(ui: &mut egui::Ui, session: &mut Session, state: &mut FitViewState) {
    egui::ScrollArea::both().show(ui, |ui| {
        ui.heading("Fit parameters to a measured run");
        fit_controls(ui, session, state);
        fit_result(ui, session);
        ui.separator();
        ui.heading("Sensitivity of the path");
        sensitivity_study(ui, session, state);
    });
}

/// The measurement, the free keys and the Fit button.
fn fit_controls(ui: &mut egui::Ui, session: &mut Session, state: &mut FitViewState) {
    use crate::session::FIT_KEYS;
    let names: Vec<String> = session
        .overlays()
        .iter()
        .map(|o| o.measured.name.clone())
        .collect();
    if names.is_empty() {
        ui.label("Load a measured run first (Open CSV… or drop a file).");
        return;
    }
    state.overlay = state.overlay.min(names.len() - 1);
    egui::ComboBox::from_label("measurement")
        .selected_text(names[state.overlay].as_str())
        .show_ui(ui, |ui| {
            for (i, n) in names.iter().enumerate() {
                ui.selectable_value(&mut state.overlay, i, n.as_str());
            }
        });
    ui.horizontal_wrapped(|ui| {
        ui.label("free:");
        for (k, key) in FIT_KEYS.iter().enumerate() {
            ui.checkbox(&mut state.free[k], *key);
        }
        ui.checkbox(&mut state.offset, "clock offset (±1 s)");
        ui.checkbox(
            &mut state.path_aligned,
            "path-aligned (shape only, no clocks)",
        );
        if state.path_aligned {
            state.offset = false;
        }
    });
    ui.label(
        RichText::new(
            "Bounds: a quarter to four times the current value, within the valid range. Bounded \
             Levenberg-Marquardt from 3 starts on the time-aligned position error; the runs use \
             the adaptive integrator.",
        )
        .small(),
    );
    let running = session.fit_progress();
    ui.horizontal(|ui| {
        if let Some(p) = running {
            if super::fit_progress(ui, p) {
                session.cancel_fit();
            }
        } else if ui.button("Fit").clicked() {
            let keys = super::chosen_keys(FIT_KEYS, &state.free);
            if let Err(e) =
                session.start_fit(state.overlay, &keys, state.offset, state.path_aligned)
            {
                session.report(e);
            }
        }
    });
}

/// The last fit: its table, notes, Apply, and the measured, current and fitted paths (borrowed
/// from the session: nothing of it is copied a frame but the paths' points for the plot).
fn fit_result(ui: &mut egui::Ui, session: &mut Session) {
    let apply = {
        let s = &*session;
        let Some(crate::session::PathFit {
            result: r,
            overlay,
            path,
        }) = s.fit_result()
        else {
            return;
        };
        super::fitted_grid(ui, "fit", r);
        ui.label(format!(
            "time-aligned RMS position error {:.4} m before, {:.4} m after ({} iterations, {} runs)",
            r.rms_before_m, r.rms_after_m, r.iterations, r.simulations
        ));
        for n in &r.notes {
            ui.label(RichText::new(n).color(palette::NOTE));
        }
        let apply = ui
            .button("Apply (put the fitted values on the sliders)")
            .clicked();
        let before = s
            .run()
            .map(|r| decimate(&r.samples, 1500, |p| [p.x, p.y]))
            .unwrap_or_default();
        // the log's points as the X-Y plot draws them (a few thousand for a big log)
        let measured = overlay.and_then(|i| s.overlays().get(i));
        let after: Vec<[f64; 2]> = path.iter().map(|q| [q[1], q[2]]).collect();
        readable(Plot::new("fit-paths"), "X (m)", "Y (m)")
            .data_aspect(1.0)
            .height(300.0)
            .legend(crate::plot_axes::legend())
            .show(ui, |p| {
                if let Some(o) = measured {
                    p.line(
                        Line::new("measured", PlotPoints::Borrowed(&o.measured.display))
                            .color(palette::measured(0)),
                    );
                }
                p.line(
                    Line::new("on screen (before applying)", PlotPoints::from(before))
                        .color(palette::PREDICTION),
                );
                p.line(Line::new("fitted", PlotPoints::from(after)).color(palette::FITTED));
            });
        apply
    };
    if apply {
        if let Err(e) = session.apply_fit() {
            session.report(e);
        }
    }
}

/// The +-percent study: a tornado chart of end-point changes and the fan of varied paths.
fn sensitivity_study(ui: &mut egui::Ui, session: &mut Session, state: &mut FitViewState) {
    ui.horizontal(|ui| {
        super::study_slider(ui, &mut state.sens_percent, "percent", "± percent");
        if ui.button("Compute").clicked() {
            if let Err(e) = session.run_sensitivity(state.sens_percent) {
                session.report(e);
            }
        }
    });
    let Some(crate::session::SensitivityStudy { percent: pct, rows }) = session.sensitivity()
    else {
        return;
    };
    ui.label(format!(
        "End-point change for −{pct} % / +{pct} % of each parameter (tornado, largest on top) \
         and the fan of varied paths."
    ));
    let n = rows.len();
    let bar = |i: usize, v: f64, name: String| {
        egui_plot::Bar::new((n - i) as f64, v).name(name).width(0.6)
    };
    let bars_minus: Vec<egui_plot::Bar> = rows
        .iter()
        .enumerate()
        .map(|(i, r)| bar(i, -r.minus_m, format!("{} −", r.key)))
        .collect();
    let bars_plus: Vec<egui_plot::Bar> = rows
        .iter()
        .enumerate()
        .map(|(i, r)| bar(i, r.plus_m, format!("{} +", r.key)))
        .collect();
    let labels: Vec<(f64, String)> = rows
        .iter()
        .enumerate()
        .map(|(i, r)| ((n - i) as f64, r.key.clone()))
        .collect();
    Plot::new("tornado")
        .height(260.0)
        .x_axis_label("end-point change (m): − side left, + side right")
        .y_axis_formatter(move |m, _| {
            labels
                .iter()
                .find(|(v, _)| (*v - m.value).abs() < 1e-9)
                .map(|(_, k)| k.clone())
                .unwrap_or_default()
        })
        .show(ui, |p| {
            p.bar_chart(
                egui_plot::BarChart::new("−", bars_minus)
                    .horizontal()
                    .color(palette::RESISTANCE),
            );
            p.bar_chart(
                egui_plot::BarChart::new("+", bars_plus)
                    .horizontal()
                    .color(palette::PREDICTION),
            );
        });
    readable(Plot::new("fan"), "X (m)", "Y (m)")
        .data_aspect(1.0)
        .height(320.0)
        .show(ui, |p| {
            if let Some(run) = &session.run() {
                let nominal = decimate(&run.samples, 1500, |q| [q.x, q.y]);
                p.line(
                    Line::new("nominal", PlotPoints::from(nominal))
                        .width(2.0)
                        .color(Color32::WHITE),
                );
            }
            for (i, r) in rows.iter().enumerate() {
                for path in &r.paths {
                    let pts: Vec<[f64; 2]> = path.iter().step_by(4).map(|q| [q[1], q[2]]).collect();
                    p.line(
                        Line::new(r.key.clone(), PlotPoints::from(pts))
                            .color(palette::measured(i))
                            .width(1.0),
                    );
                }
            }
        });
}
