//! The X-Y path: the prediction with equal axes, the measured runs, start and end, footprints at
//! every tenth of the run, and the vehicle with the teaching overlay at the playback time.

use egui::{Color32, RichText};
use egui_plot::{Arrows, Legend, Line, Plot, PlotPoints, Points, Polygon};
use tracksim_core::Sample;

use super::{decimate, COLORS};
use crate::{footprint::footprint, plot_axes::readable, session::Session};

/// Footprints on the X-Y path: the outline at `GHOSTS + 1` evenly spaced times.
const GHOSTS: usize = 10;

/// What the path view shows besides the path.
#[derive(Clone, Copy, Debug)]
pub struct PathViewState {
    /// The forces, the lateral friction and the centre of rotation on the vehicle.
    pub teaching: bool,
    /// The vehicle's outline at every tenth of the run.
    pub ghosts: bool,
}

impl Default for PathViewState {
    fn default() -> Self {
        Self {
            teaching: true,
            ghosts: true,
        }
    }
}

/// Draw the view.
pub fn show(ui: &mut egui::Ui, session: &mut Session, state: &mut PathViewState) {
    ui.horizontal_wrapped(|ui| {
        ui.checkbox(&mut state.teaching, "forces, lateral friction, centre of rotation");
        ui.checkbox(&mut state.ghosts, "footprints").on_hover_text("the vehicle's outline at every tenth of the run");
        ui.label(RichText::new("thrust green, resistance red (1 m per 1000 N); lateral friction orange; centre of rotation violet").small());
    });
    pins_bar(ui, session);
    let s = &*session;
    let pins = s.pins();
    let Some(run) = &s.run else {
        ui.label("no run yet");
        return;
    };
    let path = decimate(&run.samples, 2000, |p| [p.x, p.y]);
    let params = s.settings.config.params;
    let at = s.playback_sample().copied();
    let teaching = state.teaching;
    let ghosts = state.ghosts && !run.samples.is_empty();
    let ground = s.settings.ground.clone();
    let plot = readable(Plot::new("xy"), "X (m)", "Y (m)")
        .data_aspect(1.0)
        .legend(Legend::default())
        .show(ui, |p| {
            if let Some(g) = &ground {
                draw_ground(p, g);
            }
            for (k, pin) in pins.iter().enumerate() {
                let pts = decimate(&pin.run.samples, 2000, |q| [q.x, q.y]);
                p.line(
                    Line::new(pin.name, PlotPoints::from(pts))
                        .color(super::PIN_COLORS[k % super::PIN_COLORS.len()])
                        .style(egui_plot::LineStyle::dashed_loose())
                        .width(1.5),
                );
            }
            p.line(
                Line::new("prediction", PlotPoints::from(path))
                    .color(Color32::from_rgb(60, 110, 220))
                    .width(2.0),
            );
            for (i, o) in s.overlays.iter().enumerate() {
                // the decimated path (exact to a pixel), borrowed: no copy per frame
                p.line(
                    Line::new(
                        o.measured.name.clone(),
                        PlotPoints::Borrowed(&o.measured.display),
                    )
                    .color(COLORS[i % COLORS.len()])
                    .width(1.5),
                );
            }
            if let (Some(first), Some(last)) = (run.samples.first(), run.samples.last()) {
                p.points(
                    Points::new("start", vec![[first.x, first.y]])
                        .radius(5.0)
                        .color(Color32::from_rgb(40, 170, 40)),
                );
                p.points(
                    Points::new("end", vec![[last.x, last.y]])
                        .radius(5.0)
                        .color(Color32::from_rgb(200, 40, 40)),
                );
            }
            if ghosts {
                // the vehicle's outline at eleven evenly spaced times: a pivot turn or a
                // skid shows at a glance, without scrubbing
                let n = run.samples.len();
                for k in 0..=GHOSTS {
                    let sm = &run.samples[k * (n - 1) / GHOSTS];
                    let f = footprint(&params, sm);
                    p.polygon(
                        Polygon::new("footprints", PlotPoints::from(f.body))
                            .stroke((1.0, Color32::from_rgba_unmultiplied(150, 150, 170, 110)))
                            .fill_color(Color32::TRANSPARENT),
                    );
                    p.line(
                        Line::new(
                            "footprints",
                            PlotPoints::from(vec![f.heading.from, f.heading.to]),
                        )
                        .color(Color32::from_rgba_unmultiplied(150, 150, 170, 110)),
                    );
                }
            }
            if let Some(sm) = at {
                draw_vehicle(p, &params, &sm, teaching);
            }
        });
    super::record_rect(ui, session, "xy-plot", plot.response.rect);
}

