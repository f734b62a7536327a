//! UI tests of the app library with egui_kittest: AccessKit queries and actions without a GPU,
//! and image snapshots rendered on the CPU (wgpu on mesa's software Vulkan). Regenerate snapshots
//! with `UPDATE_SNAPSHOTS=1 cargo test -p tracksim-tests --test ui` and review them before
//! checking them in.

use egui::accesskit::Role;
use egui_kittest::{kittest::Queryable, Harness};
use tracksim_web::{
    app::Tab,
    platform::{FileKind, Incoming},
    Session, Settings, TracksimApp,
};

fn app(preset: &str) -> TracksimApp {
    TracksimApp::with_session(Session::new(Settings::from_preset(preset).expect("preset")))
}

fn harness(app: TracksimApp, size: (f32, f32)) -> Harness<'static, TracksimApp> {
    Harness::builder()
        .with_size(egui::vec2(size.0, size.1))
        .build_ui_state(|ui, app: &mut TracksimApp| app.show(ui), app)
}

fn end_y(h: &Harness<'_, TracksimApp>) -> f64 {
    h.state().session.borrow().end_point().expect("a run").y
}

#[test]
fn moving_ch4_past_neutral_flips_the_turn_of_the_drawn_path() {
    let mut h = harness(app("paper-a-bytes-right-turn"), (1280.0, 900.0));
    h.run();
    assert!(end_y(&h) < -0.1, "starts turning right");
    // move the slider the way a screen reader or the keyboard does, past neutral to 100
    h.get_by_role_and_label(Role::Slider, "Ch4 steering")
        .set_value_accesskit(100.0);
    h.run();
    assert_eq!(h.state().session.borrow().settings().ch4, 100.0);
    assert!(end_y(&h) > 0.1, "now turns left: y = {}", end_y(&h));
    // and back past neutral with the keyboard: focus, then arrow keys step one byte
    let before = h.state().session.borrow().settings().ch4;
    h.get_by_role_and_label(Role::Slider, "Ch4 steering")
        .focus();
    h.run();
    h.key_press(egui::Key::ArrowRight);
    h.run();
    assert_eq!(
        h.state().session.borrow().settings().ch4,
        before + 1.0,
        "arrow key moves the slider"
    );
    h.get_by_role_and_label(Role::Slider, "Ch4 steering")
        .set_value_accesskit(190.0);
    h.run();
    assert!(end_y(&h) < -0.1, "right again");
}

#[test]
fn a_bad_csv_shows_its_error_and_keeps_the_old_overlay() {
    let mut h = harness(app("paper-a-right-turn"), (1280.0, 900.0));
    h.run();
    let load = |h: &mut Harness<'_, TracksimApp>, name: &str, text: &str| {
        h.state().inbox.borrow_mut().push(Incoming {
            kind: FileKind::Measured,
            name: name.into(),
            text: Ok(text.into()),
        });
        h.run();
    };
    load(
        &mut h,
        "good.csv",
        "t,x,y\n0,0,0\n1,0.6,-0.05\n2,1.1,-0.4\n",
    );
    assert!(
        h.query_all_by_label("good.csv").count() >= 1,
        "the overlay is listed"
    );
    assert_eq!(h.state().session.borrow().overlays().len(), 1);
    load(&mut h, "broken.csv", "t,x,y\n0,0,0\n1,0.5\n");
    // the inline message names the file and the line
    h.get_by_label_contains("broken.csv: line 3: 2 cells");
    assert_eq!(
        h.state().session.borrow().overlays().len(),
        1,
        "the old overlay stays"
    );
    assert!(
        h.query_all_by_label("good.csv").count() >= 1,
        "and is still listed"
    );
}

#[test]
fn presets_and_tabs_respond() {
    let mut h = harness(app("paper-a-right-turn"), (1280.0, 900.0));
    h.run();
    h.get_by_label("Model terms").click();
    h.run();
    assert_eq!(h.state().tab, Tab::Terms);
    h.get_by_label("turning-centre offset d_s");
    h.get_by_label("Time series").click();
    h.run();
    assert_eq!(h.state().tab, Tab::TimeSeries);
}

