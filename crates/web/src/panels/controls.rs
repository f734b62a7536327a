//! The control panel: input mode and values, soil, vehicle, slope, run and drive-train sliders
//! (ranges, scales and units from the core's registry), then the measured runs.

use egui::RichText;
use tracksim_core::{config, soil};

use crate::{session::Session, settings::InputMode};

/// A slider for `key`: its typical range and scale and its unit from the core's registry
/// ([`ParamSpec::typical`](tracksim_core::config::ParamSpec::typical)).
fn param(ui: &mut egui::Ui, session: &mut Session, key: &str, label: &str) {
    let Some(spec) = config::spec(key) else {
        return;
    };
    let typical = spec.typical();
    let s = &mut *session;
    let mut v = (spec.get)(&s.settings().config);
    // a value outside the slider's typical range widens it: the slider never shows (or
    // silently sets) a clamped value
    let lo = typical.lo.min(v);
    let hi = typical.hi.max(v);
    let unit = if spec.unit == "-" {
        String::new()
    } else {
        format!(" {}", spec.unit)
    };
    let r = ui
        .add(
            egui::Slider::new(&mut v, lo..=hi)
                .logarithmic(typical.decades)
                .text(label)
                .suffix(unit),
        )
        .on_hover_text(format!(
            "`{key}`: {}; valid range {}",
            spec.description,
            spec.range_text()
        ));
    if r.changed() {
        let _ = s.set_param(key, v);
    }
    mark(ui, s, key, r.rect);
}

/// Record where the control of `key` is (`control:KEY` in the page's rectangles) and frame it
/// when the lesson's step asks to move it.
fn mark(ui: &egui::Ui, session: &mut Session, key: &str, rect: egui::Rect) {
    crate::views::record_rect(ui, session, &format!("control:{key}"), rect);
    if session.lesson().is_some_and(|p| p.current().control == key) {
        ui.painter().rect_stroke(
            rect.expand(3.0),
            3.0,
            (2.5, crate::palette::HIGHLIGHT),
            egui::StrokeKind::Outside,
        );
    }
}

/// A slider of an input key: its typical range (widened to show the value, never clamped), unit
/// and whole-number steps from the core's registry.
fn input_slider(ui: &mut egui::Ui, session: &mut Session, key: &str, label: &str) {
    let Some(spec) = tracksim_core::input_keys::input_key(key) else {
        return;
    };
    let s = &mut *session;
    let mut v = s.settings().get(key).unwrap_or(0.0);
    let (lo, hi) = (spec.typical.0.min(v), spec.typical.1.max(v));
    let unit = if spec.unit == "byte" {
        String::new()
    } else {
        format!(" {}", spec.unit)
    };
    let mut slider = egui::Slider::new(&mut v, lo..=hi).text(label).suffix(unit);
    if spec.integer {
        slider = slider.integer();
    }
    let r = ui.add(slider).on_hover_text(spec.description);
    if r.changed() {
        let _ = s.set_param(key, v);
    }
    mark(ui, s, key, r.rect);
}

/// Presenter mode's controls: only the lesson's (or, without one, the teacher's choice, kept
/// with the page's remembered choices), each labelled with its key; the inputs of other modes
/// are left out.
pub fn show_chosen(ui: &mut egui::Ui, session: &mut Session) {
    let lesson = session.lesson().is_some();
    let keys: Vec<String> = match session.lesson() {
        Some(p) => p.shown_keys().into_iter().map(String::from).collect(),
        None => session.ui().remembered.presenter_keys.clone(),
    };
    if !lesson {
        choose_keys(ui, session, &keys);
    }
    let mode = session.settings().mode;
    for key in keys {
        if let Some(spec) = tracksim_core::input_keys::input_key(&key) {
            // only the current mode's inputs move the run
            if mode.input_keys().contains(&spec.key) {
                input_slider(ui, session, &key, &key);
            }
        } else {
            param(ui, session, &key, &key);
        }
    }
}

/// The sliders of input `mode`.
fn input_sliders(ui: &mut egui::Ui, session: &mut Session, mode: InputMode) {
    for &key in mode.input_keys() {
        let label = match key {
            "omega_l" => "ω_L left sprocket",
            "omega_r" => "ω_R right sprocket",
            "ch2" => "Ch2 throttle",
            "ch4" => "Ch4 steering",
            "v" => "V desired speed",
            "rho" => "ρ desired radius (+ right)",
            other => other,
        };
        input_slider(ui, session, key, label);
    }
    match mode {
        InputMode::Sprockets | InputMode::Target => {}
        InputMode::Bytes => {
            ui.horizontal(|ui| {
                ui.label(RichText::new("128 = neutral; Ch4 > 128 turns right").small());
                if ui.small_button("Ch4 neutral").clicked() {
                    let _ = session.set_param("ch4", tracksim_core::input_keys::NEUTRAL_BYTE);
                }
            });
        }
        InputMode::Induction => {
            ui.label(
                RichText::new(
                    "Paper B's crawler: each side's induction motor under field-oriented speed control; \
                     the wheel-speed references are the preset's (time series show wheel speeds, torques, currents, powers).",
                )
                .small(),
            );
        }
    }
}

