//! The session's operations, without a UI: one file per concept (the column picker, big logs'
//! figures), the rest here.

use super::*;

mod big_logs;
mod columns;

#[test]
fn pinned_runs_compare_and_travel_with_the_link() {
    let mut s = Session::new(Settings::from_preset("paper-a-right-turn").unwrap());
    s.pin_run(None).unwrap();
    s.set_param("mu_y", 0.3).unwrap();
    let pins = s.pins();
    assert_eq!(pins.len(), 1);
    assert_eq!(pins[0].name, "pin 1");
    assert!(
        pins[0].end_gap_m > 0.05 && pins[0].rms_m > 0.01,
        "{:?}",
        (pins[0].end_gap_m, pins[0].rms_m)
    );
    // the pin is the run before the change
    let pinned_mu_y = s.settings.pins[0].settings.config.params.friction.mu_y;
    assert_eq!(pinned_mu_y, 0.55);
    // pinning twice, then through the share link: recomputed from its settings
    s.pin_run(Some("soft")).unwrap();
    let back = crate::share::parse_fragment(&crate::share::fragment(&s.settings)).unwrap();
    let mut other = Session::new(back);
    other.update();
    let names: Vec<&str> = other.pins().iter().map(|p| p.name).collect();
    assert_eq!(names, ["pin 1", "soft"]);
    // the second pin is the run on screen: no difference
    assert!(other.pins()[1].end_gap_m < 1e-9);
    other.unpin(0);
    assert_eq!(other.pins().len(), 1);
}

#[test]
fn a_ground_map_file_lays_soil_under_the_run_and_travels_with_the_link() {
    let mut s = Session::new(Settings::from_preset("paper-a-straight").unwrap());
    s.settings.set_soil("heavy-clay").unwrap();
    s.update();
    assert!(s.end_point().unwrap().psi.abs() < 1e-9);
    let map = r#"{"regions": [{"name": "sand", "soil": "dry-sand",
        "shape": {"rect": {"x0": -100, "y0": 0, "x1": 100, "y1": 50}}}]}"#;
    s.import_params(map).unwrap();
    let psi = s.end_point().unwrap().psi;
    assert!(psi > 0.01, "pulls toward the sand: {psi}");
    // the share link and the export carry it
    let back = crate::share::parse_fragment(&crate::share::fragment(&s.settings)).unwrap();
    assert!(back.ground == s.settings.ground && back.ground.is_some());
    // a bad map names what is wrong and changes nothing
    let e = s
        .import_params(r#"{"regions": [{"name": "x", "soil": "nope", "shape": {"rect": {"x0": 0, "y0": 0, "x1": 1, "y1": 1}}}]}"#)
        .unwrap_err();
    assert!(e.contains("unknown soil preset `nope`"), "{e}");
    assert_eq!(s.settings.ground.as_ref().unwrap().regions.len(), 1);
    // the region's soil can be changed, and the region removed
    s.set_ground_soil(0, "heavy-clay").unwrap();
    assert!(
        s.end_point().unwrap().psi.abs() < 1e-9,
        "clay on clay: straight again"
    );
    s.remove_ground_region(0);
    assert!(s.settings.ground.is_none());
}

#[test]
fn a_schedule_file_drives_the_run_until_cleared() {
    let mut s = Session::new(Settings::from_preset("paper-a-bytes-right-turn").unwrap());
    let constant_end = s.end_point().unwrap();
    // straight for 4 s, then a hard left, then stop: a path no constant input gives
    s.load_csv("drive.csv", "t,ch2,ch4\n0,200,128\n4,200,60\n8,128,128\n")
        .unwrap();
    assert!(s.settings.active_schedule().is_some());
    assert!(s.settings.config.run.t_end_s >= 8.0);
    let end = s.end_point().unwrap();
    assert!((end.x - constant_end.x).abs() + (end.y - constant_end.y).abs() > 0.1);
    assert!(end.psi > 0.3, "the left turn shows: {end:?}");
    // an edit of another parameter keeps the schedule
    s.set_param("mu_y", 0.5).unwrap();
    assert!(s.settings.active_schedule().is_some());
    // a broken schedule names its line and changes nothing
    let e = s
        .load_csv("bad.csv", "t,ch2,ch4\n0,128,128\n1,999,128\n")
        .unwrap_err();
    assert!(
        e.message().starts_with("bad.csv") && e.contains("line 3") && e.kind() == "file",
        "{e:?}"
    );
    assert!(s.settings.active_schedule().is_some());
    s.clear_schedule();
    assert!(s.settings.active_schedule().is_none());
}

