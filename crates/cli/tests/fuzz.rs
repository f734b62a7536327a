//! Seeded fuzzing of every command and reader of the `tracksim` binary: random flags,
//! values (extreme, non-finite, garbage, huge) and input files (broken CSV of every shape, real
//! formats with one thing wrong). Each case runs under a 3 GB address-space limit and a
//! wall-clock limit. It must end with exit 0 and finite output, or exit 1 or 2 with a short
//! message; never an abort, a panic or a hang.

use std::{
    io::Read,
    path::PathBuf,
    process::{Command, Stdio},
    time::{Duration, Instant},
};

/// Cases run (about 20 ms each).
const CASES: usize = 400;
/// Wall-clock limit of one case.
const CASE_LIMIT: Duration = Duration::from_secs(40);

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn pick<'a, T>(&mut self, v: &'a [T]) -> &'a T {
        &v[(self.next() % v.len() as u64) as usize]
    }
    fn chance(&mut self, one_in: u64) -> bool {
        self.next() % one_in == 0
    }
}

const COMMANDS: &[&str] = &[
    "simulate",
    "simulate",
    "simulate",
    "characterise",
    "inverse",
    "inverse",
    "validate",
    "sizing",
    "sizing",
    "fit",
    "fit",
    "compare",
    "compare",
    "sensitivity",
    "params",
    "presets",
    "soils",
    "bogus",
];

const FLAGS: &[&str] = &[
    "--preset",
    "--set",
    "--set",
    "--set",
    "--soil",
    "--t-end",
    "--dt",
    "--out-dt",
    "--integrator",
    "--as-printed",
    "--format",
    "--ch2",
    "--ch4",
    "--bytes",
    "--v",
    "--rho",
    "--table",
    "--omega",
    "--schedule",
    "--measured",
    "--columns",
    "--align",
    "--segment-by",
    "--drive-from-log",
    "--free",
    "--bounds",
    "--time-offset",
    "--path-aligned",
    "--percent",
    "--out",
    "--frobnicate",
];

const NUMBERS: &[&str] = &[
    "0", "-1", "1", "0.5", "2", "10", "128", "255", "300", "-300", "1e-9", "1e-308", "1e308",
    "-1e308", "nan", "NaN", "inf", "-inf", "abc", "", "0.1", "5", "0x10", "1,5",
];

const KEYS: &[&str] = &[
    "m",
    "I",
    "b",
    "l",
    "r",
    "A",
    "c",
    "phi",
    "K",
    "mu_x",
    "mu_y",
    "V0",
    "v_eps",
    "grade",
    "t_end",
    "dt",
    "out_dt",
    "rtol",
    "atol",
    "h_max",
    "max_steps",
    "V_batt",
    "k_t",
    "N",
    "X0",
    "psi0",
    "G",
    "eta_ch",
    "f",
    "v_max",
    "bogus",
    "",
];