/// The teacher's choice of presenter mode's controls: keys, comma-separated; an unknown key is
/// named and the choice kept as it was.
fn choose_keys(ui: &mut egui::Ui, session: &mut Session, keys: &[String]) {
    let id = egui::Id::unique("presenter-keys-text");
    let mut text = ui
        .data(|d| d.get_temp::<String>(id))
        .unwrap_or_else(|| keys.join(", "));
    egui::CollapsingHeader::new("controls shown").show(ui, |ui| {
        let r = ui.add(egui::TextEdit::singleline(&mut text).hint_text("omega_l, omega_r, mu_y"));
        if r.changed() {
            ui.data_mut(|d| d.insert_temp(id, text.clone()));
        }
        if r.lost_focus() || ui.button("Show these").clicked() {
            let chosen: Vec<String> = text
                .split(',')
                .map(|k| k.trim().to_string())
                .filter(|k| !k.is_empty())
                .collect();
            match chosen.iter().find(|k| {
                config::spec(k).is_none() && tracksim_core::input_keys::input_key(k).is_none()
            }) {
                Some(bad) => session.report(crate::session::SessionError::Param(format!(
                    "presenter mode: unknown key `{bad}` (`tracksim params` lists them)"
                ))),
                None => {
                    session.ui_mut().remembered.presenter_keys = chosen;
                    ui.data_mut(|d| d.remove::<String>(id));
                }
            }
        }
    });
}

/// The ground map's regions: each one's soil and slope, and removing it.
fn ground_map(ui: &mut egui::Ui, session: &mut Session) {
    let Some(g) = session.settings().ground.clone() else {
        ui.label(
            RichText::new(
                "Ground map: none (draw a region on the X-Y plot, or open or drop a JSON file of \
                 regions to lay soil patches and ramps)",
            )
            .small(),
        );
        return;
    };
    ui.label(format!(
        "Ground map: {} region(s) (each track on the soil under it, the slope under the centre \
         of gravity)",
        g.regions.len()
    ));
    for (k, r) in g.regions.iter().enumerate() {
        ui.horizontal_wrapped(|ui| {
            ui.label(&r.name);
            let now = match r.soil {
                None => "(the soil below)",
                Some(s) => soil::SOIL_PRESETS
                    .iter()
                    .find(|p| p.soil == s)
                    .map_or("custom", |p| p.name),
            };
            egui::ComboBox::new(("ground-soil", k), "soil")
                .selected_text(now)
                .show_ui(ui, |ui| {
                    for sp in soil::SOIL_PRESETS {
                        if ui.selectable_label(sp.name == now, sp.name).clicked() {
                            if let Err(e) = session.set_ground_soil(k, sp.name) {
                                session.report(e);
                            }
                        }
                    }
                });
            let mut ramp = r.slope.is_some();
            let mut slope = r.slope.unwrap_or(tracksim_core::slope::Slope {
                grade: 0.1,
                uphill_dir_rad: 0.0,
            });
            let mut changed = ui
                .checkbox(&mut ramp, "ramp")
                .on_hover_text("its own plane slope, under the centre of gravity")
                .changed();
            if ramp {
                changed |= ui
                    .add(
                        egui::DragValue::new(&mut slope.grade)
                            .speed(0.005)
                            .range(-1.0..=1.0)
                            .prefix("grade "),
                    )
                    .changed();
                changed |= ui
                    .add(
                        egui::DragValue::new(&mut slope.uphill_dir_rad)
                            .speed(0.02)
                            .range(-7.0..=7.0)
                            .prefix("rising toward ")
                            .suffix(" rad"),
                    )
                    .changed();
            }
            if changed {
                if let Err(e) = session.set_ground_slope(k, ramp.then_some(slope)) {
                    session.report(e);
                }
            }
            if ui.small_button("remove").clicked() {
                session.remove_ground_region(k);
            }
        });
    }
}

