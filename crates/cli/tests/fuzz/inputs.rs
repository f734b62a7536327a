//! The fuzzer's inputs: the commands, flags, numbers and keys it draws from, the files it writes
//! (broken CSV of every shape, real formats with one thing wrong) and the cases it builds of them.

/// The fuzzer's generator (the core's seeded one) with the draws the cases are built of.
pub struct Rng(tracksim_core::rng::Rng);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Self(tracksim_core::rng::Rng::new(seed))
    }
    /// The next number.
    pub fn next(&mut self) -> u64 {
        self.0.next_u64()
    }
    /// One of `v` (the fuzzer's lists are never empty).
    pub fn pick<'a, T>(&mut self, v: &'a [T]) -> &'a T {
        &v[self.0.below(v.len())]
    }
    /// True one time in `one_in`.
    pub fn chance(&mut self, one_in: u64) -> bool {
        self.0.chance(one_in)
    }
}

pub const COMMANDS: &[&str] = &[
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

pub const FLAGS: &[&str] = &[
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

pub const NUMBERS: &[&str] = &[
    "0", "-1", "1", "0.5", "2", "10", "128", "255", "300", "-300", "1e-9", "1e-308", "1e308",
    "-1e308", "nan", "NaN", "inf", "-inf", "abc", "", "0.1", "5", "0x10", "1,5",
];

pub const KEYS: &[&str] = &[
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
pub fn file_text(rng: &mut Rng) -> String {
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

/// A value for `flag` (a file written under `dir` for the flags that take one, named by case `k`).
pub fn value(rng: &mut Rng, flag: &str, dir: &std::path::Path, k: usize) -> String {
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

/// One case's arguments: a command, usually a preset where it takes one (so that cases reach the
/// deeper checks), a log where it reads one, and up to three random flags with values.
pub fn case_args(rng: &mut Rng, dir: &std::path::Path, k: usize) -> Vec<String> {
    let cmd = *rng.pick(COMMANDS);
    let mut args: Vec<String> = vec![cmd.into()];
    if matches!(cmd, "simulate" | "fit" | "compare" | "sensitivity") && !rng.chance(5) {
        args.push("--preset".into());
        args.push((*rng.pick(&["paper-a-right-turn", "paper-a-straight", "pivot-turn"])).into());
    }
    if cmd == "fit" && !rng.chance(4) {
        args.push("--free".into());
        args.push("mu_y".into());
    }
    if matches!(cmd, "fit" | "compare") && !rng.chance(4) {
        args.push("--measured".into());
        args.push(value(rng, "--measured", dir, k));
    }
    for _ in 0..(rng.next() % 4) {
        let flag = *rng.pick(FLAGS);
        args.push(flag.into());
        if !matches!(flag, "--as-printed" | "--path-aligned") || rng.chance(8) {
            args.push(value(rng, flag, dir, k));
        }
    }
    args
}
