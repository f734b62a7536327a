//! `tracksim`: batch runs of the tracked-vehicle model from the command line.
//!
//! Argument parsing and formatting only; all physics lives in `tracksim-core`.

mod args;
mod output;
mod stream;

use std::{io::Write, process::ExitCode};

use args::{Command, SimulateArgs, UsageError};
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
  tracksim fit --preset NAME --measured FILE.csv --free KEY[,KEY...] [--bounds KEY=LO:HI,...]
               [--time-offset MAX_S | --path-aligned] [--columns t=NAME,x=NAME,y=NAME]
               [--align as-logged|align-start|run-from-log] [--set KEY=VALUE]... [--format json]
                                   fit parameters to a measured path, with uncertainty
  tracksim compare --preset NAME --measured FILE.csv [--columns ...] [--align ...] [input flags]
                                   the run's time- and path-aligned errors against a measured log
                                   (plain t,x,y[,psi] logs, ROS odometry exports, GPS lat/lon)
  tracksim sensitivity --preset NAME [--percent P] [--set KEY=VALUE]...
                                   end-point change when each parameter moves by +-P % (default 10)
  tracksim steady --preset NAME [input flags | --omega-grid LO:HI:N | --slip FILE]
                                   steady states (u, v, w, radius, slips, side slip) of the
                                   preset's input or the given one held constant (a schedule at
                                   its last row), of a grid of sprocket speeds, or of a slip
                                   table's rows with the error against it
  tracksim fit --preset NAME --slip FILE --free KEY[,KEY...] [--bounds ...] [--weights beta=1,alpha=0.1]
                                   fit parameters to a table of measured steady-state slip
  tracksim sizing [--set KEY=VALUE]...
                                   paper B's drive-motor sizing (eqs 1-7) beside its Table 2
  tracksim validate [--set KEY=VALUE]... [--soil NAME] [--format json]
                                   paper A's validation method in simulation, beside its figures
  tracksim digest                  print the golden-run digests (native vs wasm check)
  tracksim help                    this text

every flag at most once; a flag the command or input mode does not use is refused.
exit status: 0 success, 1 the run failed (diverged, step budget spent, output failed),
             2 bad arguments, parameters or input files";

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
        Command::Help => emit(&None, &format!("{USAGE}\n")),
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

/// The measured log placed as `--align` says, and the scenario adjusted for `run-from-log`;
/// the notes say how.
fn placed_measurement(
    sc: &mut tracksim_core::Scenario,
    m: &args::MeasuredArgs,
) -> Result<(tracksim_core::measurement::Measurement, Vec<String>), (String, u8)> {
    use tracksim_core::measurement::placement::{self, Placement};
    let meas = args::read_measured(&m.measured, &m.columns).map_err(|e| (e.to_string(), 2))?;
    let mut notes = meas.notes.clone();
    if m.placement == Placement::RunFromLog {
        let (x, y, psi, v) = placement::start_from_log(&meas).ok_or_else(|| {
            (
                "--align run-from-log: the log's first heading cannot be told (no heading column and it barely moves)".to_string(),
                2,
            )
        })?;
        for (k, val) in [("X0", x), ("Y0", y), ("psi0", psi), ("V0", v)] {
            sc.config.set(k, val).map_err(|e| (e.to_string(), 2))?;
        }
        notes.push(format!(
            "the run starts at the log's first pose and speed: X0 = {x:.4} m, Y0 = {y:.4} m, psi0 = {psi:.4} rad, V0 = {v:.4} m/s"
        ));
    }
    let p = sc.config.params.initial_pose;
    let placed = placement::place(&meas, m.placement, p).map_err(|e| (e.to_string(), 2))?;
    notes.push(format!("placement: {}", m.placement.describe()));
    Ok((placed, notes))
}

fn read_slip(path: &str) -> Result<tracksim_core::slip::SlipTable, String> {
    let text = args::read(path).map_err(|e| e.to_string())?;
    tracksim_core::slip::SlipTable::from_csv(&text)
        .map_err(|e| format!("{}: {e}", tracksim_core::text_table::quote(path)))
}

