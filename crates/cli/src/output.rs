//! Formatting of runs: CSV (header row, SI units, shortest round-trip numbers) and JSON.

use core::fmt::Write;

use tracksim_core::{sample, Run, Scenario};

/// The run as CSV: header `t,x,y,psi,u,v,w,slip_l,slip_r,f_l,f_r,d_s,...`, one row per sample.
pub fn csv(run: &Run) -> String {
    let mut s = String::with_capacity(run.samples.len() * 200 + 200);
    s.push_str(&sample::COLUMNS.join(","));
    s.push('\n');
    for smp in &run.samples {
        for (k, v) in smp.values().iter().enumerate() {
            if k > 0 {
                s.push(',');
            }
            // `+ 0.0` turns -0 into 0
            let _ = write!(s, "{}", v + 0.0);
        }
        s.push('\n');
    }
    s
}

/// The run as one JSON document: preset, configuration, columns with units, rows, solver work.
pub fn json(preset: &str, scenario: &Scenario, run: &Run) -> String {
    let rows: Vec<Vec<f64>> = run.samples.iter().map(|s| s.values().to_vec()).collect();
    let doc = serde_json::json!({
        "preset": preset,
        "config": scenario.config,
        "input": scenario.input,
        "columns": sample::COLUMNS,
        "units": sample::UNITS,
        "rows": rows,
        "stats": run.stats,
    });
    let mut out =
        serde_json::to_string_pretty(&doc).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    out.push('\n');
    out
}
