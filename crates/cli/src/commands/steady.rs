//! `tracksim steady`: steady states from any input mode, a grid of them, or a slip table scored.

use super::measured_input::read_slip;
use crate::*;

pub(crate) fn steady(a: &SimulateArgs, ma: &args::MeasuredArgs) -> ExitCode {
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
        match read_slip(p, &sc.config) {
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
    // the table's rows are the states just computed, one each, in its order
    let score = table
        .as_ref()
        .map(|t| tracksim_core::slip::score_of(&sc.config, t, &rows));
    let text = match a.format() {
        args::Format::Json => {
            let doc = serde_json::json!({ "steady_states": rows, "score": score });
            serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n"
        }
        args::Format::Csv => csv(&rows, score.as_ref()),
    };
    emit(&a.out, &text)
}

/// The steady states as CSV, one row each, with the error against a slip table as a closing
/// comment.
fn csv(
    rows: &[tracksim_core::steady::SteadyState],
    score: Option<&tracksim_core::slip::SlipScore>,
) -> String {
    match score {
        Some(sc) => tracksim_core::slip::prediction_csv(rows, sc),
        None => tracksim_core::steady::states_csv(rows),
    }
}
