//! The X-Y path: the prediction with equal axes, the measured runs, start and end, footprints at
//! every fifth of the run, and the vehicle with the teaching overlay at the playback time.

use egui::RichText;
use egui_plot::{Line, Plot, PlotPoints};
use tracksim_core::Run;

mod draw;

use super::decimate;
use crate::{palette, plot_axes::readable, session::Session};
use draw::{draw_centres, draw_ends, draw_footprints, draw_region_outline, draw_scale_bar};
pub use draw::{draw_ground, draw_vehicle};

/// Footprints on the X-Y path: the outline at `GHOSTS + 1` evenly spaced times (few enough not to
/// crowd the default view).
const GHOSTS: usize = 5;

/// The plot's height (in body text rows) below which the X-Y plot leaves its legend out: the
/// legend's entries (eight without pins or logs) and the axes' labels need it.
const LEGEND_ROOM_ROWS: f32 = 12.0;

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
    /// The no-slip path of the run last drawn.
    pub no_slip: Option<NoSlipCache>,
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
            no_slip: None,
        }
    }
}

/// Draw the view.
pub fn show(ui: &mut egui::Ui, session: &mut Session, state: &mut PathViewState) {
    let compact = session.ui().compact;
    options_bar(ui, session, state, compact);
    // on a phone or a projector "Draw a region" shares the pins' row
    let drawing_in_pins = compact && state.drawing.is_none();
    pins_bar(ui, session, |ui| {
        if drawing_in_pins {
            draw_button(ui, state);
        }
    });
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
    if !drawing_in_pins {
        drawing_bar(ui, session, state);
    }
    let drawn = state.drawing.as_ref().map(|d| d.points.clone());
    let Some(plot) = plot(ui, session, state, drawn.is_none()) else {
        ui.label("no run yet");
        return;
    };
    if state.teaching {
        let params = session.settings().config.params;
        draw_scale_bar(ui, plot.response.rect, &plot.transform, &params);
    }
    if let Some(pts) = &drawn {
        draw_region_outline(ui, &plot, pts);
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

/// The switches of what the plot shows, and the scale of the force arrows; in the compact layout
/// (a phone, presenter mode) folded under one line (they wrap over three rows there and push
/// the plot down).
fn options_bar(ui: &mut egui::Ui, session: &mut Session, state: &mut PathViewState, compact: bool) {
    if compact {
        egui::CollapsingHeader::new("what the plot shows")
            .default_open(false)
            .show(ui, |ui| options(ui, session, state));
    } else {
        options(ui, session, state);
    }
}

/// The switches and the arrows' scale, wrapped.
fn options(ui: &mut egui::Ui, session: &mut Session, state: &mut PathViewState) {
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
}

/// The no-slip path of `run` for sprocket radius `r` and half track `b`, as drawn: a smooth
/// curve of at most 400 points (a pixel's accuracy, and dashes are cheap to tessellate); computed
/// once per run and kept in `cache`.
fn no_slip_path<'a>(
    cache: &'a mut Option<NoSlipCache>,
    run: &Run,
    r: f64,
    b: f64,
) -> &'a [[f64; 2]] {
    let key = run_key(run, r, b);
    if cache.as_ref().is_none_or(|c| c.key != key) {
        let p = tracksim_core::kinematics::no_slip_path(&run.samples, r, b);
        let points = decimate(&p, 400, |q| [q[1], q[2]]);
        *cache = Some(NoSlipCache { key, points });
    }
    &cache.as_ref().expect("set above").points
}

/// What identifies a run for the no-slip cache: its length, its last sample and the geometry.
fn run_key(run: &Run, r: f64, b: f64) -> [f64; 6] {
    let last = run.samples.last().map_or([0.0; 3], |s| [s.t, s.x, s.y]);
    [run.samples.len() as f64, last[0], last[1], last[2], r, b]
}

/// The no-slip path last drawn, with the run it is of.
#[derive(Clone, Debug)]
pub struct NoSlipCache {
    key: [f64; 6],
    points: Vec<[f64; 2]>,
}

/// The plot: the ground, the pins, the no-slip path, the prediction, the measured runs, start and
/// end, the footprints and the vehicle at the playback time; `None` without a run. The plot's
/// response carries the pointer's coordinate.
fn plot(
    ui: &mut egui::Ui,
    session: &Session,
    state: &mut PathViewState,
    reset_on_double_click: bool,
) -> Option<egui_plot::PlotResponse<Option<egui_plot::PlotPoint>>> {
    let s = session;
    let pins = s.pins();
    let run = s.run()?;
    let path = decimate(&run.samples, 2000, |p| [p.x, p.y]);
    let params = s.settings().config.params;
    let at = s.playback_sample();
    let (r, b) = (
        params.vehicle.sprocket_radius_m,
        params.vehicle.half_track_m,
    );
    let no_slip = state
        .kinematic
        .then(|| no_slip_path(&mut state.no_slip, run, r, b).to_vec());
    let (teaching, centres) = (state.teaching, state.centres);
    let ghosts = state.ghosts && !run.samples.is_empty();
    let ground = s.settings().ground.clone();
    // while a region is drawn a double click does not reset the view (its corners are painted
    // over the plot below, so they do not move the view either)
    let plot = readable(Plot::new("xy"), "X (m)", "Y (m)")
        .allow_double_click_reset(reset_on_double_click)
        .data_aspect(1.0);
    // the legend has a row per curve: on a plot too short for it (a phone in presenter mode
    // with a lesson open) it would cover the path, so it is left out there
    let legend_room = LEGEND_ROOM_ROWS * ui.text_style_height(&egui::TextStyle::Body);
    let plot = if ui.available_height() >= legend_room {
        plot.legend(crate::plot_axes::legend())
    } else {
        plot
    };
    Some(plot.show(ui, |p| {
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
        draw_ends(p, &run.samples);
        if ghosts {
            draw_footprints(p, &params, &run.samples);
        }
        if let Some(sm) = at {
            // with the centres' overlay on, it marks the body's centre itself
            draw_vehicle(p, &params, &sm, teaching, !centres);
            if centres {
                draw_centres(p, &params, &sm);
            }
        }
        p.pointer_coordinate()
    }))
}

/// The button that starts drawing a region.
fn draw_button(ui: &mut egui::Ui, state: &mut PathViewState) {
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
}

/// Draw a ground region: start, choose its soil and ramp, finish or cancel.
fn drawing_bar(ui: &mut egui::Ui, session: &mut Session, state: &mut PathViewState) {
    ui.horizontal_wrapped(|ui| {
        let Some(d) = state.drawing.as_mut() else {
            draw_button(ui, state);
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

/// Pin the run on screen (with `beside` after the button); each pinned run with its differences
/// from it, and a remove button.
fn pins_bar(ui: &mut egui::Ui, session: &mut Session, beside: impl FnOnce(&mut egui::Ui)) {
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
        beside(ui);
        for (k, (name, gap, rms)) in rows.iter().enumerate() {
            ui.colored_label(palette::pin(k), "- -");
            ui.label(format!("{name}: end {gap:.3} m apart, RMS {rms:.3} m"));
            if ui.small_button("unpin").clicked() {
                session.unpin(k);
            }
        }
    });
}
