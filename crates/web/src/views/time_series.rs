//! Signals over time, one plot per quantity, sharing the time axis, the cursor and the playback
//! line.

use egui::Color32;
use egui_plot::{Line, Plot, PlotPoint, PlotPoints, VLine};

use tracksim_core::Sample;

use super::decimate;
use crate::{plot_axes::readable, session::Session};

/// A named series of `(t, value)` points, in a pinned run's colour (dashed) or the default; the
/// plot draws them and the hover reads them, both borrowed.
type Series<'a> = (String, Option<Color32>, Vec<PlotPoint>);

/// At most about `max` of `samples`, as `(t, f)` plot points.
fn series(samples: &[Sample], max: usize, f: impl Fn(&Sample) -> f64) -> Vec<PlotPoint> {
    decimate(samples, max, |p| [p.t, f(p)])
        .into_iter()
        .map(|[t, v]| PlotPoint::new(t, v))
        .collect()
}

/// A quantity of a panel: its name and how to read it from a sample.
type Quantity = (&'static str, Box<dyn Fn(&Sample) -> f64>);

/// The panels of `run`: each a title (naming its unit) and its quantities; the drive's torques
/// and currents where the run has those columns.
fn panels(run: &tracksim_core::Run) -> Vec<(&'static str, Vec<Quantity>)> {
    let extra = |name: &str| run.extra_columns.iter().position(|c| c == name);
    let q = |name: &'static str, f: fn(&Sample) -> f64| -> Quantity { (name, Box::new(f)) };
    let mut panels: Vec<(&str, Vec<Quantity>)> = vec![
        ("speeds (m/s)", vec![q("u", |p| p.u), q("v", |p| p.v)]),
        ("yaw rate w (rad/s)", vec![q("w", |p| p.w)]),
        (
            "track slip i (dimensionless)",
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
    panels
}

/// Each quantity's series in `run`, followed by the pinned runs' same quantity in their colours
/// (drive columns only where the pinned run has them).
fn lines_of<'a>(
    run: &tracksim_core::Run,
    pins: &[crate::session::PinView<'_>],
    quantities: &[Quantity],
) -> Vec<Series<'a>> {
    let mut lines: Vec<Series<'_>> = Vec::new();
    for (name, f) in quantities {
        lines.push((String::from(*name), None, series(&run.samples, 1500, f)));
        for (k, pin) in pins.iter().enumerate() {
            if pin.run.extra_columns != run.extra_columns {
                continue;
            }
            lines.push((
                format!("{name} ({})", pin.name),
                Some(crate::palette::pin(k)),
                series(&pin.run.samples, 1500, f),
            ));
        }
    }
    lines
}

/// Draw the view.
pub fn show(ui: &mut egui::Ui, session: &mut Session) {
    let s = &*session;
    let Some(run) = &s.run() else { return };
    let t_now = s.playback_t();
    let pins = s.pins();
    let panels: Vec<(&str, Vec<Series<'_>>)> = panels(run)
        .into_iter()
        .map(|(title, qs)| (title, lines_of(run, &pins, &qs)))
        .collect();
    let h = ((ui.available_height() - 10.0) / panels.len() as f32).max(150.0);
    let link = egui::Id::unique("time-link");
    let mut plot_rect = None;
    egui::ScrollArea::vertical().show(ui, |ui| {
        for (title, lines) in panels {
            ui.label(title);
            let rect = panel(ui, title, &lines, h, link, t_now);
            plot_rect.get_or_insert(rect);
        }
    });
    if let Some(r) = plot_rect {
        super::record_rect(ui, session, "time-series-plot", r);
    }
}

/// One panel's plot, `h` high, its time axis and cursor linked to the others by `link`, with the
/// playback line at `t_now`; the plot's rectangle.
fn panel(
    ui: &mut egui::Ui,
    title: &str,
    lines: &[Series<'_>],
    h: f32,
    link: egui::Id,
    t_now: f64,
) -> egui::Rect {
    // the title above says what it is; the axis says the unit
    let unit = title
        .rsplit_once('(')
        .map_or("-", |(_, u)| u.trim_end_matches(')'));
    let span = min_half_span(lines);
    let unit_of_hover = unit.to_owned();
    let plot = readable(Plot::new(title), "t (s)", unit);
    let resp = crate::plot_axes::wheel_when_focused(plot, ui, title)
        .height(h - 20.0)
        .legend(crate::plot_axes::legend())
        .link_axis(link, [true, false])
        .link_cursor(link, [true, false])
        // one width for every panel's y axis, so that t lines up down the page
        .y_axis_min_width(84.0)
        .include_y(span)
        .include_y(-span)
        // the curves' values at the cursor's time, for the hover label (read, not copied)
        .label_formatter(move |hover| {
            let at = match hover {
                egui_plot::HoverPosition::NearDataPoint { position, .. } => *position,
                egui_plot::HoverPosition::Elsewhere { position } => *position,
            };
            let mut text = format!("t = {:.3} s", at.x);
            for (name, _, pts) in lines {
                if let Some(v) = value_at(pts, at.x) {
                    text.push_str(&format!("\n{name} = {} {unit_of_hover}", short(v)));
                }
            }
            Some(text)
        })
        .show(ui, |p| {
            for (name, colour, pts) in lines {
                let line = Line::new(name.as_str(), PlotPoints::Borrowed(pts));
                p.line(match *colour {
                    Some(c) => line.color(c).style(egui_plot::LineStyle::dashed_loose()),
                    None => line,
                });
            }
            p.vline(VLine::new("now", t_now).color(crate::palette::NOW));
        });
    crate::plot_axes::track_focus(ui, title, &resp.response);
    resp.response.rect
}

/// The smallest half span of a panel's y axis: a thousandth of its largest value, and never
/// below 1e-3 of the unit, so that a quantity that is zero but for rounding shows as zero.
fn min_half_span(lines: &[Series<'_>]) -> f64 {
    let largest = lines
        .iter()
        .flat_map(|(_, _, pts)| pts.iter().map(|p| p.y.abs()))
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max);
    (largest * 1e-3).max(1e-3)
}

/// The value of a curve `(t, y)` (t rising) at `t`, linear between its points.
pub fn value_at(pts: &[PlotPoint], t: f64) -> Option<f64> {
    let k = pts.partition_point(|p| p.x < t);
    if k == 0 || k == pts.len() {
        return (k == 0 && pts.first().is_some_and(|p| p.x == t)).then(|| pts[0].y);
    }
    let (a, b) = (pts[k - 1], pts[k]);
    let f = if b.x > a.x {
        (t - a.x) / (b.x - a.x)
    } else {
        0.0
    };
    Some(a.y + f * (b.y - a.y))
}

/// Four significant digits, without noise digits.
fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor();
    if !(-4.0..6.0).contains(&mag) {
        return format!("{v:.3e}");
    }
    let decimals = (3.0 - mag).clamp(0.0, 8.0) as usize;
    crate::plot_axes::fixed(v, decimals)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hover_reads_the_curve_between_its_points() {
        let pts = [[0.0, 0.0], [1.0, 10.0], [2.0, 0.0]].map(|[t, y]| PlotPoint::new(t, y));
        assert_eq!(value_at(&pts, 0.5), Some(5.0));
        assert_eq!(value_at(&pts, 1.5), Some(5.0));
        assert_eq!(value_at(&pts, 0.0), Some(0.0));
        assert_eq!(value_at(&pts, 3.0), None);
        assert_eq!(short(0.123456), "0.1235");
        assert_eq!(short(-2e-9), "-2.000e-9");
        assert_eq!(short(215000.0), "215000");
    }
}
