//! The central views, each a function of the session and its own UI state; `app/` keeps the
//! frame (top bar, controls, playback, tabs) and calls them.

use crate::session::Session;

pub mod contact;
pub mod drive;
pub mod fit;
pub mod follow;
pub mod path;
pub mod segments;
pub mod sizing;
pub mod slip;
pub mod terms;
pub mod time_series;

/// At most about `max` points of a series (every k-th item plus the last), each as `f` draws it.
pub fn decimate<T>(samples: &[T], max: usize, f: impl Fn(&T) -> [f64; 2]) -> Vec<[f64; 2]> {
    let step = samples.len().div_ceil(max.max(1)).max(1);
    let mut out: Vec<[f64; 2]> = samples.iter().step_by(step).map(&f).collect();
    if let Some(last) = samples.last() {
        if (samples.len() - 1) % step != 0 {
            out.push(f(last));
        }
    }
    out
}

/// A slider of a study's setting (the core's [`tracksim_core::input_keys::STUDY_KEYS`]): its
/// typical span, unit and description from there.
pub fn study_slider(ui: &mut egui::Ui, value: &mut f64, key: &str, label: &str) -> egui::Response {
    let Some(spec) = tracksim_core::input_keys::study_key(key) else {
        return ui.label(format!("no study setting `{key}`"));
    };
    ui.add(
        egui::Slider::new(value, spec.typical.0..=spec.typical.1)
            .text(label)
            .suffix(format!(" {}", spec.unit)),
    )
    .on_hover_text(spec.description)
}

/// Remember where a control is on screen (CSS pixels), for automation.
pub fn record_rect(ui: &egui::Ui, session: &mut Session, name: &str, r: egui::Rect) {
    let z = ui.ctx().zoom_factor();
    session.record_rect(
        name,
        [r.min.x * z, r.min.y * z, r.width() * z, r.height() * z],
    );
}

/// The keys of `keys` whose flag in `free` is set.
pub fn chosen_keys<'a>(keys: &[&'a str], free: &[bool]) -> Vec<&'a str> {
    keys.iter()
        .zip(free)
        .filter(|(_, f)| **f)
        .map(|(k, _)| *k)
        .collect()
}

/// A running fit's progress bar and Cancel button; true when Cancel was clicked.
pub fn fit_progress(ui: &mut egui::Ui, p: f64) -> bool {
    ui.add(
        egui::ProgressBar::new(p as f32)
            .text(format!("fitting {:.0} %", 100.0 * p))
            .desired_width(240.0),
    );
    ui.button("Cancel").clicked()
}

/// A fit's table: each key before and after, its standard error and whether it is identifiable,
/// under the core's headings and in its cells (the CLI's table too).
pub fn fitted_grid(ui: &mut egui::Ui, id: &str, r: &tracksim_core::fit::FitResult) {
    use egui::RichText;
    egui::Grid::new(id)
        .striped(true)
        .num_columns(5)
        .show(ui, |ui| {
            for h in tracksim_core::fit::Fitted::HEADINGS {
                ui.strong(h);
            }
            ui.end_row();
            for p in &r.params {
                let [key, initial, value, se, identifiable] = p.cells();
                ui.label(key);
                for number in [initial, value, se] {
                    ui.label(RichText::new(number).monospace());
                }
                ui.label(identifiable);
                ui.end_row();
            }
        });
}
