//! What the X-Y plot draws besides the lines: the ground's regions, the run's ends, the
//! footprints, the vehicle with its forces, the centres of rotation, the scale bar, a region
//! being drawn.

use egui::Color32;
use egui_plot::{Arrows, Line, PlotPoints, Points, Polygon};
use tracksim_core::Sample;

use super::GHOSTS;
use crate::{footprint::footprint, palette};

/// The run's start (a circle) and end (a square).
pub(super) fn draw_ends(p: &mut egui_plot::PlotUi, samples: &[Sample]) {
    if let (Some(first), Some(last)) = (samples.first(), samples.last()) {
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
}

/// The vehicle's outline at `GHOSTS + 1` evenly spaced times: a pivot turn or a skid shows at a
/// glance, without scrubbing.
pub(super) fn draw_footprints(
    p: &mut egui_plot::PlotUi,
    params: &tracksim_core::Params,
    samples: &[Sample],
) {
    let n = samples.len();
    let faint = Color32::from_rgba_unmultiplied(150, 150, 170, 110);
    for k in 0..=GHOSTS {
        let f = footprint(params, &samples[k * (n - 1) / GHOSTS]);
        p.polygon(
            Polygon::new("", PlotPoints::from(f.body))
                .stroke((1.0, faint))
                .fill_color(Color32::TRANSPARENT),
        );
        p.line(Line::new("", PlotPoints::from(vec![f.heading.from, f.heading.to])).color(faint));
    }
}

/// The vertices of a region being drawn, painted over the plot.
pub(super) fn draw_region_outline(
    ui: &egui::Ui,
    plot: &egui_plot::PlotResponse<Option<egui_plot::PlotPoint>>,
    pts: &[[f64; 2]],
) {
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
pub(super) fn draw_scale_bar(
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
    // the whole sentence where it fits beside the plot's right edge, else the force alone (a
    // phone's narrow plot)
    let layout = |text: String| {
        painter.layout_no_wrap(text, egui::FontId::proportional(12.0), palette::THRUST)
    };
    let mut label = layout(format!("force arrows: this bar ({l:.2} m) is {kn:.3} kN"));
    if label.size().x > frame.max.x - start.x - 4.0 {
        label = layout(format!("bar: {kn:.3} kN"));
    }
    let at = start - egui::vec2(0.0, 8.0 + label.size().y);
    painter.galley(at, label, palette::THRUST);
}

/// The instantaneous centres of rotation of the body and both tracks at a sample, on their common
/// line across the body, each labelled with its distance: the body's from the centre of gravity
/// (the turning radius), each track's from its own track (its slip velocity over the yaw rate).
pub(super) fn draw_centres(
    p: &mut egui_plot::PlotUi<'_>,
    params: &tracksim_core::Params,
    sm: &Sample,
) {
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

/// The vehicle at a sample: body, tracks, heading, and the teaching overlay (with the body's
/// centre of rotation if `centre`).
pub fn draw_vehicle(
    p: &mut egui_plot::PlotUi<'_>,
    params: &tracksim_core::Params,
    sm: &Sample,
    teaching: bool,
    centre: bool,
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
    if let Some(icr) = f.icr.filter(|_| centre) {
        p.points(
            Points::new("centre of rotation", vec![icr])
                .radius(4.0)
                .color(palette::ROTATION),
        );
    }
}
