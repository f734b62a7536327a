//! Formatting of runs: CSV (header row, SI units, shortest round-trip numbers) and JSON.

use core::fmt::Write;

use tracksim_core::{sample, Run, Scenario};

/// The run as CSV (the core's format: header `t,x,y,psi,u,v,w,slip_l,slip_r,f_l,f_r,d_s,...`).
pub fn csv(run: &Run) -> String {
    run.to_csv()
}

/// The run as one JSON document: preset, configuration, columns with units, rows, solver work.
pub fn json(preset: &str, scenario: &Scenario, run: &Run) -> String {
    let rows: Vec<Vec<f64>> = run
        .samples
        .iter()
        .map(|s| {
            let mut r = Vec::new();
            run.row_into(s, &mut r);
            r
        })
        .collect();
    let units: Vec<&str> = sample::UNITS
        .iter()
        .copied()
        .chain(run.extra_columns.iter().map(|c| extra_unit(c)))
        .collect();
    let doc = serde_json::json!({
        "preset": preset,
        "config": scenario.config,
        "input": scenario.input,
        "columns": run.columns(),
        "units": units,
        "notes": run.notes,
        "rows": rows,
        "stats": run.stats,
    });
    let mut out =
        serde_json::to_string_pretty(&doc).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    out.push('\n');
    out
}

/// Unit of a drive's extra column.
fn extra_unit(name: &str) -> &'static str {
    match name {
        "ch2" | "ch4" => "byte",
        "w_l" | "w_r" => "rad/s",
        "i_l" | "i_r" => "A",
        _ => "",
    }
}

/// Paper A's validation figures beside ours, as a text table.
pub fn validation_table(v: &tracksim_core::validation::Validation) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<52} {:>9} {:>9} {:>7}",
        "RMS percentage error", "tracksim", "paper A", "points"
    );
    for r in &v.rows {
        let _ = writeln!(
            s,
            "{:<52} {:>8.3}% {:>8.2}% {:>7}",
            r.what, r.ours_percent, r.paper_percent, r.points
        );
    }
    for (k, name) in ["right turn", "left turn"].iter().enumerate() {
        let (c2, c4, clamped) = v.manoeuvre_bytes[k];
        let _ = writeln!(
            s,
            "bytes for paper A's {name}: ch2 = {c2}, ch4 = {c4}{}",
            if clamped {
                " (clamped: the request is outside the table)"
            } else {
                ""
            }
        );
    }
    s
}
