//! Big logs' error figures summed across frames, and what removing or placing a log does to them.

use super::*;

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
