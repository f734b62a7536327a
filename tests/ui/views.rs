//! The views: the X-Y path and time series, footprints, pins, the sizing table, the fit and the slip view.

use super::*;

#[test]
fn snapshot_main_screen_and_time_series() {
    let mut h = snapshot_harness("paper-a-right-turn", (1280.0, 800.0));
    h.state().session.borrow_mut().set_playback_t(6.0);
    h.run();
    h.snapshot("main_screen");
    h.state().session.borrow_mut().ui_mut().tab = Tab::TimeSeries;
    h.run();
    h.snapshot("time_series");
}

#[test]
fn sizing_tab_shows_paper_b_table_2() {
    let mut h = harness(app("paper-a-right-turn"), (1280.0, 900.0));
    h.run();
    h.get_by_label("Motor sizing (paper B)").click();
    h.run();
    assert_eq!(h.state().session.borrow().ui().tab, Tab::Sizing);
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
    // the figures are computed again for the new values, across frames
    h.run_steps(3);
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
        h.state().session.borrow().sensitivity().unwrap().rows.len(),
        tracksim_core::fit::SENSITIVITY_KEYS.len()
    );
}

/// The source's layout of the slip table (motor speeds, no sprocket columns) dropped on another
/// preset: the view says which gear ratio divides them, and the robot's preset offered there
/// reads them by its own, predicting the table as the sprocket columns do.
#[test]
fn a_slip_table_of_motor_speeds_follows_the_gear_ratio() {
    let mut h = harness(app("paper-a-right-turn"), (1280.0, 900.0));
    h.run();
    let motor: String = include_str!("../../data/maxxii-indoor/slip-train.csv")
        .lines()
        .map(|l| l.split(',').take(5).collect::<Vec<_>>().join(",") + "\n")
        .collect();
    drop_file(&mut h, FileKind::Measured, "motor-speeds.csv", motor);
    h.run();
    h.get_by_label_contains("motor-speeds.csv: 135 rows");
    h.get_by_label_contains("divided by the gear ratio N = 20.6");
    h.get_by_label("use the robot's preset (maxxii-indoor-turn)")
        .click();
    h.run_steps(3);
    h.get_by_label_contains("divided by the gear ratio N = 34.45");
    h.get_by_label_contains("current settings: RMS beta_l 0.0096 m/s, beta_r 0.0128 m/s");
}

#[test]
fn slip_tab_loads_a_table_fits_and_applies() {
    // the real robot's slip table, dropped on the app: the slip view opens with the measured and
    // predicted points; a fit of two keys runs across frames and applies to the sliders
    let mut h = snapshot_harness("maxxii-indoor-turn", (1280.0, 1100.0));
    drop_file(
        &mut h,
        FileKind::Measured,
        "slip-train.csv",
        include_str!("../../data/maxxii-indoor/slip-train.csv"),
    );
    h.run();
    assert_eq!(h.state().session.borrow().ui().tab, Tab::Slip);
    h.get_by_label_contains("slip-train.csv: 135 rows");
    h.get_by_label_contains("current settings: RMS beta_l");
    h.snapshot("slip_view");
    // the prediction exports as tracksim steady --slip writes it: a row a table row, the score
    h.get_by_label("Export the prediction (CSV)");
    {
        let s = h.state().session.borrow();
        let st = s.slip().unwrap();
        assert_eq!(st.prediction_file_name(), "slip-train-prediction.csv");
        let csv = st.prediction_csv().unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], tracksim_core::steady::STATES_CSV_HEADER);
        assert_eq!(lines.len(), 1 + 135 + 1, "{}", lines.len());
        assert!(lines[136].starts_with("# against the table: RMS beta_l"));
    }
    let before = h
        .state()
        .session
        .borrow()
        .settings()
        .config
        .params
        .reference_point_m;
    // free k_v and x_ref only (from the robot's calibration: phi, K, mu_x, e_cp, x_ref, y_ref)
    for key in ["phi", "K", "mu_x", "e_cp", "y_ref", "k_v"] {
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
    // the figures are computed again for the new values, across frames
    h.run_steps(3);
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
    // a phone, 390 points wide: the top bar is compact, the controls fold, and the X-Y plot fits
    // the width; paper B's pivot turn shows its rotation as footprints
    let mut h = snapshot_harness("paper-b-pivot-turn-v1", (390.0, 844.0));
    h.snapshot("phone_pivot_turn");
    let xy = h.state().session.borrow().ui_rect("xy-plot");
    let xy = xy.expect("the X-Y plot's rectangle is recorded");
    assert!(
        xy[0] >= 0.0 && xy[0] + xy[2] <= 390.0 + 0.5,
        "the X-Y plot fits the width: {xy:?}"
    );
}

