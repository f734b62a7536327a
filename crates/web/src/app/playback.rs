//! Below the views: the progress and error messages, and the playback bar.

use egui::RichText;

use super::TracksimApp;
use crate::{session::SessionError, ui_state::Tab};

/// The width the playback slider with its value and name takes in a row, in body text heights.
const PLAYBACK_SLIDER_ROW_EM: f32 = 20.0;

/// The width of the state at the playback time (`x .. y .. psi .. u .. w ..`), in body text
/// heights.
const PLAYBACK_STATE_EM: f32 = 24.0;

/// The shortest rail of the playback slider, points.
const MIN_RAIL_PT: f32 = 48.0;

/// The room left in the current row of a wrapping layout, in body text heights.
fn room_em(ui: &egui::Ui) -> f32 {
    (ui.max_rect().right() - ui.cursor().min.x) / ui.text_style_height(&egui::TextStyle::Body)
}

impl TracksimApp {
    /// The progress of long work, the last error (by its kind) and the status line.
    pub(super) fn messages(&mut self, ui: &mut egui::Ui) {
        let s = self.session.borrow();
        if let Some(p) = s.run_progress() {
            ui.add(egui::ProgressBar::new(p as f32).text(format!(
                "computing the run {:.0} % (the last run stays on screen)",
                100.0 * p
            )));
        }
        if let Some(p) = s.table_progress() {
            ui.add(egui::ProgressBar::new(p as f32).text(format!(
                "characterising the drive (inverse database) {:.0} %",
                100.0 * p
            )));
        }
        if let Some(e) = s.last_error() {
            // the kind says where to look: a parameter's slider, the file, the run or a study
            let head = match e {
                SessionError::Param(_) => "Parameter",
                SessionError::File(_) => "File",
                SessionError::Run(_) => "Run",
                SessionError::Missing(_) => "Not available",
            };
            ui.label(RichText::new(format!("{head}: {e}")).color(crate::palette::ERROR));
        }
        if !self.status.is_empty() {
            ui.label(RichText::new(&self.status).weak());
        }
    }

    /// Play/Pause, the playback time and the state there (while driving, the driven state).
    pub(super) fn playback_bar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            if self.show_timing {
                ui.label(
                    RichText::new(format!(
                        "run {:.1} ms",
                        self.session.borrow().recompute_ms()
                    ))
                    .weak(),
                )
                .on_hover_text("wall time of the last recompute");
            }
            if ui
                .button(if self.playing { "Pause" } else { "Play" })
                .clicked()
            {
                self.playing = !self.playing;
            }
            let mut s = self.session.borrow_mut();
            // while driving, the bar says where the driven vehicle is, not the static run
            let driving = s.ui().tab == Tab::Drive;
            if let (true, Some(live)) = (driving, s.drive().live.as_ref()) {
                if let Some(sm) = live.samples().last() {
                    ui.label(format!(
                        "driving: t {:.2} s  x {:.3} m  y {:.3} m  ψ {:.3} rad  u {:.3} m/s  w {:.3} rad/s",
                        sm.t, sm.x, sm.y, sm.psi, sm.u, sm.w
                    ));
                }
                return;
            }
            let t_end = s.end_point().map_or(0.0, |e| e.t);
            let mut t = s.playback_t();
            if !self.playing && t == 0.0 {
                ui.label(
                    RichText::new("press Play to watch the vehicle drive the run")
                        .color(crate::palette::NOTE),
                );
                // on a phone the slider, its value and its name do not fit beside the hint, and
                // a slider does not wrap: its own row
                if room_em(ui) < PLAYBACK_SLIDER_ROW_EM {
                    ui.end_row();
                }
            }
            // the rail shrinks to what the row leaves beside the value and the name (a slider
            // does not wrap; presenter mode's large text on a phone would push it off screen),
            // and the name goes to the hover text where even a short rail does not fit
            let name = "playback time";
            let font = egui::TextStyle::Body.resolve(ui.style());
            let width = |text: String| {
                ui.painter()
                    .layout_no_wrap(text, font.clone(), egui::Color32::WHITE)
                    .size()
                    .x
            };
            let sp = ui.spacing().clone();
            let value_w = width(format!("{t_end:.2} s")) + 2.0 * sp.button_padding.x;
            let room = ui.max_rect().right() - ui.cursor().min.x - value_w - 2.0 * sp.item_spacing.x;
            let name_w = width(name.to_owned()) + sp.item_spacing.x;
            let named = room - name_w >= MIN_RAIL_PT;
            let rail = if named { room - name_w } else { room };
            ui.spacing_mut().slider_width = rail.clamp(MIN_RAIL_PT, sp.slider_width);
            let slider = egui::Slider::new(&mut t, 0.0..=t_end.max(1e-3)).suffix(" s");
            let slider = if named { slider.text(name) } else { slider };
            let r = ui.add(slider);
            let r = if named { r } else { r.on_hover_text(name) };
            if r.changed() {
                s.set_playback_t(t);
            }
            let degrees = s.ui().degrees;
            if let Some(sm) = s.playback_sample() {
                // the state reads as one line: on its own row where it does not fit beside
                if room_em(ui) < PLAYBACK_STATE_EM {
                    ui.end_row();
                }
                let heading = if degrees {
                    format!("{:.1}°", sm.psi.to_degrees())
                } else {
                    format!("{:.3} rad", sm.psi)
                };
                let rate = if degrees {
                    format!("{:.1} °/s", sm.w.to_degrees())
                } else {
                    format!("{:.3} rad/s", sm.w)
                };
                ui.label(format!(
                    "x {:.3} m  y {:.3} m  ψ {heading}  u {:.3} m/s  w {rate}",
                    sm.x, sm.y, sm.u
                ));
            }
        });
    }
}