#[test]
fn narrow_screens_fold_the_controls() {
    let mut h = harness(app("paper-a-right-turn"), (400.0, 800.0));
    h.run();
    assert!(
        h.query_by_label("Ch2 throttle").is_none()
            && h.query_by_label("μ_y lateral friction").is_none()
    );
    h.get_by_label("Controls").click();
    h.run();
    h.get_by_role_and_label(Role::Slider, "μ_y lateral friction");
}

// Image snapshots: rendered on the CPU through wgpu (mesa's software Vulkan).
#[test]
fn snapshot_main_screen_and_time_series() {
    let mut a = app("paper-a-right-turn");
    a.show_timing = false; // a wall-clock figure would differ from run to run
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .wgpu()
        .build_ui_state(|ui, app: &mut TracksimApp| app.show(ui), a);
    h.run();
    h.state().session.borrow_mut().set_playback_t(6.0);
    h.run();
    h.snapshot("main_screen");
    h.state_mut().tab = Tab::TimeSeries;
    h.run();
    h.snapshot("time_series");
}

#[test]
fn measured_csv_reader_never_panics() {
    let mut s = Session::default();
    let (mut ok, mut err) = (0, 0);
    for text in tracksim_tests::fuzz_texts(5_000) {
        match s.load_csv("fuzz.csv", &text) {
            Ok(()) => ok += 1,
            Err(e) => {
                err += 1;
                assert!(e.message().starts_with("fuzz.csv: "), "{e}");
            }
        }
        s.clear_overlays();
    }
    assert!(err > 1000, "ok {ok}, err {err}");
    // and well-formed files still load, in every delimiter
    for d in [",", ";", "\t"] {
        let text = format!("t{d}x{d}y\n0{d}0{d}0\n1{d}0.5{d}0.1\n");
        s.load_csv("good.csv", &text).unwrap();
    }
}

#[test]
fn sizing_tab_shows_paper_b_table_2() {
    let mut h = harness(app("paper-a-right-turn"), (1280.0, 900.0));
    h.run();
    h.get_by_label("Motor sizing (paper B)").click();
    h.run();
    assert_eq!(h.state().tab, Tab::Sizing);
    h.get_by_label("P_e rated power per motor (eq 1)");
    h.get_by_label("35.53");
    h.get_by_label("1035.00");
}

#[test]
fn fit_tab_fits_applies_and_shows_the_tornado() {
    let mut truth = Session::default();
    truth.set_param("mu_y", 0.45).unwrap();
    let mut csv = String::from("t,x,y\n");
    for s in truth.run().unwrap().samples.iter().step_by(10) {
        csv += &format!("{},{},{}\n", s.t, s.x, s.y);
    }
    let a = app("paper-a-right-turn");
    a.session.borrow_mut().load_csv("log.csv", &csv).unwrap();
    let mut h = harness(a, (1280.0, 1000.0));
    h.run();
    h.get_by_label("Fit & sensitivity").click();
    h.run();
    h.get_by_label("Fit").click();
    // the fit runs a budget of work per frame and asks for the next frame while it is busy
    for _ in 0..400 {
        h.step();
        if h.state().session.borrow().fit_result().is_some() {
            break;
        }
    }
    h.run();
    assert!(
        h.state().session.borrow().fit_result().is_some(),
        "the fit finished across frames"
    );
    h.get_by_label("Apply (put the fitted values on the sliders)")
        .click();
    h.run();
    let mu_y = h
        .state()
        .session
        .borrow()
        .settings()
        .config
        .params
        .friction
        .mu_y;
    assert!((mu_y - 0.45).abs() < 0.02, "applied mu_y {mu_y}");
    h.get_by_label("Compute").click();
    h.run();
    assert_eq!(
        h.state()
            .session
            .borrow()
            .sensitivity()
            .as_ref()
            .unwrap()
            .1
            .len(),
        tracksim_core::fit::SENSITIVITY_KEYS.len()
    );
}

