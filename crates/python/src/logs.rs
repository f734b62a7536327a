//! Measured logs: comparing the model with them, predicting their runs and fitting to them.

use pyo3::{prelude::*, types::PyBytes};
use serde_json::{json, Map, Value};
use tracksim_core::{
    fit::{FitJob, FitOptions},
    log_run::{free_keys, DriveFromLog, LogRun, LogRuns},
    measurement::{columns::ColumnChoice, placement::Placement, segments::read_segments},
    presets,
    segment_errors::summarise,
    Run, Scenario,
};

use crate::{
    err,
    request::{input_of, parse, rows, scenario},
    to_python, PyRun,
};

/// The measured-log options of a fit or a comparison.
struct LogOptions {
    columns: ColumnChoice,
    /// `align`; `None`: the core's default ([`tracksim_core::log_run::run_defaults`]).
    placement: Option<Placement>,
    segment_by: Option<String>,
    /// `drive_from_log`; `None`: the core's default (an input given asks for the scenario's).
    drive: Option<DriveFromLog>,
}

impl LogOptions {
    /// Whether the runs are made from the log: segmented, or driven by its speeds.
    fn runs_from_log(&self) -> bool {
        self.segment_by.is_some() || self.drive.is_some_and(|d| d != DriveFromLog::Scenario)
    }
}

fn log_options(req: &Map<String, Value>) -> Result<LogOptions, String> {
    let text = |k: &str| req.get(k).and_then(Value::as_str);
    let columns = match text("columns") {
        Some(c) => ColumnChoice::parse(c).map_err(|e| format!("columns: {e}"))?,
        None => ColumnChoice::default(),
    };
    let placement = match text("align") {
        Some(a) => Some(Placement::parse(a).map_err(|e| format!("align: {e}"))?),
        None => None,
    };
    let named = match text("drive_from_log") {
        Some(d) => Some(DriveFromLog::parse(d).map_err(|e| format!("drive_from_log: {e}"))?),
        None => None,
    };
    let drive = DriveFromLog::asked(named, input_of(req)?.is_some());
    Ok(LogOptions {
        columns,
        placement,
        segment_by: text("segment_by").map(String::from),
        drive,
    })
}

/// The log's runs (segmented, or the whole log driven from itself).
fn log_runs(sc: &Scenario, o: &LogOptions, text: &str) -> Result<LogRuns, String> {
    match &o.segment_by {
        Some(col) => {
            let segs = read_segments(text, &o.columns, col).map_err(|e| e.to_string())?;
            LogRuns::new(sc, segs, Some(col), o.placement, o.drive)
        }
        None => {
            let m =
                tracksim_core::measurement::read(text, &o.columns).map_err(|e| e.to_string())?;
            LogRuns::whole(sc, m, o.placement, o.drive)
        }
    }
}

/// The whole log as one run of the scenario's own input, placed as `align` says (as logged
/// where it says nothing).
fn whole_log_run(sc: &Scenario, o: &LogOptions, text: &str) -> Result<LogRun, String> {
    let m = tracksim_core::measurement::read(text, &o.columns).map_err(|e| e.to_string())?;
    LogRun::new(
        sc,
        &m,
        o.placement.unwrap_or_default(),
        DriveFromLog::Scenario,
        false,
    )
}

/// `(key, lo, hi)` of every bound given.
type Bounds = Vec<(String, f64, f64)>;

pub(crate) fn free_and_bounds(req: &Map<String, Value>) -> Result<(Vec<String>, Bounds), String> {
    let free: Vec<String> = match req.get("free").filter(|v| !v.is_null()) {
        Some(Value::Array(a)) => a
            .iter()
            .map(|k| {
                k.as_str()
                    .map(String::from)
                    .ok_or_else(|| format!("free: `{k}` is not a key name"))
            })
            .collect::<Result<_, _>>()?,
        Some(Value::String(s)) => s.split(',').map(|k| k.trim().to_string()).collect(),
        Some(v) => return Err(format!("free: expected a list of keys, got {v}")),
        None => Vec::new(),
    };
    let mut bounds = Vec::new();
    if let Some(b) = req.get("bounds").filter(|v| !v.is_null()) {
        let b = b
            .as_object()
            .ok_or("bounds: expected a dict of key: (lo, hi)")?;
        for (k, v) in b {
            let r = rows(&json!([v]), &format!("bounds {k}"), 2)?;
            // their ranges and order are checked by the fit (`fit::FitJob`), as the tool's are
            bounds.push((k.clone(), r[0][0], r[0][1]));
        }
    }
    Ok((free, bounds))
}