fn steady(a: &SimulateArgs, ma: &args::MeasuredArgs) -> ExitCode {
    use tracksim_core::steady::steady_state;
    let sc = match a.scenario() {
        Ok(s) => s,
        Err(e) => return fail(e, 2),
    };
    let mut pairs: Vec<[f64; 2]> = Vec::new();
    let mut table = None;
    let mut rows = Vec::new();
    if let Some((lo, hi, n)) = ma.grid {
        for i in 0..n {
            for j in 0..n {
                let f = |k: usize| lo + (hi - lo) * k as f64 / (n - 1) as f64;
                pairs.push([f(i), f(j)]);
            }
        }
    } else if let Some(p) = &ma.slip {
        match read_slip(p) {
            Ok(t) => {
                pairs = t.rows.iter().map(|r| r.omega_rad_s).collect();
                table = Some(t);
            }
            Err(e) => return fail(e, 2),
        }
    } else {
        // the scenario's own input, or the one given on the command line
        match tracksim_core::steady::steady_state_of(&sc) {
            Ok((s, notes)) => {
                for n in notes {
                    eprintln!("note: {n}");
                }
                rows.push(s);
            }
            Err(e) => return sim_fail(e, &sc.config),
        }
    }
    let mut warm = None;
    for [l, r] in pairs {
        match steady_state(&sc.config, l, r, warm) {
            Ok(s) => {
                warm = Some([s.u_m_s, s.v_m_s, s.w_rad_s]);
                rows.push(s);
            }
            Err(e) => return sim_fail(e, &sc.config),
        }
    }
    let score = match &table {
        Some(t) => match tracksim_core::slip::score(&sc.config, t) {
            Ok(s) => Some(s),
            Err(e) => return sim_fail(e, &sc.config),
        },
        None => None,
    };
    let text = match a.format() {
        args::Format::Json => {
            let doc = serde_json::json!({ "steady_states": rows, "score": score });
            serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n"
        }
        args::Format::Csv => {
            let mut s =
                String::from("w_l,w_r,u,v,w,radius,slip_l,slip_r,beta_l,beta_r,alpha,residual\n");
            for r in &rows {
                let mut line = String::new();
                for (k, v) in [
                    r.omega_rad_s[0],
                    r.omega_rad_s[1],
                    r.u_m_s,
                    r.v_m_s,
                    r.w_rad_s,
                ]
                .into_iter()
                .enumerate()
                {
                    if k > 0 {
                        line.push(',');
                    }
                    tracksim_core::sample::push_number(&mut line, v);
                }
                match r.radius_m {
                    Some(x) => {
                        line.push(',');
                        tracksim_core::sample::push_number(&mut line, x);
                    }
                    None => line.push_str(",straight"),
                }
                for v in [
                    r.slip[0],
                    r.slip[1],
                    r.beta_m_s[0],
                    r.beta_m_s[1],
                    r.alpha_rad,
                ] {
                    line.push(',');
                    tracksim_core::sample::push_number(&mut line, v);
                }
                s += &format!("{line},{:e}\n", r.residual);
            }
            if let Some(sc) = &score {
                s += &format!(
                    "# against the table: {}\n",
                    tracksim_core::slip::describe(sc)
                );
            }
            s
        }
    };
    emit(&a.out, &text)
}

fn fit(a: &SimulateArgs, fa: &args::MeasuredArgs) -> ExitCode {
    use tracksim_core::fit::{FitJob, FitOptions};
    if fa.slip.is_some() {
        return fit_slip(a, fa);
    }
    let mut sc = match a.scenario() {
        Ok(s) => s,
        Err(e) => return fail(e, 2),
    };
    let (meas, notes) = match placed_measurement(&mut sc, fa) {
        Ok(m) => m,
        Err((e, code)) => return fail(e, code),
    };
    let free = match free_params(fa, &sc.config) {
        Ok(f) => f,
        Err(e) => return fail(e, 2),
    };
    let opt = FitOptions {
        max_time_offset_s: fa.max_offset_s,
        path_aligned: fa.path_aligned,
        ..FitOptions::default()
    };
    // the first run tells how long each takes: refuse up front a fit that would take minutes
    let started = std::time::Instant::now();
    let mut job = match FitJob::new(&sc, &free, &meas.path, &opt) {
        Ok(j) => j,
        Err(e) => return sim_fail(e, &sc.config),
    };
    let r = match run_fit(
        &mut job,
        &opt,
        free.len(),
        started,
        "the fit",
        "a larger --out-dt, a shorter log or fewer --free keys make it faster",
    ) {
        Ok(r) => r,
        Err(e) => return fail(e, 2),
    };
    let text = match a.format() {
        args::Format::Json => {
            let mut doc = serde_json::to_value(&r).unwrap_or_default();
            doc["measurement"] = serde_json::json!(notes);
            serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n"
        }
        args::Format::Csv => {
            let mut s = output::fitted_table(&r);
            s += &format!(
                "{} RMS position error: {:.4} m before, {:.4} m after ({} iterations, {} runs)\n",
                if fa.path_aligned {
                    "path-aligned"
                } else {
                    "time-aligned"
                },
                r.rms_before_m,
                r.rms_after_m,
                r.iterations,
                r.simulations
            );
            for n in notes.iter().chain(&r.notes) {
                s += &format!("note: {n}\n");
            }
            s
        }
    };
    emit(&a.out, &text)
}

