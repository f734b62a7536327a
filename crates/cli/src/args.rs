//! Command-line parsing, by hand so that every error is one line naming the flag or key.

use tracksim_core::{
    config::{self, IntegratorKind},
    presets, soil, ParamError, Scenario,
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

/// `tracksim simulate` options.
#[derive(Debug)]
pub struct SimulateArgs {
    pub preset: String,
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
}

fn number(flag: &str, key: &str, text: &str) -> Result<f64, UsageError> {
    let v: f64 = text.trim().parse().map_err(|_| {
        let range = config::spec(key)
            .map(|s| s.range_text())
            .unwrap_or_default();
        UsageError(
            format!("{flag}: `{text}` is not a number (valid range for `{key}`: {range})"),
            false,
        )
    })?;
    Ok(v)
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
        "simulate" => parse_simulate(rest).map(Command::Simulate),
        other => Err(usage(format!("unknown command `{other}`"))),
    }
}

fn parse_simulate(rest: &[String]) -> Result<SimulateArgs, UsageError> {
    let mut a = SimulateArgs {
        preset: String::new(),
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
            "--format" => {
                a.format = match value()?.as_str() {
                    "csv" => Format::Csv,
                    "json" => Format::Json,
                    v => return Err(usage(format!("--format: `{v}` is not one of csv, json"))),
                }
            }
            other => return Err(usage(format!("simulate: unknown option `{other}`"))),
        }
    }
    if a.preset.is_empty() {
        return Err(usage(
            "simulate needs --preset NAME (`tracksim presets` lists them)",
        ));
    }
    Ok(a)
}

impl SimulateArgs {
    /// The scenario these options describe, every value checked.
    pub fn scenario(&self) -> Result<Scenario, UsageError> {
        let preset = presets::find(&self.preset).ok_or_else(|| {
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
        if let Some(i) = self.integrator {
            sc.config.run.integrator = i;
        }
        sc.config
            .validate()
            .map_err(|e| UsageError(e.to_string(), false))?;
        Ok(sc)
    }
}
