//! The measured-runs panel: a log whose columns are not named as the reader knows them.

use egui_kittest::kittest::By;

use super::*;

/// A log with German column names: time in ms, east and north in metres, the wheel speeds in rpm.
const LOG: &str = "zeit [ms];ost;nord;links [rpm];rechts [rpm]\n\
                   0;0;0;60;60\n\
                   500;0.2;0;60;60\n\
                   1000;0.4;0.01;60;66\n";

#[test]
fn a_log_with_unknown_names_is_read_by_the_columns_picked_for_it() {
    let mut h = snapshot_harness("paper-a-right-turn", (1280.0, 1300.0));
    drop_file(&mut h, FileKind::Measured, "robot.csv", LOG);
    h.run();
    h.get_by_label("Which columns of robot.csv are time and position?");
    assert!(h.state().session.borrow().pending_columns().is_some());
    // time, x and y are asked for; the heading and speeds wait under their header
    assert!(h
        .query_by_label_contains("w_l (left track or wheel speed)")
        .is_none());
    h.get_by_label("Heading and speeds (optional)").click();
    h.run();
    h.get_by_label("left speed:");
    // the choice as the picker's rows make it: the units of the header, or those picked
    let choice = tracksim_core::measurement::columns::ColumnChoice::parse(
        "t=zeit [ms],x=ost,y=nord:cm,w_l=links [rpm],w_r=rechts [rpm]",
    )
    .unwrap();
    h.state().session.borrow_mut().choose_columns(choice);
    h.run();
    // the unit shown for a column picked without one is its header's
    for (label, value) in [
        ("time:", "zeit [ms]"),
        ("t unit", "ms"),
        ("y unit", "cm"),
        ("left speed:", "links [rpm]"),
        ("w_r unit", "rpm"),
        ("psi unit", "rad"),
    ] {
        h.get(By::new().label(label).value(value));
    }
    h.snapshot("column_picker");
    h.get_by_label("Load with these columns").click();
    h.run();
    let s = h.state().session.borrow();
    assert!(s.pending_columns().is_none());
    let o = &s.overlays()[0].measured;
    let p = o.raw.path[2];
    assert!(
        p[0] == 1.0 && p[1] == 0.4 && (p[2] - 1e-4).abs() < 1e-15,
        "{p:?}"
    );
    let (wl, wr) = o.omega.as_ref().expect("the wheel speeds were read");
    let rpm = 2.0 * std::f64::consts::PI / 60.0;
    assert!((wl[0] - 60.0 * rpm).abs() < 1e-12 && (wr[2] - 66.0 * rpm).abs() < 1e-12);
}

#[test]
fn a_segmented_log_with_unknown_names_is_asked_for_and_opens_split() {
    let renamed = super::views::warthog_windows(3).replacen(
        "t,cmd_left,cmd_right,meas_left,meas_right,x,y,yaw",
        "zeit,soll_l,soll_r,links,rechts,ost,nord,gier",
        1,
    );
    let mut h = harness(app("warthog"), (1280.0, 1300.0));
    h.run();
    drop_file(&mut h, FileKind::Measured, "fenster.csv", renamed);
    h.run();
    h.get_by_label("Which columns of fenster.csv are time and position?");
    h.get_by_label("a log of many runs, split by `window`");
    let mut choice = tracksim_core::measurement::columns::ColumnChoice::parse(
        "t=zeit,x=ost,y=nord,psi=gier,w_l=links,w_r=rechts",
    )
    .unwrap();
    choice.segment_by = h
        .state()
        .session
        .borrow()
        .pending_columns()
        .and_then(|p| p.choice.segment_by.clone());
    h.state().session.borrow_mut().choose_columns(choice);
    h.run();
    h.get_by_label("Load with these columns").click();
    h.run();
    assert_eq!(h.state().session.borrow().ui().tab, Tab::Segments);
    h.get_by_label_contains("fenster.csv: 3 segments by `window`");
}

#[test]
fn a_loaded_logs_columns_can_be_chosen_again() {
    let mut h = snapshot_harness("paper-a-right-turn", (1280.0, 1300.0));
    let text = "t,x,y,east\n0,0,0,0\n1,0.8,0.1,0.2\n2,1.6,0.4,0.5\n";
    drop_file(&mut h, FileKind::Measured, "log.csv", text);
    h.run();
    assert_eq!(h.state().session.borrow().overlays().len(), 1);
    h.get_by_label("Columns…").click();
    h.run();
    h.get_by_label("Which columns of log.csv are read?");
    // read by their names: every row says so, none asks to choose
    h.get(By::new().label("time:").value("(by its name)"));
    h.get(By::new().label("x (east):").value("(by its name)"));
    assert!(h.query_by_label("(choose)").is_none());
    let east = tracksim_core::measurement::columns::ColumnChoice::parse("x=east").unwrap();
    h.state().session.borrow_mut().choose_columns(east);
    h.run();
    h.get(By::new().label("x (east):").value("east"));
    h.snapshot("columns_again");
    h.get_by_label("Load with these columns").click();
    h.run();
    let s = h.state().session.borrow();
    assert!(s.pending_columns().is_none());
    assert_eq!(s.overlays().len(), 1, "read again in its place");
    assert_eq!(s.overlays()[0].measured.raw.path[2], [2.0, 0.5, 0.4]);
}