fn fit_slip(a: &SimulateArgs, fa: &args::MeasuredArgs) -> ExitCode {
    use tracksim_core::fit::{FitJob, FitOptions};
    let sc = match a.scenario() {
        Ok(s) => s,
        Err(e) => return fail(e, 2),
    };
    let table = match read_slip(fa.slip.as_deref().unwrap_or_default()) {
        Ok(t) => t,
        Err(e) => return fail(e, 2),
    };
    let free = match free_params(fa, &sc.config) {
        Ok(f) => f,
        Err(e) => return fail(e, 2),
    };
    let opt = FitOptions::default();
    let before = match tracksim_core::slip::score(&sc.config, &table) {
        Ok(s) => s,
        Err(e) => return sim_fail(e, &sc.config),
    };
    let started = std::time::Instant::now();
    let mut job = match FitJob::new_slip(&sc, &free, &table, &fa.weights, &opt) {
        Ok(j) => j,
        Err(e) => return sim_fail(e, &sc.config),
    };
    let r = match run_fit(
        &mut job,
        &opt,
        free.len(),
        started,
        "the slip fit",
        "fewer rows or fewer --free keys make it faster",
    ) {
        Ok(r) => r,
        Err(e) => return fail(e, 2),
    };
    let after = tracksim_core::slip::score(&job.best_scenario().config, &table).ok();
    let text = match a.format() {
        args::Format::Json => {
            let mut doc = serde_json::to_value(&r).unwrap_or_default();
            doc["score_before"] = serde_json::json!(before);
            doc["score_after"] = serde_json::json!(after);
            serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n"
        }
        args::Format::Csv => {
            let mut s = output::fitted_table(&r);
            s += &format!("before: {}\n", tracksim_core::slip::describe(&before));
            if let Some(after) = &after {
                s += &format!("after:  {}\n", tracksim_core::slip::describe(after));
            }
            s += &format!(
                "weighted RMS residual per row {:.5} -> {:.5} m/s ({} iterations, {} solves of the table)\n",
                r.rms_before_m, r.rms_after_m, r.iterations, r.simulations
            );
            for n in &r.notes {
                s += &format!("note: {n}\n");
            }
            s
        }
    };
    emit(&a.out, &text)
}

/// The free keys of `--free`, each with its default bounds ([`FreeParam::around`]) unless
/// `--bounds` gives them.
fn free_params(
    fa: &args::MeasuredArgs,
    config: &tracksim_core::Config,
) -> Result<Vec<tracksim_core::fit::FreeParam>, String> {
    fa.free
        .iter()
        .map(|key| {
            let mut f = tracksim_core::fit::FreeParam::around(key, config)
                .ok_or_else(|| format!("unknown parameter `{key}`"))?;
            if let Some(b) = fa.bounds.iter().find(|b| &b.0 == key) {
                f.lo = b.1;
                f.hi = b.2;
            }
            Ok(f)
        })
        .collect()
}

/// Run a fit whose starting point took `started.elapsed()` to evaluate: refused up front when
/// its runs would take over [`MAX_STUDY_S`] (the error says so with `hint`), progress on stderr
/// otherwise.
fn run_fit(
    job: &mut tracksim_core::fit::FitJob,
    opt: &tracksim_core::fit::FitOptions,
    free: usize,
    started: std::time::Instant,
    what: &'static str,
    hint: &str,
) -> Result<tracksim_core::fit::FitResult, String> {
    let per_run = started.elapsed().as_secs_f64();
    let runs = opt.starts * opt.iterations * (free + 2);
    let estimate = per_run * runs as f64;
    if estimate > MAX_STUDY_S {
        return Err(format!(
            "{what} could take about {:.0} min ({runs} runs of {per_run:.2} s each); {hint}",
            estimate / 60.0
        ));
    }
    let mut progress = output::Progress::new(what);
    while !job.step() {
        progress.now(job.progress());
    }
    progress.done();
    Ok(job.result())
}

