//! The slip view: a real robot's measured steady-state slip against the model's, over the
//! commanded speeds, with a fit to it and "apply".

use egui::{Color32, RichText};
use egui_plot::{MarkerShape, Plot, PlotPoints, Points};

use crate::{
    palette,
    plot_axes::readable,
    session::Session,
    studies::slip::{Prediction, SlipStudy, SLIP_FIT_KEYS},
};

/// The view's own state: which keys are free (at first the robot preset's calibration).
#[derive(Clone, Debug)]
pub struct SlipViewState {
    /// One flag per [`SLIP_FIT_KEYS`] key.
    pub free: Vec<bool>,
}

impl Default for SlipViewState {
    fn default() -> Self {
        Self {
            free: SLIP_FIT_KEYS
                .iter()
                .map(|k| {
                    tracksim_core::presets::MAXXII_CALIBRATION
                        .iter()
                        .any(|c| c.0 == *k)
                })
                .collect(),
        }
    }
}

const MEASURED: Color32 = palette::MEASURED[0];
const PREDICTED: Color32 = palette::PREDICTION;
const FITTED: Color32 = palette::FITTED;

/// Points `[x, y]` of one quantity of every row: `x` from the commanded sprocket speeds, `y` from
/// a slip velocity pair and side-slip angle; `None` drops the row.
type Pick<'a> = &'a dyn Fn([f64; 2], [f64; 2], f64) -> Option<[f64; 2]>;

/// A side-slip angle about the line of travel: reversing rows (near +-pi) folded by pi, so that
/// a measured 3.1 and a predicted -3.1 rad show as the small angles they are.
fn fold(a: f64) -> f64 {
    use core::f64::consts::{FRAC_PI_2, PI};
    if a > FRAC_PI_2 {
        a - PI
    } else if a < -FRAC_PI_2 {
        a + PI
    } else {
        a
    }
}

/// Draw the view.
pub fn show(ui: &mut egui::Ui, session: &mut Session, state: &mut SlipViewState) {
    egui::ScrollArea::both().show(ui, |ui| {
        ui.heading("Steady-state slip of a real robot: measured against the model");
        if session.slip().is_none() {
            ui.label(
                "Load a slip table (Open CSV… or drop a file) with columns omega_l, omega_r (sprocket rad/s; or wheel_l, wheel_r at the motor, divided by the gear ratio N), \
                 beta_l, beta_r (slip velocity, m/s) and alpha (side-slip angle, rad), as in \
                 data/maxxii-indoor/slip-train.csv. The preset maxxii-indoor-turn is that robot; \
                 the contact-patch track model (track_model = 1) is the one that can fit it.",
            );
            return;
        }
        summary(ui, session);
        fit_controls(ui, session, state);
        let config = session.settings().config;
        if let Some(st) = session.slip() {
            plots(ui, st, &config);
        }
    });
}

/// The table's name and size, the offer of the robot's own preset, and the current settings'
/// errors against the table.
fn summary(ui: &mut egui::Ui, session: &mut Session) {
    let Some(st) = session.slip() else { return };
    ui.label(format!("{}: {} rows", st.name, st.table.rows.len()));
    if let Some(n) = st.table.note() {
        ui.label(RichText::new(n).small());
    }
    let current = st
        .prediction()
        .map(|p| (p.states.as_ref().err().cloned(), st.score(p)));
    // the table is compared against whatever is loaded: offer the robot the data is from
    const ROBOT: &str = "maxxii-indoor-turn";
    if session.settings().preset != ROBOT {
        ui.horizontal_wrapped(|ui| {
            ui.label(format!(
                "compared against the preset `{}`;",
                session.settings().preset
            ));
            if ui
                .button(format!("use the robot's preset ({ROBOT})"))
                .on_hover_text("the MAXXII tracked robot of the bundled slip table, on the contact-patch model")
                .clicked()
            {
                let _ = session.load_preset(ROBOT);
            }
        });
    }
    match current {
        None => {
            ui.label("The model's steady states are being computed.");
        }
        Some((Some(e), _)) => {
            ui.colored_label(palette::ERROR, format!("no steady state: {e}"));
        }
        Some((None, Some(s))) => {
            ui.label(format!(
                "current settings: {}",
                tracksim_core::slip::describe(&s)
            ));
            export(ui, session);
        }
        Some((None, None)) => {}
    }
}

/// The button that saves the current settings' steady states, one row a table row.
fn export(ui: &mut egui::Ui, session: &mut Session) {
    let Some(st) = session.slip() else { return };
    if ui
        .button("Export the prediction (CSV)")
        .on_hover_text("the model's steady state of every row and its errors against the table, as tracksim steady --slip writes them")
        .clicked()
    {
        if let Some(text) = st.prediction_csv() {
            let name = st.prediction_file_name();
            if let Err(e) = crate::platform::save_file(&name, &text) {
                session.report(crate::session::SessionError::File(e));
            }
        }
    }
}

