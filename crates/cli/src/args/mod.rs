//! Command-line parsing, by hand so that every error is one line naming the flag or key.
//!
//! Rules: every flag at most once (`--set` once per key); a flag a command or an input mode does
//! not use is refused rather than ignored; every number is checked (finite, in its range) before
//! any work starts; a quoted input is at most 80 characters. One concept per file: the commands
//! and their arguments here, the flags and numbers (`flags.rs`), the files they name (`files.rs`),
//! the scenario a simulate-like command builds (`scenario.rs`).

mod files;
mod flags;
mod scenario;

pub use files::{read, read_measured, read_table};
use flags::{input_number, key_value, number, pairs};

use tracksim_core::{
    config::{self, IntegratorKind},
    drive::{ByteSchedule, SprocketSchedule},
    measurement::{columns::ColumnChoice, placement::Placement},
    presets,
    scenario::{Input, Target},
    soil,
    text_table::quote,
    ParamError, Scenario,
};

/// A usage error: the message, and whether to point at `tracksim help`.
#[derive(Debug)]
pub struct UsageError(pub String, pub bool);

fn usage(msg: impl Into<String>) -> UsageError {
    UsageError(msg.into(), true)
}

fn bad(msg: impl Into<String>) -> UsageError {
    UsageError(msg.into(), false)
}

/// Output format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// CSV with a header row (or a text table).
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
    /// `--follow FILE [--lookahead M] [--speed M_PER_S]`: follow `x,y` waypoints in closed loop.
    Follow(String),
}

/// Options shared by the commands that build a scenario.
#[derive(Debug, Default)]
pub struct SimulateArgs {
    pub preset: String,
    /// `--ground FILE.json`: regions of other soil.
    pub ground: Option<String>,
    /// `--lookahead M` of `--follow`.
    pub lookahead: Option<f64>,
    /// `--speed M_PER_S` of `--follow`.
    pub speed: Option<f64>,
    pub input: Option<InputOverride>,
    pub table: Option<String>,
    pub soil: Option<String>,
    /// `--set` pairs and the shorthand flags, in the order given.
    pub sets: Vec<(String, f64)>,
    pub integrator: Option<IntegratorKind>,
    pub out: Option<String>,
    pub format: Option<Format>,
}

impl SimulateArgs {
    /// The output format (CSV unless `--format json`).
    pub fn format(&self) -> Format {
        self.format.unwrap_or(Format::Csv)
    }
}

/// `tracksim fit` and `tracksim compare` options besides the scenario ones.
#[derive(Debug, Default)]
pub struct MeasuredArgs {
    pub measured: String,
    pub columns: ColumnChoice,
    pub placement: Placement,
    pub free: Vec<String>,
    pub bounds: Vec<(String, f64, f64)>,
    pub max_offset_s: Option<f64>,
    pub path_aligned: bool,
    /// `--slip FILE`: a table of measured steady states.
    pub slip: Option<String>,
    /// `--weights beta=W,alpha=W` of a slip fit.
    pub weights: tracksim_core::slip::SlipWeights,
    /// `--omega-grid LO:HI:N` of `steady`, rad/s.
    pub grid: Option<(f64, f64, usize)>,
    /// `--segment-by COLUMN`: each value of the column is a run of its own.
    pub segment_by: Option<String>,
    /// `--drive-from-log measured|commanded`.
    pub drive_from_log: tracksim_core::log_run::DriveFromLog,
}

/// A parsed command.
#[derive(Debug)]
pub enum Command {
    /// The usage text, whole or of one command.
    Help(Option<String>),
    Presets,
    Params,
    Soils,
    Digest,
    Simulate(SimulateArgs),
    Characterise(SimulateArgs),
    Inverse(SimulateArgs),
    Validate(SimulateArgs),
    Sizing(Vec<(String, f64)>),
    Fit(SimulateArgs, MeasuredArgs),
    Compare(SimulateArgs, MeasuredArgs),
    Sensitivity(SimulateArgs, f64),
    Steady(SimulateArgs, MeasuredArgs),
}

