//! The one table of commands and flags: which commands take each flag, its value, one line of
//! help and how it applies. The parser, the usage text and `tracksim help COMMAND` all read it.

use super::apply::*;
use super::Parsed;
use super::UsageError;

/// A command of the tool.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Cmd {
    Help,
    Presets,
    Params,
    Soils,
    Simulate,
    Characterise,
    Inverse,
    Fit,
    Compare,
    Sensitivity,
    Steady,
    Sizing,
    Validate,
    Digest,
}

/// A set of commands, one bit each.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Cmds(u32);

impl Cmds {
    const fn of(list: &[Cmd]) -> Cmds {
        let mut bits = 0;
        let mut i = 0;
        while i < list.len() {
            bits |= 1 << list[i] as u32;
            i += 1;
        }
        Cmds(bits)
    }

    const fn and(self, other: Cmds) -> Cmds {
        Cmds(self.0 | other.0)
    }

    /// Whether `cmd` is in the set.
    pub(crate) fn has(self, cmd: Cmd) -> bool {
        self.0 & (1 << cmd as u32) != 0
    }
}

/// The commands that build a scenario of a preset and run it.
const RUNS: Cmds = Cmds::of(&[
    Cmd::Simulate,
    Cmd::Fit,
    Cmd::Compare,
    Cmd::Sensitivity,
    Cmd::Steady,
]);
/// The commands that take the model's physics (characterisation, inverse and validation set
/// their own durations, sampling and integrator: those flags would do nothing there).
const PHYSICS: Cmds = RUNS.and(Cmds::of(&[Cmd::Characterise, Cmd::Inverse, Cmd::Validate]));
/// The commands that take an input mode.
const INPUTS: Cmds = RUNS;
/// The commands that read a measured log.
const LOGS: Cmds = Cmds::of(&[Cmd::Fit, Cmd::Compare]);
/// The commands that print CSV or JSON.
const FORMATS: Cmds = Cmds::of(&[
    Cmd::Simulate,
    Cmd::Validate,
    Cmd::Fit,
    Cmd::Compare,
    Cmd::Steady,
]);

/// What a flag is about, to group the help.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Category {
    Model,
    Run,
    Input,
    Log,
    Fit,
    Output,
}

