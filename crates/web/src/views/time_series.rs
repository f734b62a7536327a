//! Signals over time, one plot per quantity, sharing the time axis, the cursor and the playback
//! line.

use egui::Color32;
use egui_plot::{Legend, Line, Plot, PlotPoints, VLine};

use super::decimate;
use crate::{plot_axes::readable, session::Session};

/// A named series of `[t, value]` points.
type Series<'a> = (&'a str, Vec<[f64; 2]>);

/// Draw the view.
pub fn show(ui: &mut egui::Ui, session: &mut Session) {
    let s = &*session;
    let Some(run) = &s.run else { return };
    let t_now = s.playback_t;
    let extra = |name: &str| run.extra_columns.iter().position(|c| c == name);
    let mut panels: Vec<(&str, Vec<Series<'_>>)> = vec![
        (
            "speeds (m/s)",
            vec![
                ("u", decimate(&run.samples, 1500, |p| [p.t, p.u])),
                ("v", decimate(&run.samples, 1500, |p| [p.t, p.v])),
            ],
        ),
        (
            "yaw rate w (rad/s)",
            vec![("w", decimate(&run.samples, 1500, |p| [p.t, p.w]))],
        ),
        (
            "slip",
            vec![
                ("slip_l", decimate(&run.samples, 1500, |p| [p.t, p.slip_l])),
                ("slip_r", decimate(&run.samples, 1500, |p| [p.t, p.slip_r])),
            ],
        ),
        (
            "thrust (N)",
            vec![
                ("F_L", decimate(&run.samples, 1500, |p| [p.t, p.f_l])),
                ("F_R", decimate(&run.samples, 1500, |p| [p.t, p.f_r])),
            ],
        ),
        (
            "turning-centre offset d_s (m)",
            vec![("d_s", decimate(&run.samples, 1500, |p| [p.t, p.d_s]))],
        ),
    ];
    if let (Some(tl), Some(tr)) = (extra("torque_l"), extra("torque_r")) {
        panels.push((
            "driving-wheel torque (N m)",
            vec![
                (
                    "torque_l",
                    decimate(&run.samples, 1500, |p| [p.t, p.extra[tl]]),
                ),
                (
                    "torque_r",
                    decimate(&run.samples, 1500, |p| [p.t, p.extra[tr]]),
                ),
            ],
        ));
    }
    if let (Some(il), Some(ir)) = (extra("i_l"), extra("i_r")) {
        panels.push((
            "motor currents (A)",
            vec![
                ("i_l", decimate(&run.samples, 1500, |p| [p.t, p.extra[il]])),
                ("i_r", decimate(&run.samples, 1500, |p| [p.t, p.extra[ir]])),
            ],
        ));
    }
    let h = ((ui.available_height() - 10.0) / panels.len() as f32).max(150.0);
    let link = egui::Id::unique("time-link");
    egui::ScrollArea::vertical().show(ui, |ui| {
        for (title, lines) in panels {
            ui.label(title);
            // the title above says what it is; the axis says the unit
            let unit = title
                .rsplit_once('(')
                .map_or("-", |(_, u)| u.trim_end_matches(')'));
            readable(Plot::new(title), "t (s)", unit)
                .height(h - 20.0)
                .legend(Legend::default())
                .link_axis(link, [true, false])
                .link_cursor(link, [true, false])
                .y_axis_min_width(48.0)
                .include_y(0.0)
                .show(ui, |p| {
                    for (name, pts) in lines {
                        p.line(Line::new(name, PlotPoints::from(pts)));
                    }
                    p.vline(VLine::new("now", t_now).color(Color32::from_rgb(230, 180, 40)));
                });
        }
    });
}
