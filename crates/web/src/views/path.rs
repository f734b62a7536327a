//! The X-Y path: the prediction with equal axes, the measured runs, start and end, footprints at
//! every fifth of the run, and the vehicle with the teaching overlay at the playback time.

use egui::{Color32, RichText};
use egui_plot::{Arrows, Legend, Line, Plot, PlotPoints, Points, Polygon};
use tracksim_core::Sample;

use super::decimate;
use crate::{footprint::footprint, palette, plot_axes::readable, session::Session};

/// Footprints on the X-Y path: the outline at `GHOSTS + 1` evenly spaced times (few enough not to
/// crowd the default view).
const GHOSTS: usize = 5;

/// What the path view shows besides the path.
#[derive(Clone, Debug)]
pub struct PathViewState {
    /// The forces, the lateral friction and the centre of rotation on the vehicle.
    pub teaching: bool,
    /// The vehicle's outline at every fifth of the run.
    pub ghosts: bool,
    /// A ground region being drawn by clicks on the plot, if any.
    pub drawing: Option<Drawing>,
    /// The path without slip, on the run's own sprocket speeds.
    pub kinematic: bool,
    /// The instantaneous centres of rotation of the body and each track at the playback time,
    /// with their distances.
    pub centres: bool,
}

/// A ground region being drawn: its vertices so far, its soil and its ramp.
#[derive(Clone, Debug)]
pub struct Drawing {
    /// Vertices clicked so far, global m.
    pub points: Vec<[f64; 2]>,
    /// A soil preset's name, or none for the soil below (a ramp).
    pub soil: Option<&'static str>,
    /// Its own plane slope, if a ramp.
    pub slope: Option<tracksim_core::slope::Slope>,
}

impl Default for PathViewState {
    fn default() -> Self {
        Self {
            teaching: true,
            ghosts: true,
            drawing: None,
            kinematic: true,
            centres: false,
        }
    }
}

