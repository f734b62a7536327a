//! Command-line parsing, by hand so that every error is one line naming the flag or key.

use tracksim_core::{
    config::{self, IntegratorKind},
    drive::{ByteSchedule, SprocketSchedule},
    presets,
    sim::{Input, Target},
    soil, ParamError, Scenario,
};

/// A usage error: the message, and whether to point at `tracksim help`.
#[derive(Debug)]
pub struct UsageError(pub String, pub bool);

fn usage(msg: impl Into<String>) -> UsageError {
    UsageError(msg.into(), true)
}

/// Output format of `simulate`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// CSV with a header row.
    Csv,
    /// One JSON document.
    Json,
}

/// How the command line overrides the preset's input.
#[derive(Debug, Clone)]
pub enum InputOverride {
    /// Constant bytes `--ch2 N --ch4 N` (either alone keeps the other at neutral 128).
    Bytes(Option<f64>, Option<f64>),
    /// `--bytes FILE`: a `t,ch2,ch4` schedule.
    BytesFile(String),
    /// `--v M_PER_S --rho M`: through the inverse database.
    Target(Option<f64>, Option<f64>),
    /// `--omega WL,WR`: constant sprocket speeds.
    Omega(f64, f64),
    /// `--schedule FILE`: a `t,w_l,w_r` schedule.
    ScheduleFile(String),
}

/// Options shared by `simulate`, `characterise`, `inverse` and `validate`.
#[derive(Debug)]
pub struct SimulateArgs {
    pub preset: String,
    pub input: Option<InputOverride>,
    pub table: Option<String>,
    pub soil: Option<String>,
    /// `--set` pairs and the shorthand flags, in the order given.
    pub sets: Vec<(String, f64)>,
    pub integrator: Option<IntegratorKind>,
    pub out: Option<String>,
    pub format: Format,
}

/// A parsed command.
#[derive(Debug)]
pub enum Command {
    Help,
    Presets,
    Params,
    Soils,
    Digest,
    Simulate(SimulateArgs),
    Characterise(SimulateArgs),
    Inverse(SimulateArgs),
    Validate(SimulateArgs),
    Sizing(Vec<(String, f64)>),
    Fit(SimulateArgs, FitArgs),
    Sensitivity(SimulateArgs, f64),
}

fn number(flag: &str, key: &str, text: &str) -> Result<f64, UsageError> {
    let v: f64 = text.trim().parse().map_err(|_| {
        let msg = match config::spec(key) {
            Some(s) => format!(
                "{flag}: `{text}` is not a number (valid range for `{key}`: {})",
                s.range_text()
            ),
            None => format!("{flag}: `{text}` is not a number ({key})"),
        };
        UsageError(msg, false)
    })?;
    Ok(v)
}

fn read(path: &str) -> Result<String, UsageError> {
    std::fs::read_to_string(path).map_err(|e| UsageError(format!("cannot read {path}: {e}"), false))
}

/// Read and parse a characterisation table file.
pub fn read_table(path: &str) -> Result<tracksim_core::controller::CharTable, UsageError> {
    tracksim_core::controller::CharTable::from_csv(&read(path)?)
        .map_err(|e| UsageError(format!("{path}: {e}"), false))
}

