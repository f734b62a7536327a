//! The model's terms at the playback time, with their units and equations.

use egui::RichText;

use crate::session::Session;

/// Draw the view.
pub fn show(ui: &mut egui::Ui, session: &mut Session) {
    let s = &*session;
    let Some(sm) = s.playback_sample() else {
        return;
    };
    ui.label(format!("Model terms at t = {:.2} s", sm.t));
    // a phone scrolls the table sideways instead of cutting off its equations
    egui::ScrollArea::horizontal().show(ui, |ui| terms(ui, &sm));
    ui.label(
        RichText::new(
            "Why the path bends: the faster track's thrust minus its resistance, times b, turns the vehicle against \
             M_lat; the lateral force needed for the turn shifts the turning centre forward by d_s.",
        )
        .small(),
    );
}

/// The table of terms.
fn terms(ui: &mut egui::Ui, sm: &tracksim_core::Sample) {
    egui::Grid::new("terms")
        .striped(true)
        .num_columns(4)
        .show(ui, |ui| {
            for (name, value, unit, eq) in [
                (
                    "slip left i_L",
                    sm.slip_l,
                    "",
                    "i = (r ω − V) / max(|r ω|, |V|, v_ε)",
                ),
                (
                    "slip right i_R",
                    sm.slip_r,
                    "",
                    "V_L = u − b w,  V_R = u + b w",
                ),
                (
                    "thrust F_L",
                    sm.f_l,
                    "N",
                    "F = F_max sign(i) [1 − K/(|i| L) (1 − e^(−|i| L/K))]",
                ),
                ("thrust F_R", sm.f_r, "N", "F_max = A c + W_t tan φ"),
                (
                    "resistance R_L",
                    sm.r_l,
                    "N",
                    "R = μ_x W_t, against the track's ground speed",
                ),
                ("resistance R_R", sm.r_r, "N", ""),
                (
                    "lateral force F_lat",
                    sm.f_lat,
                    "N",
                    "F_lat = 4 f_y d_s (Coulomb limit)",
                ),
                (
                    "lateral moment M_lat",
                    sm.m_lat,
                    "N m",
                    "M_lat = −2 f_y (l² − d_s²) sign(w)",
                ),
                (
                    "turning-centre offset d_s",
                    sm.d_s,
                    "m",
                    "d_s = clamp(−v / w, −l, l)",
                ),
                (
                    "forward speed u",
                    sm.u,
                    "m/s",
                    "m (u' − v w) = F_L + F_R − R_L − R_R",
                ),
                ("lateral speed v", sm.v, "m/s", "m (v' + u w) = F_lat"),
                (
                    "yaw rate w",
                    sm.w,
                    "rad/s",
                    "I w' = b (F_R − R_R) − b (F_L − R_L) + M_lat",
                ),
                ("sprocket power P_L", sm.p_l, "W", "P = F r ω"),
                ("sprocket power P_R", sm.p_r, "W", ""),
            ] {
                ui.label(name);
                ui.label(RichText::new(format!("{value:.4}")).monospace());
                ui.label(unit);
                ui.label(RichText::new(eq).small());
                ui.end_row();
            }
        });
}
