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
        Command::Help(c) => emit(&None, &args::help(c.as_deref())),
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
            s += &input_key_rows(tracksim_core::input_keys::INPUT_KEYS);
            s += "\nstudy settings (the CLI's --lookahead, --speed and --percent; the app's sliders):\n";
            s += &input_key_rows(tracksim_core::input_keys::STUDY_KEYS);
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

/// The rows of `tracksim params` for input keys or study settings (no default of their own).
fn input_key_rows(keys: &[tracksim_core::input_keys::InputKey]) -> String {
    let mut s = String::new();
    for k in keys {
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
    s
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
