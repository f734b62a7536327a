//! Below the views: the progress and error messages, and the playback bar.

use egui::RichText;

use super::TracksimApp;
use crate::{session::SessionError, ui_state::Tab};

/// The width the playback slider with its value and name takes in a row, points.
const PLAYBACK_SLIDER_ROW_PT: f32 = 280.0;

/// The width of the state at the playback time (`x .. y .. psi .. u .. w ..`), points.
const PLAYBACK_STATE_PT: f32 = 330.0;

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
                let left_in_row = ui.max_rect().right() - ui.cursor().min.x;
                if left_in_row < PLAYBACK_SLIDER_ROW_PT {
                    ui.end_row();
                }
            }
            if ui
                .add(
                    egui::Slider::new(&mut t, 0.0..=t_end.max(1e-3))
                        .text("playback time")
                        .suffix(" s"),
                )
                .changed()
            {
                s.set_playback_t(t);
            }
            let degrees = s.ui().degrees;
            if let Some(sm) = s.playback_sample() {
                // the state reads as one line: on its own row where it does not fit beside
                if ui.max_rect().right() - ui.cursor().min.x < PLAYBACK_STATE_PT {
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
