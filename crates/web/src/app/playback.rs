//! Below the views: the progress and error messages, and the playback bar.

use egui::RichText;

use super::TracksimApp;
use crate::{session::SessionError, ui_state::Tab};

/// The shortest rail of the playback slider, points.
const MIN_RAIL_PT: f32 = 48.0;

/// The room left in the current row of a wrapping layout, points.
fn room_pt(ui: &egui::Ui) -> f32 {
    ui.max_rect().right() - ui.cursor().min.x
}

/// The width of `text` on one line in body text, points.
fn text_width_pt(ui: &egui::Ui, text: &str) -> f32 {
    let font = egui::TextStyle::Body.resolve(ui.style());
    ui.painter()
        .layout_no_wrap(text.to_owned(), font, egui::Color32::WHITE)
        .size()
        .x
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
            let t_end = s.playback_end_s();
            let mut t = s.playback_t();
            // a slider does not wrap: its rail is fitted to the row, measured from the laid-out
            // value and name, and where even a short rail with both does not fit beside what is
            // there (the hint on a phone), it starts a row of its own; the name goes to the hover
            // text where a short rail does not fit beside it even then (presenter mode's large
            // text on a phone)
            let name = "playback time";
            let sp = ui.spacing().clone();
            let value_w = text_width_pt(ui, &format!("{t_end:.2} s")) + 2.0 * sp.button_padding.x;
            let name_w = text_width_pt(ui, name) + sp.item_spacing.x;
            let slider_w = |room: f32| room - value_w - 2.0 * sp.item_spacing.x;
            if !self.playing && t == 0.0 {
                let hint = if s.ui().tab == Tab::Segments && s.segments().is_some() {
                    "press Play to watch the segment's run beside its log"
                } else {
                    "press Play to watch the vehicle drive the run"
                };
                ui.label(RichText::new(hint).color(crate::palette::NOTE));
                if slider_w(room_pt(ui)) - name_w < sp.slider_width {
                    ui.end_row();
                }
            }
            let room = slider_w(room_pt(ui));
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
                let state = format!(
                    "x {:.3} m  y {:.3} m  ψ {heading}  u {:.3} m/s  w {rate}",
                    sm.x, sm.y, sm.u
                );
                // the state reads as one line: on its own row where it does not fit beside
                if room_pt(ui) < text_width_pt(ui, &state) + ui.spacing().item_spacing.x {
                    ui.end_row();
                }
                ui.label(state);
            }
        });
    }
}