#[test]
fn snapshot_pinned_runs_beside_the_current_one() {
    // pin the right turn, soften the lateral friction: both paths (the pin dashed) and their
    // differences; the time series carry the pin too
    let mut h = snapshot_harness("paper-a-right-turn", (1280.0, 800.0));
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
    h.state().session.borrow_mut().ui_mut().tab = Tab::TimeSeries;
    h.run();
    h.get_by_label_contains("u (pin 1)");
}

/// The first `n` windows of the Warthog's training log (its header and their rows).
pub fn warthog_windows(n: usize) -> String {
    let text = include_str!("../../data/warthog-drive/windows-train.csv");
    text.lines()
        .take(1 + 40 * n)
        .map(|l| format!("{l}\n"))
        .collect()
}

/// Step the app until every segment's figures are computed (a few segments a frame).
fn until_every_segments_figures(h: &mut Harness<'_, TracksimApp>) {
    for _ in 0..400 {
        h.step();
        if h.state()
            .session
            .borrow()
            .segments()
            .is_some_and(|s| s.figures_done() >= 1.0)
        {
            break;
        }
    }
    h.run();
}

#[test]
fn segments_tab_opens_a_segmented_log_and_fits_all_segments() {
    // a log of many runs, dropped on the app: the segments view opens split by its `window`
    // column, the runs driven by their measured wheel speeds; every segment's figures come in
    // across frames, and a fit over all segments runs across frames and applies to the sliders
    let mut h = harness(app("warthog"), (1280.0, 1400.0));
    h.run();
    drop_file(
        &mut h,
        FileKind::Measured,
        "windows.csv",
        warthog_windows(4),
    );
    // the figures come in a few segments a frame
    h.run_steps(2);
    assert_eq!(h.state().session.borrow().ui().tab, Tab::Segments);
    h.get_by_label_contains("windows.csv: 4 segments by `window`");
    until_every_segments_figures(&mut h);
    h.get_by_label_contains("end error: median");
    {
        let s = h.state().session.borrow();
        let st = s.segments().unwrap();
        assert_eq!(st.rows().len(), 4);
        assert!(st.rows().iter().all(|r| r.is_ok()), "{:?}", st.rows());
        assert_eq!(st.drive, tracksim_core::log_run::DriveFromLog::Measured);
    }
    h.get_by_label_contains("segment `6`: measured and predicted");
    // the figures export as CSV, one row a segment, the numbers the list shows
    h.get_by_label("Export the figures (CSV)");
    {
        let s = h.state().session.borrow();
        let st = s.segments().unwrap();
        assert_eq!(st.figures_file_name(), "windows-segments.csv");
        let csv = st.figures_csv();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], tracksim_core::segment_errors::FIGURES_CSV_HEADER);
        assert_eq!(lines.len(), 5, "{csv}");
        let cells: Vec<&str> = lines[1].split(',').collect();
        assert_eq!(cells[0], "6");
        let first = st.rows()[0].as_ref().unwrap();
        assert_eq!(cells[1].parse::<f64>().unwrap(), first.end_error_m);
        assert_eq!(cells[4].parse::<usize>().unwrap(), first.points);
    }
    // the preset names the keys: fit the friction alone
    for key in ["K", "mu_x", "k_v"] {
        h.get_by_role_and_label(Role::CheckBox, key).click();
    }
    h.run();
    h.get_by_label("Fit over all segments").click();
    for _ in 0..2000 {
        h.step();
        if h.state()
            .session
            .borrow()
            .segments()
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
        .segments()
        .and_then(|s| s.fitted_values())
        .expect("the fit finished across frames");
    assert_eq!(fitted.len(), 1);
    assert_eq!(fitted[0].0, "phi");
    h.get_by_label("Apply (put the fitted values on the sliders)")
        .click();
    // the figures are computed again for the new values, across frames
    h.run_steps(3);
    let phi = h
        .state()
        .session
        .borrow()
        .settings()
        .config
        .params
        .soil
        .friction_angle_rad;
    assert_eq!(phi, fitted[0].1);
}

#[test]
fn a_segmented_log_with_gaps_opens_and_says_what_was_left_out() {
    // a dropout (an empty x) in the second window: the row goes, the view says so
    let mut lines: Vec<String> = warthog_windows(3).lines().map(String::from).collect();
    let mut cells: Vec<String> = lines[45].split(',').map(String::from).collect();
    cells[9].clear();
    lines[45] = cells.join(",");
    let mut h = harness(app("warthog"), (1280.0, 1000.0));
    h.run();
    drop_file(
        &mut h,
        FileKind::Measured,
        "gaps.csv",
        lines.join("\n") + "\n",
    );
    h.run_steps(2);
    h.get_by_label_contains("gaps.csv: 3 segments by `window`");
    h.get_by_label(
        "1 row with a missing value (empty or NaN) left out: line 46 (1 of the 3 segments)",
    );
}

