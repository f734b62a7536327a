//! The inputs the fuzzer has found getting through, kept as cases of their own.

use std::{
    path::PathBuf,
    process::Command,
    time::{Duration, Instant},
};

/// The inputs the fuzzer has found getting through, each refused at once with its reason (or,
/// for the header with units, read): a header line of 50 MB, a cell of 1e308, a degenerate
/// characterisation table, two columns of one name holding different values, a switch fitted,
/// an empty `--out`, and a directory as `--out` of commands that write only at the end.
#[test]
fn the_cases_the_fuzzer_found_are_refused_with_their_reason() {
    let dir: PathBuf = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("tracksim-fuzz-cases-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_string_lossy().into_owned()
    };
    let run = |args: &[&str]| {
        let t0 = Instant::now();
        let o = Command::new(env!("CARGO_BIN_EXE_tracksim"))
            .args(args)
            .output()
            .unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stdout).into_owned(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
            t0.elapsed(),
        )
    };
    let mut huge = String::from("t,x,");
    huge.push_str(&"y".repeat(50_000_000));
    huge.push_str("\n0,0,0\n");
    let huge = file("huge.csv", &huge);
    let big_cell = file("big.csv", "t,x,y\n0,0,0\n1,1e308,0\n2,2,0\n");
    let flat = file(
        "flat.csv",
        "ch2,ch4,v,rho\n128,128,0,0\n255,128,0,0\n128,255,0,0\n255,255,0,0\n",
    );
    let same_speed = file(
        "same-speed.csv",
        "ch2,ch4,v,rho\n128,128,0.3,inf\n255,128,0.3,inf\n128,255,0.3,1\n255,255,0.3,2\n",
    );
    let twin_schedule = file("twin-schedule.csv", "t,w_l,w_r,w_l\n0,1,1,2\n1,1,1,2\n");
    let twin_log = file("twin-log.csv", "t,x,y,x [m]\n0,0,0,5\n1,1,0,6\n2,2,0,7\n");
    let twin_bytes = file("twin-bytes.csv", "t,ch2,ch4,ch2\n0,200,128,150\n");
    let twin_table = file(
        "twin-table.csv",
        "ch2,ch4,v,rho,v\n128,128,0,inf,0\n255,128,1,inf,1\n128,255,0,1,0\n255,255,1,2,1\n",
    );
    let suffixed = file(
        "suffixed.csv",
        "t_s,x_m,y_m\n0,0,0\n1,0.7,-0.1\n2,1.3,-0.5\n",
    );
    let out_dir = dir.to_string_lossy().into_owned();
    let cases: Vec<(Vec<&str>, Option<i32>, &str)> = vec![
        (
            vec![
                "fit",
                "--preset",
                "paper-a-right-turn",
                "--free",
                "mu_y",
                "--measured",
                &huge,
            ],
            Some(2),
            "the header line is 50000004 bytes long",
        ),
        (
            vec![
                "fit",
                "--preset",
                "paper-a-right-turn",
                "--free",
                "mu_y",
                "--measured",
                &big_cell,
            ],
            Some(2),
            "out of range for x",
        ),
        (
            vec!["inverse", "--v", "0.5", "--rho", "1", "--table", &flat],
            Some(2),
            "a radius of 0 m has no curvature",
        ),
        (
            vec![
                "inverse",
                "--v",
                "0.5",
                "--rho",
                "1",
                "--table",
                &same_speed,
            ],
            Some(2),
            "spans no speed",
        ),
        (
            vec![
                "simulate",
                "--preset",
                "paper-a-bytes-right-turn",
                "--v",
                "0.5",
                "--rho",
                "1",
                "--table",
                &flat,
            ],
            Some(2),
            "a radius of 0 m has no curvature",
        ),
        (
            vec![
                "simulate",
                "--preset",
                "paper-a-straight",
                "--schedule",
                &twin_schedule,
            ],
            Some(2),
            "are both `w_l` but hold different values",
        ),
        (
            vec![
                "compare",
                "--preset",
                "paper-a-straight",
                "--measured",
                &twin_log,
            ],
            Some(2),
            "are both `x` but hold different values",
        ),
        (
            vec![
                "simulate",
                "--preset",
                "paper-a-bytes-right-turn",
                "--bytes",
                &twin_bytes,
            ],
            Some(2),
            "are both `ch2` but hold different values",
        ),
        (
            vec![
                "inverse",
                "--v",
                "0.5",
                "--rho",
                "1",
                "--table",
                &twin_table,
            ],
            Some(2),
            "are both `v`",
        ),
        (
            vec![
                "fit",
                "--preset",
                "paper-a-right-turn",
                "--free",
                "as_printed",
                "--measured",
                &suffixed,
            ],
            Some(2),
            "is a switch",
        ),
        (
            vec!["simulate", "--preset", "paper-a-straight", "--out", ""],
            Some(2),
            "--out needs a file name",
        ),
        (
            vec!["characterise", "--out", &out_dir],
            Some(2),
            "is a directory",
        ),
        (
            vec!["validate", "--out", &out_dir],
            Some(2),
            "is a directory",
        ),
        (
            vec![
                "compare",
                "--preset",
                "paper-a-right-turn",
                "--measured",
                &suffixed,
            ],
            Some(0),
            "time-aligned RMS position error",
        ),
    ];
    for (args, code, says) in cases {
        let (got, stdout, stderr, took) = run(&args);
        let shown: Vec<String> = args.iter().map(|a| a.chars().take(60).collect()).collect();
        assert_eq!(got, code, "{shown:?}: {stderr}");
        let text = if code == Some(0) { &stdout } else { &stderr };
        assert!(text.contains(says), "{shown:?}: {text}");
        assert!(took < Duration::from_secs(10), "{shown:?} took {took:?}");
        if code != Some(0) {
            assert!(
                stderr.lines().all(|l| l.starts_with("tracksim: ")),
                "{stderr}"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
