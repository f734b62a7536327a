//! The native half of the `tracksim` Python package: the core's runs, fits, comparisons and
//! steady states behind a few functions that take a JSON request (the Python half,
//! `python/tracksim/__init__.py`, builds it from keyword arguments and turns the answers into
//! NumPy arrays and dicts). Every rule (keys and ranges, presets, readers, placement, the fits) is
//! the core's; messages are the core's, so they read as the command-line tool's. Runs release the
//! interpreter, so threads run them side by side.

use pyo3::{exceptions::PyValueError, prelude::*, types::PyBytes};
use serde_json::{json, Value};
use tracksim_core::{
    fit::{FitJob, FitOptions, FreeParam},
    log_run::{free_keys, DriveFromLog},
    presets, Run,
};

mod logs;
mod request;

use logs::{compare, fit, free_and_bounds, predict};
use request::{number, parse, scenario};

/// A failure as the Python exception it raises.
fn err(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// What Python receives of a run: its column names and their units, its values column after
/// column as little-endian f64 bytes, the solver's work `(steps, rejected, rhs_evals)` and its
/// notes. The configuration is not sent: [`config`] gives it from the same request when it is
/// asked for.
type PyRun = (
    Vec<String>,
    Vec<String>,
    Py<PyBytes>,
    (u64, u64, u64),
    Vec<String>,
);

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
        run.units().into_iter().map(String::from).collect(),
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

/// `steady_slip(request, table_text)`: every row's steady state of a table of measured
/// steady-state slip, and the RMS errors against it (`tracksim steady --slip`).
#[pyfunction]
fn steady_slip(py: Python<'_>, request: &str, table: &str) -> PyResult<String> {
    let sc = parse(request).and_then(|r| scenario(&r)).map_err(err)?;
    py.detach(|| {
        let config = &sc.config;
        let gear_ratio = config.params.drive_train.motor.gear_ratio;
        let t = tracksim_core::slip::SlipTable::from_csv(table, gear_ratio)
            .map_err(|e| e.to_string())?;
        let states = tracksim_core::slip::predict(config, &t).map_err(|e| e.to_string())?;
        let score = tracksim_core::slip::score_of(config, &t, &states);
        let notes: Vec<String> = t.note().into_iter().collect();
        Ok(json!({"steady_states": states, "score": score, "notes": notes}).to_string())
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
        let t = tracksim_core::slip::SlipTable::from_csv(
            table,
            sc.config.params.drive_train.motor.gear_ratio,
        )
        .map_err(|e| e.to_string())?;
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

/// `check_file_size(size)`: refuse a file of `size` bytes over the size a reader takes
/// (`tracksim_core::text_encoding::MAX_FILE_BYTES`, the CLI's limit too) before it is read.
#[pyfunction]
fn check_file_size(size: u64) -> PyResult<()> {
    tracksim_core::text_encoding::check_size(size, tracksim_core::text_encoding::MAX_FILE_BYTES)
        .map_err(err)
}

/// `decode_text(data)`: a file's bytes as text in any encoding the core reads, with the note
/// for one that is not UTF-8 (`tracksim_core::text_encoding::decode`, the CLI's and the app's).
#[pyfunction]
fn decode_text(data: &[u8]) -> PyResult<(String, Option<&'static str>)> {
    let (text, encoding) = tracksim_core::text_encoding::decode(data.to_vec()).map_err(err)?;
    Ok((text, encoding.note()))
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
    m.add_function(wrap_pyfunction!(steady_slip, m)?)?;
    m.add_function(wrap_pyfunction!(presets_json, m)?)?;
    m.add_function(wrap_pyfunction!(params_json, m)?)?;
    m.add_function(wrap_pyfunction!(default_bounds, m)?)?;
    m.add_function(wrap_pyfunction!(bench_native, m)?)?;
    m.add_function(wrap_pyfunction!(decode_text, m)?)?;
    m.add_function(wrap_pyfunction!(check_file_size, m)?)?;
    Ok(())
}