/// Parse the arguments after the program name.
pub fn parse(argv: &[String]) -> Result<Command, UsageError> {
    let Some(cmd) = argv.first() else {
        return Ok(Command::Help(None));
    };
    let rest = &argv[1..];
    const COMMANDS: [&str; 15] = [
        "help",
        "presets",
        "params",
        "soils",
        "digest",
        "simulate",
        "characterise",
        "characterize",
        "inverse",
        "validate",
        "fit",
        "compare",
        "sensitivity",
        "sizing",
        "steady",
    ];
    // `tracksim COMMAND --help` and `tracksim help COMMAND`: that command's usage
    if COMMANDS.contains(&cmd.as_str()) && rest.iter().any(|a| a == "--help" || a == "-h") {
        return Ok(Command::Help(Some(
            cmd.replace("characterize", "characterise"),
        )));
    }
    if matches!(cmd.as_str(), "help" | "--help" | "-h") {
        return match rest {
            [] => Ok(Command::Help(None)),
            [c] if COMMANDS.contains(&c.as_str()) => Ok(Command::Help(Some(
                c.replace("characterize", "characterise"),
            ))),
            [c] => Err(usage(format!(
                "help: unknown command `{}` (`tracksim help` lists them)",
                quote(c)
            ))),
            [_, extra, ..] => Err(usage(format!(
                "help takes one command, got also `{}`",
                quote(extra)
            ))),
        };
    }
    let no_args = |c: Command| {
        if let Some(extra) = rest.first() {
            Err(usage(format!(
                "`{cmd}` takes no arguments, got `{}`",
                quote(extra)
            )))
        } else {
            Ok(c)
        }
    };
    match cmd.as_str() {
        "presets" => return no_args(Command::Presets),
        "params" => return no_args(Command::Params),
        "soils" => return no_args(Command::Soils),
        "digest" => return no_args(Command::Digest),
        "simulate" | "characterise" | "characterize" | "inverse" | "validate" | "fit"
        | "compare" | "sensitivity" | "sizing" | "steady" => {}
        other => return Err(usage(format!("unknown command `{}`", quote(other)))),
    }
    let pairs = pairs(cmd, rest)?;
    if cmd == "sizing" {
        let mut sets: Vec<(String, f64)> = Vec::new();
        for (_, v) in pairs {
            let (k, v) = key_value(v.as_deref().unwrap_or(""))?;
            if sets.iter().any(|s| s.0 == k) {
                return Err(usage(format!("--set {k} is given twice")));
            }
            sets.push((k, v));
        }
        return Ok(Command::Sizing(sets));
    }
    let mut a = SimulateArgs::default();
    let mut m = MeasuredArgs::default();
    let mut percent = 10.0;
    for (name, value) in &pairs {
        let v = value.clone().unwrap_or_default();
        match name.as_str() {
            "--preset" => a.preset = v,
            "--soil" => a.soil = Some(v),
            "--set" => {
                let (k, x) = key_value(&v)?;
                let spec = config::spec(&k).ok_or_else(|| {
                    bad(format!(
                        "{} (`tracksim params` lists the keys)",
                        ParamError::UnknownKey { key: k.clone() }
                    ))
                })?;
                if a.sets.iter().any(|s| s.0 == spec.key) {
                    return Err(usage(format!("--set {k} is given twice")));
                }
                a.sets.push((spec.key.to_string(), x));
            }
            "--t-end" | "--dt" | "--out-dt" => {
                let key = match name.as_str() {
                    "--t-end" => "t_end",
                    "--dt" => "dt",
                    _ => "out_dt",
                };
                if a.sets.iter().any(|s| s.0 == key) {
                    return Err(usage(format!("{name} and --set {key} say the same")));
                }
                let x: f64 = v.trim().parse().map_err(|_| {
                    bad(format!(
                        "{name}: `{}` is not a number (valid range for `{key}`: {})",
                        quote(&v),
                        config::spec(key)
                            .map(|s| s.range_text())
                            .unwrap_or_default()
                    ))
                })?;
                a.sets.push((key.into(), x));
            }
            "--as-printed" => a.sets.push(("as_printed".into(), 1.0)),
            "--integrator" => {
                a.integrator = Some(IntegratorKind::parse(&v).ok_or_else(|| {
                    usage(format!(
                        "--integrator: `{}` is not one of adaptive, rk4",
                        quote(&v)
                    ))
                })?)
            }
            "--out" => {
                // refused before any work: every command writes its output only at the end
                if v.trim().is_empty() {
                    return Err(usage("--out needs a file name"));
                }
                let path = std::path::Path::new(&v);
                if path.is_dir() {
                    return Err(bad(format!("--out {}: is a directory", quote(&v))));
                }
                let parent = path
                    .parent()
                    .filter(|p| !p.as_os_str().is_empty())
                    .unwrap_or(std::path::Path::new("."));
                if !parent.is_dir() {
                    return Err(bad(format!(
                        "--out {}: cannot write there: no directory `{}`",
                        quote(&v),
                        quote(&parent.to_string_lossy())
                    )));
                }
                a.out = Some(v)
            }
            "--format" => {
                a.format = Some(match v.as_str() {
                    "csv" => Format::Csv,
                    "json" => Format::Json,
                    other => {
                        return Err(usage(format!(
                            "--format: `{}` is not one of csv, json",
                            quote(other)
                        )))
                    }
                })
            }
            "--table" => a.table = Some(v),
            "--ground" => a.ground = Some(v),
            "--ch2" | "--ch4" => {
                let x = input_number(name, &name[2..], &v)?;
                let (mut c2, mut c4) = match a.input.take() {
                    Some(InputOverride::Bytes(c2, c4)) => (c2, c4),
                    None => (None, None),
                    Some(_) => return Err(usage(format!("{name}: only one input mode at a time"))),
                };
                if name == "--ch2" {
                    c2 = Some(x)
                } else {
                    c4 = Some(x)
                }
                a.input = Some(InputOverride::Bytes(c2, c4));
            }
            "--v" | "--rho" => {
                // `--rho inf` is straight too (as 0), beyond the input key's range
                let x = if name == "--rho" && v.trim().trim_start_matches(['+', '-']) == "inf" {
                    v.trim().parse().unwrap_or(f64::INFINITY)
                } else {
                    input_number(name, &name[2..], &v)?
                };
                let (mut sp, mut rho) = match a.input.take() {
                    Some(InputOverride::Target(sp, rho)) => (sp, rho),
                    None => (None, None),
                    Some(_) => return Err(usage(format!("{name}: only one input mode at a time"))),
                };
                if name == "--v" {
                    sp = Some(x)
                } else {
                    rho = Some(x)
                }
                a.input = Some(InputOverride::Target(sp, rho));
            }
            "--lookahead" | "--speed" => {
                let x = number(name, &v)?;
                if !(x.is_finite() && x > 0.0) {
                    return Err(bad(format!("{name} = {} must be positive", config::num(x))));
                }
                if name == "--lookahead" {
                    a.lookahead = Some(x);
                } else {
                    a.speed = Some(x);
                }
            }
            "--bytes" | "--schedule" | "--omega" | "--follow" => {
                if a.input.is_some() {
                    return Err(usage(format!("{name}: only one input mode at a time")));
                }
                a.input = Some(match name.as_str() {
                    "--bytes" => InputOverride::BytesFile(v),
                    "--follow" => InputOverride::Follow(v),
                    "--schedule" => InputOverride::ScheduleFile(v),
                    _ => {
                        let (l, r) = v.split_once(',').ok_or_else(|| {
                            usage(format!("--omega `{}`: expected WL,WR in rad/s", quote(&v)))
                        })?;
                        let l = input_number("--omega", "omega_l", l)?;
                        let r = input_number("--omega", "omega_r", r)?;
                        InputOverride::Omega(l, r)
                    }
                });
            }
            "--percent" => {
                percent = number(name, &v)?;
                if !(percent > 0.0 && percent < 100.0) {
                    return Err(bad(format!(
                        "--percent = {} is out of range; valid range (0, 100)",
                        config::num(percent)
                    )));
                }
            }
            "--measured" => m.measured = v,
            "--columns" => {
                m.columns = ColumnChoice::parse(&v).map_err(|e| bad(format!("--columns: {e}")))?
            }
            "--align" => {
                m.placement = Placement::parse(&v).ok_or_else(|| {
                    usage(format!(
                        "--align: `{}` is not one of as-logged, align-start, run-from-log",
                        quote(&v)
                    ))
                })?
            }
            "--free" => {
                for k in v.split(',').map(str::trim).filter(|k| !k.is_empty()) {
                    let spec = config::spec(k).ok_or_else(|| {
                        bad(format!(
                            "--free: unknown parameter `{}` (`tracksim params` lists the keys)",
                            quote(k)
                        ))
                    })?;
                    if m.free.iter().any(|f| f == spec.key) {
                        return Err(bad(format!("--free: `{k}` is given twice")));
                    }
                    m.free.push(spec.key.into());
                }
            }
            "--bounds" => {
                for b in v.split(',').map(str::trim).filter(|b| !b.is_empty()) {
                    let (k, range) = b.split_once('=').ok_or_else(|| {
                        usage(format!("--bounds `{}`: expected KEY=LO:HI", quote(b)))
                    })?;
                    let (lo, hi) = range.split_once(':').ok_or_else(|| {
                        usage(format!("--bounds `{}`: expected KEY=LO:HI", quote(b)))
                    })?;
                    let k = k.trim();
                    if m.bounds.iter().any(|x| x.0 == k) {
                        return Err(bad(format!("--bounds: `{}` is given twice", quote(k))));
                    }
                    m.bounds
                        .push((k.into(), number("--bounds", lo)?, number("--bounds", hi)?));
                }
            }
            "--time-offset" => {
                let o = number(name, &v)?;
                let max = tracksim_core::fit::MAX_TIME_OFFSET_S;
                if !(o > 0.0 && o <= max) {
                    return Err(bad(format!(
                        "--time-offset = {} is out of range; valid range (0, {max}] s",
                        config::num(o)
                    )));
                }
                m.max_offset_s = Some(o);
            }
            "--path-aligned" => m.path_aligned = true,
            "--segment-by" => {
                if v.trim().is_empty() {
                    return Err(usage("--segment-by needs a column name"));
                }
                m.segment_by = Some(v.trim().into())
            }
            "--drive-from-log" => {
                m.drive_from_log =
                    tracksim_core::log_run::DriveFromLog::parse(&v).ok_or_else(|| {
                        usage(format!(
                            "--drive-from-log: `{}` is not one of measured, commanded",
                            quote(&v)
                        ))
                    })?
            }
            "--slip" => m.slip = Some(v),
            "--weights" => {
                for part in v.split(',').map(str::trim).filter(|p| !p.is_empty()) {
                    let (k, x) = part.split_once('=').ok_or_else(|| {
                        usage(format!(
                            "--weights `{}`: expected beta=W,alpha=W,common=W",
                            quote(part)
                        ))
                    })?;
                    let x = number("--weights", x)?;
                    if x < 0.0 {
                        return Err(bad(format!(
                            "--weights {k}: {} is negative",
                            config::num(x)
                        )));
                    }
                    m.weights
                        .set(k, x)
                        .map_err(|e| bad(format!("--weights: {e}")))?;
                }
            }
            "--omega-grid" => {
                let parts: Vec<&str> = v.split(':').collect();
                if parts.len() != 3 {
                    return Err(usage(format!(
                        "--omega-grid `{}`: expected LO:HI:N (rad/s, N points per track)",
                        quote(&v)
                    )));
                }
                let (lo, hi) = (number(name, parts[0])?, number(name, parts[1])?);
                let n: usize = parts[2].trim().parse().map_err(|_| {
                    bad(format!(
                        "--omega-grid: `{}` is not a count",
                        quote(parts[2])
                    ))
                })?;
                let max = tracksim_core::drive::schedule::MAX_SPROCKET_RAD_S;
                if !(2..=101).contains(&n) || lo >= hi || lo.abs() > max || hi.abs() > max {
                    return Err(bad(format!(
                        "--omega-grid {lo}:{hi}:{n}: needs LO < HI within [-{max:e}, {max:e}] rad/s and 2 to 101 points"
                    )));
                }
                m.grid = Some((lo, hi, n));
            }
            other => return Err(usage(format!("`{cmd}` has no option `{}`", quote(other)))),
        }
    }
    // flags that would do nothing in the mode given are refused
    if (a.lookahead.is_some() || a.speed.is_some())
        && !matches!(a.input, Some(InputOverride::Follow(..)))
    {
        return Err(usage(
            "--lookahead and --speed set the path follower: they need --follow FILE",
        ));
    }
    if a.table.is_some()
        && !matches!(
            a.input,
            Some(InputOverride::Target(..)) | Some(InputOverride::Follow(..))
        )
        && cmd != "inverse"
    {
        return Err(usage(
            "--table is the characterisation of a target or follower run: it needs --v and --rho, or --follow",
        ));
    }
    if a.integrator == Some(IntegratorKind::Adaptive) && a.sets.iter().any(|s| s.0 == "dt") {
        // dt is also the adaptive integrator's first step: allowed
    }
    let needs_preset = |what: &str| -> Result<(), UsageError> {
        if a.preset.is_empty() {
            Err(usage(format!(
                "{what} needs --preset NAME (`tracksim presets` lists them)"
            )))
        } else {
            Ok(())
        }
    };
    match cmd.as_str() {
        "simulate" => {
            needs_preset("simulate")?;
            Ok(Command::Simulate(a))
        }
        "characterise" | "characterize" => Ok(Command::Characterise(a)),
        "validate" => Ok(Command::Validate(a)),
        "inverse" => match a.input {
            Some(InputOverride::Target(Some(_), Some(_))) => Ok(Command::Inverse(a)),
            _ => Err(usage("inverse needs --v M_PER_S and --rho M")),
        },
        "sensitivity" => {
            needs_preset("sensitivity")?;
            Ok(Command::Sensitivity(a, percent))
        }
        "steady" => {
            needs_preset("steady")?;
            let modes = [a.input.is_some(), m.grid.is_some(), m.slip.is_some()];
            if modes.iter().filter(|&&x| x).count() > 1 {
                return Err(usage(
                    "steady takes one of: an input (--omega WL,WR, --ch2 N --ch4 N, --v --rho, --bytes FILE, --schedule FILE; none: the preset's own), --omega-grid LO:HI:N or --slip FILE",
                ));
            }
            Ok(Command::Steady(a, m))
        }
        "fit" | "compare" => {
            needs_preset(cmd)?;
            if cmd == "fit" && m.slip.is_some() {
                if !m.measured.is_empty() {
                    return Err(usage("fit takes --measured or --slip, not both"));
                }
                if m.max_offset_s.is_some() || m.path_aligned || a.input.is_some() {
                    return Err(usage(
                        "a --slip fit has no clocks, path or input of its own: no --time-offset, --path-aligned or input flags",
                    ));
                }
            } else if m.measured.is_empty() {
                return Err(usage(format!("{cmd} needs --measured FILE.csv")));
            }
            let from_log = m.segment_by.is_some()
                || m.drive_from_log != tracksim_core::log_run::DriveFromLog::Scenario;
            if from_log && (m.slip.is_some() || m.max_offset_s.is_some() || m.path_aligned) {
                return Err(usage(
                    "--segment-by and --drive-from-log compare each run at its own times: no --slip, --time-offset or --path-aligned",
                ));
            }
            if m.drive_from_log != tracksim_core::log_run::DriveFromLog::Scenario
                && a.input.is_some()
            {
                return Err(usage(
                    "--drive-from-log is the run's input: no other input flag with it",
                ));
            }
            if cmd == "fit" {
                let preset_calibrates = tracksim_core::presets::find(&a.preset)
                    .is_some_and(|p| !p.calibrate.is_empty());
                if m.free.is_empty()
                    && (m.max_offset_s.is_none() || m.slip.is_some())
                    && !preset_calibrates
                {
                    return Err(usage(
                        "fit needs --free KEY[,KEY...] (or --time-offset S; presets of real vehicles name their own)",
                    ));
                }
                if m.path_aligned && m.max_offset_s.is_some() {
                    return Err(usage(
                        "--path-aligned ignores the clocks: it cannot fit a --time-offset",
                    ));
                }
                let calibrated: Vec<&str> = tracksim_core::presets::find(&a.preset)
                    .map(|p| p.calibrate.iter().map(|c| c.0).collect())
                    .unwrap_or_default();
                for (k, lo, hi) in &m.bounds {
                    let known = if m.free.is_empty() {
                        calibrated.contains(&k.as_str())
                    } else {
                        m.free.iter().any(|f| f == k)
                    };
                    if !known {
                        return Err(bad(format!(
                            "--bounds: `{}` is not among the --free keys",
                            quote(k)
                        )));
                    }
                    let spec = config::spec(k).expect("free keys are known");
                    for x in [*lo, *hi] {
                        spec.check(x)
                            .map_err(|e| bad(format!("--bounds {k}: {e}")))?;
                    }
                    if lo >= hi {
                        return Err(bad(format!(
                            "--bounds {k}: {} is not below {}",
                            config::num(*lo),
                            config::num(*hi)
                        )));
                    }
                }
                Ok(Command::Fit(a, m))
            } else {
                Ok(Command::Compare(a, m))
            }
        }
        _ => unreachable!("commands are matched above"),
    }
}
