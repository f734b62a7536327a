//! `tracksim`: batch runs of the tracked-vehicle model from the command line.
//!
//! Argument parsing and formatting only; all physics lives in `tracksim-core`.

mod args;
mod commands;
mod output;
mod stream;

use std::{io::Write, process::ExitCode};

use args::{Command, SimulateArgs, UsageError};
use commands::{
    fit::fit,
    paper::{characterise, inverse, sizing, validate},
    simulate::simulate,
    steady::steady,
    study::{compare, sensitivity},
};
use tracksim_core::{config, presets, soil};

const USAGE: &str = "\
tracksim: simulate a tracked vehicle on soil (3-DOF model after paper A)

usage:
  tracksim presets                 list the preset scenarios
  tracksim params                  list every settable key with unit, default and valid range
  tracksim soils                   list the soil presets
  tracksim simulate --preset NAME [--set KEY=VALUE]... [--soil NAME] [--ground MAP.json]
                    [--t-end S] [--dt S]
                    [--out-dt S] [--integrator rk4|adaptive] [--as-printed]
                    [--out FILE] [--format csv|json]
                    [--ch2 N --ch4 N | --bytes FILE | --v M_PER_S --rho M [--table FILE]
                     | --omega WL,WR | --schedule FILE
                     | --follow WAYPOINTS.csv [--lookahead M] [--speed M_PER_S] [--table FILE]]
                                   run a preset, optionally with another input: constant channel
                                   bytes, a t,ch2,ch4 schedule, a desired speed and radius through
                                   the inverse database, sprocket speeds (rad/s), or a path
                                   of x,y waypoints followed in closed loop (pure pursuit at
                                   50 Hz through the inverse database; cross-track figures on
                                   standard error)
  tracksim characterise [--out table.csv] [--set KEY=VALUE]... [--soil NAME]
                                   sweep Ch2 x Ch4 to steady state (paper A Fig. 4) as CSV
  tracksim inverse --v M_PER_S --rho M [--table FILE] [--set KEY=VALUE]...
                                   the bytes for a speed and turning radius (rho > 0 turns right)
  tracksim fit --preset NAME --measured FILE.csv [--free KEY[,KEY...]] [--bounds KEY=LO:HI,...]
               [--time-offset MAX_S | --path-aligned] [--columns t=NAME,x=NAME,y=NAME]
               [--align as-logged|align-start|run-from-log] [--segment-by COLUMN]
               [--drive-from-log measured|commanded] [--set KEY=VALUE]... [--format json]
                                   fit parameters to a measured path (or all of a log's segments),
                                   with uncertainty; --free may be left out where the preset
                                   names its calibration
  tracksim compare --preset NAME --measured FILE.csv [--columns ...] [--align ...] [input flags]
                   [--segment-by COLUMN] [--drive-from-log measured|commanded] [--format json]
                                   the run's time- and path-aligned errors against a measured log
                                   (plain t,x,y[,psi] logs, ROS odometry exports, GPS lat/lon),
                                   or each segment's end errors with their median and mean
  tracksim sensitivity --preset NAME [--percent P] [--set KEY=VALUE]...
                                   end-point change when each parameter moves by +-P % (default 10)
  tracksim steady --preset NAME [input flags | --omega-grid LO:HI:N | --slip FILE]
                                   steady states (u, v, w, radius, slips, side slip) of the
                                   preset's input or the given one held constant (a schedule at
                                   its last row), of a grid of sprocket speeds, or of a slip
                                   table's rows with the error against it
  tracksim fit --preset NAME --slip FILE [--free KEY[,KEY...]] [--bounds ...]
               [--weights beta=1,alpha=0.1,common=1]
                                   fit parameters to a table of measured steady-state slip
  tracksim sizing [--set KEY=VALUE]...
                                   paper B's drive-motor sizing (eqs 1-7) beside its Table 2
  tracksim validate [--set KEY=VALUE]... [--soil NAME] [--format json]
                                   paper A's validation method in simulation, beside its figures
  tracksim digest                  print the golden-run digests (native vs wasm check)
  tracksim help [COMMAND]          this text, or one command's (also: tracksim COMMAND --help)

every flag at most once; a flag the command or input mode does not use is refused.
exit status: 0 success, 1 the run failed (diverged, step budget spent, output failed),
             2 bad arguments, parameters or input files";

/// The usage of one command: its blocks of [`USAGE`] (each from its `tracksim COMMAND` line to
/// the next command's), then the closing notes.
fn usage_of(command: &str) -> String {
    let head = format!("  tracksim {command}");
    let mut out = String::new();
    let mut inside = false;
    for line in USAGE.lines() {
        if line.starts_with("  tracksim ") {
            inside = line == head || line.starts_with(&format!("{head} "));
        } else if line.is_empty() {
            inside = false;
        }
        if inside {
            out.push_str(line);
            out.push('\n');
        }
    }
    let notes = USAGE.rsplit("\n\n").next().unwrap_or("");
    format!("usage:\n{out}\n{notes}\n")
}

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    match args::parse(&argv) {
        Ok(cmd) => run(cmd),
        Err(e) => {
            eprintln!("tracksim: {e}");
            ExitCode::from(2)
        }
    }
}