#[test]
fn bad_csv_keeps_the_old_overlay() {
    let mut s = Session::default();
    s.load_csv("good.csv", "t,x,y\n0,0,0\n1,0.5,-0.1\n2,1,-0.4\n")
        .unwrap();
    let e = s
        .load_csv("bad.csv", "t,x,y\n0,0,0\n1,abc,0\n")
        .unwrap_err();
    assert!(e.contains("line 3, column `x`"), "{e}");
    assert_eq!(s.logs.overlays.len(), 1);
    assert!(s.logs.overlays[0].error.trajectory.is_some());
    assert!(s.state_json().contains("line 3"));
}

#[test]
fn failed_run_keeps_the_last_good_one() {
    let mut s = Session::default();
    let before = s.end_point().unwrap();
    s.settings.config.run.integrator = tracksim_core::config::IntegratorKind::Rk4;
    s.set_param("dt", 0.05).unwrap();
    s.set_param("K", 1e-4).unwrap();
    assert!(
        s.last_error
            .as_ref()
            .is_some_and(|e| e.contains("stopped at") && e.kind() == "run"),
        "{:?}",
        s.last_error
    );
    assert!(s.run.is_some());
    assert_ne!(s.end_point(), None);
    let _ = before;
}

/// A "measurement": the default preset's run with mu_y = 0.45, every tenth sample as `t,x,y`.
fn log_with_mu_y_045() -> String {
    let mut truth = Session::default();
    truth.set_param("mu_y", 0.45).unwrap();
    let run = truth.run.clone().unwrap();
    let mut csv = String::from("t,x,y\n");
    for smp in run.samples.iter().step_by(10) {
        csv += &format!("{},{},{}\n", smp.t, smp.x, smp.y);
    }
    csv
}

#[test]
fn fit_runs_across_frames_and_applies() {
    let csv = log_with_mu_y_045();
    let mut s = Session::default();
    s.load_csv("log.csv", &csv).unwrap();
    s.start_fit(0, &["mu_y"], false, false).unwrap();
    let mut frames = 0;
    while s.update_fit() {
        frames += 1;
        assert!(s.fit_progress().is_some());
    }
    let _ = frames;
    let PathFit {
        result: r,
        overlay,
        path,
    } = s.fit_result().cloned().unwrap();
    assert_eq!(overlay, Some(0));
    assert!(!path.is_empty());
    assert!((r.params[0].value - 0.45).abs() < 0.01, "{:?}", r.params);
    s.apply_fit().unwrap();
    assert!((s.settings.config.params.friction.mu_y - r.params[0].value).abs() < 1e-12);
    assert!(s.logs.overlays[0].error.trajectory.unwrap().rms_m < 0.01);
    s.run_sensitivity(10.0).unwrap();
    assert_eq!(
        s.sensitivity().unwrap().rows.len(),
        tracksim_core::fit::SENSITIVITY_KEYS.len()
    );
}

#[test]
fn induction_runs_are_computed_in_slices() {
    let mut settings = Settings::from_preset("paper-b-straight-v1").unwrap();
    settings.config.run.t_end_s = 45.0;
    let mut s = Session::new(settings);
    let mut frames = 1;
    while s.update() {
        frames += 1;
        let p = s.run_progress().unwrap();
        assert!(p > 0.0 && p < 1.0);
    }
    assert!(frames >= 4, "45 s in 10 s slices: {frames} frames");
    let e = s.end_point().unwrap();
    assert!(s.last_error.is_none(), "{:?}", s.last_error);
    // the sliced run agrees with a single call to within the adaptive tolerance
    let whole = s.settings.scenario(None).unwrap().simulate().unwrap();
    let w = whole.samples.last().unwrap();
    assert!(
        (w.x - e.x).abs() < 1e-4 && (w.t - e.t).abs() < 1e-12,
        "{} vs {}",
        w.x,
        e.x
    );
}