/// Texts for files: broken CSV of many shapes, and real formats with one thing wrong.
fn file_text(rng: &mut Rng) -> String {
    let good = [
        "t,x,y\n0,0,0\n1,0.7,-0.1\n2,1.3,-0.5\n",
        "\u{feff}time [s];x [m];y [m]\r\n0;0;0\r\n0,5;0,3;0\r\n1;0,6;-0,1\r\n",
        "t,ch2,ch4\n0,128,128\n1,200,128\n3,200,170\n",
        "t,w_l,w_r\n0,0,0\n1,5,5\n2,5,3\n",
        "ch2,ch4,v,rho\n150,100,0.2,-1\n150,128,0.2,inf\n200,100,0.6,-2\n200,128,0.6,inf\n",
        "%time,field.pose.pose.position.x,field.pose.pose.position.y,field.pose.pose.orientation.x,field.pose.pose.orientation.y,field.pose.pose.orientation.z,field.pose.pose.orientation.w\n1734180000000000000,0,0,0,0,0,1\n1734180000500000000,0.3,0,0,0,0.1,0.995\n",
        "time,lat,lon\n0,45,7\n1,45.00001,7\n2,45.00002,7.00001\n",
    ];
    let tokens = [
        "t",
        "time",
        "x",
        "y",
        "psi",
        "ch2",
        "ch4",
        "w_l",
        "w_r",
        "v",
        "rho",
        "lat",
        "lon",
        "0",
        "1",
        "-1",
        "0.5",
        "1e308",
        "-1e308",
        "inf",
        "nan",
        "abc",
        "",
        "\"1",
        "255",
        "256",
        "1,5",
        "#",
        "\u{fffd}",
        "99999999999999999999999",
    ];
    match rng.next() % 4 {
        0 => (*rng.pick(&good)).to_string(),
        1 => {
            // a good file with one character changed, a line dropped or doubled
            let mut s: Vec<char> = rng.pick(&good).chars().collect();
            let at = (rng.next() % s.len() as u64) as usize;
            match rng.next() % 3 {
                0 => s[at] = *rng.pick(&['x', ',', ';', '\n', '-', '"', '9', ' ']),
                1 => {
                    s.remove(at);
                }
                _ => s.insert(at, *rng.pick(&['\n', ',', '.', 'e'])),
            }
            s.into_iter().collect()
        }
        2 => {
            let delim = *rng.pick(&[",", ";", "\t", " "]);
            let cols = 1 + (rng.next() % 5) as usize;
            let mut s = String::new();
            for r in 0..(rng.next() % 8) {
                let c = if rng.chance(5) { cols + 1 } else { cols };
                let row: Vec<String> = (0..c)
                    .map(|_| {
                        if r > 0 && rng.chance(2) {
                            format!("{}", (rng.next() % 1000) as f64 / 10.0 - 20.0)
                        } else {
                            rng.pick(&tokens).to_string()
                        }
                    })
                    .collect();
                s += &row.join(delim);
                s.push(if rng.chance(6) { '\r' } else { '\n' });
            }
            s
        }
        _ => {
            let len = (rng.next() % 300) as usize;
            let bytes: Vec<u8> = (0..len).map(|_| (rng.next() % 256) as u8).collect();
            String::from_utf8_lossy(&bytes).into_owned()
        }
    }
}

fn value(rng: &mut Rng, flag: &str, dir: &std::path::Path, k: usize) -> String {
    let file = |rng: &mut Rng| -> String {
        match rng.next() % 6 {
            0 => "/nonexistent/file.csv".into(),
            1 => dir.to_string_lossy().into_owned(),
            _ => {
                let p = dir.join(format!("case{k}-{}.csv", rng.next() % 1000));
                std::fs::write(&p, file_text(rng)).unwrap();
                p.to_string_lossy().into_owned()
            }
        }
    };
    match flag {
        "--preset" => (*rng.pick(&[
            "paper-a-right-turn",
            "paper-a-straight",
            "pivot-turn",
            "paper-a-bytes-right-turn",
            "paper-b-straight-v1",
            "warthog",
            "nope",
            "",
        ]))
        .into(),
        "--set" => format!("{}={}", rng.pick(KEYS), rng.pick(NUMBERS)),
        "--soil" => (*rng.pick(&["heavy-clay", "dry-sand", "nope"])).into(),
        "--integrator" => (*rng.pick(&["adaptive", "rk4", "euler"])).into(),
        "--format" => (*rng.pick(&["csv", "json", "xml"])).into(),
        "--omega" => format!("{},{}", rng.pick(NUMBERS), rng.pick(NUMBERS)),
        "--bytes" | "--schedule" | "--table" | "--measured" => file(rng),
        "--columns" => {
            (*rng.pick(&["t=t,x=x,y=y", "t=a", "speed=x", "x=x:kg", "t=t:ms,t=t"])).into()
        }
        "--align" => (*rng.pick(&["as-logged", "align-start", "run-from-log", "sideways"])).into(),
        "--segment-by" => (*rng.pick(&["t", "x", "window", "", "nope"])).into(),
        "--drive-from-log" => (*rng.pick(&["measured", "commanded", "scenario", "wished"])).into(),
        "--free" => (*rng.pick(&["mu_y", "mu_y,K", "mu_y,mu_y", "bogus", "c", ""])).into(),
        "--bounds" => format!(
            "{}={}:{}",
            rng.pick(KEYS),
            rng.pick(NUMBERS),
            rng.pick(NUMBERS)
        ),
        "--out" => {
            if rng.chance(2) {
                "/nonexistent/dir/out.csv".into()
            } else {
                dir.join(format!("out{k}.csv"))
                    .to_string_lossy()
                    .into_owned()
            }
        }
        _ => {
            if rng.chance(30) {
                "z".repeat(100_000)
            } else {
                (*rng.pick(NUMBERS)).into()
            }
        }
    }
}