/// A study (fit) estimated to take longer than this is refused up front, in s.
const MAX_STUDY_S: f64 = 300.0;

fn compare(a: &SimulateArgs, ma: &args::MeasuredArgs) -> ExitCode {
    let mut sc = match a.scenario() {
        Ok(s) => s,
        Err(e) => return fail(e, 2),
    };
    let (meas, notes) = match placed_measurement(&mut sc, ma) {
        Ok(m) => m,
        Err((e, code)) => return fail(e, code),
    };
    let run = match sc.simulate() {
        Ok(r) => r,
        Err(e) => return sim_fail(e, &sc.config),
    };
    let e = tracksim_core::metrics::trajectory_error(&run.path(), &meas.path);
    let text = match a.format() {
        args::Format::Json => {
            let doc = serde_json::json!({ "trajectory": e, "notes": notes });
            serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n"
        }
        args::Format::Csv => {
            let mut s = String::new();
            match e {
                Some(e) => {
                    let pct = |p: Option<f64>| match p {
                        Some(p) => format!("{p:.2} % of the log's {:.3} m extent", e.extent_m),
                        None => "the log has no extent for a percentage".into(),
                    };
                    s += &format!(
                        "time-aligned RMS position error: {:.4} m ({}, {} points)\n",
                        e.rms_m,
                        pct(e.rms_percent),
                        e.points
                    );
                    s += &format!(
                        "path-aligned RMS position error: {:.4} m ({})\n",
                        e.path_rms_m,
                        pct(e.path_rms_percent)
                    );
                }
                None => {
                    s += "no error figures: no measured time falls inside the run (raise --t-end) or the log has no extent\n"
                }
            }
            for n in &notes {
                s += &format!("note: {n}\n");
            }
            s
        }
    };
    emit(&a.out, &text)
}

fn sensitivity(a: &SimulateArgs, percent: f64) -> ExitCode {
    let sc = match a.scenario() {
        Ok(s) => s,
        Err(e) => return fail(e, 2),
    };
    let keys = tracksim_core::fit::SENSITIVITY_KEYS;
    match tracksim_core::fit::sensitivity(&sc, &keys, percent) {
        Ok(rows) => {
            let mut s = format!("end-point change for -{percent} % / +{percent} % of each parameter (largest first)\n");
            s += &format!("{:<6} {:>12} {:>12}\n", "key", "minus (m)", "plus (m)");
            for r in rows {
                s += &format!("{:<6} {:>12.5} {:>12.5}\n", r.key, r.minus_m, r.plus_m);
            }
            emit(&a.out, &s)
        }
        Err(e) => sim_fail(e, &sc.config),
    }
}