#[test]
fn snapshot_a_segmented_log_on_a_phone() {
    // the Warthog's windows dropped on a phone: the segment list, the histogram and the chosen
    // segment's overlay fit its 390 points
    let mut h = snapshot_harness("warthog", (390.0, 844.0));
    drop_file(
        &mut h,
        FileKind::Measured,
        "windows.csv",
        warthog_windows(6),
    );
    until_every_segments_figures(&mut h);
    h.get_by_label_contains("end error: median");
    h.snapshot("segments_phone");
}

#[test]
fn snapshot_the_no_slip_path_and_the_centres_of_rotation() {
    // the right turn at 5 s: the kinematic circle inside the simulated path, the three centres
    // on their line with their distances, the heading in degrees
    let mut a = app("paper-a-right-turn");
    a.show_timing = false;
    a.path_view.centres = true;
    let mut h = gpu_harness(a, (1280.0, 800.0));
    h.state().session.borrow_mut().set_playback_t(5.0);
    h.state().session.borrow_mut().ui_mut().degrees = true;
    h.run();
    // (plot text is painted, not in the accessibility tree: the snapshot shows the labels)
    h.get_by_label_contains("°/s");
    h.snapshot("teaching_overlays");
}

#[test]
fn snapshot_inside_the_contact_patch() {
    // the MAXXII turning left at 5 s on the contact-patch model: both patches' stress and
    // sliding, and the resultants; on paper A's lumped model the view offers the switch
    let mut a = app("maxxii-indoor-turn");
    a.show_timing = false;
    let mut h = gpu_harness(a, (1280.0, 800.0));
    h.state().session.borrow_mut().set_playback_t(5.0);
    h.state().session.borrow_mut().ui_mut().tab = Tab::Patch;
    h.run();
    h.get_by_label_contains("left track: thrust F_x");
    assert!(h.state().session.borrow().ui_rect("patch-plot").is_some());
    h.snapshot("contact_patch");
    h.state()
        .session
        .borrow_mut()
        .load_preset("paper-a-right-turn")
        .unwrap();
    h.run();
    h.get_by_label("Use the contact-patch model (track_model = 1)")
        .click();
    h.run();
    assert_eq!(
        h.state()
            .session
            .borrow()
            .settings()
            .config
            .params
            .track_model,
        tracksim_core::params::TrackModel::ContactPatch
    );
    h.get_by_label_contains("left track: thrust F_x");
}

#[test]
fn the_wheel_over_a_plot_scrolls_the_page_until_the_plot_is_clicked() {
    let mut h = harness(app("paper-a-right-turn"), (1280.0, 800.0));
    h.state().session.borrow_mut().ui_mut().tab = Tab::TimeSeries;
    h.run();
    let rect = |h: &Harness<'_, TracksimApp>| {
        h.state()
            .session
            .borrow()
            .ui_rect("time-series-plot")
            .expect("the first panel's rectangle")
    };
    let wheel = |h: &mut Harness<'_, TracksimApp>, at: egui::Pos2| {
        h.event(egui::Event::PointerMoved(at));
        h.run();
        h.event(egui::Event::MouseWheel {
            unit: egui::MouseWheelUnit::Point,
            delta: egui::vec2(0.0, -120.0),
            modifiers: egui::Modifiers::NONE,
            phase: egui::TouchPhase::Move,
            source: egui::MouseWheelSource::Wheel,
        });
        h.run_steps(4);
    };
    let r0 = rect(&h);
    let at = egui::pos2(r0[0] + 0.5 * r0[2], r0[1] + 0.5 * r0[3]);
    wheel(&mut h, at);
    let r1 = rect(&h);
    assert!(
        r1[1] < r0[1] - 20.0,
        "the page did not scroll: {r0:?} -> {r1:?}"
    );
    // a click gives the plot the wheel: now the page stays
    let r = rect(&h);
    click_at(&mut h, r, (0.5, 0.5));
    let r2 = rect(&h);
    let at = egui::pos2(r2[0] + 0.5 * r2[2], r2[1] + 0.5 * r2[3]);
    wheel(&mut h, at);
    let r3 = rect(&h);
    assert!(
        (r3[1] - r2[1]).abs() < 1.0,
        "the page scrolled under a focused plot: {r2:?} -> {r3:?}"
    );
}