/// Pin the run on screen; each pinned run with its differences from it, and a remove button.
fn pins_bar(ui: &mut egui::Ui, session: &mut Session) {
    let rows: Vec<(String, f64, f64)> = session
        .pins()
        .iter()
        .map(|p| (p.name.to_owned(), p.end_gap_m, p.rms_m))
        .collect();
    ui.horizontal_wrapped(|ui| {
        if ui
            .button("Pin this run")
            .on_hover_text("keep it on screen to compare: change any parameter and see both")
            .clicked()
        {
            if let Err(e) = session.pin_run(None) {
                session.last_error = Some(e);
            }
        }
        for (k, (name, gap, rms)) in rows.iter().enumerate() {
            ui.colored_label(super::PIN_COLORS[k % super::PIN_COLORS.len()], "- -");
            ui.label(format!("{name}: end {gap:.3} m apart, RMS {rms:.3} m"));
            if ui.small_button("unpin").clicked() {
                session.unpin(k);
            }
        }
    });
}

/// The ground map's regions under the path, tinted by soil (named in the legend).
fn draw_ground(p: &mut egui_plot::PlotUi<'_>, g: &tracksim_core::ground::Ground) {
    use tracksim_core::ground::Shape;
    for r in &g.regions {
        let pts: Vec<[f64; 2]> = match &r.shape {
            Shape::Rect { x0, y0, x1, y1 } => {
                vec![[*x0, *y0], [*x1, *y0], [*x1, *y1], [*x0, *y1]]
            }
            Shape::Polygon { points } => points.clone(),
        };
        // weaker soil lighter: the tint follows the friction angle
        let shade = (r.soil.friction_angle_rad / 0.8).clamp(0.0, 1.0);
        let c = Color32::from_rgba_unmultiplied(
            (200.0 - 90.0 * shade) as u8,
            (170.0 - 60.0 * shade) as u8,
            (110.0 - 40.0 * shade) as u8,
            50,
        );
        p.polygon(
            Polygon::new(format!("ground: {}", r.name), PlotPoints::from(pts))
                .fill_color(c)
                .stroke((1.0, c.gamma_multiply(2.0))),
        );
    }
}

/// The vehicle at a sample: body, tracks, heading, and the teaching overlay.
pub fn draw_vehicle(
    p: &mut egui_plot::PlotUi<'_>,
    params: &tracksim_core::Params,
    sm: &Sample,
    teaching: bool,
) {
    let f = footprint(params, sm);
    let grey = Color32::from_gray(120);
    p.polygon(
        Polygon::new("vehicle", PlotPoints::from(f.body.clone()))
            .stroke((1.5, grey))
            .fill_color(Color32::from_rgba_unmultiplied(120, 120, 120, 40)),
    );
    for t in &f.tracks {
        p.polygon(
            Polygon::new("vehicle", PlotPoints::from(t.clone()))
                .stroke((1.0, Color32::from_gray(60)))
                .fill_color(Color32::from_rgba_unmultiplied(60, 60, 60, 90)),
        );
    }
    p.arrows(Arrows::new("heading", vec![f.heading.from], vec![f.heading.to]).color(grey));
    if !teaching {
        return;
    }
    let arrows = |name: &str, a: &[crate::footprint::Arrow], c: Color32| {
        Arrows::new(
            name,
            a.iter().map(|x| x.from).collect::<Vec<_>>(),
            a.iter().map(|x| x.to).collect::<Vec<_>>(),
        )
        .color(c)
    };
    p.arrows(arrows("thrust", &f.thrust, Color32::from_rgb(30, 160, 60)));
    p.arrows(arrows(
        "resistance",
        &f.resistance,
        Color32::from_rgb(210, 50, 50),
    ));
    p.arrows(arrows(
        "lateral friction",
        &f.lateral,
        Color32::from_rgb(240, 150, 30),
    ));
    p.points(
        Points::new("d_s", vec![f.offset_point])
            .radius(3.0)
            .color(Color32::from_rgb(140, 70, 200)),
    );
    if let Some(icr) = f.icr {
        p.points(
            Points::new("centre of rotation", vec![icr])
                .radius(4.0)
                .color(Color32::from_rgb(140, 70, 200)),
        );
    }
}