/// Parse the arguments after the program name.
pub fn parse(argv: &[String]) -> Result<Command, UsageError> {
    let Some(cmd) = argv.first() else {
        return Ok(Command::Help);
    };
    let rest = &argv[1..];
    let no_args = |c: Command| {
        if let Some(extra) = rest.first() {
            Err(usage(format!("`{cmd}` takes no arguments, got `{extra}`")))
        } else {
            Ok(c)
        }
    };
    match cmd.as_str() {
        "help" | "--help" | "-h" => Ok(Command::Help),
        "presets" => no_args(Command::Presets),
        "params" => no_args(Command::Params),
        "soils" => no_args(Command::Soils),
        "digest" => no_args(Command::Digest),
        "simulate" => {
            let a = parse_simulate(rest)?;
            if a.preset.is_empty() {
                return Err(usage(
                    "simulate needs --preset NAME (`tracksim presets` lists them)",
                ));
            }
            Ok(Command::Simulate(a))
        }
        "characterise" | "characterize" => parse_simulate(rest).map(Command::Characterise),
        "validate" => parse_simulate(rest).map(Command::Validate),
        "fit" => {
            let (rest, fa) = split_fit_args(rest)?;
            let a = parse_simulate(&rest)?;
            if a.preset.is_empty() {
                return Err(usage("fit needs --preset NAME"));
            }
            Ok(Command::Fit(a, fa))
        }
        "sensitivity" => {
            let mut percent = 10.0;
            let mut kept = Vec::new();
            let mut it = rest.iter();
            while let Some(f) = it.next() {
                if f == "--percent" {
                    let v = it.next().ok_or_else(|| usage("--percent needs a value"))?;
                    percent = number("--percent", "percent", v)?;
                    if !(percent > 0.0 && percent < 100.0) {
                        return Err(UsageError(
                            format!("--percent = {percent} is out of range; valid range (0, 100)"),
                            false,
                        ));
                    }
                } else {
                    kept.push(f.clone());
                }
            }
            let a = parse_simulate(&kept)?;
            if a.preset.is_empty() {
                return Err(usage("sensitivity needs --preset NAME"));
            }
            Ok(Command::Sensitivity(a, percent))
        }
        "sizing" => {
            let mut sets = Vec::new();
            let mut it = rest.iter();
            while let Some(flag) = it.next() {
                if flag != "--set" {
                    return Err(usage(format!(
                        "sizing: unknown option `{flag}` (only --set KEY=VALUE)"
                    )));
                }
                let kv = it.next().ok_or_else(|| usage("--set needs KEY=VALUE"))?;
                let (k, v) = kv
                    .split_once('=')
                    .ok_or_else(|| usage(format!("--set `{kv}`: expected KEY=VALUE")))?;
                let v: f64 = v
                    .trim()
                    .parse()
                    .map_err(|_| UsageError(format!("--set {k}: `{v}` is not a number"), false))?;
                sets.push((k.trim().to_string(), v));
            }
            Ok(Command::Sizing(sets))
        }
        "inverse" => {
            let a = parse_simulate(rest)?;
            match a.input {
                Some(InputOverride::Target(Some(_), Some(_))) => Ok(Command::Inverse(a)),
                _ => Err(usage("inverse needs --v M_PER_S and --rho M")),
            }
        }
        other => Err(usage(format!("unknown command `{other}`"))),
    }
}

/// `tracksim fit` options besides the simulate ones.
#[derive(Debug)]
pub struct FitArgs {
    pub measured: String,
    pub free: Vec<String>,
    pub bounds: Vec<(String, f64, f64)>,
    pub max_offset_s: Option<f64>,
    pub path_aligned: bool,
}

fn split_fit_args(rest: &[String]) -> Result<(Vec<String>, FitArgs), UsageError> {
    let mut fa = FitArgs {
        measured: String::new(),
        free: Vec::new(),
        bounds: Vec::new(),
        max_offset_s: None,
        path_aligned: false,
    };
    let mut kept = Vec::new();
    let mut it = rest.iter();
    while let Some(f) = it.next() {
        let mut val = || {
            it.next()
                .cloned()
                .ok_or_else(|| usage(format!("{f} needs a value")))
        };
        match f.as_str() {
            "--measured" => fa.measured = val()?,
            "--free" => {
                fa.free = val()?
                    .split(',')
                    .map(|k| k.trim().to_string())
                    .filter(|k| !k.is_empty())
                    .collect()
            }
            "--bounds" => {
                for b in val()?.split(',') {
                    let (k, range) = b
                        .split_once('=')
                        .ok_or_else(|| usage(format!("--bounds `{b}`: expected KEY=LO:HI")))?;
                    let (lo, hi) = range
                        .split_once(':')
                        .ok_or_else(|| usage(format!("--bounds `{b}`: expected KEY=LO:HI")))?;
                    fa.bounds.push((
                        k.trim().into(),
                        number("--bounds", k.trim(), lo)?,
                        number("--bounds", k.trim(), hi)?,
                    ));
                }
            }
            "--time-offset" => {
                fa.max_offset_s = Some(number(
                    "--time-offset",
                    "maximum clock offset in s",
                    &val()?,
                )?)
            }
            _ => kept.push(f.clone()),
        }
    }
    if fa.measured.is_empty() || fa.free.is_empty() {
        return Err(usage(
            "fit needs --measured FILE.csv and --free KEY[,KEY...]",
        ));
    }
    Ok((kept, fa))
}

