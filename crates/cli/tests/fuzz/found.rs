//! The inputs the fuzzer has found getting through, kept as cases of their own.

use std::{
    path::{Path, PathBuf},
    process::Command,
    time::{Duration, Instant},
};

/// The files the cases read, written under `dir`, each under the `{name}` its cases give as an
/// argument (and `{dir}`: the directory itself).
fn fixtures(dir: &Path) -> Vec<(&'static str, String)> {
    let mut huge = String::from("t,x,");
    huge.push_str(&"y".repeat(50_000_000));
    huge.push_str("\n0,0,0\n");
    let files: [(&str, &str); 9] = [
        ("huge", &huge),
        ("big_cell", "t,x,y\n0,0,0\n1,1e308,0\n2,2,0\n"),
        (
            "flat",
            "ch2,ch4,v,rho\n128,128,0,0\n255,128,0,0\n128,255,0,0\n255,255,0,0\n",
        ),
        (
            "same_speed",
            "ch2,ch4,v,rho\n128,128,0.3,inf\n255,128,0.3,inf\n128,255,0.3,1\n255,255,0.3,2\n",
        ),
        ("twin_schedule", "t,w_l,w_r,w_l\n0,1,1,2\n1,1,1,2\n"),
        ("twin_log", "t,x,y,x [m]\n0,0,0,5\n1,1,0,6\n2,2,0,7\n"),
        ("twin_bytes", "t,ch2,ch4,ch2\n0,200,128,150\n"),
        (
            "twin_table",
            "ch2,ch4,v,rho,v\n128,128,0,inf,0\n255,128,1,inf,1\n128,255,0,1,0\n255,255,1,2,1\n",
        ),
        ("suffixed", "t_s,x_m,y_m\n0,0,0\n1,0.7,-0.1\n2,1.3,-0.5\n"),
    ];
    let mut named: Vec<(&str, String)> = files
        .iter()
        .map(|&(name, text)| {
            let p = dir.join(format!("{name}.csv"));
            std::fs::write(&p, text).unwrap();
            (name, p.to_string_lossy().into_owned())
        })
        .collect();
    named.push(("dir", dir.to_string_lossy().into_owned()));
    named
}

/// Run the binary: its exit code, stdout, stderr and how long it took.
fn run(args: &[&str]) -> (Option<i32>, String, String, Duration) {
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
}

/// The inputs the fuzzer has found getting through, each refused at once with its reason (or,
/// for the header with units, read): a header line of 50 MB, a cell of 1e308, a degenerate
/// characterisation table, two columns of one name holding different values, a switch fitted,
/// an empty `--out`, and a directory as `--out` of commands that write only at the end.
#[test]
fn the_cases_the_fuzzer_found_are_refused_with_their_reason() {
    let dir: PathBuf = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("tracksim-fuzz-cases-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let named = fixtures(&dir);
    // each case's arguments split at spaces, `{name}` the fixture of that name, `{empty}` ""
    let cases: [(&str, i32, &str); 14] = [
        (
            "fit --preset paper-a-right-turn --free mu_y --measured {huge}",
            2,
            "the header line is 50000004 bytes long",
        ),
        (
            "fit --preset paper-a-right-turn --free mu_y --measured {big_cell}",
            2,
            "out of range for x",
        ),
        (
            "inverse --v 0.5 --rho 1 --table {flat}",
            2,
            "a radius of 0 m has no curvature",
        ),
        (
            "inverse --v 0.5 --rho 1 --table {same_speed}",
            2,
            "spans no speed",
        ),
        (
            "simulate --preset paper-a-bytes-right-turn --v 0.5 --rho 1 --table {flat}",
            2,
            "a radius of 0 m has no curvature",
        ),
        (
            "simulate --preset paper-a-straight --schedule {twin_schedule}",
            2,
            "are both `w_l` but hold different values",
        ),
        (
            "compare --preset paper-a-straight --measured {twin_log}",
            2,
            "are both `x` but hold different values",
        ),
        (
            "simulate --preset paper-a-bytes-right-turn --bytes {twin_bytes}",
            2,
            "are both `ch2` but hold different values",
        ),
        (
            "inverse --v 0.5 --rho 1 --table {twin_table}",
            2,
            "are both `v`",
        ),
        (
            "fit --preset paper-a-right-turn --free as_printed --measured {suffixed}",
            2,
            "is a switch",
        ),
        (
            "simulate --preset paper-a-straight --out {empty}",
            2,
            "--out needs a file name",
        ),
        ("characterise --out {dir}", 2, "is a directory"),
        ("validate --out {dir}", 2, "is a directory"),
        (
            "compare --preset paper-a-right-turn --measured {suffixed}",
            0,
            "time-aligned RMS position error",
        ),
    ];
    for (line, code, says) in cases {
        let args: Vec<&str> = line
            .split(' ')
            .map(|a| {
                let inner = a.strip_prefix('{').and_then(|a| a.strip_suffix('}'));
                match (inner, named.iter().find(|n| Some(n.0) == inner)) {
                    (_, Some(n)) => n.1.as_str(),
                    (Some("empty"), None) => "",
                    (Some(other), None) => panic!("no fixture `{other}`"),
                    (None, None) => a,
                }
            })
            .collect();
        let code = Some(code);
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
