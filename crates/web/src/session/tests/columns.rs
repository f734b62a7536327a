//! The column picker: logs whose columns are asked for, named by the hook, chosen again.

use super::*;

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
fn a_segmented_logs_columns_chosen_again_replace_its_study_only_once_read() {
    use tracksim_core::measurement::columns::ColumnChoice;
    let mut s = Session::new(Settings::from_preset("warthog").unwrap());
    s.load_csv("windows.csv", &warthog_windows(3)).unwrap();
    assert!(s.pending_columns().is_none());
    // asked from another tab: the segments view is shown with the picker; on another tab the
    // measured runs' panel draws it
    s.set_tab("path").unwrap();
    s.choose_segment_columns_again().unwrap();
    assert_eq!(s.ui().tab, crate::ui_state::Tab::Segments);
    assert!(s.picker_on_segments_view());
    let v: serde_json::Value = serde_json::from_str(&s.state_json()).unwrap();
    assert_eq!(v["pending_columns"]["replaces_segments"], true);
    assert!(v["pending_columns"]["replaces"].is_null());
    s.set_tab("path").unwrap();
    assert!(!s.picker_on_segments_view());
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

#[test]
fn a_logs_text_is_shared_between_the_picker_its_overlay_and_its_segments_never_copied() {
    use std::sync::Arc;
    use tracksim_core::measurement::columns::ColumnChoice;
    let mut s = Session::default();
    let text = "zeit_ms;ost;nord\n0;5;3\n1000;5;3.5\n2000;5;4\n";
    s.load_csv("robot.csv", text).unwrap_err();
    let waiting = Arc::clone(&s.pending_columns().unwrap().text);
    // asked again for a column still missing: the same text waits
    s.load_pending_with(ColumnChoice::parse("t=zeit_ms:ms").unwrap())
        .unwrap_err();
    assert!(Arc::ptr_eq(&s.pending_columns().unwrap().text, &waiting));
    // read: the overlay keeps the picker's text
    s.load_pending_columns("t=zeit_ms:ms,x=ost,y=nord").unwrap();
    let kept = |s: &Session| Arc::clone(&s.overlays()[0].source.as_ref().unwrap().text);
    assert!(Arc::ptr_eq(&kept(&s), &waiting));
    // chosen again and read again: still that text
    s.choose_columns_again(0).unwrap();
    assert!(Arc::ptr_eq(&s.pending_columns().unwrap().text, &waiting));
    s.load_pending_columns("t=zeit_ms:ms,x=nord,y=ost").unwrap();
    assert!(Arc::ptr_eq(&kept(&s), &waiting));
    // a segmented log split again by its column, or its columns read again, keeps its text
    let mut s = Session::new(Settings::from_preset("warthog").unwrap());
    s.load_csv("windows.csv", &warthog_windows(3)).unwrap();
    let first = s.segments().unwrap().shared_text();
    s.set_segment_column("window").unwrap();
    assert!(Arc::ptr_eq(&s.segments().unwrap().shared_text(), &first));
    s.choose_segment_columns_again().unwrap();
    let mut cmd = ColumnChoice::parse("w_l=cmd_left,w_r=cmd_right").unwrap();
    cmd.segment_by = Some("window".into());
    s.load_pending_with(cmd).unwrap();
    assert!(Arc::ptr_eq(&s.segments().unwrap().shared_text(), &first));
}
