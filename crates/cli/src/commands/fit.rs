//! `tracksim fit` (to a measured path) and `tracksim fit --slip` (to a slip table): the free keys, their bounds, the fit with progress and its report.

use super::{
    measured_input::{placed_measurement, read_slip},
    MAX_STUDY_S,
};
use crate::*;

pub(crate) fn fit(a: &SimulateArgs, fa: &args::MeasuredArgs) -> ExitCode {
    use tracksim_core::fit::{FitJob, FitOptions};
    if fa.slip.is_some() {
        return fit_slip(a, fa);
    }
    if super::log_runs::wanted(fa) {
        return super::log_runs::fit(a, fa);
    }
    let mut sc = match a.scenario() {
        Ok(s) => s,
        Err(e) => return fail(e, 2),
    };
    let (meas, notes) = match placed_measurement(&mut sc, fa) {
        Ok(m) => m,
        Err((e, code)) => return fail(e, code),
    };
    let (free, free_note) = match free_params(
        a,
        fa,
        &sc.config,
        tracksim_core::log_run::DriveFromLog::Scenario,
    ) {
        Ok(f) => f,
        Err(e) => return fail(e, 2),
    };
    let notes: Vec<String> = notes.into_iter().chain(free_note).collect();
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

pub(crate) fn fit_slip(a: &SimulateArgs, fa: &args::MeasuredArgs) -> ExitCode {
    use tracksim_core::fit::{FitJob, FitOptions};
    let sc = match a.scenario() {
        Ok(s) => s,
        Err(e) => return fail(e, 2),
    };
    let table = match read_slip(fa.slip.as_deref().unwrap_or_default(), &sc.config) {
        Ok(t) => t,
        Err(e) => return fail(e, 2),
    };
    let (free, free_note) = match free_params(
        a,
        fa,
        &sc.config,
        tracksim_core::log_run::DriveFromLog::Scenario,
    ) {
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
            for n in free_note.iter().chain(&r.notes) {
                s += &format!("note: {n}\n");
            }
            s
        }
    };
    emit(&a.out, &text)
}

/// The free keys of `--free` (or the preset's calibration for runs driven as `drive` says,
/// where `--free` is left out), as the core's [`free_keys`](tracksim_core::log_run::free_keys)
/// resolves them; the note says where they came from.
pub(crate) fn free_params(
    a: &SimulateArgs,
    fa: &args::MeasuredArgs,
    config: &tracksim_core::Config,
    drive: tracksim_core::log_run::DriveFromLog,
) -> Result<(Vec<tracksim_core::fit::FreeParam>, Option<String>), String> {
    tracksim_core::log_run::free_keys(
        &fa.free,
        &fa.bounds,
        config,
        tracksim_core::presets::find(&a.preset),
        drive,
    )
}

/// Run a fit whose starting point took `started.elapsed()` to evaluate: refused up front when
/// its runs would take over [`MAX_STUDY_S`] (the error says so with `hint`), progress on stderr
/// otherwise.
pub(crate) fn run_fit(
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
