//! Runs made from a robot's log: segments started at their own state and driven by their own
//! wheel speeds, and the fit over all of them, on synthetic logs of the Warthog preset whose
//! parameters are known.

use tracksim_core::{
    drive::{SchedulePoint, SprocketSchedule},
    fit::{FitJob, FitOptions, FreeParam, SegmentRun},
    log_run::{DriveFromLog, LogRun},
    measurement::{placement::Placement, Layout, Measurement},
    presets,
    scenario::Input,
    segment_errors::{segment_errors, summarise},
    Scenario,
};

/// The Warthog with known ground parameters.
fn truth() -> Scenario {
    let mut sc = presets::find("warthog").unwrap().scenario();
    for (k, v) in [("phi", 0.55), ("K", 0.05), ("mu_x", 0.03), ("k_v", 0.8)] {
        sc.config.set(k, v).unwrap();
    }
    sc
}

/// A 2 s log of `sc` driven by sprocket speeds ramping from `from` to `to`, started at
/// `(u, v, w)`: 20 Hz rows of pose and wheel speeds, as a robot logs them (seeded rows only; no
/// noise, so the figures are the model's own).
fn log(sc: &Scenario, from: [f64; 2], to: [f64; 2], start: [f64; 3]) -> Measurement {
    let mut sc = sc.clone();
    sc.input = Input::Sprockets(
        SprocketSchedule::new(vec![
            SchedulePoint {
                t_s: 0.0,
                omega_l_rad_s: from[0],
                omega_r_rad_s: from[1],
            },
            SchedulePoint {
                t_s: 1.0,
                omega_l_rad_s: to[0],
                omega_r_rad_s: to[1],
            },
        ])
        .unwrap(),
    );
    for (k, v) in [("V0", start[0]), ("Vy0", start[1]), ("w0", start[2])] {
        sc.config.set(k, v).unwrap();
    }
    sc.config.set("out_dt", 0.05).unwrap();
    sc.config.set("t_end", 1.95).unwrap();
    let run = sc.simulate().unwrap();
    let s = &run.samples;
    Measurement {
        path: s.iter().map(|p| [p.t, p.x, p.y]).collect(),
        psi: Some(s.iter().map(|p| p.psi).collect()),
        yaw_rate: None,
        omega: Some((
            s.iter().map(|p| p.omega_l).collect(),
            s.iter().map(|p| p.omega_r).collect(),
        )),
        commanded: None,
        omega_kind: Default::default(),
        commanded_kind: Default::default(),
        lines: (2..2 + s.len()).collect(),
        left_out_lines: Vec::new(),
        layout: Layout::Plain,
        notes: Vec::new(),
    }
}

fn logs(sc: &Scenario) -> Vec<Measurement> {
    vec![
        log(sc, [8.0, 8.0], [10.0, 6.0], [2.3, 0.0, 0.0]),
        log(sc, [5.0, -5.0], [6.0, -6.0], [0.0, 0.0, -1.0]),
        log(sc, [-9.0, -12.0], [-9.0, -12.0], [-3.0, 0.0, -0.3]),
        log(sc, [2.0, 9.0], [0.0, 11.0], [1.5, 0.1, 1.2]),
        log(sc, [12.0, 12.0], [3.0, 3.0], [3.5, 0.0, 0.0]),
        log(sc, [0.0, 0.0], [-6.0, 4.0], [0.0, 0.0, 0.0]),
    ]
}