fn sizing(sets: &[(String, f64)]) -> ExitCode {
    use tracksim_core::sizing::{size, SizingInputs, SIZING_KEYS};
    let mut inputs = SizingInputs::default();
    for (k, v) in sets {
        if let Err(e) = inputs.set(k, *v) {
            return fail(e, 2);
        }
    }
    let mut s = String::from(
        "inputs (paper B Table 1 and model.md section 5; `not in paper B` = our assumption):\n",
    );
    for (k, unit, what) in SIZING_KEYS {
        s += &format!(
            "  {k:<10} {:>12} {unit:<6} {what}\n",
            inputs
                .get(k)
                .map(tracksim_core::config::num)
                .unwrap_or_default()
        );
    }
    s += &format!(
        "\n{:<46} {:>12} {:>10} {:>8}  unit\n",
        "result", "tracksim", "paper B", "ratio"
    );
    for r in size(&inputs).rows() {
        if !r.ours.is_finite() {
            return fail(
                format!("sizing: {} cannot be computed from these inputs", r.name),
                2,
            );
        }
        match r.paper {
            Some(p) => {
                s += &format!(
                    "{:<46} {:>12.4} {:>10.2} {:>8.3}  {}\n",
                    r.name,
                    r.ours,
                    p,
                    r.ours / p,
                    r.unit
                )
            }
            None => {
                s += &format!(
                    "{:<46} {:>12.4} {:>10} {:>8}  {}\n",
                    r.name, r.ours, "", "", r.unit
                )
            }
        }
    }
    emit(&None, &s)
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

fn characterise(a: &SimulateArgs) -> ExitCode {
    let sc = match a.scenario() {
        Ok(s) => s,
        Err(e) => return fail(e, 2),
    };
    let mut progress = output::Progress::new("characterisation");
    let t = tracksim_core::controller::characterise::characterise_with(
        &sc.config,
        &tracksim_core::controller::Sweep::default(),
        &mut |f| progress.now(f),
    );
    progress.done();
    match t {
        Ok(t) => emit(&a.out, &t.to_csv()),
        Err(e) => sim_fail(e, &sc.config),
    }
}

fn inverse(a: &SimulateArgs) -> ExitCode {
    let sc = match a.scenario() {
        Ok(s) => s,
        Err(e) => return fail(e, 2),
    };
    let tracksim_core::scenario::Input::Target(t) = &sc.input else {
        return fail("inverse needs --v and --rho", 2);
    };
    let table = match &t.table {
        Some(t) => t.clone(),
        None => match tracksim_core::controller::characterise(
            &sc.config,
            &tracksim_core::controller::Sweep::default(),
        ) {
            Ok(t) => t,
            Err(e) => return sim_fail(e, &sc.config),
        },
    };
    let r = tracksim_core::controller::InverseDatabase::new(&table).lookup(t.speed_m_s, t.radius_m);
    println!("ch2 = {:.2} (byte {})", r.ch2, r.ch2.round());
    println!("ch4 = {:.2} (byte {})", r.ch4, r.ch4.round());
    if r.clamped {
        println!(
            "clamped: yes, the request is outside the table; the nearest point it covers is V = {:.4} m/s, rho = {:.4} m",
            r.speed_m_s, r.radius_m
        );
    } else {
        println!("clamped: no");
    }
    ExitCode::SUCCESS
}

fn validate(a: &SimulateArgs) -> ExitCode {
    let sc = match a.scenario() {
        Ok(s) => s,
        Err(e) => return fail(e, 2),
    };
    let mut progress = output::Progress::new("validation");
    let v = tracksim_core::validation::validate_with(&sc.config, &mut |f| progress.now(f));
    progress.done();
    let v = match v {
        Ok(v) => v,
        Err(e) => return sim_fail(e, &sc.config),
    };
    let text = match a.format() {
        args::Format::Json => {
            let doc = serde_json::json!({ "rows": v.rows, "manoeuvre_bytes": v.manoeuvre_bytes });
            serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n"
        }
        args::Format::Csv => output::validation_table(&v),
    };
    emit(&a.out, &text)
}

fn simulate(a: &SimulateArgs) -> ExitCode {
    let scenario = match a.scenario() {
        Ok(s) => s,
        Err(e) => {
            eprintln!("tracksim: {e}");
            return ExitCode::from(2);
        }
    };
    if let Some(args::InputOverride::Follow(path)) = &a.input {
        return follow(a, &scenario, path);
    }
    // the destination first: an unwritable --out is refused before any work
    let (dest, mut sink) = match stream::Destination::open(&a.out) {
        Ok(d) => d,
        Err(e) => return fail(e, 2),
    };
    let mut sim = match scenario.start() {
        Ok(s) => s,
        Err(e) => {
            dest.abandon(0);
            return sim_fail(e, &scenario.config);
        }
    };
    for n in sim.notes() {
        eprintln!("tracksim: note: {n}");
    }
    let columns = sim.columns();
    let head = match a.format() {
        args::Format::Csv => columns.join(",") + "\n",
        args::Format::Json => output::json_head(&a.preset, &scenario, &columns, sim.notes()),
    };
    if let Err(e) = sink.write_all(head.as_bytes()) {
        dest.abandon(0);
        return fail(format!("cannot write: {e}"), 1);
    }
    let style = match a.format() {
        args::Format::Csv => stream::RowStyle::Csv,
        args::Format::Json => stream::RowStyle::Json,
    };
    let mut writer = stream::RowWriter::start(sink, columns.len(), style);
    let n_extra = sim.extra_columns().len();
    let t_end = scenario.config.run.t_end_s;
    let mut progress = output::Progress::new("the run");
    let mut row = Vec::with_capacity(columns.len());
    let result = sim.advance_with(f64::INFINITY, &mut |smp| {
        row.clear();
        row.extend_from_slice(&smp.values());
        row.extend_from_slice(&smp.extra[..n_extra]);
        progress.update(smp.t / t_end);
        writer
            .push(&row)
            .map_err(|what| tracksim_core::SimError::Output { what })
    });
    progress.done();
    let rows = writer.rows;
    if let Err(e) = result {
        let _ = writer.finish();
        eprintln!("tracksim: {}", dest.abandon(rows));
        return sim_fail(e, &scenario.config);
    }
    let tail = match a.format() {
        args::Format::Csv => String::new(),
        args::Format::Json => output::json_tail(&sim.stats()),
    };
    let finished = writer.finish().and_then(|mut w| {
        w.write_all(tail.as_bytes())
            .and_then(|_| w.flush())
            .map_err(|e| format!("cannot write: {e}"))
    });
    if let Err(e) = finished.and_then(|_| dest.commit()) {
        eprintln!("tracksim: {}", dest.abandon(rows));
        return fail(e, 1);
    }
    ExitCode::SUCCESS
}

/// `simulate --follow FILE`: the path follower's run, its rows written as a run's are, the
/// cross-track figures on standard error (and in the JSON notes).
fn follow(a: &SimulateArgs, scenario: &tracksim_core::Scenario, path: &str) -> ExitCode {
    use tracksim_core::follower::{follow, FollowerSettings, Waypoints};
    let waypoints = match args::read(path).map_err(|e| e.to_string()).and_then(|t| {
        Waypoints::from_csv(&t)
            .map_err(|e| format!("{}: {e}", tracksim_core::text_table::quote(path)))
    }) {
        Ok(w) => w,
        Err(e) => return fail(e, 2),
    };
    let mut settings = FollowerSettings::default();
    if let Some(l) = a.lookahead {
        settings.lookahead_m = l;
    }
    if let Some(v) = a.speed {
        settings.speed_m_s = v;
    }
    if let Err(e) = settings.check() {
        return fail(e.to_string(), 2);
    }
    let (dest, mut sink) = match stream::Destination::open(&a.out) {
        Ok(d) => d,
        Err(e) => return fail(e, 2),
    };
    let table = match &a.table {
        Some(p) => match args::read_table(p) {
            Ok(t) => t,
            Err(e) => return fail(e.to_string(), 2),
        },
        None => match tracksim_core::controller::characterise(
            &scenario.config,
            &tracksim_core::controller::Sweep::default(),
        ) {
            Ok(t) => t,
            Err(e) => return sim_fail(e, &scenario.config),
        },
    };
    let f = match follow(&scenario.config, &table, &waypoints, &settings) {
        Ok(f) => f,
        Err(e) => {
            dest.abandon(0);
            return sim_fail(e, &scenario.config);
        }
    };
    let mut notes = vec![format!(
        "path follower (pure pursuit, look-ahead {} m, {} m/s, {} Hz, through the inverse database): cross-track error RMS {:.4} m, max {:.4} m; end {:.4} m from the last waypoint{}",
        settings.lookahead_m,
        settings.speed_m_s,
        settings.rate_hz,
        f.rms_cross_track_m,
        f.max_cross_track_m,
        f.end_gap_m,
        if f.reached_end { "" } else { " (the path was not finished)" }
    )];
    notes.extend(f.notes.iter().cloned());
    for n in &notes {
        eprintln!("tracksim: note: {n}");
    }
    let columns = f.run.columns();
    let head = match a.format() {
        args::Format::Csv => columns.join(",") + "\n",
        args::Format::Json => output::json_head(&a.preset, scenario, &columns, &notes),
    };
    if let Err(e) = sink.write_all(head.as_bytes()) {
        dest.abandon(0);
        return fail(format!("cannot write: {e}"), 1);
    }
    // the rows as a streamed run writes them
    let style = match a.format() {
        args::Format::Csv => stream::RowStyle::Csv,
        args::Format::Json => stream::RowStyle::Json,
    };
    let mut writer = stream::RowWriter::start(sink, columns.len(), style);
    let mut row = Vec::with_capacity(columns.len());
    for smp in &f.run.samples {
        row.clear();
        f.run.row_into(smp, &mut row);
        if let Err(e) = writer.push(&row) {
            let rows = writer.rows;
            let _ = writer.finish();
            eprintln!("tracksim: {}", dest.abandon(rows));
            return fail(e, 1);
        }
    }
    let rows = writer.rows;
    let tail = match a.format() {
        args::Format::Csv => String::new(),
        args::Format::Json => output::json_tail(&f.run.stats),
    };
    let finished = writer.finish().and_then(|mut w| {
        w.write_all(tail.as_bytes())
            .and_then(|_| w.flush())
            .map_err(|e| format!("cannot write: {e}"))
    });
    if let Err(e) = finished.and_then(|_| dest.commit()) {
        eprintln!("tracksim: {}", dest.abandon(rows));
        return fail(e, 1);
    }
    ExitCode::SUCCESS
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
