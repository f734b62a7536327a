//! Paper A's and B's own procedures: drive-motor sizing, the characterisation, the inverse database, the validation.

use crate::*;

pub(crate) fn sizing(sets: &[(String, f64)]) -> ExitCode {
    use tracksim_core::sizing::{size, SizingInputs, SIZING_KEYS};
    let mut inputs = SizingInputs::default();
    for (k, v) in sets {
        if let Err(e) = inputs.set(k, *v) {
            return fail(e, 2);
        }
    }
    let mut s = String::from(
        "inputs (paper B Table 1 and docs/paper-b.md; `not in paper B` = our assumption):\n",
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

pub(crate) fn characterise(a: &SimulateArgs) -> ExitCode {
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

pub(crate) fn inverse(a: &SimulateArgs) -> ExitCode {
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

pub(crate) fn validate(a: &SimulateArgs) -> ExitCode {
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