/// `compare(request, measured_text)`: the figures of the runs against the log (per segment with
/// their summary when segmented or driven from the log, else the time- and path-aligned errors).
#[pyfunction]
pub(crate) fn compare(py: Python<'_>, request: &str, measured: &str) -> PyResult<String> {
    let req = parse(request).map_err(err)?;
    let sc = scenario(&req).map_err(err)?;
    let o = log_options(&req).map_err(err)?;
    py.detach(|| {
        if o.runs_from_log() {
            let runs = log_runs(&sc, &o, measured)?;
            let rows = runs.figures()?;
            let summary = summarise(&rows);
            return Ok(
                json!({"segments": rows, "summary": summary, "notes": runs.notes}).to_string(),
            );
        }
        let lr = whole_log_run(&sc, &o, measured)?;
        let run = lr.scenario.simulate().map_err(|e| e.to_string())?;
        let e = tracksim_core::metrics::trajectory_error(&run.path(), &lr.measurement.path);
        Ok(json!({"trajectory": e, "notes": lr.notes}).to_string())
    })
    .map_err(|e: String| err(e))
}

/// One segment's prediction: its id, its run, the log's samples it is compared with and whether
/// they include the heading.
type Predicted = (String, PyRun, Py<PyBytes>, bool);

/// `predict(request, measured_text)`: every run made from the log (as `compare` makes them), with
/// the log's samples as compared (`t, x, y` and the heading where it has one, column after
/// column as little-endian f64 bytes).
#[pyfunction]
pub(crate) fn predict(py: Python<'_>, request: &str, measured: &str) -> PyResult<Vec<Predicted>> {
    let req = parse(request).map_err(err)?;
    let sc = scenario(&req).map_err(err)?;
    let o = log_options(&req).map_err(err)?;
    let parts: Vec<(String, Run, Vec<u8>, bool)> = py
        .detach(|| {
            let runs = log_runs(&sc, &o, measured)?;
            tracksim_core::parallel::map(&runs.runs, |(id, lr)| {
                let run = lr
                    .scenario
                    .simulate()
                    .map_err(|e| format!("segment `{id}`: {e}"))?;
                let m = &lr.measurement;
                let mut cols: Vec<f64> = Vec::with_capacity(4 * m.path.len());
                for j in 0..3 {
                    cols.extend(m.path.iter().map(|p| p[j]));
                }
                if let Some(psi) = &m.psi {
                    cols.extend_from_slice(psi);
                }
                let bytes: Vec<u8> = cols.iter().flat_map(|v| v.to_le_bytes()).collect();
                Ok((id.clone(), run, bytes, m.psi.is_some()))
            })
            .into_iter()
            .collect::<Result<Vec<_>, String>>()
        })
        .map_err(err)?;
    parts
        .into_iter()
        .map(|(id, run, m, psi)| Ok((id, to_python(py, &run)?, PyBytes::new(py, &m).unbind(), psi)))
        .collect()
}

fn run_job(mut job: FitJob) -> tracksim_core::fit::FitResult {
    while !job.step() {}
    job.result()
}

/// `fit(request, measured_text)`: calibrate the free keys to the log (one fit over all segments
/// when segmented or driven from the log).
#[pyfunction]
pub(crate) fn fit(py: Python<'_>, request: &str, measured: &str) -> PyResult<String> {
    let req = parse(request).map_err(err)?;
    let sc = scenario(&req).map_err(err)?;
    let o = log_options(&req).map_err(err)?;
    let (keys, bounds) = free_and_bounds(&req).map_err(err)?;
    let preset = req
        .get("preset")
        .and_then(Value::as_str)
        .and_then(presets::find);
    let time_offset = req.get("time_offset").and_then(Value::as_f64);
    let path_aligned = req
        .get("path_aligned")
        .and_then(Value::as_bool)
        .unwrap_or(false);
    py.detach(|| {
        if o.runs_from_log() {
            let runs = log_runs(&sc, &o, measured)?;
            let (free, note) = free_keys(&keys, &bounds, &sc.config, preset, runs.drive)?;
            let before = runs.figures().ok().and_then(|r| summarise(&r));
            let job = FitJob::new_segments(runs.segment_runs(), &free, &FitOptions::for_segments())
                .map_err(|e| e.to_string())?;
            let r = run_job(job);
            let values: Vec<(String, f64)> =
                r.params.iter().map(|p| (p.key.clone(), p.value)).collect();
            let rows = runs.with_values(&values)?.figures()?;
            let mut doc = serde_json::to_value(&r).map_err(|e| e.to_string())?;
            let mut notes = runs.notes.clone();
            notes.extend(note);
            doc["summary_before"] = json!(before);
            doc["summary"] = json!(summarise(&rows));
            doc["segments"] = json!(rows);
            doc["notes_of_runs"] = json!(notes);
            return Ok(doc.to_string());
        }
        let (free, note) = free_keys(&keys, &bounds, &sc.config, preset, DriveFromLog::Scenario)?;
        let lr = whole_log_run(&sc, &o, measured)?;
        let opt = FitOptions {
            max_time_offset_s: time_offset,
            path_aligned,
            ..FitOptions::default()
        };
        let job = FitJob::new(&lr.scenario, &free, &lr.measurement.path, &opt)
            .map_err(|e| e.to_string())?;
        let r = run_job(job);
        let mut doc = serde_json::to_value(&r).map_err(|e| e.to_string())?;
        let mut notes = lr.notes.clone();
        notes.extend(note);
        doc["measurement"] = json!(notes);
        Ok(doc.to_string())
    })
    .map_err(|e: String| err(e))
}
