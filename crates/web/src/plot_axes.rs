//! Readable plot axes, one rule for every plot: labelled grid lines at 1, 2 or 5 times a power of
//! ten, as close together as egui_plot will still draw their labels at full strength (32 points
//! on the y axis, 80 on the x axis); egui_plot's default powers of ten left a plot of 0.8 m/s
//! with a single `0` label. Axis labels carry units, and hovering shows the cursor's value in them.

use egui_plot::{GridInput, GridMark, HoverPosition, Plot};

/// The legend of every plot: its entries in the order the plot draws them (so that a panel's
/// curves come before its playback line, and every panel of a kind lists alike), not sorted by
/// name.
pub fn legend() -> egui_plot::Legend {
    egui_plot::Legend::default().follow_insertion_order(true)
}

/// The smallest step of 1, 2 or 5 times a power of ten that is at least `min`.
pub fn nice_step(min: f64) -> f64 {
    if !(min.is_finite() && min > 0.0) {
        return 1.0;
    }
    let p = 10f64.powf(min.log10().floor());
    let m = min / p;
    let k = if m <= 1.0 + 1e-9 {
        1.0
    } else if m <= 2.0 + 1e-9 {
        2.0
    } else if m <= 5.0 + 1e-9 {
        5.0
    } else {
        10.0
    };
    k * p
}

/// Grid marks with labelled lines `major_px` or more apart on screen and thinner lines at a
/// fifth of that. `input.base_step_size` is 8 screen points in plot units (egui_plot's default
/// grid spacing).
fn marks(input: GridInput, major_px: f64) -> Vec<GridMark> {
    let (lo, hi) = input.bounds;
    let major = nice_step(input.base_step_size * major_px / 8.0);
    let minor = major / 5.0;
    let mut out = Vec::new();
    if !(lo.is_finite() && hi.is_finite() && minor > 0.0) {
        return out;
    }
    let first = (lo / minor).ceil() as i64;
    let last = (hi / minor).floor() as i64;
    if last - first > 5000 {
        return out;
    }
    for k in first..=last {
        let step_size = if k % 5 == 0 { major } else { minor };
        out.push(GridMark {
            value: k as f64 * minor,
            step_size,
        });
    }
    out
}

/// X-axis marks: labels at least 80 points apart (egui_plot shows x labels fully from 80).
pub fn nice_grid_x(input: GridInput) -> Vec<GridMark> {
    marks(input, 80.0)
}

/// Y-axis marks: labels at least 32 points apart (shown fully from 30).
pub fn nice_grid_y(input: GridInput) -> Vec<GridMark> {
    marks(input, 32.0)
}

/// A tick label: as many decimals as the mark's step needs (0.5 -> `0.5`, not egui_plot's `0`),
/// never `-0`.
pub fn tick_label(mark: GridMark, _range: &std::ops::RangeInclusive<f64>) -> String {
    let decimals = (-mark.step_size.log10() - 1e-9).ceil().clamp(0.0, 12.0) as usize;
    fixed(mark.value, decimals)
}

/// `v` with `decimals` decimals, never `-0.00`: a value that rounds to zero shows as zero
/// (a stopped vehicle's speed of -1e-12 m/s reads `0.00`, not `-0.00`).
pub fn fixed(v: f64, decimals: usize) -> String {
    let v = v + 0.0;
    let text = format!("{v:.decimals$}");
    if text.starts_with('-') && text[1..].chars().all(|c| c == '0' || c == '.') {
        text[1..].to_owned()
    } else {
        text
    }
}

/// `plot` with readable axes: labels with units, 1-2-5 grid lines, and the cursor's value. The
/// mouse wheel scrolls the page, not the plot (drag to pan, ctrl and the wheel or a pinch to zoom,
/// double click to reset), unless [`wheel_when_focused`] gives it the wheel.
pub fn readable<'a>(plot: Plot<'a>, x_label: &str, y_label: &str) -> Plot<'a> {
    let (xl, yl) = (x_label.to_owned(), y_label.to_owned());
    plot.allow_scroll(false)
        .x_axis_label(x_label)
        .y_axis_label(y_label)
        .x_axis_formatter(tick_label)
        .y_axis_formatter(tick_label)
        .x_grid_spacer(nice_grid_x)
        .y_grid_spacer(nice_grid_y)
        .y_axis_min_width(44.0)
        .label_formatter(move |hover| {
            let (head, v) = match hover {
                HoverPosition::NearDataPoint {
                    plot_name,
                    position,
                    ..
                } => (format!("{plot_name}\n"), *position),
                HoverPosition::Elsewhere { position } => (String::new(), *position),
            };
            Some(format!("{head}{xl} = {:.4}\n{yl} = {:.4}", v.x, v.y))
        })
}