#[test]
fn every_preset_shows_every_slider_at_its_true_value() {
    use egui_kittest::kittest::NodeT;
    // a slider whose range does not hold the value widens instead of showing the range's end
    let keys = [
        ("m", "m mass"),
        ("I", "I yaw inertia"),
        ("b", "b half track"),
        ("l", "l half length"),
        ("r", "r sprocket radius"),
        ("A", "A contact area"),
        ("c", "c cohesion"),
        ("phi", "φ friction angle"),
        ("K", "K shear modulus"),
        ("mu_x", "μ_x resistance"),
        ("mu_y", "μ_y lateral friction"),
    ];
    for p in tracksim_core::presets::PRESETS {
        let mut h = harness(app(p.name), (1280.0, 1400.0));
        h.run();
        for (key, label) in keys {
            let want = h
                .state()
                .session
                .borrow()
                .settings()
                .config
                .get(key)
                .unwrap();
            let node = h.get_by_role_and_label(Role::Slider, label);
            let shown = node
                .accesskit_node()
                .numeric_value()
                .expect("a slider value");
            assert!(
                (shown - want).abs() <= 1e-9 * want.abs().max(1.0),
                "{}: `{key}` shows {shown}, is {want}",
                p.name
            );
        }
    }
}

#[test]
fn slip_tab_loads_a_table_fits_and_applies() {
    // the real robot's slip table, dropped on the app: the slip view opens with the measured and
    // predicted points; a fit of two keys runs across frames and applies to the sliders
    let mut a = app("maxxii-indoor-turn");
    a.show_timing = false;
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 1100.0))
        .wgpu()
        .build_ui_state(|ui, app: &mut TracksimApp| app.show(ui), a);
    h.run();
    h.state().inbox.borrow_mut().push(Incoming {
        kind: FileKind::Measured,
        name: "slip-train.csv".into(),
        text: Ok(include_str!("../../data/maxxii-indoor/slip-train.csv").into()),
    });
    h.run();
    assert_eq!(h.state().tab, Tab::Slip);
    h.get_by_label_contains("slip-train.csv: 135 rows");
    h.get_by_label_contains("current settings: RMS beta_l");
    h.snapshot("slip_view");
    let before = h
        .state()
        .session
        .borrow()
        .settings()
        .config
        .params
        .reference_point_m;
    // free k_v and x_ref only
    for key in ["phi", "e_cp"] {
        h.get_by_role_and_label(Role::CheckBox, key).click();
    }
    h.run();
    h.get_by_label("Fit to the table").click();
    for _ in 0..2000 {
        h.step();
        if h.state()
            .session
            .borrow()
            .slip()
            .is_some_and(|s| s.result.is_some())
        {
            break;
        }
    }
    h.run();
    let fitted = h
        .state()
        .session
        .borrow()
        .slip()
        .and_then(|s| s.fitted_values())
        .expect("the fit finished across frames");
    assert_eq!(
        fitted.iter().map(|(k, _)| k.as_str()).collect::<Vec<_>>(),
        ["k_v", "x_ref"]
    );
    h.get_by_label_contains("fitted: RMS beta_l");
    h.get_by_label("Apply (put the fitted values on the sliders)")
        .click();
    h.run();
    let after = h
        .state()
        .session
        .borrow()
        .settings()
        .config
        .params
        .reference_point_m;
    let x_ref = fitted[1].1;
    assert!(
        after == x_ref && after != before,
        "x_ref {before} -> {after} (fitted {x_ref})"
    );
}

#[test]
fn snapshot_phone_and_pivot_turn_footprints() {
    // a phone, 390 points wide: the top bar wraps, the controls fold, and the X-Y plot fits the
    // width; paper B's pivot turn shows its rotation as footprints
    let mut a = app("paper-b-pivot-turn-v1");
    a.show_timing = false;
    let mut h = Harness::builder()
        .with_size(egui::vec2(390.0, 844.0))
        .wgpu()
        .build_ui_state(|ui, app: &mut TracksimApp| app.show(ui), a);
    h.run();
    h.snapshot("phone_pivot_turn");
    let xy = h.state().session.borrow().ui_rect("xy-plot");
    let xy = xy.expect("the X-Y plot's rectangle is recorded");
    assert!(
        xy[0] >= 0.0 && xy[0] + xy[2] <= 390.0 + 0.5,
        "the X-Y plot fits the width: {xy:?}"
    );
}

