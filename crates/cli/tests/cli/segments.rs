//! Logs that hold many runs: `--segment-by`, `--align run-from-log`, `--drive-from-log`, the fit
//! over all segments and the per-segment figures.

use super::*;

/// A log of three 2 s runs of the Warthog preset (its own output: poses and wheel speeds), told
/// apart by a `run` column, each with its own clock (the second starts at t = 100 s), written as
/// `three-runs-TAG.csv` (a file of its own for each test: tests run side by side).
fn three_runs(tag: &str) -> std::path::PathBuf {
    let mut text = String::from("run,t,x,y,yaw,meas_left,meas_right,cmd_left,cmd_right\n");
    for (k, (wl, wr, v0)) in [(6.0, 6.0, 1.8), (9.0, 3.0, 1.0), (-4.0, 4.0, 0.0)]
        .into_iter()
        .enumerate()
    {
        let o = tracksim(&[
            "simulate",
            "--preset",
            "warthog",
            "--omega",
            &format!("{wl},{wr}"),
            "--set",
            &format!("V0={v0}"),
            "--t-end",
            "1.95",
            "--out-dt",
            "0.05",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let out = stdout(&o);
        let mut lines = out.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
        for l in lines {
            let c: Vec<&str> = l.split(',').collect();
            let t: f64 = c[col("t")].parse().unwrap();
            text += &format!(
                "r{k},{},{},{},{},{},{},{wl},{wr}\n",
                t + 100.0 * k as f64,
                c[col("x")],
                c[col("y")],
                c[col("psi")],
                c[col("omega_l")],
                c[col("omega_r")]
            );
        }
    }
    temp(&format!("three-runs-{tag}.csv"), &text)
}

/// `compare` of the Warthog preset against `log` split by its `run` column, with `extra` flags.
fn compare_segments(log: &std::path::Path, extra: &[&str]) -> std::process::Output {
    let args = [
        "compare",
        "--preset",
        "warthog",
        "--measured",
        log.to_str().unwrap(),
        "--segment-by",
        "run",
    ];
    tracksim(&[&args[..], extra].concat())
}

/// [`compare_segments`] with each run started and driven from its own rows, said in flags.
fn compare_by_run(log: &std::path::Path, extra: &[&str]) -> std::process::Output {
    let told = ["--align", "run-from-log", "--drive-from-log", "measured"];
    compare_segments(log, &[&told[..], extra].concat())
}

#[test]
fn compare_by_segment_prints_every_segments_figures_and_their_summary() {
    let log = three_runs("compare");
    let o = compare_by_run(&log, &["--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let segs = doc["segments"].as_array().unwrap();
    assert_eq!(segs.len(), 3);
    assert_eq!(segs[1]["id"], "r1");
    for s in segs {
        // the preset's own runs, started from their own first samples: the start estimate's
        // error carried over 2 s (largest where the run accelerates hardest at its start, r1:
        // 0.065 m, 0.041 rad)
        let end = s["end_error_m"].as_f64().unwrap();
        assert!(end < 0.1, "{s}");
        assert!(s["end_yaw_error_rad"].as_f64().unwrap() < 0.06, "{s}");
        assert!(s["rms_m"].as_f64().unwrap() <= end + 0.05, "{s}");
    }
    for k in ["end_error_m", "end_yaw_error_rad", "rms_m"] {
        let m = &doc["summary"][k];
        assert!(m["median"].is_f64() && m["mean"].is_f64(), "{doc}");
    }
    let o = compare_by_run(&log, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.starts_with("id "), "{text}");
    assert!(text.contains("summary over 3 segments"), "{text}");
    assert!(text.contains("note: 3 segments by `run`"), "{text}");
}

#[test]
fn rows_with_a_missing_value_are_left_out_and_said_once_for_the_log() {
    let log = three_runs("gaps");
    let text = std::fs::read_to_string(&log).unwrap();
    // a dropout in the first run (line 5, an empty x) and a NaN wheel speed in the third
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let blank = |l: &str, col: usize, with: &str| {
        let mut c: Vec<&str> = l.split(',').collect();
        c[col] = with;
        c.join(",")
    };
    lines[4] = blank(&lines[4], 2, "");
    lines[100] = blank(&lines[100], 5, "NaN");
    let gaps = temp("three-runs-with-gaps.csv", &(lines.join("\n") + "\n"));
    let o = compare_by_run(&gaps, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains(
            "note: 2 rows with a missing value (empty or NaN) left out, the first at line 5 (2 of the 3 segments)"
        ),
        "{out}"
    );
    assert_eq!(out.matches("missing value").count(), 1, "{out}");
    assert!(out.contains("summary over 3 segments"), "{out}");
}

#[test]
fn surface_speeds_in_m_s_drive_the_runs_as_their_sprocket_speeds() {
    // the same log with the wheel speeds as rim speeds (r = 0.3 m, the Warthog's): the same
    // figures, and a note that says how they were read
    let log = three_runs("surface");
    let text = std::fs::read_to_string(&log).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let mut out = header
        .replace("meas_left", "v_left [m/s]")
        .replace("meas_right", "v_right [m/s]")
        + "\n";
    for l in lines {
        let mut c: Vec<String> = l.split(',').map(String::from).collect();
        for k in [5, 6] {
            c[k] = format!("{}", c[k].parse::<f64>().unwrap() * 0.3);
        }
        out += &(c.join(",") + "\n");
    }
    let surface = temp("three-runs-surface-speeds.csv", &out);
    let figures = |path: &std::path::Path, extra: &[&str]| {
        let o = compare_by_run(path, &[&["--format", "json"], extra].concat());
        assert!(o.status.success(), "{}", stderr(&o));
        serde_json::from_str::<serde_json::Value>(&stdout(&o)).unwrap()
    };
    let a = figures(&log, &[]);
    let b = figures(&surface, &["--columns", "w_l=v_left,w_r=v_right"]);
    for k in 0..3 {
        let (x, y) = (&a["segments"][k], &b["segments"][k]);
        let d = (x["end_error_m"].as_f64().unwrap() - y["end_error_m"].as_f64().unwrap()).abs();
        assert!(d < 1e-9, "{x} {y}");
    }
    assert!(
        b["notes"].to_string().contains("surface speeds (m/s)"),
        "{}",
        b["notes"]
    );
}

#[test]
fn a_segment_of_one_row_is_listed_but_left_out_of_the_summary() {
    let log = three_runs("single");
    let mut text = std::fs::read_to_string(&log).unwrap();
    text += "r9,500,1.0,2.0,0.3,4.0,4.0,4.0,4.0\n";
    let with_single = temp("three-runs-and-one-row.csv", &text);
    let compare = |path: &std::path::Path, extra: &[&str]| {
        let o = compare_by_run(path, extra);
        assert!(o.status.success(), "{}", stderr(&o));
        stdout(&o)
    };
    let json = |path| -> serde_json::Value {
        serde_json::from_str(&compare(path, &["--format", "json"])).unwrap()
    };
    let (before, after) = (json(&log), json(&with_single));
    assert_eq!(after["segments"].as_array().unwrap().len(), 4, "{after}");
    assert_eq!(after["segments"][3]["points"], 1, "{after}");
    assert_eq!(after["summary"]["segments"], 3, "{after}");
    assert_eq!(after["summary"]["single_sample"], 1, "{after}");
    for k in ["end_error_m", "end_yaw_error_rad", "rms_m"] {
        assert_eq!(before["summary"][k], after["summary"][k], "{k}: {after}");
    }
    let text = compare(&with_single, &[]);
    assert!(
        text.contains("1 segment compared at a single sample"),
        "{text}"
    );
    assert!(text.contains("summary over 3 segments"), "{text}");
}

#[test]
fn fit_by_segment_takes_the_presets_keys_and_fits_all_segments_at_once() {
    let log = three_runs("fit");
    let o = tracksim(&[
        "fit",
        "--preset",
        "warthog",
        "--measured",
        log.to_str().unwrap(),
        "--segment-by",
        "run",
        "--align",
        "run-from-log",
        "--drive-from-log",
        "measured",
        "--set",
        "phi=0.3",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let keys: Vec<&str> = doc["params"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["key"].as_str().unwrap())
        .collect();
    assert_eq!(
        keys,
        ["phi", "K", "mu_x", "k_v"],
        "the preset's keys for measured speeds"
    );
    let notes = doc["notes_of_runs"].to_string();
    assert!(
        notes.contains("free keys from the preset `warthog`"),
        "{notes}"
    );
    // three short runs do not tell the friction from its slip-speed part (tests/whole_runs
    // recovers the ground from six): the fit must still bring the runs back to their logs
    let (before, after) = (
        doc["rms_before_m"].as_f64().unwrap(),
        doc["rms_after_m"].as_f64().unwrap(),
    );
    assert!(after < 0.5 * before, "{before} -> {after}");
    assert!(
        doc["summary"]["end_error_m"]["median"].as_f64().unwrap() < 0.1,
        "{doc}"
    );
}

#[test]
fn segment_flags_are_checked() {
    let log = three_runs("flags");
    let p = log.to_str().unwrap();
    let base = ["compare", "--preset", "warthog", "--measured", p];
    let o = tracksim(&[&base[..], &["--segment-by", "lap"]].concat());
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("segment column `lap` is not in the header"),
        "{}",
        stderr(&o)
    );
    let o = tracksim(&[&base[..], &["--drive-from-log", "wished"]].concat());
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("not one of measured, commanded, scenario"),
        "{}",
        stderr(&o)
    );
    let o = tracksim(
        &[
            &base[..],
            &["--drive-from-log", "measured", "--omega", "1,1"],
        ]
        .concat(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no other input flag"), "{}", stderr(&o));
    // commanded speeds need their columns
    let plain = temp(
        "plain.csv",
        "t,x,y,yaw\n0,0,0,0\n0.1,0.1,0,0\n0.2,0.2,0,0\n",
    );
    let o = tracksim(&[
        "compare",
        "--preset",
        "warthog",
        "--measured",
        plain.to_str().unwrap(),
        "--drive-from-log",
        "commanded",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("no commanded wheel or track speeds"),
        "{}",
        stderr(&o)
    );
    // a preset without a calibration still needs --free
    let o = tracksim(&[
        "fit",
        "--preset",
        "paper-a-right-turn",
        "--measured",
        p,
        "--segment-by",
        "run",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("fit needs --free"), "{}", stderr(&o));
}

#[test]
fn a_segmented_log_starts_and_drives_its_runs_from_itself_unless_told_otherwise() {
    let log = three_runs("defaults");
    let figures = |o: &std::process::Output| -> serde_json::Value {
        assert!(o.status.success(), "{}", stderr(o));
        let doc: serde_json::Value = serde_json::from_str(&stdout(o)).unwrap();
        doc["segments"].clone()
    };
    let told = compare_by_run(&log, &["--format", "json"]);
    let by = |extra: &[&str]| compare_segments(&log, &[&["--format", "json"][..], extra].concat());
    // no --align, no --drive-from-log: the same runs as told, and the note says so
    let plain = by(&[]);
    assert_eq!(figures(&plain), figures(&told));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&plain)).unwrap();
    let note = doc["notes"][0].as_str().unwrap();
    assert!(
        note.contains("align run-from-log") && note.contains("drive-from-log measured"),
        "{note}"
    );
    // a drive named alone still starts each run at its log's state
    let commanded = by(&["--drive-from-log", "commanded"]);
    let told_commanded = by(&["--drive-from-log", "commanded", "--align", "run-from-log"]);
    assert_eq!(figures(&commanded), figures(&told_commanded));
    let as_logged = by(&["--drive-from-log", "commanded", "--align", "as-logged"]);
    assert_ne!(figures(&commanded), figures(&as_logged));
    // an input flag asks for the scenario's input: not the log's speeds
    let own = figures(&by(&["--omega", "5,5"]));
    assert_ne!(own, figures(&told));
}