impl Category {
    /// The help's heading for the category, in the order shown.
    pub(crate) const ALL: [(Category, &'static str); 6] = [
        (Category::Model, "the model"),
        (Category::Run, "the run"),
        (Category::Input, "the input (one mode at a time)"),
        (Category::Log, "the measured log"),
        (Category::Fit, "the fit and the study"),
        (Category::Output, "output"),
    ];
}

/// How a flag applies its value to what is being parsed (switches get an empty value).
pub(crate) type Apply = fn(&mut Parsed, &str, &str) -> Result<(), UsageError>;

/// One flag: its name, its value's placeholder (none: a switch), the commands that take it, what
/// it is about, one line of help and how it applies.
pub(crate) struct Flag {
    pub name: &'static str,
    pub value: Option<&'static str>,
    pub commands: Cmds,
    pub category: Category,
    pub help: &'static str,
    pub apply: Apply,
}

macro_rules! flag {
    ($name:literal, $value:expr, $commands:expr, $cat:ident, $help:literal, $apply:expr) => {
        Flag {
            name: $name,
            value: $value,
            commands: $commands,
            category: Category::$cat,
            help: $help,
            apply: $apply,
        }
    };
}

/// Every flag of the tool.
#[rustfmt::skip]
pub(crate) const FLAGS: &[Flag] = &[
    flag!("--preset", Some("NAME"), PHYSICS, Model,
        "the preset scenario to start from (`tracksim presets` lists them)", preset),
    flag!("--set", Some("KEY=VALUE"), PHYSICS.and(Cmds::of(&[Cmd::Sizing])), Model,
        "set one key, once per key (`tracksim params` lists the model's keys and ranges; `sizing` takes paper B's)", set),
    flag!("--soil", Some("NAME"), PHYSICS, Model,
        "a soil preset (`tracksim soils` lists them)", soil),
    flag!("--as-printed", None, PHYSICS, Model,
        "paper A's equations as printed (same as --set as_printed=1)", as_printed),
    flag!("--ground", Some("MAP.json"), RUNS, Model,
        "regions of other soil, grade or lateral friction", ground),
    flag!("--t-end", Some("S"), RUNS, Run, "the run's duration (key t_end)", shorthand),
    flag!("--dt", Some("S"), RUNS, Run,
        "the RK4 step, the adaptive integrator's first step (key dt)", shorthand),
    flag!("--out-dt", Some("S"), RUNS, Run, "the output sampling interval (key out_dt)", shorthand),
    flag!("--integrator", Some("adaptive|rk4"), RUNS, Run,
        "the integrator (default adaptive: Rosenbrock, error-controlled)", integrator),
    flag!("--ch2", Some("N"), INPUTS, Input,
        "constant Channel 2 byte, speed (the other channel neutral if not given)", channel),
    flag!("--ch4", Some("N"), INPUTS, Input, "constant Channel 4 byte, turn", channel),
    flag!("--bytes", Some("FILE"), INPUTS, Input, "a t,ch2,ch4 schedule of channel bytes", input_file),
    flag!("--v", Some("M_PER_S"), INPUTS.and(Cmds::of(&[Cmd::Inverse])), Input,
        "desired speed, through the inverse database (with --rho)", target),
    flag!("--rho", Some("M"), INPUTS.and(Cmds::of(&[Cmd::Inverse])), Input,
        "desired turning radius, > 0 turns right; 0 or inf: straight (with --v)", target),
    flag!("--table", Some("FILE"), INPUTS.and(Cmds::of(&[Cmd::Inverse])), Input,
        "the characterisation table of --v/--rho or --follow (default: computed)", table),
    flag!("--omega", Some("WL,WR"), INPUTS, Input, "constant sprocket speeds, rad/s", omega),
    flag!("--schedule", Some("FILE"), INPUTS, Input, "a t,w_l,w_r schedule of sprocket speeds, rad/s", input_file),
    flag!("--follow", Some("WAYPOINTS.csv"), Cmds::of(&[Cmd::Simulate]), Input,
        "follow x,y waypoints in closed loop (pure pursuit at 50 Hz through the inverse database; the cross-track error on stderr)", input_file),
    flag!("--lookahead", Some("M"), Cmds::of(&[Cmd::Simulate]), Input,
        "the follower's look-ahead distance", follower),
    flag!("--speed", Some("M_PER_S"), Cmds::of(&[Cmd::Simulate]), Input,
        "the follower's speed", follower),
    flag!("--measured", Some("FILE.csv"), LOGS, Log,
        "the measured log (t,x,y[,psi], ROS odometry exports, GPS lat/lon)", measured),
    flag!("--columns", Some("t=NAME,x=NAME,..."), LOGS, Log,
        "the log's columns where their names are not recognised (NAME:UNIT gives a unit)", columns),
    flag!("--align", Some("as-logged|align-start|run-from-log"), LOGS, Log,
        "where the run starts against the log: as logged, moved to the run's start, or the run started at the log's first pose and velocity (the default with --segment-by or --drive-from-log; else as logged)", align),
    flag!("--segment-by", Some("COLUMN"), LOGS, Log,
        "each value of the column is a run of its own, with its own clock and figures", segment_by),
    flag!("--drive-from-log", Some("measured|commanded|scenario"), LOGS, Log,
        "drive each run by the log's measured wheel speeds, its commanded ones through a wheel-speed loop, or the scenario's own input (with --segment-by the default is the first the log has, unless an input flag is given)", drive_from_log),
    flag!("--slip", Some("FILE"), Cmds::of(&[Cmd::Fit, Cmd::Steady]), Fit,
        "a table of measured steady-state slip (fit to it, or each row's steady state against it)", slip),
    flag!("--weights", Some("beta=W,alpha=W,common=W"), Cmds::of(&[Cmd::Fit]), Fit,
        "the slip fit's weights of the slip velocities, the side slip and their common part", weights),
    flag!("--free", Some("KEY[,KEY...]"), Cmds::of(&[Cmd::Fit]), Fit,
        "the keys to fit (may be left out where the preset names its calibration)", free),
    flag!("--bounds", Some("KEY=LO:HI,..."), Cmds::of(&[Cmd::Fit]), Fit,
        "bounds of the fitted keys (default: each key's valid range)", bounds),
    flag!("--time-offset", Some("MAX_S"), Cmds::of(&[Cmd::Fit]), Fit,
        "fit the log's clock offset too, at most MAX_S either way", time_offset),
    flag!("--path-aligned", None, Cmds::of(&[Cmd::Fit]), Fit,
        "fit the path's shape, ignoring the clocks", path_aligned),
    flag!("--percent", Some("P"), Cmds::of(&[Cmd::Sensitivity]), Fit,
        "how far each parameter moves, +-P % (default 10)", percent),
    flag!("--omega-grid", Some("LO:HI:N"), Cmds::of(&[Cmd::Steady]), Fit,
        "the steady states of a grid of sprocket speeds, N per track, rad/s", omega_grid),
    flag!("--out", Some("FILE"), FORMATS.and(Cmds::of(&[Cmd::Characterise, Cmd::Sensitivity])), Output,
        "write to FILE instead of stdout (refused before any work if it cannot be written)", out),
    flag!("--format", Some("csv|json"), FORMATS, Output, "the output format (default csv)", format),
];

/// One command: its name, what follows the name in its usage line(s), and a summary.
pub(crate) struct CommandDef {
    pub cmd: Cmd,
    pub name: &'static str,
    pub forms: &'static [&'static str],
    pub summary: &'static str,
}