fn run(cmd: Command) -> ExitCode {
    match cmd {
        Command::Help(None) => emit(&None, &format!("{USAGE}\n")),
        Command::Help(Some(c)) => emit(&None, &usage_of(&c)),
        Command::Presets => {
            let mut s = String::new();
            for p in presets::PRESETS {
                s += &format!("{:<22} {}\n", p.name, p.description);
            }
            emit(&None, &s)
        }
        Command::Soils => {
            let mut s = String::new();
            for p in soil::SOIL_PRESETS {
                s += &format!("{:<12} {}\n", p.name, p.description);
            }
            emit(&None, &s)
        }
        Command::Params => {
            let d = config::Config::default();
            let mut s = format!(
                "{:<11} {:<9} {:>10}  {:<24} {:<18} description\n",
                "key", "unit", "default", "valid range", "typical"
            );
            for p in config::PARAMS {
                let t = p.typical();
                let typical = if p.flag {
                    String::from("0 or 1")
                } else {
                    format!(
                        "{}..{}{}",
                        config::num(t.lo),
                        config::num(t.hi),
                        if t.decades { " (log)" } else { "" }
                    )
                };
                s += &format!(
                    "{:<11} {:<9} {:>10}  {:<24} {:<18} {}\n",
                    p.key,
                    p.unit,
                    config::num((p.get)(&d)),
                    p.range_text(),
                    typical,
                    p.description
                );
            }
            s += "\ninput keys (the app's sliders and the page's setParam; the CLI gives the same inputs as --omega, --ch2/--ch4, --v/--rho):\n";
            for k in tracksim_core::input_keys::INPUT_KEYS {
                s += &format!(
                    "{:<11} {:<9} {:>10}  {:<24} {:<18} {}\n",
                    k.key,
                    k.unit,
                    "-",
                    k.range_text(),
                    format!("{}..{}", config::num(k.typical.0), config::num(k.typical.1)),
                    k.description
                );
            }
            s += &format!(
                "\nlimits: a run may ask for at most {:e} output samples (t_end / out_dt) and about {:e} integration steps (RK4: t_end / dt; adaptive: estimated from rtol and h_max); a run kept in memory (the app) at most {:e} samples\n",
                config::MAX_WORK,
                config::MAX_WORK,
                tracksim_core::sim::MAX_SAMPLES_IN_MEMORY
            );
            emit(&None, &s)
        }
        Command::Digest => {
            let mut s = String::new();
            for i in 0..tracksim_core::digest::GOLDEN_CASES.len() {
                match tracksim_core::digest::golden_case_digest(i) {
                    Some(d) => s += &format!("{d:#018x}\n"),
                    None => s += "run failed\n",
                }
            }
            emit(&None, &s)
        }
        Command::Simulate(a) => simulate(&a),
        Command::Characterise(a) => characterise(&a),
        Command::Inverse(a) => inverse(&a),
        Command::Validate(a) => validate(&a),
        Command::Sizing(sets) => sizing(&sets),
        Command::Fit(a, fa) => fit(&a, &fa),
        Command::Compare(a, ma) => compare(&a, &ma),
        Command::Steady(a, ma) => steady(&a, &ma),
        Command::Sensitivity(a, p) => sensitivity(&a, p),
    }
}

fn fail(e: impl core::fmt::Display, code: u8) -> ExitCode {
    eprintln!("tracksim: {e}");
    ExitCode::from(code)
}

/// A failed run: exit 2 for bad parameters or input, 1 for a run that stopped, with the flag that
/// would help.
fn sim_fail(e: tracksim_core::SimError, config: &tracksim_core::Config) -> ExitCode {
    use tracksim_core::SimError;
    match &e {
        SimError::Param(_) | SimError::Input { .. } => fail(e, 2),
        SimError::Diverged { reason, .. } => {
            let hint = if reason.contains("max_steps") {
                format!(
                    "; `--set max_steps=N` (now {:e}) lets it run longer",
                    config.run.max_steps
                )
            } else if config.run.integrator == tracksim_core::config::IntegratorKind::Rk4 {
                "; try a smaller step (--dt) or --integrator adaptive".into()
            } else {
                "; a tighter tolerance (--set rtol=...) or a larger stick band (--set v_eps=...) may help".into()
            };
            fail(format!("{e}{hint}"), 1)
        }
        _ => fail(e, 1),
    }
}

fn emit(out: &Option<String>, text: &str) -> ExitCode {
    let written = match out {
        Some(path) => std::fs::write(path, text).map_err(|e| format!("cannot write {path}: {e}")),
        None => std::io::stdout()
            .lock()
            .write_all(text.as_bytes())
            .map_err(|e| format!("cannot write to stdout: {e}")),
    };
    match written {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(e, 1),
    }
}

impl core::fmt::Display for UsageError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{}", self.0)?;
        if self.1 {
            write!(f, " (run `tracksim help` for usage)")?;
        }
        Ok(())
    }
}
