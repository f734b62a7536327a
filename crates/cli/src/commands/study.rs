//! `tracksim compare` and `tracksim sensitivity`: a run against a measured log, and the fan of runs with each key varied.

use super::measured_input::placed_measurement;
use crate::*;

pub(crate) fn compare(a: &SimulateArgs, ma: &args::MeasuredArgs) -> ExitCode {
    if super::log_runs::wanted(ma) {
        return super::log_runs::compare(a, ma);
    }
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
                        "time-aligned RMS position error: {:.4} m ({}, {})\n",
                        e.rms_m,
                        pct(e.rms_percent),
                        tracksim_core::text_table::count(e.points, "point")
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

pub(crate) fn sensitivity(a: &SimulateArgs, percent: f64) -> ExitCode {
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
