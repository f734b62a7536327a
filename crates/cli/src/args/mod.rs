//! Command-line parsing, from one table of commands and flags, so that every error is one line
//! naming the flag or key.
//!
//! Rules: every flag at most once (`--set` once per key); a flag a command or an input mode does
//! not use is refused rather than ignored; every number is checked (finite, in its range, by the
//! core's registry where the core has one) before any work starts; a quoted input is at most 80
//! characters. One concept per file: the parsed commands here, the table of commands and flags
//! (`table.rs`), how each flag applies (`apply.rs`), the rules between flags (`rules.rs`), the
//! usage rendered from the table (`help.rs`), tokens and numbers (`flags.rs`), the files they
//! name (`files.rs`), the scenario a simulate-like command builds (`scenario.rs`).

mod apply;
mod files;
mod flags;
mod help;
mod rules;
mod scenario;
mod table;

pub use files::{read, read_measured, read_table};
use flags::pairs;

use tracksim_core::{
    config::{self, IntegratorKind},
    drive::{ByteSchedule, SprocketSchedule},
    log_run::DriveFromLog,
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
    /// `--align`; `None`: the core's default ([`tracksim_core::log_run::run_defaults`]).
    pub placement: Option<Placement>,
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
    /// `--drive-from-log measured|commanded|scenario`; `None`: the core's default
    /// ([`tracksim_core::log_run::run_defaults`]).
    pub drive_from_log: Option<tracksim_core::log_run::DriveFromLog>,
}

impl MeasuredArgs {
    /// Whether a log's runs are made from it: segmented, or driven by its own speeds.
    pub fn runs_from_log(&self) -> bool {
        self.segment_by.is_some() || self.driven_from_log()
    }

    /// Whether `--drive-from-log` names the log's measured or commanded speeds.
    pub fn driven_from_log(&self) -> bool {
        self.drive_from_log
            .is_some_and(|d| d != tracksim_core::log_run::DriveFromLog::Scenario)
    }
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

/// What the flags of a command line have set so far.
pub(crate) struct Parsed {
    cmd: table::Cmd,
    a: SimulateArgs,
    m: MeasuredArgs,
    /// `--percent` of `sensitivity`.
    percent: f64,
    /// `--set` pairs of `sizing` (paper B's keys, not the model's).
    sizing: Vec<(String, f64)>,
}

/// Parse the arguments after the program name: the command, then each flag through its entry in
/// the table (`table::FLAGS`), then the rules between flags (`rules.rs`).
pub fn parse(argv: &[String]) -> Result<Command, UsageError> {
    let Some(name) = argv.first() else {
        return Ok(Command::Help(None));
    };
    let rest = &argv[1..];
    let help_of = |c: &str| table::command(c).map(|c| Command::Help(Some(c.name.to_string())));
    if matches!(name.as_str(), "help" | "--help" | "-h") {
        return match rest {
            [] => Ok(Command::Help(None)),
            [c] => help_of(c).ok_or_else(|| {
                usage(format!(
                    "help: unknown command `{}` (`tracksim help` lists them)",
                    quote(c)
                ))
            }),
            [_, extra, ..] => Err(usage(format!(
                "help takes one command, got also `{}`",
                quote(extra)
            ))),
        };
    }
    let Some(def) = table::command(name) else {
        return Err(usage(format!("unknown command `{}`", quote(name))));
    };
    // `tracksim COMMAND --help`: that command's usage
    if rest.iter().any(|a| a == "--help" || a == "-h") {
        return Ok(Command::Help(Some(def.name.to_string())));
    }
    let listing = match def.cmd {
        table::Cmd::Presets => Some(Command::Presets),
        table::Cmd::Params => Some(Command::Params),
        table::Cmd::Soils => Some(Command::Soils),
        table::Cmd::Digest => Some(Command::Digest),
        _ => None,
    };
    if let Some(c) = listing {
        return match rest.first() {
            Some(extra) => Err(usage(format!(
                "`{}` takes no arguments, got `{}`",
                def.name,
                quote(extra)
            ))),
            None => Ok(c),
        };
    }
    let mut p = Parsed {
        cmd: def.cmd,
        a: SimulateArgs::default(),
        m: MeasuredArgs::default(),
        percent: tracksim_core::fit::DEFAULT_SENSITIVITY_PERCENT,
        sizing: Vec::new(),
    };
    for (flag, value) in pairs(def, rest)? {
        (flag.apply)(&mut p, flag.name, &value)?;
    }
    rules::finish(p)
}

/// The usage text: the whole, or one command's.
pub fn help(command: Option<&str>) -> String {
    match command.and_then(table::command) {
        Some(c) => help::usage_of(c),
        None => help::usage(),
    }
}