/// Draw the view.
pub fn show(ui: &mut egui::Ui, session: &mut Session, state: &mut PathViewState) {
    ui.horizontal_wrapped(|ui| {
        ui.checkbox(&mut state.teaching, "forces, lateral friction, centre of rotation");
        ui.checkbox(&mut state.ghosts, "footprints").on_hover_text("the vehicle's outline at every fifth of the run");
        ui.checkbox(&mut state.kinematic, "no-slip path")
            .on_hover_text("where the vehicle would go if its tracks did not slip: the kinematic path on the same sprocket speeds");
        ui.checkbox(&mut state.centres, "centres of rotation")
            .on_hover_text("the body's and each track's instantaneous centre at the playback time, on the line the textbooks draw, with their distances");
        let mut degrees = session.ui().degrees;
        if ui.checkbox(&mut degrees, "degrees").on_hover_text("angles in degrees").changed() {
            session.ui_mut().degrees = degrees;
        }
        let p = session.settings().config.params;
        let kn = p.vehicle.half_length_m / crate::footprint::force_scale_m_per_n(&p) / 1e3;
        ui.label(
            RichText::new(format!(
                "arrows: thrust and resistance, an arrow as long as the half length l ({:.2} m) is {kn:.3} kN (W/2); lateral friction per metre across the tracks",
                p.vehicle.half_length_m
            ))
            .small(),
        );
    });
    pins_bar(ui, session);
    // each measured run's figures beside the plot (the controls hold its placement)
    for (i, o) in session.overlays().iter().enumerate() {
        ui.horizontal_wrapped(|ui| {
            ui.colored_label(palette::measured(i), "——");
            ui.label(format!(
                "{}: {}",
                o.measured.name,
                crate::panels::measurements::figures(o)
            ));
        });
    }
    drawing_bar(ui, session, state);
    let drawn = state.drawing.as_ref().map(|d| d.points.clone());
    let s = &*session;
    let pins = s.pins();
    let Some(run) = &s.run() else {
        ui.label("no run yet");
        return;
    };
    let path = decimate(&run.samples, 2000, |p| [p.x, p.y]);
    let params = s.settings().config.params;
    let at = s.playback_sample().copied();
    let teaching = state.teaching;
    let (r, b) = (
        params.vehicle.sprocket_radius_m,
        params.vehicle.half_track_m,
    );
    let no_slip = state.kinematic.then(|| {
        let p = tracksim_core::kinematics::no_slip_path(&run.samples, r, b);
        // a smooth curve: 400 points draw it to a pixel, and dashes are cheap to tessellate
        let step = p.len().div_ceil(400).max(1);
        p.iter()
            .step_by(step)
            .map(|q| [q[1], q[2]])
            .collect::<Vec<_>>()
    });
    let centres = state.centres;
    let ghosts = state.ghosts && !run.samples.is_empty();
    let ground = s.settings().ground.clone();
    // while a region is drawn a double click does not reset the view (its corners are painted
    // over the plot below, so they do not move the view either)
    let plot = readable(Plot::new("xy"), "X (m)", "Y (m)")
        .allow_double_click_reset(drawn.is_none())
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
                        .color(palette::pin(k))
                        .style(egui_plot::LineStyle::dashed_loose())
                        .width(1.5),
                );
            }
            if let Some(k) = no_slip {
                p.line(
                    Line::new("no-slip path", PlotPoints::from(k))
                        .color(palette::KINEMATIC)
                        .style(egui_plot::LineStyle::dashed_loose())
                        .width(1.5),
                );
            }
            p.line(
                Line::new("prediction", PlotPoints::from(path))
                    .color(palette::PREDICTION)
                    .width(2.0),
            );
            for (i, o) in s.overlays().iter().enumerate() {
                // the decimated path (exact to a pixel), borrowed: no copy per frame
                p.line(
                    Line::new(
                        o.measured.name.clone(),
                        PlotPoints::Borrowed(&o.measured.display),
                    )
                    .color(palette::measured(i))
                    .width(1.5),
                );
            }
            if let (Some(first), Some(last)) = (run.samples.first(), run.samples.last()) {
                p.points(
                    Points::new("start", vec![[first.x, first.y]])
                        .radius(5.0)
                        .shape(egui_plot::MarkerShape::Circle)
                        .color(palette::PREDICTION),
                );
                p.points(
                    Points::new("end", vec![[last.x, last.y]])
                        .radius(6.0)
                        .shape(egui_plot::MarkerShape::Square)
                        .color(palette::PREDICTION),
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
                        Polygon::new("", PlotPoints::from(f.body))
                            .stroke((1.0, Color32::from_rgba_unmultiplied(150, 150, 170, 110)))
                            .fill_color(Color32::TRANSPARENT),
                    );
                    p.line(
                        Line::new("", PlotPoints::from(vec![f.heading.from, f.heading.to]))
                            .color(Color32::from_rgba_unmultiplied(150, 150, 170, 110)),
                    );
                }
            }
            if let Some(sm) = at {
                draw_vehicle(p, &params, &sm, teaching);
                if centres {
                    draw_centres(p, &params, &sm);
                }
            }
            p.pointer_coordinate()
        });
    if teaching {
        draw_scale_bar(ui, plot.response.rect, &plot.transform, &params);
    }
    if let Some(pts) = &drawn {
        let c = palette::HIGHLIGHT;
        let painter = ui.painter_at(plot.response.rect);
        let screen: Vec<egui::Pos2> = pts
            .iter()
            .map(|q| {
                plot.transform
                    .position_from_point(&egui_plot::PlotPoint::new(q[0], q[1]))
            })
            .collect();
        painter.add(egui::Shape::line(screen.clone(), egui::Stroke::new(1.5, c)));
        for q in screen {
            painter.circle_filled(q, 3.0, c);
        }
    }
    // while drawing a region, a click adds a vertex where it lands
    if let (Some(d), true) = (state.drawing.as_mut(), plot.response.clicked()) {
        if let Some(pt) = plot.inner {
            d.points.push([pt.x, pt.y]);
        }
    }
    super::record_rect(ui, session, "path-plot", plot.response.rect);
    super::record_rect(ui, session, "xy-plot", plot.response.rect);
}

