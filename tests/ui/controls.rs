//! The controls: sliders at their true values, input modes, presets, tabs, the narrow layout, bad CSVs.

use super::*;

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
        drop_file(h, FileKind::Measured, name, text);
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
    assert_eq!(h.state().session.borrow().ui().tab, Tab::Terms);
    h.get_by_label("turning-centre offset d_s");
    h.get_by_label("Time series").click();
    h.run();
    assert_eq!(h.state().session.borrow().ui().tab, Tab::TimeSeries);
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
