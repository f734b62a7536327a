//! Follow a path in closed loop: the reference (clicked on the plot, a shape, a `x,y` file or a
//! measured run), the follower's driven path and the open loop's beside it, the cross-track error
//! over time and its figures.

use egui::{Color32, RichText};
use egui_plot::{Line, Plot, PlotPoints, Points};

use super::decimate;
use crate::{plot_axes::readable, session::Session};

/// Draw the view.
pub fn show(ui: &mut egui::Ui, session: &mut Session) {
    egui::ScrollArea::vertical().show(ui, |ui| {
        ui.heading("Follow a path: pure pursuit at 50 Hz through paper A's inverse database");
        ui.label(
            RichText::new(
                "Click on the plot to add waypoints, take a shape or a measured run, or open a CSV of x,y \
                 waypoints. The follower steers paper A's vehicle and DC motors (the drive train in the \
                 controls) from rest; the open loop feeds the inverse database the reference's own \
                 curvature, without feedback.",
            )
            .small(),
        );
        reference_controls(ui, session);
        let st = &mut session.follow_mut().settings;
        // one slider a line: a phone has room for one
        super::study_slider(ui, &mut st.lookahead_m, "lookahead", "look-ahead");
        super::study_slider(ui, &mut st.speed_m_s, "follow_speed", "set speed");
        let can = session.follow_mut().reference.len() >= 2;
        if ui
            .add_enabled(can, egui::Button::new("Follow"))
            .on_disabled_hover_text("the reference needs two waypoints")
            .clicked()
        {
            let _ = session.run_follow();
        }
        figures(ui, session);
        plots(ui, session);
    });
}

/// Where the reference comes from.
fn reference_controls(ui: &mut egui::Ui, session: &mut Session) {
    use tracksim_core::follower::shapes;
    ui.horizontal_wrapped(|ui| {
        ui.label(format!(
            "reference: {} waypoints",
            session.follow_mut().reference.len()
        ));
        let set = |pts: Vec<[f64; 2]>, session: &mut Session| {
            session.follow_mut().reference = pts;
            session.follow_mut().result = None;
        };
        if ui.button("circle 2 m").clicked() {
            set(shapes::circle(2.0), session);
        }
        if ui.button("figure of eight").clicked() {
            set(shapes::figure_eight(2.0), session);
        }
        if ui.button("lane change").clicked() {
            set(shapes::lane_change(3.0, 4.0, 1.5), session);
        }
        let names: Vec<String> = session
            .overlays()
            .iter()
            .map(|o| o.measured.name.clone())
            .collect();
        for (k, n) in names.iter().enumerate() {
            if ui.button(format!("measured: {n}")).clicked() {
                if let Err(e) = session.follow_measured(k) {
                    session.report(e);
                }
            }
        }
        if ui.button("clear").clicked() {
            set(Vec::new(), session);
        }
    });
}

/// Cross-track figures, closed loop against open loop.
fn figures(ui: &mut egui::Ui, session: &Session) {
    let Some(r) = &session.follow().result else {
        return;
    };
    let c = &r.closed;
    ui.label(format!(
        "closed loop: cross-track error RMS {:.3} m, max {:.3} m, end {:.3} m from the last waypoint{}",
        c.rms_cross_track_m,
        c.max_cross_track_m,
        c.end_gap_m,
        if c.reached_end { "" } else { " (not finished)" }
    ));
    ui.label(format!(
        "open loop (no feedback): RMS {:.3} m, max {:.3} m",
        r.open_cross_track.1, r.open_cross_track.2
    ));
    for n in &c.notes {
        ui.label(RichText::new(n).color(crate::palette::NOTE));
    }
}

/// The paths and the cross-track error over time.
fn plots(ui: &mut egui::Ui, session: &mut Session) {
    // borrowed for drawing; the session changes only after, on a click
    let (reference, result) = (&session.follow().reference, &session.follow().result);
    let resp = readable(Plot::new("follow-xy"), "X (m)", "Y (m)")
        .data_aspect(1.0)
        .height(420.0)
        .legend(crate::plot_axes::legend())
        .show(ui, |p| {
            if let Some(r) = result {
                p.line(
                    Line::new(
                        "open loop",
                        PlotPoints::from(decimate(&r.open.samples, 2000, |q| [q.x, q.y])),
                    )
                    .color(Color32::from_gray(140))
                    .style(egui_plot::LineStyle::dashed_loose()),
                );
                p.line(
                    Line::new(
                        "followed",
                        PlotPoints::from(decimate(&r.closed.run.samples, 2000, |q| [q.x, q.y])),
                    )
                    .color(crate::palette::PREDICTION)
                    .width(2.0),
                );
            }
            p.line(
                Line::new("reference", PlotPoints::from(reference.clone()))
                    .color(crate::palette::MEASURED[2]),
            );
            if reference.len() < 400 {
                p.points(
                    Points::new("waypoints", PlotPoints::from(reference.clone()))
                        .color(crate::palette::MEASURED[2])
                        .radius(3.0),
                );
            }
            p.pointer_coordinate()
        });
    if let Some(r) = result {
        let closed = &r.closed.cross_track;
        let open = decimate(&r.open_cross_track.0, 1500, |p| *p);
        let plot = readable(Plot::new("follow-xte"), "t (s)", "m");
        let resp = crate::plot_axes::wheel_when_focused(plot, ui, "follow-xte")
            .height(180.0)
            .legend(crate::plot_axes::legend())
            .include_y(0.0)
            .show(ui, |p| {
                p.line(
                    Line::new(
                        "cross-track error, followed",
                        PlotPoints::from(decimate(closed, 1500, |p| *p)),
                    )
                    .color(crate::palette::PREDICTION),
                );
                p.line(
                    Line::new("cross-track error, open loop", PlotPoints::from(open))
                        .color(Color32::from_gray(140)),
                );
            });
        crate::plot_axes::track_focus(ui, "follow-xte", &resp.response);
    }
    // a click adds a waypoint where it lands
    if resp.response.clicked() {
        if let Some(pt) = resp.inner {
            session.follow_mut().reference.push([pt.x, pt.y]);
            session.follow_mut().result = None;
        }
    }
    super::record_rect(ui, session, "follow-plot", resp.response.rect);
}