#[test]
fn every_command_and_reader_fails_cleanly_or_succeeds_finitely() {
    let dir: PathBuf = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("tracksim-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let exe = env!("CARGO_BIN_EXE_tracksim");
    let seed = std::env::var("TRACKSIM_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x5eed_1234_abcd_ef01u64);
    let mut rng = Rng(seed | 1);
    let (mut ok, mut refused) = (0, 0);
    for k in 0..CASES {
        let cmd = *rng.pick(COMMANDS);
        let mut args: Vec<String> = vec![cmd.into()];
        // commands that take a preset usually get one, so cases reach the deeper checks
        if matches!(cmd, "simulate" | "fit" | "compare" | "sensitivity") && !rng.chance(5) {
            args.push("--preset".into());
            args.push(
                (*rng.pick(&["paper-a-right-turn", "paper-a-straight", "pivot-turn"])).into(),
            );
        }
        if cmd == "fit" && !rng.chance(4) {
            args.push("--free".into());
            args.push("mu_y".into());
        }
        if matches!(cmd, "fit" | "compare") && !rng.chance(4) {
            args.push("--measured".into());
            args.push(value(&mut rng, "--measured", &dir, k));
        }
        for _ in 0..(rng.next() % 4) {
            let flag = *rng.pick(FLAGS);
            args.push(flag.into());
            if !matches!(flag, "--as-printed" | "--path-aligned") || rng.chance(8) {
                args.push(value(&mut rng, flag, &dir, k));
            }
        }
        let shown: Vec<String> = args
            .iter()
            .map(|a| {
                if a.len() > 60 {
                    format!("{}...", &a[..20])
                } else {
                    a.clone()
                }
            })
            .collect();
        // a 3 GB address-space limit: memory must stay bounded whatever the input
        let mut child = Command::new("sh")
            .arg("-c")
            .arg("ulimit -v 3000000; exec \"$@\"")
            .arg("sh")
            .arg(exe)
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the binary runs");
        let mut out = child.stdout.take().unwrap();
        let mut err = child.stderr.take().unwrap();
        let reader = std::thread::spawn(move || {
            let mut s = Vec::new();
            let _ = out.read_to_end(&mut s);
            s
        });
        let err_reader = std::thread::spawn(move || {
            let mut s = Vec::new();
            let _ = err.read_to_end(&mut s);
            s
        });
        let start = Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break s;
            }
            if start.elapsed() > CASE_LIMIT {
                let _ = child.kill();
                panic!("case {k} {shown:?}: no answer in {CASE_LIMIT:?}");
            }
            std::thread::sleep(Duration::from_millis(2));
        };
        let stdout = String::from_utf8_lossy(&reader.join().unwrap()).into_owned();
        let stderr = String::from_utf8_lossy(&err_reader.join().unwrap()).into_owned();
        let code = status.code();
        assert!(
            !stderr.contains("panicked") && code.is_some(),
            "case {k} {shown:?}: abort or panic ({status}): {stderr}"
        );
        match code {
            Some(0) => {
                ok += 1;
                for bad in ["NaN", "nan"] {
                    assert!(
                        !stdout.contains(bad),
                        "case {k} {shown:?}: `{bad}` in the output"
                    );
                }
                // `inf` is a straight line's radius in a characterisation table only
                if cmd != "characterise" {
                    assert!(
                        !stdout
                            .split(|c: char| !c.is_ascii_alphanumeric())
                            .any(|w| w == "inf"),
                        "case {k} {shown:?}: `inf` in the output"
                    );
                }
            }
            Some(1) | Some(2) => {
                refused += 1;
                let last = stderr.lines().last().unwrap_or("");
                assert!(
                    last.starts_with("tracksim: ") && last.len() < 600,
                    "case {k} {shown:?}: exit {code:?} with message {stderr:?}"
                );
                assert!(
                    stderr.lines().all(|l| l.starts_with("tracksim: ")),
                    "case {k} {shown:?}: {stderr:?}"
                );
            }
            other => panic!("case {k} {shown:?}: exit {other:?}: {stderr}"),
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    println!("fuzz: {ok} succeeded, {refused} refused cleanly");
    assert!(
        ok > 20 && refused > 100,
        "{ok} / {refused}: the cases reach both outcomes"
    );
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
