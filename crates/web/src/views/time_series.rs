//! Signals over time, one plot per quantity, sharing the time axis, the cursor and the playback
//! line.

use egui::Color32;
use egui_plot::{Legend, Line, Plot, PlotPoints, VLine};

use tracksim_core::Sample;

use super::decimate;
use crate::{plot_axes::readable, session::Session};

/// A named series of `[t, value]` points, in a pinned run's colour (dashed) or the default.
type Series<'a> = (String, Option<Color32>, Vec<[f64; 2]>);

/// Draw the view.
pub fn show(ui: &mut egui::Ui, session: &mut Session) {
    let s = &*session;
    let Some(run) = &s.run() else { return };
    let t_now = s.playback_t();
    let pins = s.pins();
    let extra = |name: &str| run.extra_columns.iter().position(|c| c == name);
    // each panel: a title and its quantities, read from a sample
    type Quantity = (&'static str, Box<dyn Fn(&Sample) -> f64>);
    let q = |name: &'static str, f: fn(&Sample) -> f64| -> Quantity { (name, Box::new(f)) };
    let mut panels: Vec<(&str, Vec<Quantity>)> = vec![
        ("speeds (m/s)", vec![q("u", |p| p.u), q("v", |p| p.v)]),
        ("yaw rate w (rad/s)", vec![q("w", |p| p.w)]),
        (
            "slip",
            vec![q("slip_l", |p| p.slip_l), q("slip_r", |p| p.slip_r)],
        ),
        ("thrust (N)", vec![q("F_L", |p| p.f_l), q("F_R", |p| p.f_r)]),
        ("turning-centre offset d_s (m)", vec![q("d_s", |p| p.d_s)]),
    ];
    let col = |name: &'static str, k: usize| -> Quantity {
        (name, Box::new(move |p: &Sample| p.extra[k]))
    };
    if let (Some(tl), Some(tr)) = (extra("torque_l"), extra("torque_r")) {
        panels.push((
            "driving-wheel torque (N m)",
            vec![col("torque_l", tl), col("torque_r", tr)],
        ));
    }
    if let (Some(il), Some(ir)) = (extra("i_l"), extra("i_r")) {
        panels.push(("motor currents (A)", vec![col("i_l", il), col("i_r", ir)]));
    }
    let panels: Vec<(&str, Vec<Series<'_>>)> = panels
        .into_iter()
        .map(|(title, qs)| {
            let mut lines: Vec<Series<'_>> = Vec::new();
            for (name, f) in &qs {
                lines.push((
                    String::from(*name),
                    None,
                    decimate(&run.samples, 1500, |p| [p.t, f(p)]),
                ));
                // the pinned runs' same quantity, dashed in their colours (drive columns only
                // where the pinned run has them)
                for (k, pin) in pins.iter().enumerate() {
                    if pin.run.extra_columns != run.extra_columns {
                        continue;
                    }
                    lines.push((
                        format!("{name} ({})", pin.name),
                        Some(super::PIN_COLORS[k % super::PIN_COLORS.len()]),
                        decimate(&pin.run.samples, 1500, |p| [p.t, f(p)]),
                    ));
                }
            }
            (title, lines)
        })
        .collect();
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
                    for (name, colour, pts) in lines {
                        let line = Line::new(name, PlotPoints::from(pts));
                        p.line(match colour {
                            Some(c) => line.color(c).style(egui_plot::LineStyle::dashed_loose()),
                            None => line,
                        });
                    }
                    p.vline(VLine::new("now", t_now).color(Color32::from_rgb(230, 180, 40)));
                });
        }
    });
}