#[test]
fn target_mode_computes_the_table_in_slices() {
    let mut s = Session::default();
    s.settings.mode = crate::settings::InputMode::Target;
    s.settings.speed = 0.4;
    s.settings.radius = 2.0;
    let mut frames = 0;
    while s.update() {
        frames += 1;
        assert!(s.table_progress().unwrap() < 1.0);
    }
    assert!(frames >= 77 / TABLE_POINTS_PER_FRAME, "{frames} frames");
    let e = s.end_point().unwrap();
    assert!(e.y < 0.0, "turns right");
    assert!(s.last_error.is_none(), "{:?}", s.last_error);
}

#[test]
fn errors_are_typed_and_name_what_and_where() {
    let mut s = Session::new(Settings::from_preset("paper-a-right-turn").unwrap());
    let e = s.set_param("m", -1.0).unwrap_err();
    assert_eq!(e.kind(), "parameter");
    assert!(e.contains("`m`") && !e.contains("--"), "{e}");
    assert_eq!(s.last_error(), Some(&e));
    s.set_param("m", 150.0).unwrap();
    assert!(s.last_error().is_none(), "a success clears it");
    let e = s.load_ground("{\"regions\": 3}").unwrap_err();
    assert_eq!(e.kind(), "file");
    assert!(e.contains("ground map"), "{e}");
    let e = s.set_ground_soil(0, "dry-sand").unwrap_err();
    assert_eq!(e, SessionError::Missing("no ground map"));
    let e = s.set_soil("moon-dust").unwrap_err();
    assert_eq!(e.kind(), "parameter");
    let e = s
        .load_csv("log.csv", "t,x,y\n0,0,0\n1,nope,0\n")
        .unwrap_err();
    assert!(
        e.kind() == "file" && e.message().starts_with("log.csv"),
        "{e:?}"
    );
    // the app's own file-name prefix keeps the kind
    let e = SessionError::Param("bad value".into()).in_file("p.json");
    assert_eq!(e, SessionError::Param("p.json: bad value".into()));
    s.dismiss_error();
    assert!(s.last_error().is_none());
}

#[test]
fn state_says_what_a_segmented_log_holds_and_its_figures() {
    let text = warthog_windows(3);
    let mut s = Session::new(Settings::from_preset("warthog").unwrap());
    assert!(!s.state_json().contains("\"segments\":{"));
    s.load_csv("windows.csv", &text).unwrap();
    for _ in 0..100 {
        if !s.update_segment_figures() {
            break;
        }
    }
    let v: serde_json::Value = serde_json::from_str(&s.state_json()).unwrap();
    let seg = &v["segments"];
    assert_eq!(seg["name"], "windows.csv");
    assert_eq!(seg["column"], "window");
    assert_eq!(seg["segments"], 3);
    assert_eq!(seg["drive"], "measured");
    // the first segment is shown; selecting past the last shows the last
    assert_eq!(seg["selected"], "6");
    assert_eq!(seg["figures_done"], 1.0);
    assert_eq!(seg["summary"]["segments"], 3);
    let median = seg["summary"]["end_error_m"]["median"].as_f64().unwrap();
    assert!(median > 0.0 && median < 2.0, "{seg}");
    assert_eq!(v["tab"], "segments");
    s.select_segment(99);
    let v: serde_json::Value = serde_json::from_str(&s.state_json()).unwrap();
    let last = s.segments().unwrap().id(2).to_string();
    assert_eq!(v["segments"]["selected"], last.as_str());
}