#[test]
fn the_true_parameters_reproduce_their_own_logs_run_by_run() {
    let sc = truth();
    let rows: Vec<_> = logs(&sc)
        .iter()
        .enumerate()
        .map(|(k, m)| {
            let lr =
                LogRun::new(&sc, m, Placement::RunFromLog, DriveFromLog::Measured, true).unwrap();
            assert!((lr.scenario.config.run.t_end_s - 1.95).abs() < 1e-12);
            let run = lr.scenario.simulate().unwrap();
            segment_errors(&k.to_string(), &run, &lr.measurement).unwrap()
        })
        .collect();
    // the start velocity is estimated from the first 0.5 s (a quadratic through a run that
    // accelerates and turns): what is left is that estimate's error carried over 2 s
    for r in &rows {
        assert!(r.end_error_m < 0.05, "{r:?}");
        assert!(r.end_yaw_error_rad.unwrap() < 0.03, "{r:?}");
    }
    let s = summarise(&rows).unwrap();
    assert_eq!(s.segments, 6);
    assert!(s.end_error_m.median <= s.end_error_m.mean * 1.5 + 1e-9);
}

#[test]
fn one_fit_over_many_segments_recovers_the_ground() {
    let logs = logs(&truth());
    let mut start = truth();
    for (k, v) in [("phi", 0.8), ("K", 0.02), ("mu_x", 0.1)] {
        start.config.set(k, v).unwrap();
    }
    let runs: Vec<SegmentRun> = logs
        .iter()
        .map(|m| {
            let lr = LogRun::new(
                &start,
                m,
                Placement::RunFromLog,
                DriveFromLog::Measured,
                true,
            )
            .unwrap();
            SegmentRun {
                scenario: lr.scenario,
                path: lr.measurement.path.clone(),
                psi: lr.measurement.psi.clone(),
            }
        })
        .collect();
    let free: Vec<FreeParam> = presets::find("warthog")
        .unwrap()
        .calibration_for(DriveFromLog::Measured)
        .into_iter()
        .filter(|f| f.key != "k_v")
        .collect();
    assert_eq!(
        free.iter().map(|f| f.key.as_str()).collect::<Vec<_>>(),
        ["phi", "K", "mu_x"],
        "measured speeds: the loop's keys are not calibrated"
    );
    let mut job = FitJob::new_segments(runs, &free, &FitOptions::for_segments()).unwrap();
    while !job.step() {}
    let r = job.result();
    let got = |k: &str| r.params.iter().find(|p| p.key == k).unwrap().value;
    assert!((got("phi") - 0.55).abs() < 0.03, "{r:?}");
    assert!((got("K") - 0.05).abs() < 0.01, "{r:?}");
    assert!(r.rms_after_m < 0.3 * r.rms_before_m, "{r:?}");
}

#[test]
fn commanded_speeds_pass_through_the_loop_and_its_keys_are_calibrated() {
    let sc = truth();
    let mut m = log(&sc, [6.0, 6.0], [6.0, 6.0], [1.8, 0.0, 0.0]);
    assert!(
        LogRun::new(
            &sc,
            &m,
            Placement::RunFromLog,
            DriveFromLog::Commanded,
            true
        )
        .is_err(),
        "no commanded columns: refused"
    );
    let n = m.path.len();
    m.commanded = Some((vec![20.0; n], vec![20.0; n]));
    let lr = LogRun::new(
        &sc,
        &m,
        Placement::RunFromLog,
        DriveFromLog::Commanded,
        true,
    )
    .unwrap();
    let run = lr.scenario.simulate().unwrap();
    let end = run.samples.last().unwrap();
    // the Warthog's loop saturates at 13 rad/s
    assert!(end.omega_l > 6.5 && end.omega_l <= 13.0 + 1e-9, "{end:?}");
    // the loop's columns say their unit
    assert_eq!(run.extra_columns, ["w_cmd_l", "w_cmd_r"]);
    assert_eq!(run.units()[run.units().len() - 2..], ["rad/s", "rad/s"]);
    let keys: Vec<String> = presets::find("warthog")
        .unwrap()
        .calibration_for(DriveFromLog::Commanded)
        .into_iter()
        .map(|f| f.key)
        .collect();
    assert!(keys.iter().any(|k| k == "tau_w") && keys.iter().any(|k| k == "delay_w"));
}