/// The keys to fit, the fit's progress or its button, and the last fit with its Apply.
fn fit_controls(ui: &mut egui::Ui, session: &mut Session, state: &mut SlipViewState) {
    ui.horizontal_wrapped(|ui| {
        ui.label("free:");
        for (k, key) in SLIP_FIT_KEYS.iter().enumerate() {
            ui.checkbox(&mut state.free[k], *key);
        }
    });
    ui.label(
        RichText::new(
            "Bounds: a quarter to four times the current value within the valid range (e_cp within ±l/3, \
             x_ref within ±l, y_ref within ±b). Levenberg-Marquardt on both slip velocities (m/s) and the side-slip angle \
             at 0.1 m/s per rad over the moving rows.",
        )
        .small(),
    );
    let Some(st) = session.slip() else { return };
    let progress = st.progress();
    let fitted = st
        .result
        .as_ref()
        .map(|(res, p)| (res.clone(), st.score(p)));
    ui.horizontal(|ui| {
        if let Some(p) = progress {
            if super::fit_progress(ui, p) {
                session.cancel_slip_fit();
            }
        } else if ui.button("Fit to the table").clicked() {
            let keys = super::chosen_keys(SLIP_FIT_KEYS, &state.free);
            if let Err(e) = session.start_slip_fit(&keys) {
                session.report(e);
            }
        }
    });
    if let Some((res, score)) = fitted {
        super::fitted_grid(ui, "slip-fit", &res);
        if let Some(s) = score {
            ui.label(format!("fitted: {}", tracksim_core::slip::describe(&s)));
        }
        for n in &res.notes {
            ui.label(RichText::new(n).color(palette::NOTE));
        }
        if ui
            .button("Apply (put the fitted values on the sliders)")
            .clicked()
        {
            if let Err(e) = session.apply_slip_fit() {
                session.report(e);
            }
        }
    }
}

/// Measured against predicted: each slip velocity against its track's commanded speed, and the
/// side slip against the commanded yaw rate, with the fitted model's if there is one.
fn plots(ui: &mut egui::Ui, st: &SlipStudy, config: &tracksim_core::Config) {
    let (r, b) = (
        config.params.vehicle.sprocket_radius_m,
        config.params.vehicle.half_track_m,
    );
    let Some(prediction) = st.prediction() else {
        return;
    };
    let fitted = st.result.as_ref().map(|(_, p)| p);
    let moving = |om: [f64; 2]| {
        (r * (om[0] + om[1]) / 2.0).abs() >= tracksim_core::slip::ALPHA_MIN_SPEED_M_S
    };
    let plots: [(&str, &str, &str, Pick<'_>); 3] = [
        (
            "slip-beta-l",
            "commanded left track speed r w_L (m/s)",
            "left slip velocity beta_L (m/s)",
            &|om, beta, _| Some([r * om[0], beta[0]]),
        ),
        (
            "slip-beta-r",
            "commanded right track speed r w_R (m/s)",
            "right slip velocity beta_R (m/s)",
            &|om, beta, _| Some([r * om[1], beta[1]]),
        ),
        (
            "slip-alpha",
            "commanded yaw rate r (w_R - w_L) / 2b (rad/s); rows moving >= 0.05 m/s, reversing ones about pi",
            "side slip alpha (rad)",
            &|om, _, a| moving(om).then_some([r * (om[1] - om[0]) / (2.0 * b), fold(a)]),
        ),
    ];
    let series = |p: &Prediction, pick: Pick<'_>| -> Vec<[f64; 2]> {
        match &p.states {
            Ok(states) => states
                .iter()
                .filter_map(|s| pick(s.omega_rad_s, s.beta_m_s, s.alpha_rad))
                .collect(),
            Err(_) => Vec::new(),
        }
    };
    let width = ui.available_width();
    for (id, x_label, y_label, pick) in plots {
        let measured: Vec<[f64; 2]> = st
            .table
            .rows
            .iter()
            .filter_map(|row| pick(row.omega_rad_s, row.beta_m_s, row.alpha_rad))
            .collect();
        let predicted = series(prediction, pick);
        let after = fitted.map(|p| series(p, pick));
        let plot = readable(Plot::new(id), x_label, y_label);
        let resp = crate::plot_axes::wheel_when_focused(plot, ui, id)
            .height(220.0)
            .width(width)
            .legend(crate::plot_axes::legend())
            .show(ui, |p| {
                p.points(
                    Points::new("measured", PlotPoints::from(measured))
                        .color(MEASURED)
                        .radius(3.0),
                );
                p.points(
                    Points::new("model (current settings)", PlotPoints::from(predicted))
                        .color(PREDICTED)
                        .shape(MarkerShape::Cross)
                        .radius(3.5),
                );
                if let Some(after) = after {
                    p.points(
                        Points::new("model (fitted)", PlotPoints::from(after))
                            .color(FITTED)
                            .shape(MarkerShape::Diamond)
                            .radius(3.0),
                    );
                }
            });
        crate::plot_axes::track_focus(ui, id, &resp.response);
    }
}
