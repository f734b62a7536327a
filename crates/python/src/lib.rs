//! The native half of the `tracksim` Python package: the core's runs, fits, comparisons and
//! steady states behind a few functions that take a JSON request (the Python half,
//! `python/tracksim/__init__.py`, builds it from keyword arguments and turns the answers into
//! NumPy arrays and dicts). Every rule (keys and ranges, presets, readers, placement, the fits) is
//! the core's; messages are the core's, so they read as the command-line tool's. Runs release the
//! interpreter, so threads run them side by side.

use pyo3::{exceptions::PyValueError, prelude::*, types::PyBytes};
use serde_json::{json, Map, Value};
use tracksim_core::{
    config::IntegratorKind,
    drive::{BytePoint, ByteSchedule, SchedulePoint, SprocketSchedule},
    fit::{FitJob, FitOptions, FreeParam},
    log_run::{free_keys, DriveFromLog, LogRun, LogRuns},
    measurement::{columns::ColumnChoice, placement::Placement, segments::read_segments},
    presets,
    scenario::{Input, Target},
    segment_errors::summarise,
    soil, Run, Scenario,
};

/// A failure as the Python exception it raises.
fn err(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

fn parse(text: &str) -> Result<Map<String, Value>, String> {
    match serde_json::from_str::<Value>(text) {
        Ok(Value::Object(m)) => Ok(m),
        Ok(_) => Err("a request is a dict".into()),
        Err(e) => Err(format!("the request: {e}")),
    }
}

fn number(v: &Value, what: &str) -> Result<f64, String> {
    v.as_f64()
        .filter(|x| x.is_finite())
        .ok_or_else(|| format!("{what}: expected a finite number, got {v}"))
}

/// Rows of numbers, each of `width`.
fn rows(v: &Value, what: &str, width: usize) -> Result<Vec<Vec<f64>>, String> {
    let a = v
        .as_array()
        .ok_or_else(|| format!("{what}: expected rows of {width} numbers"))?;
    a.iter()
        .enumerate()
        .map(|(k, r)| {
            let r = r
                .as_array()
                .filter(|r| r.len() == width)
                .ok_or_else(|| format!("{what}: row {} is not {width} numbers", k + 1))?;
            r.iter()
                .map(|x| number(x, &format!("{what}: row {}", k + 1)))
                .collect()
        })
        .collect()
}

/// The scenario a request describes, every value checked by the core.
fn scenario(req: &Map<String, Value>) -> Result<Scenario, String> {
    let name = req
        .get("preset")
        .and_then(Value::as_str)
        .ok_or("a preset name is needed (tracksim.presets() lists them)")?;
    let mut sc = presets::lookup(name)?.scenario();
    if let Some(s) = req.get("soil").filter(|v| !v.is_null()) {
        let s = s.as_str().ok_or("soil: expected a soil name")?;
        sc.config.params.soil = soil::lookup(s)?.soil;
    }
    if let Some(set) = req.get("set").filter(|v| !v.is_null()) {
        let set = set
            .as_object()
            .ok_or("set: expected a dict of key: value")?;
        for (k, v) in set {
            let x = number(v, &format!("set {k}"))?;
            sc.config.set(k, x).map_err(|e| e.to_string())?;
        }
    }
    for (arg, key) in [("t_end", "t_end"), ("out_dt", "out_dt"), ("dt", "dt")] {
        if let Some(v) = req.get(arg).filter(|v| !v.is_null()) {
            sc.config
                .set(key, number(v, arg)?)
                .map_err(|e| e.to_string())?;
        }
    }
    if let Some(i) = req.get("integrator").filter(|v| !v.is_null()) {
        let i = i.as_str().unwrap_or_default();
        sc.config.run.integrator = IntegratorKind::parse(i)
            .ok_or_else(|| format!("integrator: `{i}` is not one of adaptive, rk4"))?;
    }
    let given: Vec<&str> = ["omega", "bytes", "schedule", "v"]
        .into_iter()
        .filter(|k| req.get(*k).is_some_and(|v| !v.is_null()))
        .collect();
    if given.len() > 1 {
        return Err(format!(
            "only one input mode at a time (given: {})",
            given.join(", ")
        ));
    }
    let sim_err = |e: tracksim_core::SimError| e.to_string();
    if let Some(om) = req.get("omega").filter(|v| !v.is_null()) {
        let r = rows(&json!([om]), "omega", 2)?;
        sc.input = Input::Sprockets(
            SprocketSchedule::new(vec![SchedulePoint {
                t_s: 0.0,
                omega_l_rad_s: r[0][0],
                omega_r_rad_s: r[0][1],
            }])
            .map_err(sim_err)?,
        );
    }
    if let Some(b) = req.get("bytes").filter(|v| !v.is_null()) {
        // (ch2, ch4), or rows (t, ch2, ch4) each held until the next
        let points = match rows(b, "bytes", 3) {
            Ok(r) => r
                .iter()
                .map(|p| BytePoint {
                    t_s: p[0],
                    ch2: p[1],
                    ch4: p[2],
                })
                .collect(),
            Err(_) => {
                let r = rows(&json!([b]), "bytes (ch2, ch4) or rows (t, ch2, ch4)", 2)?;
                vec![BytePoint {
                    t_s: 0.0,
                    ch2: r[0][0],
                    ch4: r[0][1],
                }]
            }
        };
        sc.input = Input::Bytes(ByteSchedule::new(points).map_err(sim_err)?);
    }
    if let Some(s) = req.get("schedule").filter(|v| !v.is_null()) {
        let points = rows(s, "schedule (rows t, w_l, w_r)", 3)?
            .iter()
            .map(|p| SchedulePoint {
                t_s: p[0],
                omega_l_rad_s: p[1],
                omega_r_rad_s: p[2],
            })
            .collect();
        sc.input = Input::Sprockets(SprocketSchedule::new(points).map_err(sim_err)?);
    }
    match (
        req.get("v").filter(|v| !v.is_null()),
        req.get("rho").filter(|v| !v.is_null()),
    ) {
        (Some(v), Some(rho)) => {
            let (v, rho) = (number(v, "v")?, number(rho, "rho")?);
            Target::check(v, rho).map_err(sim_err)?;
            sc.input = Input::Target(Target {
                speed_m_s: v,
                radius_m: rho,
                table: None,
            });
        }
        (None, None) => {}
        _ => return Err("a target run needs both v (m/s) and rho (m)".into()),
    }
    sc.config.validate().map_err(|e| e.to_string())?;
    if let Some(g) = req.get("ground").filter(|v| !v.is_null()) {
        let g: tracksim_core::ground::Ground =
            serde_json::from_value(g.clone()).map_err(|e| format!("ground: {e}"))?;
        g.check().map_err(|e| format!("ground: {e}"))?;
        sc.ground = Some(g);
    }
    Ok(sc)
}

/// What Python receives of a run: its column names, its values column after column as
/// little-endian f64 bytes, the solver's work `(steps, rejected, rhs_evals)` and its notes. The
/// configuration is not sent: [`config`] gives it from the same request when it is asked for.
type PyRun = (Vec<String>, Py<PyBytes>, (u64, u64, u64), Vec<String>);

/// Write `run`'s values column after column into `out` (8 bytes a value).
fn write_columns(run: &Run, ncols: usize, out: &mut [u8]) {
    let n = run.samples.len();
    let mut row = Vec::with_capacity(ncols);
    for (i, s) in run.samples.iter().enumerate() {
        row.clear();
        run.row_into(s, &mut row);
        for (k, v) in row.iter().enumerate() {
            let at = 8 * (k * n + i);
            out[at..at + 8].copy_from_slice(&v.to_le_bytes());
        }
    }
}

/// A run as Python receives it: one bytes object written in place.
fn to_python(py: Python<'_>, run: &Run) -> PyResult<PyRun> {
    let columns = run.columns();
    let ncols = columns.len();
    let data = PyBytes::new_with(py, 8 * ncols * run.samples.len(), |buf| {
        write_columns(run, ncols, buf);
        Ok(())
    })?
    .unbind();
    let st = &run.stats;
    Ok((
        columns,
        data,
        (st.steps, st.rejected, st.rhs_evals),
        run.notes.clone(),
    ))
}

/// `config(request)`: the configuration a request runs, as JSON (what `Run.config` shows).
#[pyfunction]
fn config(request: &str) -> PyResult<String> {
    let sc = parse(request).and_then(|r| scenario(&r)).map_err(err)?;
    serde_json::to_string(&sc.config).map_err(err)
}

/// `simulate(request)`: one run.
#[pyfunction]
fn simulate(py: Python<'_>, request: &str) -> PyResult<PyRun> {
    let sc = parse(request).and_then(|r| scenario(&r)).map_err(err)?;
    let run = py.detach(|| sc.simulate()).map_err(err)?;
    to_python(py, &run)
}

/// `simulate_many(requests, threads)`: the runs spread over `threads` threads (all cores when
/// `None`), in order; an error names the request.
#[pyfunction]
#[pyo3(signature = (requests, threads=None))]
fn simulate_many(
    py: Python<'_>,
    requests: Vec<String>,
    threads: Option<usize>,
) -> PyResult<Vec<PyRun>> {
    let scenarios = requests
        .iter()
        .enumerate()
        .map(|(k, r)| {
            parse(r)
                .and_then(|r| scenario(&r))
                .map_err(|e| format!("run {k}: {e}"))
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(err)?;
    let n = threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, scenarios.len().max(1));
    let results: Vec<Result<Run, String>> = py.detach(|| {
        let next = std::sync::atomic::AtomicUsize::new(0);
        let slots: Vec<std::sync::Mutex<Option<Result<Run, String>>>> = scenarios
            .iter()
            .map(|_| std::sync::Mutex::new(None))
            .collect();
        std::thread::scope(|s| {
            for _ in 0..n {
                s.spawn(|| loop {
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(sc) = scenarios.get(k) else {
                        break;
                    };
                    let r = sc.simulate().map_err(|e| format!("run {k}: {e}"));
                    if let Ok(mut slot) = slots[k].lock() {
                        *slot = Some(r);
                    }
                });
            }
        });
        slots
            .into_iter()
            .map(|m| {
                m.into_inner()
                    .ok()
                    .flatten()
                    .unwrap_or_else(|| Err("a run did not finish".into()))
            })
            .collect()
    });
    results
        .into_iter()
        .map(|r| r.map_err(err).and_then(|run| to_python(py, &run)))
        .collect()
}

/// The measured-log options of a fit or a comparison.
struct LogOptions {
    columns: ColumnChoice,
    placement: Placement,
    segment_by: Option<String>,
    drive: DriveFromLog,
}

fn log_options(req: &Map<String, Value>) -> Result<LogOptions, String> {
    let text = |k: &str| req.get(k).and_then(Value::as_str);
    let columns = match text("columns") {
        Some(c) => ColumnChoice::parse(c).map_err(|e| format!("columns: {e}"))?,
        None => ColumnChoice::default(),
    };
    let placement = match text("align") {
        Some(a) => Placement::parse(a).ok_or_else(|| {
            format!("align: `{a}` is not one of as-logged, align-start, run-from-log")
        })?,
        None => Placement::AsLogged,
    };
    let drive = match text("drive_from_log") {
        Some(d) => DriveFromLog::parse(d)
            .ok_or_else(|| format!("drive_from_log: `{d}` is not one of measured, commanded"))?,
        None => DriveFromLog::Scenario,
    };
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

/// `(key, lo, hi)` of every bound given.
type Bounds = Vec<(String, f64, f64)>;

fn free_and_bounds(req: &Map<String, Value>) -> Result<(Vec<String>, Bounds), String> {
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
fn compare(py: Python<'_>, request: &str, measured: &str) -> PyResult<String> {
    let req = parse(request).map_err(err)?;
    let sc = scenario(&req).map_err(err)?;
    let o = log_options(&req).map_err(err)?;
    py.detach(|| {
        if o.segment_by.is_some() || o.drive != DriveFromLog::Scenario {
            let runs = log_runs(&sc, &o, measured)?;
            let rows = runs.figures()?;
            let summary = summarise(&rows);
            return Ok(
                json!({"segments": rows, "summary": summary, "notes": runs.notes}).to_string(),
            );
        }
        let m =
            tracksim_core::measurement::read(measured, &o.columns).map_err(|e| e.to_string())?;
        let lr = LogRun::new(&sc, &m, o.placement, DriveFromLog::Scenario, false)?;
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
fn predict(py: Python<'_>, request: &str, measured: &str) -> PyResult<Vec<Predicted>> {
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
fn fit(py: Python<'_>, request: &str, measured: &str) -> PyResult<String> {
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
        let (free, note) = free_keys(&keys, &bounds, &sc.config, preset, o.drive)?;
        if o.segment_by.is_some() || o.drive != DriveFromLog::Scenario {
            let runs = log_runs(&sc, &o, measured)?;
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
        let m =
            tracksim_core::measurement::read(measured, &o.columns).map_err(|e| e.to_string())?;
        let lr = LogRun::new(&sc, &m, o.placement, DriveFromLog::Scenario, false)?;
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

/// `steady(request)`: the steady state of the scenario's input.
#[pyfunction]
fn steady(py: Python<'_>, request: &str) -> PyResult<String> {
    let sc = parse(request).and_then(|r| scenario(&r)).map_err(err)?;
    py.detach(|| {
        let (s, notes) = tracksim_core::steady::steady_state_of(&sc).map_err(|e| e.to_string())?;
        Ok(json!({"steady_state": s, "notes": notes}).to_string())
    })
    .map_err(|e: String| err(e))
}

/// `fit_slip(request, table_text)`: fit the free keys to a table of measured steady-state slip.
#[pyfunction]
fn fit_slip(py: Python<'_>, request: &str, table: &str) -> PyResult<String> {
    let req = parse(request).map_err(err)?;
    let sc = scenario(&req).map_err(err)?;
    let (keys, bounds) = free_and_bounds(&req).map_err(err)?;
    let mut weights = tracksim_core::slip::SlipWeights::default();
    if let Some(w) = req.get("weights").and_then(Value::as_object) {
        for (k, v) in w {
            let x = number(v, &format!("weights {k}")).map_err(err)?;
            weights
                .set(k, x)
                .map_err(|e| err(format!("weights: {e}")))?;
        }
    }
    let preset = req
        .get("preset")
        .and_then(Value::as_str)
        .and_then(presets::find);
    py.detach(|| {
        let t = tracksim_core::slip::SlipTable::from_csv(table).map_err(|e| e.to_string())?;
        let (free, _) = free_keys(&keys, &bounds, &sc.config, preset, DriveFromLog::Scenario)?;
        let before = tracksim_core::slip::score(&sc.config, &t).map_err(|e| e.to_string())?;
        let job = FitJob::new_slip(&sc, &free, &t, &weights, &FitOptions::default())
            .map_err(|e| e.to_string())?;
        let mut job = job;
        while !job.step() {}
        let r = job.result();
        let after = tracksim_core::slip::score(&job.best_scenario().config, &t).ok();
        let mut doc = serde_json::to_value(&r).map_err(|e| e.to_string())?;
        doc["score_before"] = json!(before);
        doc["score_after"] = json!(after);
        Ok(doc.to_string())
    })
    .map_err(|e: String| err(e))
}

/// `presets()`: every preset's name, description and calibration, as JSON.
#[pyfunction]
fn presets_json() -> String {
    let v: Vec<Value> = presets::PRESETS
        .iter()
        .map(|p| {
            json!({
                "name": p.name,
                "description": p.description,
                "calibrate": p.calibrate.iter().map(|(k, lo, hi)| json!([k, lo, hi])).collect::<Vec<_>>(),
            })
        })
        .collect();
    Value::Array(v).to_string()
}

/// `params()`: the registry of keys (key, unit, default, range, meaning), as JSON.
#[pyfunction]
fn params_json() -> String {
    let c = tracksim_core::Config::default();
    let v: Vec<Value> = tracksim_core::config::PARAMS
        .iter()
        .map(|s| {
            json!({
                "key": s.key,
                "unit": s.unit,
                "default": (s.get)(&c),
                "min": s.min,
                "max": s.max,
                "switch": s.flag,
                "description": s.description,
            })
        })
        .collect();
    Value::Array(v).to_string()
}

/// A free-key spec's default bounds, as the fits use them (for `tracksim.free_bounds`).
#[pyfunction]
fn default_bounds(request: &str, key: &str) -> PyResult<(f64, f64)> {
    let sc = parse(request).and_then(|r| scenario(&r)).map_err(err)?;
    let f: FreeParam = FreeParam::around(key, &sc.config)
        .ok_or_else(|| err(format!("unknown parameter `{key}`")))?;
    Ok((f.lo, f.hi))
}

/// `bench_native(request, repeats)`: the fastest of `repeats` runs of the request, in seconds,
/// timed inside the native code (no interpreter, no conversion): what `bench.py` sets the call
/// overhead of `simulate` against.
#[pyfunction]
#[pyo3(signature = (request, repeats, whole=false))]
fn bench_native(py: Python<'_>, request: &str, repeats: usize, whole: bool) -> PyResult<f64> {
    let sc = parse(request).and_then(|r| scenario(&r)).map_err(err)?;
    let mut best = f64::INFINITY;
    for _ in 0..repeats.max(1) {
        let t0 = std::time::Instant::now();
        if whole {
            // the request read, the run, and its columns written for Python
            let sc = parse(request).and_then(|r| scenario(&r)).map_err(err)?;
            let run = py.detach(|| sc.simulate()).map_err(err)?;
            std::hint::black_box(to_python(py, &run)?);
        } else {
            let run = py.detach(|| sc.simulate()).map_err(err)?;
            std::hint::black_box(run);
        }
        best = best.min(t0.elapsed().as_secs_f64());
    }
    Ok(best)
}

/// Keep freed memory in the process for reuse (glibc). A run's samples and the bytes handed to
/// NumPy are a few hundred kB each, just above glibc's default thresholds for giving memory back
/// to the system, so every call would fault fresh pages in: about 200 us of a 350 us run on a
/// 2-core VM. Freed blocks of up to 64 MB now stay in the heap (the process keeps at most that
/// much more than it uses); other allocators are left alone.
fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets two tuning parameters of glibc's allocator; it is called once, at
    // import, before this module allocates.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 64 << 20);
    }
}

/// The native module.
#[pymodule]
fn _tracksim(m: &Bound<'_, PyModule>) -> PyResult<()> {
    keep_freed_memory();
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(config, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_many, m)?)?;
    m.add_function(wrap_pyfunction!(compare, m)?)?;
    m.add_function(wrap_pyfunction!(predict, m)?)?;
    m.add_function(wrap_pyfunction!(fit, m)?)?;
    m.add_function(wrap_pyfunction!(steady, m)?)?;
    m.add_function(wrap_pyfunction!(fit_slip, m)?)?;
    m.add_function(wrap_pyfunction!(presets_json, m)?)?;
    m.add_function(wrap_pyfunction!(params_json, m)?)?;
    m.add_function(wrap_pyfunction!(default_bounds, m)?)?;
    m.add_function(wrap_pyfunction!(bench_native, m)?)?;
    Ok(())
}