/// Read a measured run (`t, x, y` columns) for the fitter.
pub fn read_measured(path: &str) -> Result<Vec<tracksim_core::metrics::PathPoint>, UsageError> {
    let c = tracksim_core::csv::NumericCsv::parse(&read(path)?)
        .map_err(|e| UsageError(format!("{path}: {e}"), false))?;
    let col = |a: &[&str], what: &str| {
        c.require(a, what)
            .map_err(|e| UsageError(format!("{path}: {e}"), false))
    };
    let (t, x, y) = (
        col(&["t", "time"], "time in s")?,
        col(&["x"], "x in m")?,
        col(&["y"], "y in m")?,
    );
    Ok(c.rows.iter().map(|r| [r[t], r[x], r[y]]).collect())
}

fn parse_simulate(rest: &[String]) -> Result<SimulateArgs, UsageError> {
    let mut a = SimulateArgs {
        preset: String::new(),
        input: None,
        table: None,
        soil: None,
        sets: Vec::new(),
        integrator: None,
        out: None,
        format: Format::Csv,
    };
    let mut it = rest.iter();
    while let Some(flag) = it.next() {
        // accept --flag=value as well as --flag value
        let (name, inline) = match flag.split_once('=') {
            Some((n, v)) if n.starts_with("--") => (n, Some(v.to_string())),
            _ => (flag.as_str(), None),
        };
        let mut value = || -> Result<String, UsageError> {
            match &inline {
                Some(v) => Ok(v.clone()),
                None => it
                    .next()
                    .cloned()
                    .ok_or_else(|| usage(format!("{name} needs a value"))),
            }
        };
        match name {
            "--preset" => a.preset = value()?,
            "--soil" => a.soil = Some(value()?),
            "--set" => {
                let kv = value()?;
                let (k, v) = kv
                    .split_once('=')
                    .ok_or_else(|| usage(format!("--set `{kv}`: expected KEY=VALUE")))?;
                let k = k.trim();
                let spec = config::spec(k).ok_or_else(|| {
                    UsageError(ParamError::UnknownKey { key: k.into() }.to_string(), false)
                })?;
                a.sets.push((k.to_string(), number("--set", spec.key, v)?));
            }
            "--t-end" => a
                .sets
                .push(("t_end".into(), number(name, "t_end", &value()?)?)),
            "--dt" => a.sets.push(("dt".into(), number(name, "dt", &value()?)?)),
            "--out-dt" => a
                .sets
                .push(("out_dt".into(), number(name, "out_dt", &value()?)?)),
            "--as-printed" => {
                if inline.is_some() {
                    return Err(usage("--as-printed takes no value"));
                }
                a.sets.push(("as_printed".into(), 1.0));
            }
            "--integrator" => {
                let v = value()?;
                a.integrator = Some(IntegratorKind::parse(&v).ok_or_else(|| {
                    usage(format!("--integrator: `{v}` is not one of rk4, adaptive"))
                })?);
            }
            "--out" => a.out = Some(value()?),
            "--table" => a.table = Some(value()?),
            "--ch2" | "--ch4" => {
                let v = number(name, "byte", &value()?)?;
                let (mut c2, mut c4) = match a.input.take() {
                    Some(InputOverride::Bytes(c2, c4)) => (c2, c4),
                    None => (None, None),
                    Some(_) => return Err(usage(format!("{name}: only one input mode at a time"))),
                };
                if name == "--ch2" {
                    c2 = Some(v)
                } else {
                    c4 = Some(v)
                }
                a.input = Some(InputOverride::Bytes(c2, c4));
            }
            "--v" | "--rho" => {
                let v = number(
                    name,
                    if name == "--v" {
                        "target speed"
                    } else {
                        "target radius"
                    },
                    &value()?,
                )?;
                let (mut sp, mut rho) = match a.input.take() {
                    Some(InputOverride::Target(sp, rho)) => (sp, rho),
                    None => (None, None),
                    Some(_) => return Err(usage(format!("{name}: only one input mode at a time"))),
                };
                if name == "--v" {
                    sp = Some(v)
                } else {
                    rho = Some(v)
                }
                a.input = Some(InputOverride::Target(sp, rho));
            }
            "--bytes" | "--schedule" | "--omega" => {
                if a.input.is_some() {
                    return Err(usage(format!("{name}: only one input mode at a time")));
                }
                let v = value()?;
                a.input = Some(match name {
                    "--bytes" => InputOverride::BytesFile(v),
                    "--schedule" => InputOverride::ScheduleFile(v),
                    _ => {
                        let (l, r) = v.split_once(',').ok_or_else(|| {
                            usage(format!("--omega `{v}`: expected WL,WR in rad/s"))
                        })?;
                        InputOverride::Omega(number(name, "w_l", l)?, number(name, "w_r", r)?)
                    }
                });
            }
            "--format" => {
                a.format = match value()?.as_str() {
                    "csv" => Format::Csv,
                    "json" => Format::Json,
                    v => return Err(usage(format!("--format: `{v}` is not one of csv, json"))),
                }
            }
            other => return Err(usage(format!("unknown option `{other}`"))),
        }
    }
    Ok(a)
}