/// The sliders of the soil, the vehicle, the slope, the run and the drive train: key and label.
const SOIL: &[(&str, &str)] = &[
    ("c", "c cohesion"),
    ("phi", "φ friction angle"),
    ("K", "K shear modulus"),
    ("mu_x", "μ_x resistance"),
    ("mu_y", "μ_y lateral friction"),
];
const VEHICLE: &[(&str, &str)] = &[
    ("m", "m mass"),
    ("I", "I yaw inertia"),
    ("b", "b half track"),
    ("l", "l half length"),
    ("r", "r sprocket radius"),
    ("A", "A contact area"),
    ("V0", "V0 initial speed"),
];
const SLOPE: &[(&str, &str)] = &[
    ("grade", "grade (rise/run)"),
    ("grade_dir", "uphill direction"),
];
const RUN: &[(&str, &str)] = &[
    ("t_end", "duration"),
    ("dt", "RK4 step"),
    ("v_eps", "stick-band speed"),
];
const DRIVE_TRAIN: &[(&str, &str)] = &[
    ("V_batt", "battery"),
    ("R_a", "armature resistance"),
    ("k_e", "back-EMF constant"),
    ("k_t", "torque constant"),
    ("N", "gear ratio"),
    ("eta", "gear efficiency"),
    ("dead_band", "channel dead band"),
];

fn params(ui: &mut egui::Ui, session: &mut Session, keys: &[(&str, &str)]) {
    for (key, label) in keys {
        param(ui, session, key, label);
    }
}

/// Draw the controls panel.
pub fn show(ui: &mut egui::Ui, session: &mut Session) {
    ui.heading("Input");
    input(ui, session);
    ui.separator();
    ui.heading("Soil");
    soil(ui, session);
    ui.separator();
    ui.heading("Vehicle");
    params(ui, session, VEHICLE);
    ui.separator();
    ui.heading("Slope");
    params(ui, session, SLOPE);
    ui.separator();
    ui.heading("Run");
    params(ui, session, RUN);
    switches(ui, session);
    // open while a lesson's step asks to move one of its controls
    let wanted = session
        .lesson()
        .is_some_and(|p| DRIVE_TRAIN.iter().any(|(k, _)| *k == p.current().control));
    egui::CollapsingHeader::new("Drive train (byte and target runs)")
        .open(wanted.then_some(true))
        .show(ui, |ui| params(ui, session, DRIVE_TRAIN));
    ui.separator();
    super::measurements::show(ui, session);
}

/// The input mode, a timed schedule if one drives the run, and the mode's sliders.
fn input(ui: &mut egui::Ui, session: &mut Session) {
    let mode = session.settings().mode;
    ui.horizontal_wrapped(|ui| {
        let has_induction = session.settings().has_induction();
        for m in [
            InputMode::Sprockets,
            InputMode::Bytes,
            InputMode::Target,
            InputMode::Induction,
        ] {
            if m == InputMode::Induction && !has_induction {
                continue;
            }
            if ui.selectable_label(mode == m, m.label()).clicked() && mode != m {
                session.set_mode(m);
            }
        }
    });
    let schedule = session
        .settings()
        .active_schedule()
        .map(|t| (t.len(), t.last_time_s()));
    if let Some((rows, last)) = schedule {
        ui.label(format!(
            "driven by a timed schedule: {rows} rows, 0 to {last} s (the sliders are not used)"
        ));
        if ui.button("Use constant values instead").clicked() {
            session.clear_schedule();
        }
    }
    ui.add_enabled_ui(schedule.is_none(), |ui| input_sliders(ui, session, mode));
}

/// The soil preset, the ground map, the soil's sliders and its Bekker values where it has them.
fn soil(ui: &mut egui::Ui, session: &mut Session) {
    let soil_name = session.settings().soil.clone();
    let choices = soil::SOIL_PRESETS
        .iter()
        .map(|sp| (sp.name, sp.description));
    if let (_, Some(name)) = crate::choice::named_choice(ui, "soil preset", &soil_name, choices) {
        let _ = session.set_soil(name);
    }
    ground_map(ui, session);
    params(ui, session, SOIL);
    if let Some(b) = session.settings().config.params.soil.bekker {
        ui.label(
            RichText::new(format!(
                "Bekker: n {}, k_c {} N/m^(n+1), k_φ {} N/m^(n+2) (not used: no sinkage in this model)",
                b.n, b.k_c, b.k_phi
            ))
            .small(),
        );
    }
}

/// The integrator and paper A's equations as printed.
fn switches(ui: &mut egui::Ui, session: &mut Session) {
    let s = &mut *session;
    let mut adaptive = s.settings().config.run.integrator == config::IntegratorKind::Adaptive;
    let r = ui.checkbox(
        &mut adaptive,
        "adaptive integrator (byte and target runs always use it)",
    );
    let mut printed = !s.settings().config.params.velocity_coupling;
    let r2 = ui
        .checkbox(&mut printed, "paper A's eqs 1-2 as printed (no v w, u w terms)")
        .on_hover_text("teaching option: without the coupling terms v stays 0 and the turning centre never shifts");
    if r.changed() {
        s.set_integrator(if adaptive {
            config::IntegratorKind::Adaptive
        } else {
            config::IntegratorKind::Rk4
        });
    }
    if r2.changed() {
        let _ = s.set_param("as_printed", if printed { 1.0 } else { 0.0 });
    }
}
