//! The demos beyond the papers: the ground map (dropped and drawn), path following, driving live.

use super::*;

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
    let mut h = gpu_harness(a, (1280.0, 800.0));
    h.run();
    drop_file(
        &mut h,
        FileKind::Params,
        "split.json",
        r#"{"regions": [{"name": "sand strip", "soil": "dry-sand",
            "shape": {"rect": {"x0": -2, "y0": 0, "x1": 30, "y1": 3}}}]}"#,
    );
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
    let mut h = gpu_harness(a, (1280.0, 800.0));
    h.run();
    let psi0 = h.state().session.borrow().end_point().unwrap().psi;
    h.get_by_label("Draw a region").click();
    h.run();
    let r = h.state().session.borrow().ui_rect("xy-plot").unwrap();
    // the plot's corners in screen fractions: the upper half (Y > 0 is up) from left to right
    for (fx, fy) in [(0.1, 0.15), (0.8, 0.15), (0.8, 0.499), (0.1, 0.499)] {
        click_at(&mut h, r, (fx, fy));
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
fn follow_tab_follows_a_shape_and_clicks_add_waypoints() {
    let mut h = snapshot_harness("paper-a-bytes-right-turn", (1280.0, 1000.0));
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
        click_at(&mut h, r, (fx, fy));
    }
    assert_eq!(h.state().session.borrow().follow().reference.len(), 2);
}

#[test]
fn drive_with_keys_export_and_replay_to_the_bit() {
    // synthetic key presses drive paper A's vehicle live; the recorded bytes, replayed through
    // the core as a byte schedule, give the same run (equal digests)
    let mut h = snapshot_harness("paper-a-bytes-right-turn", (1280.0, 900.0));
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