/// The app on a laptop with the warthog preset and three of its windows dropped (as
/// `windows.csv`, a segmented log).
fn three_warthog_windows() -> Harness<'static, TracksimApp> {
    let mut h = snapshot_harness("warthog", (1280.0, 1000.0));
    drop_file(
        &mut h,
        FileKind::Measured,
        "windows.csv",
        super::views::warthog_windows(3),
    );
    h.run();
    h
}

#[test]
fn a_segmented_logs_columns_are_chosen_again_on_the_segments_view() {
    let mut h = three_warthog_windows();
    assert_eq!(h.state().session.borrow().ui().tab, Tab::Segments);
    h.get_by_label("Columns…").click();
    h.run();
    // one picker, on the segments view, saying the split
    h.get_by_label("Which columns of windows.csv are read?");
    h.get_by_label("a log of many runs, split by `window`");
    h.get(By::new().label("time:").value("(by its name)"));
    h.snapshot("segment_columns_again");
    h.get_by_label("Cancel").click();
    h.run();
    let s = h.state().session.borrow();
    assert!(s.pending_columns().is_none());
    assert_eq!(s.segments().unwrap().len(), 3);
}

#[test]
fn a_click_on_started_at_starts_a_segmented_logs_runs_there() {
    use tracksim_core::measurement::placement::Placement;
    let mut h = three_warthog_windows();
    let placement =
        |h: &Harness<'_, TracksimApp>| h.state().session.borrow().segments().unwrap().placement;
    assert_eq!(placement(&h), Placement::RunFromLog);
    for (label, want) in [
        ("the controls' start", Placement::AlignStart),
        ("as logged", Placement::AsLogged),
        ("each segment's state", Placement::RunFromLog),
    ] {
        h.get_by_label(label).click();
        h.run();
        assert_eq!(placement(&h), want, "{label}");
    }
}

#[test]
fn play_on_the_segments_view_plays_the_segment_shown() {
    let mut h = three_warthog_windows();
    let segment_end = |h: &Harness<'_, TracksimApp>| {
        let s = h.state().session.borrow();
        let (run, _) = s.selected_segment_run().unwrap().unwrap();
        run.samples.last().unwrap().t
    };
    let end = segment_end(&h);
    {
        let s = h.state().session.borrow();
        assert_eq!(s.ui().tab, Tab::Segments);
        // a 2 s window, not the preset's longer run of the controls
        assert!(end > 1.0 && end < 2.5, "segment end {end}");
        assert_eq!(s.playback_end_s(), end);
    }
    h.get_by_label("press Play to watch the segment's run beside its log");
    h.get_by_label("Play").click();
    for _ in 0..30 {
        h.step();
    }
    {
        let s = h.state().session.borrow();
        let t = s.playback_t();
        assert!(t > 0.0 && t <= end, "playback t {t} of {end}");
        // the bar's state is the segment's run at that time
        let (run, _) = s.selected_segment_run().unwrap().unwrap();
        let k = run.samples.partition_point(|sm| sm.t < t);
        assert_eq!(s.playback_sample(), Some(run.samples[k]));
    }
    h.get_by_label("Pause").click();
    h.run();
    let mut s = h.state().session.borrow_mut();
    s.set_playback_t(100.0);
    assert_eq!(s.playback_t(), end, "clamped to the segment");
    // elsewhere the bar plays the controls' run again
    s.ui_mut().tab = Tab::Path;
    let main_end = s.end_point().unwrap().t;
    assert_eq!(s.playback_end_s(), main_end);
    assert_ne!(main_end, end);
}

#[test]
fn a_log_read_in_another_encoding_says_so_in_the_status_line() {
    let mut h = snapshot_harness("paper-a-right-turn", (1280.0, 900.0));
    let mut bytes = vec![0xFF, 0xFE];
    bytes.extend(
        "t\tx\ty\n0\t0\t0\n1\t0.5\t0\n"
            .encode_utf16()
            .flat_map(u16::to_le_bytes),
    );
    let (text, encoding) = tracksim_core::text_encoding::decode(bytes).unwrap();
    h.state().inbox.borrow_mut().push(Incoming {
        kind: FileKind::Measured,
        name: "unicode.txt".into(),
        text: Ok((text, encoding.note())),
    });
    h.run();
    assert_eq!(
        h.state().status,
        "loaded unicode.txt (read as UTF-16 (little-endian) text)"
    );
    h.get_by_label("loaded unicode.txt (read as UTF-16 (little-endian) text)");
    assert_eq!(h.state().session.borrow().overlays().len(), 1);
}