#[test]
fn a_segmented_logs_runs_start_where_the_user_chooses() {
    use tracksim_core::measurement::placement::Placement;
    let median_end_error = |s: &mut Session| {
        while s.update_segment_figures() {}
        let v: serde_json::Value = serde_json::from_str(&s.state_json()).unwrap();
        v["segments"]["summary"]["end_error_m"]["median"]
            .as_f64()
            .unwrap()
    };
    let mut s = Session::new(Settings::from_preset("warthog").unwrap());
    assert!(s.set_segment_placement(Placement::AlignStart).is_err());
    s.load_csv("windows.csv", &warthog_windows(4)).unwrap();
    // the core's default for a log of many runs: each run at its segment's state
    assert_eq!(s.segments().unwrap().placement, Placement::RunFromLog);
    let from_state = median_end_error(&mut s);
    // a start or drive by a name the core does not know is refused, nothing changed
    let e = s.set_segment_start("somewhere").unwrap_err();
    assert!(
        e.kind() == "parameter" && e.message().contains("run-from-log"),
        "{e:?}"
    );
    let e = s.set_segment_drive_named("wished").unwrap_err();
    assert!(
        e.kind() == "parameter" && e.message().contains("measured"),
        "{e:?}"
    );
    assert_eq!(s.segments().unwrap().placement, Placement::RunFromLog);
    // from the controls' start (standing, V0 0) the moving windows are predicted far worse
    s.set_segment_start("align-start").unwrap();
    let v: serde_json::Value = serde_json::from_str(&s.state_json()).unwrap();
    assert_eq!(v["segments"]["placement"], "align-start");
    let from_rest = median_end_error(&mut s);
    assert!(from_rest > 2.0 * from_state, "{from_rest} {from_state}");
    // the choice outlives the log split again (a step's windows each restart their time, so
    // the log splits by `window` only)
    assert!(s.set_segment_column("calib_step").is_err());
    s.set_segment_column("window").unwrap();
    assert_eq!(s.segments().unwrap().placement, Placement::AlignStart);
    assert_eq!(median_end_error(&mut s), from_rest);
    s.set_segment_drive_named("commanded").unwrap();
    let v: serde_json::Value = serde_json::from_str(&s.state_json()).unwrap();
    assert_eq!(v["segments"]["drive"], "commanded");
}

/// The first `n` windows of the Warthog's training log (its header and their rows).
fn warthog_windows(n: usize) -> String {
    include_str!("../../../../../data/warthog-drive/windows-train.csv")
        .lines()
        .take(1 + 40 * n)
        .map(|l| format!("{l}\n"))
        .collect()
}

#[test]
fn a_fit_follows_its_log_when_logs_are_removed() {
    let csv = log_with_mu_y_045();
    let mut s = Session::default();
    for name in ["a.csv", "b.csv", "c.csv"] {
        s.load_csv(name, &csv).unwrap();
    }
    // removed while it runs (started, not yet finished): the fit of c.csv goes on and ends
    // pointing at it
    s.start_fit(2, &["mu_y"], false, false).unwrap();
    assert!(s.fit_progress().is_some());
    s.remove_overlay(0);
    while s.update_fit() {}
    let fit = s.fit_result().unwrap();
    assert_eq!(fit.overlay, Some(1));
    assert_eq!(s.overlays()[1].measured.name, "c.csv");
    assert!((fit.result.params[0].value - 0.45).abs() < 0.01);
    // a log after it removed: nothing moves; the log itself removed: it points at none
    s.load_csv("e.csv", &csv).unwrap();
    s.remove_overlay(2);
    assert_eq!(s.fit_result().unwrap().overlay, Some(1));
    s.remove_overlay(0);
    assert_eq!(s.fit_result().unwrap().overlay, Some(0));
    s.remove_overlay(0);
    assert_eq!(s.fit_result().unwrap().overlay, None);
    // read again with other columns, its fit points at none (it fitted the log as it was)
    s.load_csv("f.csv", &csv).unwrap();
    s.start_fit(0, &["mu_y"], false, false).unwrap();
    while s.update_fit() {}
    assert_eq!(s.fit_result().unwrap().overlay, Some(0));
    s.choose_columns_again(0).unwrap();
    s.load_pending_with(
        tracksim_core::measurement::columns::ColumnChoice::parse("x=y,y=x").unwrap(),
    )
    .unwrap();
    assert_eq!(s.fit_result().unwrap().overlay, None);
    // the fitted values still apply
    s.apply_fit().unwrap();
    assert!((s.settings.config.params.friction.mu_y - 0.45).abs() < 0.01);
    s.load_csv("d.csv", &csv).unwrap();
    s.start_fit(0, &["mu_y"], false, false).unwrap();
    while s.update_fit() {}
    s.clear_overlays();
    assert_eq!(s.fit_result().unwrap().overlay, None);
}
