//! The tour of the page: a few steps, each pointing at the control it explains; dismissable,
//! remembered, opened again from the `?` button.

use crate::{
    palette,
    session::{Session, TOUR},
};

/// Draw the tour's step, if the tour is open, over the page.
pub fn show(ctx: &egui::Context, session: &mut Session) {
    let Some(k) = session.ui().tour_step else {
        return;
    };
    let step = TOUR[k.min(TOUR.len() - 1)];
    let small = session.ui().small;
    // the rectangle is in CSS pixels; the page draws in points
    let z = ctx.zoom_factor();
    let at = session.ui_rect(step.target).map(|r| {
        egui::Rect::from_min_size(
            egui::pos2(r[0] / z, r[1] / z),
            egui::vec2(r[2] / z, r[3] / z),
        )
    });
    if let Some(r) = at {
        ctx.layer_painter(egui::LayerId::new(
            egui::Order::Foreground,
            egui::Id::unique("tour-highlight"),
        ))
        .rect_stroke(
            r.expand(3.0),
            4.0,
            (3.0, palette::HIGHLIGHT),
            egui::StrokeKind::Outside,
        );
    }
    let screen = ctx.content_rect();
    let pos = at.map_or(screen.center(), |r| {
        // beside the control, kept on screen
        let p = egui::pos2(r.min.x, r.max.y + 8.0);
        egui::pos2(
            p.x.min(screen.max.x - 340.0).max(screen.min.x + 4.0),
            p.y.min(screen.max.y - 160.0).max(screen.min.y + 4.0),
        )
    });
    let mut next = false;
    let mut close = false;
    egui::Window::new(format!("Tour {} / {}", k + 1, TOUR.len()))
        .id(egui::Id::unique("tour"))
        .collapsible(false)
        .resizable(false)
        .fixed_pos(pos)
        .max_width(320.0)
        .show(ctx, |ui| {
            ui.label(step.text);
            if let Some(note) = step.on_small_screen.filter(|_| small) {
                ui.label(note);
            }
            ui.horizontal(|ui| {
                let last = k + 1 == TOUR.len();
                if ui.button(if last { "Done" } else { "Next" }).clicked() {
                    next = true;
                }
                if ui.button("Skip the tour").clicked() {
                    close = true;
                }
            });
        });
    if close {
        session.close_tour();
    } else if next {
        session.next_tour_step();
    }
}