#[test]
fn snapshot_a_ground_map_under_the_path() {
    // a sand strip under the left track of a straight run on heavy clay, dropped as a JSON file:
    // drawn under the path, listed in the controls, and the path pulls toward it
    let mut a = app("paper-a-straight");
    a.show_timing = false;
    {
        let mut s = a.session.borrow_mut();
        s.set_soil("heavy-clay").unwrap();
        s.set_param("t_end", 20.0).unwrap();
    }
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .wgpu()
        .build_ui_state(|ui, app: &mut TracksimApp| app.show(ui), a);
    h.run();
    h.state().inbox.borrow_mut().push(Incoming {
        kind: FileKind::Params,
        name: "split.json".into(),
        text: Ok(r#"{"regions": [{"name": "sand strip", "soil": "dry-sand",
            "shape": {"rect": {"x0": -2, "y0": 0, "x1": 30, "y1": 3}}}]}"#
            .into()),
    });
    h.run();
    h.get_by_label_contains("Ground map: 1 region");
    let psi = h.state().session.borrow().end_point().unwrap().psi;
    assert!(psi > 0.02, "pulls toward the sand: {psi}");
    h.snapshot("ground_split");
}

#[test]
fn a_region_drawn_by_clicks_lays_sand_under_the_path() {
    // "Draw a region", four clicks around the left half of the straight run's path, finish: a
    // sand polygon on heavy clay, and the run pulls toward it; then it becomes a ramp
    let mut a = app("paper-a-straight");
    a.show_timing = false;
    {
        let mut s = a.session.borrow_mut();
        s.set_soil("heavy-clay").unwrap();
    }
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .wgpu()
        .build_ui_state(|ui, app: &mut TracksimApp| app.show(ui), a);
    h.run();
    let psi0 = h.state().session.borrow().end_point().unwrap().psi;
    h.get_by_label("Draw a region").click();
    h.run();
    let r = h.state().session.borrow().ui_rect("xy-plot").unwrap();
    // the plot's corners in screen fractions: the upper half (Y > 0 is up) from left to right
    for (fx, fy) in [(0.1, 0.15), (0.8, 0.15), (0.8, 0.499), (0.1, 0.499)] {
        let pos = egui::pos2(r[0] + fx * r[2], r[1] + fy * r[3]);
        h.event(egui::Event::PointerMoved(pos));
        h.run();
        for pressed in [true, false] {
            h.event(egui::Event::PointerButton {
                pos,
                button: egui::PointerButton::Primary,
                pressed,
                modifiers: egui::Modifiers::NONE,
            });
            h.run();
        }
    }
    h.get_by_label_contains("4 corner(s) clicked");
    h.get_by_label("Finish region").click();
    h.run();
    h.get_by_label_contains("Ground map: 1 region");
    let s = h.state().session.borrow();
    let g = s.settings().ground.as_ref().unwrap();
    assert_eq!(
        g.regions[0].soil,
        Some(tracksim_core::soil::find("dry-sand").unwrap().soil)
    );
    let psi = s.end_point().unwrap().psi;
    assert!(
        psi0.abs() < 1e-9 && psi > 0.01,
        "pulls toward the drawn sand: {psi0} -> {psi}"
    );
    drop(s);
    // the region becomes a ramp in the controls
    h.get_by_role_and_label(Role::CheckBox, "ramp").click();
    h.run();
    let s = h.state().session.borrow();
    assert_eq!(
        s.settings().ground.as_ref().unwrap().regions[0]
            .slope
            .unwrap()
            .grade,
        0.1
    );
}

#[test]
fn snapshot_pinned_runs_beside_the_current_one() {
    // pin the right turn, soften the lateral friction: both paths (the pin dashed) and their
    // differences; the time series carry the pin too
    let mut a = app("paper-a-right-turn");
    a.show_timing = false;
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .wgpu()
        .build_ui_state(|ui, app: &mut TracksimApp| app.show(ui), a);
    h.run();
    h.get_by_label("Pin this run").click();
    h.run();
    h.state()
        .session
        .borrow_mut()
        .set_param("mu_y", 0.3)
        .unwrap();
    h.run();
    h.get_by_label_contains("pin 1: end");
    assert_eq!(h.state().session.borrow().pins().len(), 1);
    h.snapshot("pinned");
    h.state_mut().tab = Tab::TimeSeries;
    h.run();
    h.get_by_label_contains("u (pin 1)");
}