/// Memory key of the plot that has the wheel (clicked last).
fn focus_key() -> egui::Id {
    egui::Id::unique("tracksim-plot-focus")
}

/// `plot` named `name`, taking the mouse wheel only while it has focus: a click on a plot gives
/// it the wheel (to pan it), a click anywhere else gives the wheel back to the page. Call
/// [`track_focus`] with the plot's response after showing it.
pub fn wheel_when_focused<'a>(plot: Plot<'a>, ui: &egui::Ui, name: &str) -> Plot<'a> {
    let focused = ui.ctx().data(|d| d.get_temp::<String>(focus_key())) == Some(name.to_owned());
    plot.allow_scroll(focused)
}

/// Give plot `name` the wheel when it was clicked, and take it back when the click was elsewhere.
pub fn track_focus(ui: &egui::Ui, name: &str, response: &egui::Response) {
    let ctx = ui.ctx();
    if response.clicked() || response.drag_started() {
        ctx.data_mut(|d| d.insert_temp(focus_key(), name.to_owned()));
    } else if ctx.input(|i| i.pointer.any_pressed()) && !response.hovered() {
        let mine = ctx.data(|d| d.get_temp::<String>(focus_key())) == Some(name.to_owned());
        if mine {
            ctx.data_mut(|d| d.remove::<String>(focus_key()));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_one_two_five_and_at_most_two_and_a_half_times_the_minimum() {
        for (min, step) in [
            (0.15, 0.2),
            (1.0, 1.0),
            (2.1, 5.0),
            (0.04, 0.05),
            (3e4, 5e4),
            (7.0, 10.0),
        ] {
            let s = nice_step(min);
            assert!((s - step).abs() < 1e-12 * step, "{min}: {s}");
        }
        for k in 0..600 {
            let min = 1e-4 * 1.03f64.powi(k);
            let s = nice_step(min);
            assert!(
                s >= min * (1.0 - 1e-9) && s <= 2.5 * min * (1.0 + 1e-9),
                "{min}: {s}"
            );
        }
    }

    #[test]
    fn tick_labels_show_the_step_and_no_minus_zero() {
        let l = |value, step_size| tick_label(GridMark { value, step_size }, &(0.0..=1.0));
        assert_eq!(l(0.5, 0.5), "0.5");
        assert_eq!(l(-0.5, 0.5), "-0.5");
        assert_eq!(l(0.4, 0.2), "0.4");
        assert_eq!(l(-0.0, 0.2), "0.0");
        assert_eq!(fixed(-1e-12, 2), "0.00");
        assert_eq!(fixed(-0.004, 3), "-0.004");
        assert_eq!(l(-1e-17, 0.05), "0.00");
        assert_eq!(l(500.0, 500.0), "500");
        assert_eq!(l(0.15, 0.05), "0.15");
        assert_eq!(l(3.0, 1.0), "3");
    }

    #[test]
    fn labelled_marks_are_far_enough_apart_to_be_drawn() {
        // a plot 130 points high showing thrusts of -560..560 N, and 0.8 m/s of speed
        for (lo, hi, px) in [
            (-560.0, 560.0, 130.0),
            (0.0, 0.8, 90.0),
            (-0.05, 0.3, 200.0),
        ] {
            let base = (hi - lo) / px * 8.0;
            let m = nice_grid_y(GridInput {
                bounds: (lo, hi),
                base_step_size: base,
            });
            let major: Vec<&GridMark> = m.iter().filter(|g| g.step_size > base * 3.9).collect();
            assert!(major.len() >= 2, "{lo}..{hi}: {m:?}");
            let spacing_px = major[0].step_size / (hi - lo) * px;
            assert!(spacing_px >= 32.0 - 1e-6, "{lo}..{hi}: {spacing_px}");
        }
    }
}