/// Draw a ground region: start, choose its soil and ramp, finish or cancel.
fn drawing_bar(ui: &mut egui::Ui, session: &mut Session, state: &mut PathViewState) {
    ui.horizontal_wrapped(|ui| {
        let Some(d) = state.drawing.as_mut() else {
            if ui
                .button("Draw a region")
                .on_hover_text("click its corners on the plot: a soil patch or a ramp")
                .clicked()
            {
                state.drawing = Some(Drawing {
                    points: Vec::new(),
                    soil: Some("dry-sand"),
                    slope: None,
                });
            }
            return;
        };
        ui.label(format!("new region: {} corner(s) clicked", d.points.len()));
        egui::ComboBox::new("draw-soil", "soil")
            .selected_text(d.soil.unwrap_or("(the soil below)"))
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut d.soil, None, "(the soil below)");
                for sp in tracksim_core::soil::SOIL_PRESETS {
                    ui.selectable_value(&mut d.soil, Some(sp.name), sp.name);
                }
            });
        let mut ramp = d.slope.is_some();
        if ui
            .checkbox(&mut ramp, "ramp 1:10 rising along +X")
            .changed()
        {
            d.slope = ramp.then_some(tracksim_core::slope::Slope {
                grade: 0.1,
                uphill_dir_rad: 0.0,
            });
        }
        let enough = d.points.len() >= 3;
        if ui
            .add_enabled(enough, egui::Button::new("Finish region"))
            .on_disabled_hover_text("a region needs three corners")
            .clicked()
        {
            let n = session
                .settings()
                .ground
                .as_ref()
                .map_or(0, |g| g.regions.len())
                + 1;
            let soil = d.soil.and_then(tracksim_core::soil::find).map(|p| p.soil);
            let name = match (d.soil, d.slope) {
                (Some(s), None) => format!("drawn {n}: {s}"),
                (None, Some(_)) => format!("drawn {n}: ramp"),
                (Some(s), Some(_)) => format!("drawn {n}: {s}, ramp"),
                (None, None) => format!("drawn {n}"),
            };
            let region = tracksim_core::ground::Region {
                name,
                shape: tracksim_core::ground::Shape::Polygon {
                    points: d.points.clone(),
                },
                soil,
                mu_x: None,
                mu_y: None,
                slope: d.slope,
            };
            match session.add_ground_region(region) {
                Ok(()) => state.drawing = None,
                Err(e) => session.report(e),
            }
        } else if ui.button("Cancel").clicked() {
            state.drawing = None;
        }
    });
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
                session.report(e);
            }
        }
        for (k, (name, gap, rms)) in rows.iter().enumerate() {
            ui.colored_label(palette::pin(k), "- -");
            ui.label(format!("{name}: end {gap:.3} m apart, RMS {rms:.3} m"));
            if ui.small_button("unpin").clicked() {
                session.unpin(k);
            }
        }
    });
}

/// The ground map's regions under the path, tinted by soil (named in the legend).
pub fn draw_ground(p: &mut egui_plot::PlotUi<'_>, g: &tracksim_core::ground::Ground) {
    for r in &g.regions {
        let pts = r.shape.vertices();
        // weaker soil lighter: the tint follows the friction angle
        let c = match r.soil {
            Some(soil) => {
                let shade = (soil.friction_angle_rad / 0.8).clamp(0.0, 1.0);
                Color32::from_rgba_unmultiplied(
                    (200.0 - 90.0 * shade) as u8,
                    (170.0 - 60.0 * shade) as u8,
                    (110.0 - 40.0 * shade) as u8,
                    50,
                )
            }
            // a ramp on the soil below: blue-grey
            None => Color32::from_rgba_unmultiplied(110, 140, 190, 45),
        };
        p.polygon(
            Polygon::new(format!("ground: {}", r.name), PlotPoints::from(pts))
                .fill_color(c)
                .stroke((1.0, c.gamma_multiply(2.0))),
        );
    }
}

/// The force arrows' scale bar in the plot's lower left corner, painted over the plot (so that
/// it never moves the plot's bounds): the half length `l`, which an arrow of one track's share of
/// the weight `W/2` is as long as, with what that is in kN.
fn draw_scale_bar(
    ui: &egui::Ui,
    frame: egui::Rect,
    transform: &egui_plot::PlotTransform,
    params: &tracksim_core::Params,
) {
    let l = params.vehicle.half_length_m;
    let px = (l * transform.dpos_dvalue_x()).abs() as f32;
    if !(px.is_finite() && px > 2.0 && px < frame.width() * 0.9) {
        return;
    }
    let painter = ui.painter_at(frame);
    let start = egui::pos2(frame.min.x + 16.0, frame.max.y - 34.0);
    let end = start + egui::vec2(px, 0.0);
    let stroke = egui::Stroke::new(2.0, palette::THRUST);
    painter.line_segment([start, end], stroke);
    for x in [start, end] {
        painter.line_segment([x, x - egui::vec2(0.0, 6.0)], stroke);
    }
    let kn = l / crate::footprint::force_scale_m_per_n(params) / 1e3;
    painter.text(
        start - egui::vec2(0.0, 8.0),
        egui::Align2::LEFT_BOTTOM,
        format!("force arrows: this bar ({l:.2} m) is {kn:.3} kN"),
        egui::FontId::proportional(12.0),
        palette::THRUST,
    );
}