#[test]
fn follow_tab_follows_a_shape_and_clicks_add_waypoints() {
    let mut a = app("paper-a-bytes-right-turn");
    a.show_timing = false;
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 1000.0))
        .wgpu()
        .build_ui_state(|ui, app: &mut TracksimApp| app.show(ui), a);
    h.run();
    h.get_by_label("Follow a path").click();
    h.run();
    h.get_by_label("figure of eight").click();
    h.run();
    h.get_by_label("Follow").click();
    h.run();
    h.get_by_label_contains("closed loop: cross-track error RMS");
    let rms = h
        .state()
        .session
        .borrow()
        .follow()
        .result
        .as_ref()
        .unwrap()
        .closed
        .rms_cross_track_m;
    assert!(rms < 0.04, "{rms}");
    h.snapshot("follow_figure_eight");
    // clear, then two clicks on the plot make a two-waypoint reference
    h.get_by_label("clear").click();
    h.run();
    let r = h.state().session.borrow().ui_rect("follow-plot").unwrap();
    for (fx, fy) in [(0.3, 0.5), (0.7, 0.4)] {
        let pos = egui::pos2(r[0] + fx * r[2], r[1] + fy * r[3]);
        h.event(egui::Event::PointerMoved(pos));
        h.run();
        for pressed in [true, false] {
            h.event(egui::Event::PointerButton {
                pos,
                button: egui::PointerButton::Primary,
                pressed,
                modifiers: egui::Modifiers::NONE,
            });
            h.run();
        }
    }
    assert_eq!(h.state().session.borrow().follow().reference.len(), 2);
}

#[test]
fn drive_with_keys_export_and_replay_to_the_bit() {
    // synthetic key presses drive paper A's vehicle live; the recorded bytes, replayed through
    // the core as a byte schedule, give the same run (equal digests)
    let mut a = app("paper-a-bytes-right-turn");
    a.show_timing = false;
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 900.0))
        .wgpu()
        .build_ui_state(|ui, app: &mut TracksimApp| app.show(ui), a);
    h.run();
    h.get_by_label("Drive").click();
    h.run();
    h.get_by_label("Start").click();
    // while driving the app keeps repainting: step frame by frame
    h.step();
    let key = |h: &mut Harness<'_, TracksimApp>, key: egui::Key, pressed: bool| {
        h.event(egui::Event::Key {
            key,
            physical_key: None,
            pressed,
            repeat: false,
            modifiers: egui::Modifiers::NONE,
        });
    };
    key(&mut h, egui::Key::ArrowUp, true);
    for _ in 0..90 {
        h.step();
    }
    key(&mut h, egui::Key::ArrowLeft, true);
    for _ in 0..60 {
        h.step();
    }
    key(&mut h, egui::Key::ArrowLeft, false);
    key(&mut h, egui::Key::ArrowUp, false);
    for _ in 0..30 {
        h.step();
    }
    h.get_by_label("Pause").click();
    h.step();
    h.run();
    h.snapshot("drive");
    let (samples, recorded, t, config) = {
        let mut s = h.state().session.borrow_mut();
        let config = s.settings().config;
        let live = s.drive_mut().live.as_mut().expect("a live run");
        (
            live.samples().to_vec(),
            live.recorded(),
            live.time_s(),
            config,
        )
    };
    assert!(t > 2.0, "simulated {t} s");
    let ch4: Vec<f64> = recorded.iter().map(|p| p.ch4).collect();
    assert!(
        ch4.contains(&1.0) && ch4.contains(&128.0),
        "left turn recorded"
    );
    let last = samples.last().unwrap();
    assert!(
        last.psi > 0.2 && last.x > 0.5,
        "drove forward and turned left: {last:?}"
    );
    // the export is the replayable schedule
    let csv = h
        .state()
        .session
        .borrow_mut()
        .drive_mut()
        .recorded_csv()
        .unwrap();
    let schedule = tracksim_core::drive::ByteSchedule::from_csv(&csv).unwrap();
    let mut c = config;
    c.run.t_end_s = t;
    c.run.integrator = tracksim_core::config::IntegratorKind::Adaptive;
    let replay = tracksim_core::Scenario {
        config: c,
        input: tracksim_core::scenario::Input::Bytes(schedule),
        ground: None,
    }
    .simulate()
    .unwrap();
    let live_run = tracksim_core::Run {
        samples,
        ..replay.clone()
    };
    let replayed = replay;
    assert!(live_run.samples.len() > 100);
    assert_eq!(
        tracksim_core::digest::run_digest(&live_run),
        tracksim_core::digest::run_digest(&replayed)
    );
}