impl SimulateArgs {
    fn input_of(&self, o: &InputOverride) -> Result<Input, UsageError> {
        let bad =
            |e: tracksim_core::SimError, path: &str| UsageError(format!("{path}: {e}"), false);
        Ok(match o {
            InputOverride::Bytes(c2, c4) => {
                let (c2, c4) = (c2.unwrap_or(128.0), c4.unwrap_or(128.0));
                for (flag, v) in [("--ch2", c2), ("--ch4", c4)] {
                    if !(0.0..=255.0).contains(&v) {
                        return Err(UsageError(
                            format!(
                                "{flag} = {v} is out of range; valid range [0, 255] (128 neutral)"
                            ),
                            false,
                        ));
                    }
                }
                Input::Bytes(ByteSchedule::constant(c2, c4))
            }
            InputOverride::BytesFile(p) => {
                Input::Bytes(ByteSchedule::from_csv(&read(p)?).map_err(|e| bad(e, p))?)
            }
            InputOverride::ScheduleFile(p) => {
                Input::Sprockets(SprocketSchedule::from_csv(&read(p)?).map_err(|e| bad(e, p))?)
            }
            InputOverride::Omega(l, r) => Input::Sprockets(
                SprocketSchedule::new(vec![tracksim_core::drive::SchedulePoint {
                    t_s: 0.0,
                    omega_l_rad_s: *l,
                    omega_r_rad_s: *r,
                }])
                .map_err(|e| bad(e, "--omega"))?,
            ),
            InputOverride::Target(v, rho) => {
                let (Some(v), Some(rho)) = (v, rho) else {
                    return Err(usage("a target run needs both --v M_PER_S and --rho M"));
                };
                let table = self.table.as_deref().map(read_table).transpose()?;
                Input::Target(Target {
                    speed_m_s: *v,
                    radius_m: *rho,
                    table,
                })
            }
        })
    }

    /// The scenario these options describe, every value checked.
    pub fn scenario(&self) -> Result<Scenario, UsageError> {
        let name = if self.preset.is_empty() {
            "paper-a-straight"
        } else {
            &self.preset
        };
        let preset = presets::find(name).ok_or_else(|| {
            let names: Vec<_> = presets::PRESETS.iter().map(|p| p.name).collect();
            UsageError(
                format!(
                    "unknown preset `{}`; presets: {}",
                    self.preset,
                    names.join(", ")
                ),
                false,
            )
        })?;
        let mut sc = preset.scenario();
        if let Some(name) = &self.soil {
            let s = soil::find(name).ok_or_else(|| {
                let names: Vec<_> = soil::SOIL_PRESETS.iter().map(|p| p.name).collect();
                UsageError(
                    format!("unknown soil `{name}`; soils: {}", names.join(", ")),
                    false,
                )
            })?;
            sc.config.params.soil = s.soil;
        }
        for (k, v) in &self.sets {
            sc.config
                .set(k, *v)
                .map_err(|e| UsageError(e.to_string(), false))?;
        }
        if let Some(input) = &self.input {
            sc.input = self.input_of(input)?;
            // byte and target runs carry the stiff motor states: the implicit scheme by default
            if !matches!(sc.input, Input::Sprockets(_)) {
                sc.config.run.integrator = IntegratorKind::Adaptive;
            }
        }
        if let Some(i) = self.integrator {
            sc.config.run.integrator = i;
        }
        sc.config
            .validate()
            .map_err(|e| UsageError(e.to_string(), false))?;
        Ok(sc)
    }
}
