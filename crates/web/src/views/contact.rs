//! Inside the contact patch: both tracks' patches at the playback time in the body frame (x
//! forward, y left), the shear stress of every contact point as a colour map, the belt's sliding
//! over the ground as arrows, and each track's resultant thrust and lateral force (Wong and
//! Chiang's skid-steering theory, computed by the core's contact-patch model).

use egui::{Color32, RichText};
use egui_plot::{Arrows, Plot, PlotPoints, Polygon};

use crate::{palette, plot_axes::readable, session::Session};

/// Contact points drawn per track.
const POINTS: usize = 48;

/// A colour-blind-safe sequential map (viridis, five stops) of `f` in `[0, 1]`.
pub fn viridis(f: f64) -> Color32 {
    const STOPS: [[f64; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let x = f.clamp(0.0, 1.0) * 4.0;
    let k = (x.floor() as usize).min(3);
    let t = x - k as f64;
    let c = |i: usize| (STOPS[k][i] + t * (STOPS[k + 1][i] - STOPS[k][i])).round() as u8;
    Color32::from_rgb(c(0), c(1), c(2))
}

/// Draw the view.
pub fn show(ui: &mut egui::Ui, session: &mut Session) {
    ui.heading("Inside the contact patch: shear stress and sliding at the playback time");
    let config = session.settings().config;
    if config.params.track_model != tracksim_core::params::TrackModel::ContactPatch {
        ui.label(
            "This run uses paper A's lumped track model, which has no contact points. The \
             contact-patch model (Wong and Chiang's skid-steering theory) integrates the shear \
             stress of every point of both tracks.",
        );
        if ui
            .button("Use the contact-patch model (track_model = 1)")
            .clicked()
        {
            let _ = session.set_param("track_model", 1.0);
        }
        return;
    }
    let Some(sm) = session.playback_sample() else {
        return;
    };
    let model = tracksim_core::dynamics::Model::new(&config.params);
    let sides = model.patch_points(sm.u, sm.v, sm.w, sm.omega_l, sm.omega_r, POINTS);
    let v = &config.params.vehicle;
    let (b, l) = (v.half_track_m, v.half_length_m);
    let half_w = crate::footprint::track_half_width_m(&config.params);
    let tau_max = sides
        .iter()
        .flat_map(|(pts, _)| pts.iter().map(|p| p.stress_pa[0].hypot(p.stress_pa[1])))
        .fold(0.0f64, f64::max);
    let slide_max = sides
        .iter()
        .flat_map(|(pts, _)| pts.iter().map(|p| p.sliding_m_s[0].hypot(p.sliding_m_s[1])))
        .fold(0.0f64, f64::max);
    ui.label(format!(
        "t = {:.2} s; colour: shear stress |τ| from 0 (dark) to {:.2} kPa (yellow); arrows: the belt sliding over the ground (longest {:.3} m/s) and each track's resultant (an arrow of the half length l is W/2 = {:.2} kN)",
        sm.t,
        tau_max / 1e3,
        slide_max,
        model.normal_load_n / 1e3,
    ));
    for (name, (_, f)) in ["left", "right"].iter().zip(&sides) {
        ui.label(
            RichText::new(format!(
                "{name} track: thrust F_x {:.1} N, lateral F_y {:.1} N, yaw moment {:.1} N m",
                f.fx_n, f.fy_n, f.mz_n_m
            ))
            .monospace(),
        );
    }
    let force_scale = l / model.normal_load_n.max(1e-9);
    let slide_scale = if slide_max > 0.0 {
        0.8 * b / slide_max
    } else {
        0.0
    };
    let resp = readable(
        Plot::new("contact-patch"),
        "x along the body (m)",
        "y across (m)",
    )
    .data_aspect(1.0)
    .legend(crate::plot_axes::legend())
    .show(ui, |p| {
        let scale = Scales {
            half_length_m: l,
            half_width_m: half_w,
            tau_max_pa: tau_max,
            slide_m_per_m_s: slide_scale,
            force_m_per_n: force_scale,
        };
        for ((pts, f), y) in sides.iter().zip([b, -b]) {
            draw_track(p, pts, f, y, &scale);
        }
    });
    super::record_rect(ui, session, "patch-plot", resp.response.rect);
}

/// How the patch is drawn: the patch's half length and a track's half width (m), the stress of the
/// brightest colour (Pa), and the lengths of the sliding and force arrows (m per m/s, m per N).
struct Scales {
    half_length_m: f64,
    half_width_m: f64,
    tau_max_pa: f64,
    slide_m_per_m_s: f64,
    force_m_per_n: f64,
}

/// One track's patch at `y`: each point's cell coloured by its shear stress, every fourth point's
/// sliding as an arrow, and the track's resultant force.
fn draw_track(
    p: &mut egui_plot::PlotUi<'_>,
    pts: &[tracksim_core::contact_patch::PointState],
    f: &tracksim_core::contact_patch::PatchForces,
    y: f64,
    sc: &Scales,
) {
    let ds = 2.0 * sc.half_length_m / pts.len().max(1) as f64;
    for q in pts {
        let mag = q.stress_pa[0].hypot(q.stress_pa[1]);
        let c = viridis(if sc.tau_max_pa > 0.0 {
            mag / sc.tau_max_pa
        } else {
            0.0
        });
        let (x0, x1) = (q.s_m - 0.5 * ds, q.s_m + 0.5 * ds);
        p.polygon(
            Polygon::new(
                "",
                PlotPoints::from(vec![
                    [x0, y - sc.half_width_m],
                    [x1, y - sc.half_width_m],
                    [x1, y + sc.half_width_m],
                    [x0, y + sc.half_width_m],
                ]),
            )
            .fill_color(c)
            .stroke((0.0, c)),
        );
    }
    let every: Vec<_> = pts.iter().step_by(4).collect();
    p.arrows(
        Arrows::new(
            "sliding velocity",
            every.iter().map(|q| [q.s_m, y]).collect::<Vec<_>>(),
            every
                .iter()
                .map(|q| {
                    [
                        q.s_m + q.sliding_m_s[0] * sc.slide_m_per_m_s,
                        y + q.sliding_m_s[1] * sc.slide_m_per_m_s,
                    ]
                })
                .collect::<Vec<_>>(),
        )
        .color(palette::ROTATION),
    );
    p.arrows(
        Arrows::new(
            "resultant force",
            vec![[0.0, y]],
            vec![[f.fx_n * sc.force_m_per_n, y + f.fy_n * sc.force_m_per_n]],
        )
        .color(palette::THRUST),
    );
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_colour_map_runs_from_dark_to_light() {
        let lum = |c: egui::Color32| {
            0.2126 * f64::from(c.r()) + 0.7152 * f64::from(c.g()) + 0.0722 * f64::from(c.b())
        };
        let mut last = -1.0;
        for k in 0..=20 {
            let l = lum(super::viridis(k as f64 / 20.0));
            assert!(l > last, "{k}: {l}");
            last = l;
        }
    }
}
