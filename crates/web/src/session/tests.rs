//! The session's operations, without a UI.

use super::*;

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
fn unknown_columns_are_asked_for_remembered_and_logs_placed() {
    let mut s = Session::default();
    let text = "zeit_ms;ost;nord\n0;5;3\n1000;5;3.5\n2000;5;4\n";
    let e = s.load_csv("robot.csv", text).unwrap_err();
    assert!(e.contains("choose them"), "{e}");
    let p = s.logs.pending_columns.clone().unwrap();
    assert_eq!(p.header.len(), 3);
    let choice =
        tracksim_core::measurement::columns::ColumnChoice::parse("t=zeit_ms:ms,x=ost,y=nord")
            .unwrap();
    s.load_csv_with(&p.name, &p.text, &choice).unwrap();
    assert!(s.logs.pending_columns.is_none());
    assert_eq!(s.logs.overlays[0].measured.path[1], [1.0, 5.0, 3.5]);
    // the same header again: the choice is remembered
    s.load_csv("robot2.csv", text).unwrap();
    assert_eq!(s.logs.overlays.len(), 2);
    // moved to the run's start: begins at the origin heading +X
    s.set_placement(
        0,
        tracksim_core::measurement::placement::Placement::AlignStart,
    )
    .unwrap();
    let m = &s.logs.overlays[0].measured;
    assert!(m.path[0][1].abs() < 1e-12 && (m.path[2][1] - 1.0).abs() < 1e-12);
    assert!(s.logs.overlays[0].error.trajectory.is_some());
    // or the run starts where the log starts
    s.start_run_at_log(1).unwrap();
    let c = s.settings.config;
    assert_eq!(c.params.initial_pose[0], 5.0);
    assert!((c.params.initial_pose[2] - core::f64::consts::FRAC_PI_2).abs() < 1e-12);
    let first = s.run.as_ref().unwrap().samples[0];
    assert_eq!((first.x, first.y), (5.0, 3.0));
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
fn a_segmented_log_with_unknown_names_is_asked_for_split_and_remembered() {
    let text = warthog_windows(3);
    let renamed = text.replacen(
        "window,calib_step,window_in_step,steady,t,cmd_left,cmd_right,meas_left,meas_right,x,y,yaw",
        "window,calib_step,window_in_step,steady,zeit,soll_l,soll_r,links,rechts,ost,nord,gier",
        1,
    );
    let mut s = Session::new(Settings::from_preset("warthog").unwrap());
    let e = s.load_csv("fenster.csv", &renamed).unwrap_err();
    assert!(e.contains("no column recognised as t, x, y"), "{e}");
    let p = s
        .pending_columns()
        .cloned()
        .expect("the columns are asked for");
    assert_eq!(p.choice.segment_by.as_deref(), Some("window"));
    let mut choice = tracksim_core::measurement::columns::ColumnChoice::parse(
        "t=zeit,x=ost,y=nord,psi=gier,w_l=links,w_r=rechts,cmd_l=soll_l,cmd_r=soll_r",
    )
    .unwrap();
    choice.segment_by = p.choice.segment_by.clone();
    s.load_csv_with(&p.name, &p.text, &choice).unwrap();
    assert!(s.pending_columns().is_none());
    let st = s.segments().expect("split by its window column");
    assert_eq!((st.len(), st.column.as_str()), (3, "window"));
    assert_eq!(st.drive, tracksim_core::log_run::DriveFromLog::Measured);
    // the same split as the log with the names the reader knows
    let mut known = Session::new(Settings::from_preset("warthog").unwrap());
    known.load_csv("windows.csv", &text).unwrap();
    for session in [&mut s, &mut known] {
        while session.update_segment_figures() {}
    }
    let figures = |s: &Session| s.segments().unwrap().figures_csv();
    assert_eq!(figures(&s), figures(&known));
    assert_eq!(figures(&s).lines().count(), 1 + 3, "{}", figures(&s));
    // the same header again opens split, with the columns remembered
    let mut again = Session::new(Settings::from_preset("warthog").unwrap());
    again.logs.column_memory = s.logs.column_memory.clone();
    again.load_csv("fenster2.csv", &renamed).unwrap();
    assert_eq!(again.segments().unwrap().len(), 3);
    // another column to split by reads the picked columns (a step's windows each start at 0 s,
    // so this one is refused, naming the picked time column) and keeps the split it had
    let e = s.set_segment_column("calib_step").unwrap_err();
    assert!(
        e.contains("column `zeit`") && e.contains("times must increase"),
        "{e}"
    );
    assert_eq!(s.segments().unwrap().column, "window");
    let e = s.set_segment_column("").unwrap_err();
    assert!(e.contains("times must increase"), "{e}");
    assert_eq!(s.segments().unwrap().len(), 3);
    assert!(s.overlays().is_empty());
    // what is remembered is the split that read
    let mut third = Session::new(Settings::from_preset("warthog").unwrap());
    third.logs.column_memory = s.logs.column_memory.clone();
    third.load_csv("fenster3.csv", &renamed).unwrap();
    assert_eq!(third.segments().unwrap().column, "window");
}

/// The first `n` windows of the Warthog's training log (its header and their rows).
fn warthog_windows(n: usize) -> String {
    include_str!("../../../../data/warthog-drive/windows-train.csv")
        .lines()
        .take(1 + 40 * n)
        .map(|l| format!("{l}\n"))
        .collect()
}

#[test]
fn the_hook_names_a_waiting_logs_columns_as_the_cli_does() {
    let mut s = Session::default();
    assert!(s
        .load_pending_columns("t=a")
        .unwrap_err()
        .contains("no log is waiting"));
    let text = "window;zeit_ms;ost;nord\n1;0;5;3\n1;1000;5;3.5\n1;2000;5;4\n";
    s.load_csv("robot.csv", text).unwrap_err();
    let v: serde_json::Value = serde_json::from_str(&s.state_json()).unwrap();
    let p = &v["pending_columns"];
    assert_eq!(p["name"], "robot.csv");
    assert_eq!(p["header"][1], "zeit_ms");
    assert_eq!(p["segment_by"], "window");
    // a spec that is not one: the message names it and the log keeps waiting
    let e = s.load_pending_columns("speed=ost").unwrap_err();
    assert!(e.contains("robot.csv: `speed` is not a column role"), "{e}");
    let e = s.load_pending_columns("t=zeit_ms:furlong").unwrap_err();
    assert!(e.contains("unit `furlong` does not fit t"), "{e}");
    assert!(s.pending_columns().is_some());
    // columns that do not read (a time column as x): the log keeps waiting, whole, with the
    // choice tried
    let e = s
        .load_pending_columns("t=ost,x=zeit_ms,y=nord")
        .unwrap_err();
    assert!(e.contains("unit `ms` does not fit x"), "{e}");
    let p = s.pending_columns().expect("still waiting");
    assert_eq!((p.name.as_str(), &*p.text), ("robot.csv", text));
    assert_eq!(p.choice.picks[0], ("t".into(), "ost".into(), String::new()));
    assert_eq!(p.choice.segment_by.as_deref(), Some("window"));
    // too few columns named: asked for again
    let e = s.load_pending_columns("t=zeit_ms:ms").unwrap_err();
    assert!(e.contains("choose them"), "{e}");
    assert_eq!(&*s.pending_columns().unwrap().text, text);
    s.load_pending_columns("t=zeit_ms,x=ost,y=nord").unwrap();
    let v: serde_json::Value = serde_json::from_str(&s.state_json()).unwrap();
    assert!(v["pending_columns"].is_null());
    assert_eq!(v["segments"]["segments"], 1);
    assert_eq!(v["segments"]["column"], "window");
}

#[test]
fn a_big_logs_figures_summed_across_frames_are_those_computed_at_once() {
    let rows: Vec<String> = std::iter::once("t,x,y".to_string())
        .chain((0..120_000).map(|k| {
            let t = k as f64 * 5e-5;
            format!("{t},{},{}", 0.79 * t, -0.02 * t * t)
        }))
        .collect();
    let text = rows.join("\n");
    let mut at_once = Session::new(Settings::from_preset("paper-a-right-turn").unwrap());
    let mut across = Session::new(Settings::from_preset("paper-a-right-turn").unwrap());
    for s in [&mut at_once, &mut across] {
        s.tick();
        s.load_csv("big.csv", &text).unwrap();
        s.set_param("mu_y", 0.5).unwrap();
        s.tick();
        assert!(
            s.errors_pending(),
            "a log of 120 000 points waits for its figures"
        );
    }
    at_once.refresh_errors();
    // a frame that computes a run scores nothing; every later one at least a chunk
    assert!(across.end_frame(0.0));
    let mut frames = 0;
    while across.end_frame(0.0) {
        frames += 1;
    }
    assert_eq!(frames + 1, 120_000usize.div_ceil(ERROR_POINTS_PER_CHUNK));
    let (a, b) = (
        at_once.overlays()[0].error.trajectory.unwrap(),
        across.overlays()[0].error.trajectory.unwrap(),
    );
    assert_eq!(a.points, b.points);
    assert!((a.rms_m - b.rms_m).abs() <= 1e-12 * a.rms_m, "{a:?} {b:?}");
    assert!(
        (a.path_rms_m - b.path_rms_m).abs() <= 1e-12 * a.path_rms_m,
        "{a:?} {b:?}"
    );
    // the budget: a quarter of the frame interval, within 4 and 50 ms
    assert_eq!(error_budget_ms(16.7), 4.175);
    assert_eq!(error_budget_ms(250.0), 50.0);
    assert_eq!(error_budget_ms(1.0), 4.0);
    assert_eq!(error_budget_ms(f64::NAN), 4.0);
}

#[test]
fn removing_or_placing_a_log_while_figures_are_summed_keeps_every_figure_right() {
    // two logs of different lengths, both big enough to be scored across frames
    let log = |n: usize, bend: f64| {
        let rows: Vec<String> = std::iter::once("t,x,y".to_string())
            .chain((0..n).map(|k| {
                let t = k as f64 * 5e-5;
                format!("{t},{},{}", 0.79 * t, bend * t * t)
            }))
            .collect();
        rows.join("\n")
    };
    let (a, b, c) = (log(90_000, -0.02), log(30_000, 0.03), log(60_000, 0.0));
    let figures = |s: &Session| -> Vec<f64> {
        s.overlays()
            .iter()
            .map(|o| o.error.trajectory.unwrap().rms_m)
            .collect()
    };
    // frames before the change: 4 are part way through the first log, 48 into the second
    for (remove, place, frames) in [
        (Some(0), None, 4),
        (Some(1), None, 4),
        (Some(2), None, 4),
        (Some(0), None, 48),
        (Some(1), None, 48),
        (None, Some(0), 4),
        (None, Some(1), 48),
    ] {
        let mut s = Session::new(Settings::from_preset("paper-a-right-turn").unwrap());
        s.tick();
        for (name, text) in [("a.csv", &a), ("b.csv", &b), ("c.csv", &c)] {
            s.load_csv(name, text).unwrap();
        }
        s.set_param("mu_y", 0.5).unwrap();
        s.tick();
        for _ in 0..frames {
            assert!(s.end_frame(0.0));
        }
        if let Some(i) = remove {
            s.remove_overlay(i);
        }
        if let Some(i) = place {
            s.set_placement(
                i,
                tracksim_core::measurement::placement::Placement::AlignStart,
            )
            .unwrap();
        }
        while s.end_frame(0.0) {}
        let across = figures(&s);
        s.logs.errors_dirty = true;
        s.refresh_errors();
        let at_once = figures(&s);
        assert_eq!(across.len(), at_once.len());
        for (x, y) in across.iter().zip(&at_once) {
            assert!(
                (x - y).abs() <= 1e-12 * y,
                "{remove:?} {place:?}: {across:?} {at_once:?}"
            );
        }
    }
}

#[test]
fn a_logs_columns_chosen_again_read_it_again_in_its_place() {
    use tracksim_core::measurement::{columns::ColumnChoice, placement::Placement};
    let mut s = Session::new(Settings::from_preset("paper-a-right-turn").unwrap());
    s.tick();
    let text = "t,x,y,east\n0,0,0,0\n1,0.8,0.1,0.2\n2,1.6,0.4,0.5\n";
    s.load_csv("first.csv", "t,x,y\n0,0,0\n1,0.7,0\n").unwrap();
    s.load_csv("log.csv", text).unwrap();
    s.set_placement(1, Placement::AlignStart).unwrap();
    let before = s.overlays()[1].clone();
    s.choose_columns_again(1).unwrap();
    let p = s.pending_columns().expect("waiting");
    assert_eq!(
        (p.name.as_str(), p.rereads),
        ("log.csv", Some(Rereads::Overlay(1)))
    );
    assert_eq!(p.header, ["t", "x", "y", "east"]);
    assert!(p.missing.is_empty() && p.choice.picks.is_empty());
    // cancelled: the overlay is as it was
    s.cancel_columns();
    assert_eq!(s.overlays()[1].measured, before.measured);
    // a choice that does not read: the overlay stays and the log keeps waiting for it
    s.choose_columns_again(1).unwrap();
    let bad = ColumnChoice::parse("x=nope").unwrap();
    assert!(s.load_pending_with(bad).unwrap_err().contains("log.csv"));
    assert_eq!(
        s.pending_columns().unwrap().rereads,
        Some(Rereads::Overlay(1))
    );
    assert_eq!(s.overlays()[1].measured, before.measured);
    // another x: read again in its place, placed as it was, with its figures
    let east = ColumnChoice::parse("x=east").unwrap();
    s.load_pending_with(east.clone()).unwrap();
    assert!(s.pending_columns().is_none());
    assert_eq!(s.overlays().len(), 2);
    let o = &s.overlays()[1];
    assert_eq!(o.measured.name, "log.csv");
    assert_eq!(o.measured.raw.path[2], [2.0, 0.5, 0.4]);
    assert_eq!(o.measured.placement, Placement::AlignStart);
    assert_eq!(o.source.as_ref().unwrap().choice, east);
    assert!(o.error.trajectory.is_some());
    assert_ne!(o.error.trajectory, before.error.trajectory);
    assert_eq!(s.overlays()[0].measured.name, "first.csv");
    // asked again, its columns are those it was read with; while it waits another log's are
    // not asked for (it would be dropped), its own are
    s.choose_columns_again(1).unwrap();
    assert_eq!(s.pending_columns().unwrap().choice, east);
    let e = s.choose_columns_again(0).unwrap_err();
    assert!(e.contains("log.csv waits for its columns"), "{e}");
    s.choose_columns_again(1).unwrap();
    assert_eq!(
        s.pending_columns().unwrap().rereads,
        Some(Rereads::Overlay(1))
    );
    // the overlay before it removed: the log waits for the overlay's new place
    s.remove_overlay(0);
    assert_eq!(
        s.pending_columns().unwrap().rereads,
        Some(Rereads::Overlay(0))
    );
    // the overlay itself removed: nothing waits for it
    s.remove_overlay(0);
    assert!(s.pending_columns().is_none() && s.overlays().is_empty());
    // a log kept without its text (a big one) says to open its file again
    s.load_csv("log.csv", text).unwrap();
    s.logs.overlays[0].source = None;
    let e = s.choose_columns_again(0).unwrap_err();
    assert!(
        e.contains("log.csv") && e.contains("open its file again"),
        "{e}"
    );
    assert!(s.choose_columns_again(5).is_err());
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

#[test]
fn a_segmented_logs_columns_chosen_again_replace_its_study_only_once_read() {
    use tracksim_core::measurement::columns::ColumnChoice;
    let mut s = Session::new(Settings::from_preset("warthog").unwrap());
    s.load_csv("windows.csv", &warthog_windows(3)).unwrap();
    assert!(s.pending_columns().is_none());
    s.choose_segment_columns_again().unwrap();
    let p = s.pending_columns().expect("waiting");
    assert_eq!(p.rereads, Some(Rereads::Segments));
    assert_eq!(p.choice.segment_by.as_deref(), Some("window"));
    assert!(p.header.iter().any(|h| h == "meas_left"));
    // cancelled, or a choice that does not read: the study stays
    s.cancel_columns();
    assert_eq!(s.segments().unwrap().len(), 3);
    s.choose_segment_columns_again().unwrap();
    let mut bad = ColumnChoice::parse("x=nope").unwrap();
    bad.segment_by = Some("window".into());
    assert!(s.load_pending_with(bad).is_err());
    assert_eq!(
        s.pending_columns().unwrap().rereads,
        Some(Rereads::Segments)
    );
    assert!(s.segments().unwrap().columns().picks.is_empty());
    // the measured speed columns named as the commanded ones: read again, split as before
    let mut cmd = ColumnChoice::parse("w_l=cmd_left,w_r=cmd_right").unwrap();
    cmd.segment_by = Some("window".into());
    s.load_pending_with(cmd.clone()).unwrap();
    assert!(s.pending_columns().is_none());
    let st = s.segments().unwrap();
    assert_eq!((st.len(), st.column.as_str()), (3, "window"));
    assert_eq!(st.columns().picks, cmd.picks);
    assert!(s.overlays().is_empty());
}
