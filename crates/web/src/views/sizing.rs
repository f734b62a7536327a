//! Paper B's drive-motor sizing beside its Table 2.

use egui::RichText;

use crate::session::Session;

/// Draw the view.
pub fn show(ui: &mut egui::Ui, session: &mut Session) {
    use tracksim_core::sizing::{size, SIZING_KEYS};
    ui.label(
        "Paper B's heavy crawler (a mining spreader): eqs 1-7 with its Table 1. Inputs marked \
         'not in paper B' are our assumptions; nothing is tuned to hit Table 2.",
    );
    let s = &mut *session;
    egui::ScrollArea::both().show(ui, |ui| {
        egui::Grid::new("sizing-inputs")
            .num_columns(3)
            .striped(true)
            .show(ui, |ui| {
                for (key, unit, what) in SIZING_KEYS {
                    let mut v = s.sizing().get(key).unwrap_or(f64::NAN);
                    ui.label(*key);
                    let speed = v.abs() * 0.005;
                    let r = ui.add(
                        egui::DragValue::new(&mut v)
                            .speed(speed)
                            .suffix(format!(" {unit}")),
                    );
                    if r.changed() {
                        let _ = s.set_sizing(key, v);
                    }
                    ui.label(RichText::new(*what).small());
                    ui.end_row();
                }
            });
        ui.separator();
        egui::Grid::new("sizing-results")
            .num_columns(5)
            .striped(true)
            .show(ui, |ui| {
                for h in ["result", "tracksim", "paper B Table 2", "ratio", "unit"] {
                    ui.strong(h);
                }
                ui.end_row();
                for r in size(s.sizing()).rows() {
                    ui.label(r.name);
                    ui.label(RichText::new(format!("{:.4}", r.ours)).monospace());
                    match r.paper {
                        Some(p) => {
                            ui.label(RichText::new(format!("{p:.2}")).monospace());
                            ui.label(RichText::new(format!("{:.3}", r.ours / p)).monospace());
                        }
                        None => {
                            ui.label("");
                            ui.label("");
                        }
                    }
                    ui.label(r.unit);
                    ui.end_row();
                }
            });
    });
}