/// Every command, in the order the usage lists them.
#[rustfmt::skip]
pub(crate) const COMMANDS: &[CommandDef] = &[
    CommandDef { cmd: Cmd::Presets, name: "presets", forms: &[""],
        summary: "list the preset scenarios" },
    CommandDef { cmd: Cmd::Params, name: "params", forms: &[""],
        summary: "list every settable key with unit, default and valid range" },
    CommandDef { cmd: Cmd::Soils, name: "soils", forms: &[""], summary: "list the soil presets" },
    CommandDef { cmd: Cmd::Simulate, name: "simulate", forms: &["--preset NAME [FLAGS]"],
        summary: "run a preset, optionally with another input (constant channel bytes, a schedule of bytes, a desired speed and radius, sprocket speeds, or waypoints followed in closed loop) as CSV or JSON rows" },
    CommandDef { cmd: Cmd::Characterise, name: "characterise", forms: &["[FLAGS]"],
        summary: "sweep Ch2 x Ch4 to steady state (paper A Fig. 4) as CSV (also spelt characterize)" },
    CommandDef { cmd: Cmd::Inverse, name: "inverse", forms: &["--v M_PER_S --rho M [FLAGS]"],
        summary: "the bytes for a speed and turning radius, and whether they clamped" },
    CommandDef { cmd: Cmd::Fit, name: "fit",
        forms: &["--preset NAME --measured FILE.csv [FLAGS]", "--preset NAME --slip FILE [FLAGS]"],
        summary: "fit parameters to a measured path (or all of a log's segments) or to a table of measured steady-state slip, with standard errors" },
    CommandDef { cmd: Cmd::Compare, name: "compare", forms: &["--preset NAME --measured FILE.csv [FLAGS]"],
        summary: "the run's time- and path-aligned errors against a measured log, or each segment's end errors with their median and mean" },
    CommandDef { cmd: Cmd::Sensitivity, name: "sensitivity", forms: &["--preset NAME [FLAGS]"],
        summary: "the end point's change when each parameter moves by +-P %" },
    CommandDef { cmd: Cmd::Steady, name: "steady", forms: &["--preset NAME [FLAGS]"],
        summary: "steady states (u, v, w, radius, slips, side slip) of the input held constant (a schedule at its last row; none: the preset's own), of a grid of sprocket speeds, or of a slip table's rows with the error against it" },
    CommandDef { cmd: Cmd::Sizing, name: "sizing", forms: &["[FLAGS]"],
        summary: "paper B's drive-motor sizing (eqs 1-7) beside its Table 2" },
    CommandDef { cmd: Cmd::Validate, name: "validate", forms: &["[FLAGS]"],
        summary: "paper A's validation method in simulation, beside its figures" },
    CommandDef { cmd: Cmd::Digest, name: "digest", forms: &[""],
        summary: "print the golden-run digests (the native against wasm check)" },
    CommandDef { cmd: Cmd::Help, name: "help", forms: &["[COMMAND]"],
        summary: "this text, or one command's (also: tracksim COMMAND --help)" },
];

/// The command of a name (`characterize` is `characterise`).
pub(crate) fn command(name: &str) -> Option<&'static CommandDef> {
    let name = if name == "characterize" {
        "characterise"
    } else {
        name
    };
    COMMANDS.iter().find(|c| c.name == name)
}

/// The flags a command takes, in the table's order.
pub(crate) fn flags_of(cmd: Cmd) -> impl Iterator<Item = &'static Flag> {
    FLAGS.iter().filter(move |f| f.commands.has(cmd))
}
