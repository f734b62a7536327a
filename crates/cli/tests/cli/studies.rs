//! The studies: characterisation, inverse database, validation, fits, sensitivity, compare, steady states.

use super::*;

#[test]
fn characterise_inverse_and_validate() {
    let o = tracksim(&["characterise"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = stdout(&o);
    assert!(table.starts_with("ch2,ch4,v,rho,w_l,w_r\n"));
    assert_eq!(table.lines().count(), 1 + 7 * 11);
    let path = temp("table.csv", &table);

    let o = tracksim(&[
        "inverse",
        "--v",
        "0.5",
        "--rho",
        "2",
        "--table",
        path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("clamped: no"), "{}", stdout(&o));
    let o = tracksim(&[
        "inverse",
        "--v",
        "3",
        "--rho",
        "2",
        "--table",
        path.to_str().unwrap(),
    ]);
    assert!(stdout(&o).contains("clamped: yes"));
    let o = tracksim(&["inverse", "--v", "0.5"]);
    assert_eq!(o.status.code(), Some(2));

    let o = tracksim(&["validate"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    for fig in [
        "1.80%", "3.70%", "7.10%", "8.14%", "5.46%", "3.11%", "7.72%", "10.60%", "12.66%",
    ] {
        assert!(out.contains(fig), "paper A's {fig} shown:\n{out}");
    }
}

#[test]
fn fit_and_sensitivity() {
    let o = tracksim(&[
        "simulate",
        "--preset",
        "paper-a-right-turn",
        "--set",
        "mu_y=0.45",
        "--out-dt",
        "0.1",
    ]);
    let mut csv = String::from("t,x,y\n");
    for l in stdout(&o).lines().skip(1) {
        let v: Vec<&str> = l.split(',').collect();
        csv += &format!("{},{},{}\n", v[0], v[1], v[2]);
    }
    let path = temp("meas.csv", &csv);
    let o = tracksim(&[
        "fit",
        "--preset",
        "paper-a-right-turn",
        "--measured",
        path.to_str().unwrap(),
        "--free",
        "mu_y",
        "--integrator",
        "adaptive",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let v = doc["params"][0]["value"].as_f64().unwrap();
    assert!((v - 0.45).abs() < 0.01, "{v}");
    let o = tracksim(&[
        "fit",
        "--preset",
        "paper-a-right-turn",
        "--measured",
        path.to_str().unwrap(),
        "--free",
        "bogus",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("`bogus`"));
    let o = tracksim(&[
        "sensitivity",
        "--preset",
        "paper-a-straight",
        "--integrator",
        "adaptive",
        "--percent",
        "5",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).lines().count() > 10);
}

#[test]
fn a_log_on_another_clock_is_refused_time_aligned_and_fits_path_aligned() {
    // a log made by the binary itself, shifted in time by 2 s: the clocks disagree
    let o = tracksim(&[
        "simulate",
        "--preset",
        "paper-a-right-turn",
        "--out-dt",
        "0.1",
    ]);
    let mut csv = String::from("\u{feff}time [ms];x [cm];y [cm]\r\n");
    for l in stdout(&o).lines().skip(1) {
        let v: Vec<f64> = l.split(',').take(3).map(|c| c.parse().unwrap()).collect();
        csv += &format!(
            "{};{};{}\r\n",
            (v[0] + 2.0) * 1000.0,
            v[1] * 100.0,
            v[2] * 100.0
        );
    }
    let path = temp("shifted.csv", &csv);
    let p = path.to_str().unwrap();
    // time-aligned: the log runs past the run's 10 s: refused, naming the overlap
    let o = tracksim(&[
        "fit",
        "--preset",
        "paper-a-right-turn",
        "--measured",
        p,
        "--free",
        "mu_y",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("overlap from 2 s to 10 s"),
        "{}",
        stderr(&o)
    );
    // path-aligned: the shape alone fits, whatever the clocks
    let o = tracksim(&[
        "fit",
        "--preset",
        "paper-a-right-turn",
        "--measured",
        p,
        "--free",
        "mu_y",
        "--path-aligned",
        "--t-end",
        "12",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(doc["rms_after_m"].as_f64().unwrap() < 0.01, "{doc}");
    // compare states the figures and the placement
    let o = tracksim(&[
        "compare",
        "--preset",
        "paper-a-right-turn",
        "--measured",
        p,
        "--align",
        "align-start",
        "--t-end",
        "12",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("path-aligned RMS position error") && out.contains("moved to start"),
        "{out}"
    );
}

#[test]
fn gps_ros_and_unnamed_logs_are_read() {
    // a GPS log and a ROS odometry export are read
    let gps = temp(
        "gps.csv",
        "time,lat,lon\n0,45.0,7.0\n1,45.000005,7.0\n2,45.00001,7.000001\n",
    );
    let o = tracksim(&[
        "compare",
        "--preset",
        "paper-a-straight",
        "--measured",
        gps.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("projection error"), "{}", stdout(&o));
    let ros = temp(
        "odom.csv",
        "%time,field.pose.pose.position.x,field.pose.pose.position.y,field.pose.pose.orientation.z,field.pose.pose.orientation.w\n1734180000000000000,0,0,0,1\n1734180000500000000,0.4,0,0,1\n1734180001000000000,0.8,0,0,1\n",
    );
    let o = tracksim(&[
        "compare",
        "--preset",
        "paper-a-straight",
        "--measured",
        ros.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("ROS odometry"), "{}", stdout(&o));
    // unknown names: asked for, then given
    let odd = temp("odd.csv", "zeit;ost;nord\n0;0;0\n1;0.7;0\n");
    let o = tracksim(&[
        "compare",
        "--preset",
        "paper-a-straight",
        "--measured",
        odd.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--columns"), "{}", stderr(&o));
    let o = tracksim(&[
        "compare",
        "--preset",
        "paper-a-straight",
        "--measured",
        odd.to_str().unwrap(),
        "--columns",
        "t=zeit,x=ost,y=nord",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn steady_from_every_input_mode() {
    // sprocket speeds, channel bytes through the motors, a target through the inverse database,
    // the preset's own input, paper B's induction drive: one row each, settled (residual tiny)
    for args in [
        &["--preset", "paper-a-right-turn", "--omega", "7.65,2.83"][..],
        &[
            "--preset",
            "paper-a-right-turn",
            "--ch2",
            "200",
            "--ch4",
            "100",
        ][..],
        &["--preset", "paper-a-right-turn", "--v", "0.5", "--rho", "3"][..],
        &["--preset", "paper-a-right-turn"][..],
        &["--preset", "paper-b-pivot-turn-v1"][..],
    ] {
        let o = tracksim(&[&["steady"][..], args].concat());
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let text = stdout(&o);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 2, "{args:?}: {text}");
        let residual: f64 = lines[1].rsplit(',').next().unwrap().parse().unwrap();
        assert!(residual < 1e-6, "{args:?}: {text}");
    }
    // a turn to the left from bytes: the right track is faster, w > 0
    let o = tracksim(&[
        "steady",
        "--preset",
        "paper-a-right-turn",
        "--ch2",
        "200",
        "--ch4",
        "100",
    ]);
    let row: Vec<f64> = stdout(&o)
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .take(5)
        .map(|v| v.parse().unwrap())
        .collect();
    assert!(row[1] > row[0] && row[4] > 0.0, "{row:?}");
    // two modes at once are refused
    let o = tracksim(&[
        "steady",
        "--preset",
        "paper-a-straight",
        "--omega-grid",
        "1:3:2",
        "--ch2",
        "100",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

/// A fit prints its values as `--set` flags; `steady --slip` given them predicts the table as the
/// fit's own "after" line says: calibrate once, predict other data with the same model.
#[test]
fn a_fits_values_carry_to_a_prediction_by_their_set_flags() {
    let text = include_str!("../../../../data/maxxii-indoor/slip-train.csv");
    let rows: String = text.lines().take(41).map(|l| format!("{l}\n")).collect();
    let table = temp("slip-40-rows.csv", &rows);
    let table = table.to_str().unwrap();
    let robot = ["--preset", "maxxii-indoor-turn", "--slip", table];
    let mut args = vec!["fit"];
    args.extend(robot);
    args.extend(["--free", "e_cp", "--set", "e_cp=0"]);
    let fit = tracksim(&args);
    assert!(fit.status.success(), "{}", stderr(&fit));
    let out = stdout(&fit);
    let line = |text: &str, prefix: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(prefix))
            .map(str::to_owned)
            .unwrap_or_else(|| panic!("no `{prefix}` in:\n{text}"))
    };
    let flags = line(&out, "to predict with these values: ");
    assert!(
        flags.starts_with("--set e_cp=") && !flags.contains("e_cp=0 "),
        "{flags}"
    );
    let after = line(&out, "after:  ");
    let mut args = vec!["steady"];
    args.extend(robot);
    args.extend(flags.split(' '));
    let steady = tracksim(&args);
    assert!(steady.status.success(), "{}", stderr(&steady));
    // the table's figures close the steady states' CSV
    assert_eq!(line(&stdout(&steady), "# against the table: "), after);
}

/// A slip table in its source's layout, motor speeds (`wheel_l`, `wheel_r`) without the sprocket
/// columns, is predicted as the table with them: the preset's gear ratio divides them, and stderr
/// says so; another ratio by `--set N=` gives other figures.
#[test]
fn a_slip_table_of_motor_speeds_is_read_through_the_gear_ratio() {
    let text = include_str!("../../../../data/maxxii-indoor/slip-train.csv");
    let motor: String = text
        .lines()
        .map(|l| l.split(',').take(5).collect::<Vec<_>>().join(",") + "\n")
        .collect();
    assert!(motor.starts_with("wheel_l,wheel_r,beta_l,beta_r,alpha\n"));
    let motor = temp("slip-motor-speeds.csv", &motor);
    let both = temp("slip-both.csv", text);
    let score = |path: &std::path::Path, extra: &[&str]| {
        let mut args = vec![
            "steady",
            "--preset",
            "maxxii-indoor-turn",
            "--slip",
            path.to_str().unwrap(),
        ];
        args.extend(extra);
        let o = tracksim(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let last = stdout(&o).lines().last().unwrap().to_owned();
        (last, stderr(&o))
    };
    let (with_sprocket, quiet) = score(&both, &[]);
    let (with_motor, note) = score(&motor, &[]);
    assert_eq!(with_motor, with_sprocket);
    assert!(with_motor.starts_with("# against the table: RMS beta_l"));
    assert!(!quiet.contains("gear ratio"), "{quiet}");
    assert!(
        note.contains("divided by the gear ratio N = 34.45"),
        "{note}"
    );
    let (other, _) = score(&motor, &["--set", "N=20"]);
    assert_ne!(other, with_motor);
}
