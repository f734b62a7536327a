//! `fit` and `compare` on runs made from a log ([`tracksim_core::log_run`]): with `--segment-by`
//! every segment is its own run; with `--drive-from-log` alone the whole log is one. Each run is
//! started as `--align` says and driven as `--drive-from-log` says; the runs are spread over all
//! cores; the figures are per segment with their summary.

use super::fit::run_fit;
use crate::*;
use tracksim_core::{
    fit::{FitJob, FitOptions},
    log_run::LogRuns,
    segment_errors::{summarise, SegmentErrors, SegmentSummary},
};

/// Whether the measured arguments ask for runs made from the log.
pub(crate) fn wanted(m: &args::MeasuredArgs) -> bool {
    m.runs_from_log()
}

/// The runs of the log (`--segment-by`'s segments, or the whole log as one), started and driven
/// as `--align` and `--drive-from-log` say, else as the core's defaults choose (an input flag
/// asks for the scenario's input).
fn log_runs(
    a: &SimulateArgs,
    sc: &tracksim_core::Scenario,
    m: &args::MeasuredArgs,
) -> Result<LogRuns, String> {
    let drive = tracksim_core::log_run::DriveFromLog::asked(m.drive_from_log, a.input.is_some());
    let segments = match &m.segment_by {
        Some(col) => {
            let text = args::read(&m.measured).map_err(|e| e.to_string())?;
            tracksim_core::measurement::segments::read_segments(&text, &m.columns, col)
                .map_err(|e| format!("{}: {e}", tracksim_core::text_table::quote(&m.measured)))?
        }
        None => {
            let meas = args::read_measured(&m.measured, &m.columns).map_err(|e| e.to_string())?;
            return LogRuns::whole(sc, meas, m.placement, drive);
        }
    };
    LogRuns::new(sc, segments, m.segment_by.as_deref(), m.placement, drive)
}

fn num_or_dash(v: Option<f64>) -> String {
    v.map_or_else(|| "-".into(), |v| format!("{v:.4}"))
}

/// The text table of the figures and their summary.
fn figures_text(rows: &[SegmentErrors], summary: &Option<SegmentSummary>) -> String {
    let mut s = format!(
        "{:<12} {:>12} {:>18} {:>10} {:>7}\n",
        "id", "end_error_m", "end_yaw_error_rad", "rms_m", "points"
    );
    for r in rows {
        s += &format!(
            "{:<12} {:>12.4} {:>18} {:>10.4} {:>7}\n",
            r.id,
            r.end_error_m,
            num_or_dash(r.end_yaw_error_rad),
            r.rms_m,
            r.points
        );
    }
    let single = rows.iter().filter(|r| r.points < 2).count();
    if single > 0 {
        s += &format!(
            "{} compared at a single sample (nothing predicted) left out of the summary\n",
            tracksim_core::text_table::count(single, "segment")
        );
    }
    if let Some(sm) = summary {
        s += &format!(
            "summary over {}: end error median {:.4} m, mean {:.4} m; end heading error median {}, mean {} rad; RMS median {:.4} m, mean {:.4} m\n",
            tracksim_core::text_table::count(sm.segments, "segment"),
            sm.end_error_m.median,
            sm.end_error_m.mean,
            num_or_dash(sm.end_yaw_error_rad.map(|y| y.median)),
            num_or_dash(sm.end_yaw_error_rad.map(|y| y.mean)),
            sm.rms_m.median,
            sm.rms_m.mean
        );
    }
    s
}

/// `compare` on runs made from the log.
pub(crate) fn compare(a: &SimulateArgs, m: &args::MeasuredArgs) -> ExitCode {
    let sc = match a.scenario() {
        Ok(s) => s,
        Err(e) => return fail(e, 2),
    };
    let runs = match log_runs(a, &sc, m) {
        Ok(r) => r,
        Err(e) => return fail(e, 2),
    };
    let notes = &runs.notes;
    let rows = match runs.figures() {
        Ok(r) => r,
        Err(e) => return fail(e, 1),
    };
    let summary = summarise(&rows);
    let text = match a.format() {
        args::Format::Json => {
            let doc = serde_json::json!({ "segments": rows, "summary": summary, "notes": notes });
            serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n"
        }
        args::Format::Csv => {
            let mut s = figures_text(&rows, &summary);
            for n in notes {
                s += &format!("note: {n}\n");
            }
            s
        }
    };
    emit(&a.out, &text)
}

/// `fit` over runs made from the log: the free keys (`--free`, else the preset's calibration for
/// this drive), one fit over all runs, then every run's figures with the fitted values.
pub(crate) fn fit(a: &SimulateArgs, m: &args::MeasuredArgs) -> ExitCode {
    let sc = match a.scenario() {
        Ok(s) => s,
        Err(e) => return fail(e, 2),
    };
    let runs = match log_runs(a, &sc, m) {
        Ok(r) => r,
        Err(e) => return fail(e, 2),
    };
    let mut notes = runs.notes.clone();
    let free = match super::fit::free_params(a, m, &sc.config, runs.drive) {
        Ok((f, note)) => {
            notes.extend(note);
            f
        }
        Err(e) => return fail(e, 2),
    };
    let before = runs.figures().ok().and_then(|r| summarise(&r));
    let segment_runs = runs.segment_runs();
    let opt = FitOptions::for_segments();
    let started = std::time::Instant::now();
    let mut job = match FitJob::new_segments(segment_runs, &free, &opt) {
        Ok(j) => j,
        Err(e) => return sim_fail(e, &sc.config),
    };
    let r = match run_fit(
        &mut job,
        &opt,
        free.len(),
        started,
        "the fit over the segments",
        "fewer segments or fewer --free keys make it faster",
    ) {
        Ok(r) => r,
        Err(e) => return fail(e, 2),
    };
    // every run again with the fitted values
    let values: Vec<(String, f64)> = r.params.iter().map(|p| (p.key.clone(), p.value)).collect();
    let rows = runs
        .with_values(&values)
        .and_then(|f| f.figures())
        .unwrap_or_default();
    let after = summarise(&rows);
    let text = match a.format() {
        args::Format::Json => {
            let mut doc = serde_json::to_value(&r).unwrap_or_default();
            doc["summary_before"] = serde_json::json!(before);
            doc["summary"] = serde_json::json!(after);
            doc["segments"] = serde_json::json!(rows);
            doc["notes_of_runs"] = serde_json::json!(notes);
            serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n"
        }
        args::Format::Csv => {
            let mut s = output::fitted_table(&r);
            s += &format!(
                "RMS residual per sample over {}: {:.4} m before, {:.4} m after ({} iterations, {} runs)\n",
                tracksim_core::text_table::count(runs.runs.len(), "segment"),
                r.rms_before_m,
                r.rms_after_m,
                r.iterations,
                r.simulations
            );
            let med = |s: &Option<SegmentSummary>| match s {
                Some(s) => format!(
                    "{:.4} m, {} rad",
                    s.end_error_m.median,
                    num_or_dash(s.end_yaw_error_rad.map(|y| y.median))
                ),
                None => "n/a".into(),
            };
            s += &format!(
                "median end error: {} before, {} after\n",
                med(&before),
                med(&after)
            );
            for n in notes.iter().chain(&r.notes) {
                s += &format!("note: {n}\n");
            }
            s
        }
    };
    emit(&a.out, &text)
}
