//! A request's JSON read into the core's types: the scenario (preset, soil, keys, run settings,
//! the input mode, the ground map), every value checked by the core.

use serde_json::{json, Map, Value};
use tracksim_core::{
    config::IntegratorKind,
    drive::{BytePoint, ByteSchedule, SchedulePoint, SprocketSchedule},
    presets,
    scenario::{Input, Target},
    soil, Scenario,
};

pub(crate) fn parse(text: &str) -> Result<Map<String, Value>, String> {
    match serde_json::from_str::<Value>(text) {
        Ok(Value::Object(m)) => Ok(m),
        Ok(_) => Err("a request is a dict".into()),
        Err(e) => Err(format!("the request: {e}")),
    }
}

pub(crate) fn number(v: &Value, what: &str) -> Result<f64, String> {
    v.as_f64()
        .filter(|x| x.is_finite())
        .ok_or_else(|| format!("{what}: expected a finite number, got {v}"))
}

/// Rows of numbers, each of `width`.
pub(crate) fn rows(v: &Value, what: &str, width: usize) -> Result<Vec<Vec<f64>>, String> {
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
pub(crate) fn scenario(req: &Map<String, Value>) -> Result<Scenario, String> {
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
        sc.config.run.integrator =
            IntegratorKind::parse(i).map_err(|e| format!("integrator: {e}"))?;
    }
    if let Some(input) = input_of(req)? {
        sc.input = input;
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

/// The input mode a request names, if any (at most one of `omega`, `bytes`, `schedule`, `v` with
/// `rho`), every value checked by the core.
pub(crate) fn input_of(req: &Map<String, Value>) -> Result<Option<Input>, String> {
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
    // a target needs both of its values, whatever else is given
    let target = match (
        req.get("v").filter(|v| !v.is_null()),
        req.get("rho").filter(|v| !v.is_null()),
    ) {
        (Some(v), Some(rho)) => Some((number(v, "v")?, number(rho, "rho")?)),
        (None, None) => None,
        _ => return Err("a target run needs both v (m/s) and rho (m)".into()),
    };
    if let Some((v, rho)) = target {
        Target::check(v, rho).map_err(sim_err)?;
        return Ok(Some(Input::Target(Target {
            speed_m_s: v,
            radius_m: rho,
            table: None,
        })));
    }
    if let Some(om) = req.get("omega").filter(|v| !v.is_null()) {
        let r = rows(&json!([om]), "omega", 2)?;
        return Ok(Some(Input::Sprockets(
            SprocketSchedule::new(vec![SchedulePoint {
                t_s: 0.0,
                omega_l_rad_s: r[0][0],
                omega_r_rad_s: r[0][1],
            }])
            .map_err(sim_err)?,
        )));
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
        return Ok(Some(Input::Bytes(
            ByteSchedule::new(points).map_err(sim_err)?,
        )));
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
        return Ok(Some(Input::Sprockets(
            SprocketSchedule::new(points).map_err(sim_err)?,
        )));
    }
    Ok(None)
}
