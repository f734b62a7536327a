//! `simulate`: the CSV and JSON output, its options, byte runs, the follower, ground maps.

use super::*;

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
    let dir = temp_dir("json");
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
    // every column's unit, the drive's own included (paper B's wheel torque in N m)
    let o = tracksim(&[
        "simulate",
        "--preset",
        "paper-b-straight-v3",
        "--t-end",
        "0.1",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let (columns, units) = (
        doc["columns"].as_array().unwrap(),
        doc["units"].as_array().unwrap(),
    );
    assert_eq!(columns.len(), units.len());
    let unit = |name: &str| &units[columns.iter().position(|c| c == name).unwrap()];
    assert_eq!(
        (unit("torque_l"), unit("pe_r"), unit("i_l")),
        (&"N m".into(), &"W".into(), &"A".into())
    );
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
fn simulate_follows_waypoints_in_closed_loop() {
    let dir = temp_dir("follow");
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
    let dir = temp_dir("ground");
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
