//! `tracksim`: batch runs of the tracked-vehicle model from the command line.
//!
//! Argument parsing and formatting only; all physics lives in `tracksim-core`.

mod args;
mod output;

use std::{io::Write, process::ExitCode};

use args::{Command, SimulateArgs, UsageError};
use tracksim_core::{config, presets, soil};

const USAGE: &str = "\
tracksim: simulate a tracked vehicle on soil (3-DOF model after paper A)

usage:
  tracksim presets                 list the preset scenarios
  tracksim params                  list every settable key with unit, default and valid range
  tracksim soils                   list the soil presets
  tracksim simulate --preset NAME [--set KEY=VALUE]... [--soil NAME] [--t-end S] [--dt S]
                    [--out-dt S] [--integrator rk4|adaptive] [--as-printed]
                    [--out FILE] [--format csv|json]
  tracksim digest                  print the golden-run digests (native vs wasm check)
  tracksim help                    this text

exit status: 0 success, 1 the run failed (diverged), 2 bad arguments or parameters";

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
        Command::Help => {
            println!("{USAGE}");
            ExitCode::SUCCESS
        }
        Command::Presets => {
            for p in presets::PRESETS {
                println!("{:<22} {}", p.name, p.description);
            }
            ExitCode::SUCCESS
        }
        Command::Soils => {
            for s in soil::SOIL_PRESETS {
                println!("{:<12} {}", s.name, s.description);
            }
            ExitCode::SUCCESS
        }
        Command::Params => {
            let d = config::Config::default();
            println!(
                "{:<11} {:<7} {:>10}  {:<24} description",
                "key", "unit", "default", "valid range"
            );
            for s in config::PARAMS {
                println!(
                    "{:<11} {:<7} {:>10}  {:<24} {}",
                    s.key,
                    s.unit,
                    (s.get)(&d),
                    s.range_text(),
                    s.description
                );
            }
            ExitCode::SUCCESS
        }
        Command::Digest => {
            for i in 0..tracksim_core::digest::GOLDEN_CASES.len() {
                match tracksim_core::digest::golden_case_digest(i) {
                    Some(d) => println!("{d:#018x}"),
                    None => println!("run failed"),
                }
            }
            ExitCode::SUCCESS
        }
        Command::Simulate(a) => simulate(&a),
    }
}

fn simulate(a: &SimulateArgs) -> ExitCode {
    let scenario = match a.scenario() {
        Ok(s) => s,
        Err(e) => {
            eprintln!("tracksim: {e}");
            return ExitCode::from(2);
        }
    };
    let run = match scenario.simulate() {
        Ok(r) => r,
        Err(tracksim_core::SimError::Param(e)) => {
            eprintln!("tracksim: {e}");
            return ExitCode::from(2);
        }
        Err(e) => {
            eprintln!("tracksim: {e}");
            return ExitCode::from(1);
        }
    };
    let text = match a.format {
        args::Format::Csv => output::csv(&run),
        args::Format::Json => output::json(&a.preset, &scenario, &run),
    };
    let written = match &a.out {
        Some(path) => std::fs::write(path, text).map_err(|e| format!("cannot write {path}: {e}")),
        None => std::io::stdout()
            .lock()
            .write_all(text.as_bytes())
            .map_err(|e| format!("cannot write to stdout: {e}")),
    };
    match written {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("tracksim: {e}");
            ExitCode::from(1)
        }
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
