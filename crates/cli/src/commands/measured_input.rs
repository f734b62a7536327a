//! Reading what a study is compared with: a measured log placed as `--align` says, a slip table.

use crate::*;

/// The measured log placed as `--align` says, and the scenario adjusted for `run-from-log`;
/// the notes say how.
pub(crate) fn placed_measurement(
    sc: &mut tracksim_core::Scenario,
    m: &args::MeasuredArgs,
) -> Result<(tracksim_core::measurement::Measurement, Vec<String>), (String, u8)> {
    use tracksim_core::measurement::placement::{self, Placement};
    let meas = args::read_measured(&m.measured, &m.columns).map_err(|e| (e.to_string(), 2))?;
    let mut notes = meas.notes.clone();
    if m.placement == Placement::RunFromLog {
        let (x, y, psi, v) = placement::start_from_log(&meas).ok_or_else(|| {
            (
                "--align run-from-log: the log's first heading cannot be told (no heading column and it barely moves)".to_string(),
                2,
            )
        })?;
        for (k, val) in [("X0", x), ("Y0", y), ("psi0", psi), ("V0", v)] {
            sc.config.set(k, val).map_err(|e| (e.to_string(), 2))?;
        }
        notes.push(format!(
            "the run starts at the log's first pose and speed: X0 = {x:.4} m, Y0 = {y:.4} m, psi0 = {psi:.4} rad, V0 = {v:.4} m/s"
        ));
    }
    let p = sc.config.params.initial_pose;
    let placed = placement::place(&meas, m.placement, p).map_err(|e| (e.to_string(), 2))?;
    notes.push(format!("placement: {}", m.placement.describe()));
    Ok((placed, notes))
}

pub(crate) fn read_slip(path: &str) -> Result<tracksim_core::slip::SlipTable, String> {
    let text = args::read(path).map_err(|e| e.to_string())?;
    tracksim_core::slip::SlipTable::from_csv(&text)
        .map_err(|e| format!("{}: {e}", tracksim_core::text_table::quote(path)))
}