/// The instantaneous centres of rotation of the body and both tracks at a sample, on their common
/// line across the body, each labelled with its distance: the body's from the centre of gravity
/// (the turning radius), each track's from its own track (its slip velocity over the yaw rate).
fn draw_centres(p: &mut egui_plot::PlotUi<'_>, params: &tracksim_core::Params, sm: &Sample) {
    let b = params.vehicle.half_track_m;
    let Some(c) = tracksim_core::kinematics::instant_centres(sm, params.vehicle.sprocket_radius_m)
    else {
        return;
    };
    // only while the centres are within view of the vehicle (a near-straight run's are far off)
    if c.body_m[1].abs() > 50.0 * b {
        return;
    }
    let pose = crate::footprint::Pose::of(sm);
    let g = |q: [f64; 2]| pose.to_global(q[0], q[1]);
    let ys = [c.body_m[1], c.left_m[1], c.right_m[1], b, -b];
    let (lo, hi) = ys
        .iter()
        .fold((f64::MAX, f64::MIN), |(l, h), y| (l.min(*y), h.max(*y)));
    p.line(
        Line::new(
            "",
            PlotPoints::from(vec![g([c.body_m[0], lo]), g([c.body_m[0], hi])]),
        )
        .color(palette::ROTATION)
        .style(egui_plot::LineStyle::dashed_dense())
        .width(1.0),
    );
    p.points(
        Points::new(
            "instant centres (body, tracks)",
            vec![g(c.body_m), g(c.left_m), g(c.right_m)],
        )
        .radius(4.0)
        .shape(egui_plot::MarkerShape::Diamond)
        .color(palette::ROTATION),
    );
    let label = |at: [f64; 2], text: String| {
        egui_plot::Text::new("", egui_plot::PlotPoint::new(at[0], at[1]), text)
            .color(palette::ROTATION)
            .anchor(egui::Align2::LEFT_BOTTOM)
    };
    p.text(label(
        g(c.body_m),
        format!(
            "  body: {:.2} m from the centre of gravity",
            c.body_m[1].abs()
        ),
    ));
    p.text(label(
        g(c.left_m),
        format!(
            "  left track's: {:.2} m off its track",
            (c.left_m[1] - b).abs()
        ),
    ));
    p.text(label(
        g(c.right_m),
        format!(
            "  right track's: {:.2} m off its track",
            (c.right_m[1] + b).abs()
        ),
    ));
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
        Polygon::new("", PlotPoints::from(f.body.clone()))
            .stroke((1.5, grey))
            .fill_color(Color32::from_rgba_unmultiplied(120, 120, 120, 40)),
    );
    for t in &f.tracks {
        p.polygon(
            Polygon::new("", PlotPoints::from(t.clone()))
                .stroke((1.0, Color32::from_gray(60)))
                .fill_color(Color32::from_rgba_unmultiplied(60, 60, 60, 90)),
        );
    }
    p.arrows(Arrows::new("", vec![f.heading.from], vec![f.heading.to]).color(grey));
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
    p.arrows(arrows("thrust", &f.thrust, palette::THRUST));
    p.arrows(arrows("resistance", &f.resistance, palette::RESISTANCE));
    p.arrows(arrows("lateral friction", &f.lateral, palette::LATERAL));
    p.points(
        Points::new("d_s", vec![f.offset_point])
            .radius(3.0)
            .color(palette::OFFSET),
    );
    if let Some(icr) = f.icr {
        p.points(
            Points::new("centre of rotation", vec![icr])
                .radius(4.0)
                .color(palette::ROTATION),
        );
    }
}
