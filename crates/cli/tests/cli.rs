//! The `tracksim` binary: output format, exit statuses and error messages.

use std::process::{Command, Output};

fn tracksim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tracksim"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn presets_and_params_list_everything() {
    let o = tracksim(&["presets"]);
    assert!(o.status.success());
    for name in [
        "paper-a-right-turn",
        "paper-a-left-turn",
        "paper-a-straight",
        "pivot-turn",
        "slope-climb",
    ] {
        assert!(stdout(&o).lines().any(|l| l.starts_with(name)), "{name}");
    }
    let o = tracksim(&["params"]);
    assert!(o.status.success());
    for key in [
        "m", "I", "b", "l", "r", "A", "c", "phi", "K", "mu_x", "mu_y", "V0", "grade",
    ] {
        let line = stdout(&o)
            .lines()
            .find(|l| l.split_whitespace().next() == Some(key))
            .unwrap_or_else(|| panic!("key {key} listed"))
            .to_string();
        assert!(line.contains('['), "{key} shows its range: {line}");
    }
}

#[test]
fn simulate_writes_csv_with_the_required_header() {
    let o = tracksim(&["simulate", "--preset", "paper-a-right-turn"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let mut lines = out.lines();
    let header = lines.next().unwrap();
    assert!(
        header.starts_with("t,x,y,psi,u,v,w,slip_l,slip_r,f_l,f_r,d_s"),
        "{header}"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 1001, "0.01 s samples over 10 s");
    assert_eq!(rows[1][0], 0.01);
    assert_eq!(rows[1000][0], 10.0);
    assert!(rows[1000][2] < 0.0, "turns right");
}

#[test]
fn simulate_options_and_json() {
    let dir = std::env::temp_dir().join(format!("tracksim-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.json");
    let o = tracksim(&[
        "simulate",
        "--preset",
        "pivot-turn",
        "--set",
        "mu_y=0.4",
        "--soil",
        "heavy-clay",
        "--t-end",
        "2",
        "--out-dt",
        "0.5",
        "--integrator",
        "adaptive",
        "--format",
        "json",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(doc["rows"].as_array().unwrap().len(), 5);
    assert_eq!(doc["config"]["params"]["friction"]["mu_y"], 0.4);
    assert_eq!(doc["config"]["params"]["soil"]["cohesion_pa"], 68950.0);
    assert_eq!(doc["columns"][11], "d_s");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_input_exits_2_with_one_line_naming_the_key() {
    for (args, must) in [
        (
            vec!["simulate", "--preset", "pivot-turn", "--set", "m=-5"],
            "`m`",
        ),
        (
            vec!["simulate", "--preset", "pivot-turn", "--set", "mu_y=NaN"],
            "`mu_y`",
        ),
        (
            vec!["simulate", "--preset", "pivot-turn", "--set", "bogus=1"],
            "`bogus`",
        ),
        (
            vec!["simulate", "--preset", "pivot-turn", "--dt", "fast"],
            "`dt`",
        ),
        (vec!["simulate", "--preset", "nope"], "nope"),
        (
            vec!["simulate", "--preset", "pivot-turn", "--frobnicate"],
            "--frobnicate",
        ),
        (vec!["simulate"], "--preset"),
        (
            vec!["simulate", "--preset", "pivot-turn", "--set", "grade=inf"],
            "`grade`",
        ),
    ] {
        let o = tracksim(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = stderr(&o);
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(must), "{args:?}: {err}");
        assert!(stdout(&o).is_empty(), "nothing on stdout");
        if must.starts_with('`') && must != "`bogus`" {
            assert!(err.contains("valid range"), "{err}");
        }
    }
}

#[test]
fn a_diverging_run_exits_1_and_names_time_and_state() {
    let o = tracksim(&[
        "simulate",
        "--preset",
        "paper-a-straight",
        "--integrator",
        "rk4",
        "--dt",
        "0.05",
        "--set",
        "K=0.0001",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("stopped at t =") && err.contains("u =") && err.contains("w ="),
        "{err}"
    );
    assert!(!err.contains("panicked"));
}

#[test]
fn digest_prints_the_golden_digests() {
    let o = tracksim(&["digest"]);
    assert!(o.status.success());
    assert_eq!(stdout(&o).lines().next(), Some("0x34cc149f30dd47d4"));
}

fn temp(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("tracksim-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn byte_runs_add_drive_columns() {
    let o = tracksim(&[
        "simulate",
        "--preset",
        "paper-a-straight",
        "--ch2",
        "200",
        "--ch4",
        "170",
        "--out-dt",
        "1",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let header = out.lines().next().unwrap();
    assert!(header.ends_with(",ch2,ch4,w_l,w_r,i_l,i_r"), "{header}");
    let last: Vec<f64> = out
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert!(last[2] < 0.0, "Ch4 above neutral turns right");
    assert_eq!(&last[20..22], &[200.0, 170.0]);

    let sched = temp("bytes.csv", "t,ch2,ch4\n0,200,128\n3,200,90\n");
    let o = tracksim(&[
        "simulate",
        "--preset",
        "paper-a-straight",
        "--bytes",
        sched.to_str().unwrap(),
        "--out-dt",
        "1",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows: Vec<Vec<f64>> = stdout(&o)
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows[2][21], 128.0);
    assert_eq!(rows[3][21], 90.0);
    assert!(
        rows[2][2].abs() < 1e-6 && rows[10][2] > 0.0,
        "straight, then left"
    );

    let bad = temp("bad.csv", "t,ch2,ch4\n0,200,128\n1,abc,128\n");
    let o = tracksim(&[
        "simulate",
        "--preset",
        "paper-a-straight",
        "--bytes",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("line 3, column 2 (`ch2`)"),
        "{}",
        stderr(&o)
    );
    let o = tracksim(&["simulate", "--preset", "paper-a-straight", "--ch2", "300"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("[0, 255]"));
}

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
fn fit_path_aligned_overlap_compare_and_real_log_formats() {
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
fn output_is_written_under_a_temporary_name_and_bad_out_is_refused_first() {
    let dir = std::env::temp_dir().join(format!("tracksim-out-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("run.csv");
    let o = tracksim(&[
        "simulate",
        "--preset",
        "paper-a-straight",
        "--out",
        good.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    assert!(good.exists() && !dir.join("run.csv.partial").exists());
    // an unwritable --out: exit 2 before any work
    let o = tracksim(&[
        "simulate",
        "--preset",
        "paper-a-straight",
        "--out",
        "/nonexistent/dir/x.csv",
    ]);
    assert_eq!(o.status.code(), Some(2));
    // a run that fails leaves no complete-looking file, and says what was written
    let bad = dir.join("bad.csv");
    let o = tracksim(&[
        "simulate",
        "--preset",
        "paper-a-straight",
        "--integrator",
        "rk4",
        "--dt",
        "0.05",
        "--set",
        "K=0.0001",
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(!bad.exists());
    assert!(
        stderr(&o).contains("rows") || stderr(&o).contains("nothing was written"),
        "{}",
        stderr(&o)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn out_to_a_device_writes_it_and_leaves_it_a_device() {
    // a temporary file renamed over /dev/null would replace the device with a plain file
    let o = tracksim(&[
        "simulate",
        "--preset",
        "paper-a-straight",
        "--out",
        "/dev/null",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let meta = std::fs::metadata("/dev/null").unwrap();
    assert!(!meta.is_file(), "/dev/null is still a device");
    assert!(!std::path::Path::new("/dev/null.partial").exists());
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

#[test]
fn simulate_follows_waypoints_in_closed_loop() {
    let dir = std::env::temp_dir().join(format!("tracksim-follow-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("lane.csv");
    let mut csv = String::from("x,y\n");
    for k in 0..=200 {
        let x = k as f64 * 0.05;
        let y = if x < 3.0 {
            0.0
        } else if x > 7.0 {
            1.5
        } else {
            0.75 * (1.0 - (std::f64::consts::PI * (x - 3.0) / 4.0).cos())
        };
        csv += &format!("{x},{y}\n");
    }
    std::fs::write(&path, csv).unwrap();
    let p = path.to_str().unwrap();
    let o = tracksim(&[
        "simulate",
        "--preset",
        "paper-a-bytes-right-turn",
        "--follow",
        p,
        "--t-end",
        "30",
        "--out-dt",
        "1",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("cross-track error RMS"), "{err}");
    let rms: f64 = err
        .split("RMS ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(rms < 0.05, "{err}");
    let text = stdout(&o);
    let last: Vec<f64> = text
        .lines()
        .last()
        .unwrap()
        .split(',')
        .take(3)
        .map(|v| v.parse().unwrap())
        .collect();
    assert!(
        (last[1] - 10.0).abs() < 0.2 && (last[2] - 1.5).abs() < 0.1,
        "ends at the last waypoint: {last:?}"
    );
    // flags that only the follower uses are refused without it; a bad path names its line
    let o = tracksim(&[
        "simulate",
        "--preset",
        "paper-a-straight",
        "--lookahead",
        "1",
    ]);
    assert_eq!(o.status.code(), Some(2));
    std::fs::write(&path, "x,y\n0,0\n1,oops\n").unwrap();
    let o = tracksim(&["simulate", "--preset", "paper-a-straight", "--follow", p]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("line 3"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn simulate_on_a_ground_map() {
    let dir = std::env::temp_dir().join(format!("tracksim-ground-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let map = dir.join("split.json");
    std::fs::write(
        &map,
        r#"{"regions": [{"name": "sand under the left track", "shape": {"rect": {"x0": -100, "y0": 0, "x1": 100, "y1": 50}}, "soil": "dry-sand"}]}"#,
    )
    .unwrap();
    let m = map.to_str().unwrap();
    let o = tracksim(&[
        "simulate",
        "--preset",
        "paper-a-straight",
        "--soil",
        "heavy-clay",
        "--ground",
        m,
        "--out-dt",
        "10",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let end: Vec<f64> = stdout(&o)
        .lines()
        .last()
        .unwrap()
        .split(',')
        .take(4)
        .map(|v| v.parse().unwrap())
        .collect();
    assert!(
        end[3] > 0.01,
        "pulls toward the sand (left): psi {}",
        end[3]
    );
    // a bad map names the file, the place and what is wrong
    std::fs::write(&map, r#"{"regions": [{"name": "x", "shape": {"rect": {"x0": 1, "y0": 0, "x1": 0, "y1": 1}}, "soil": "dry-sand"}]}"#).unwrap();
    let o = tracksim(&["simulate", "--preset", "paper-a-straight", "--ground", m]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("x0 < x1"));
    let _ = std::fs::remove_dir_all(&dir);
}
