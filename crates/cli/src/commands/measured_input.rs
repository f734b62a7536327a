//! Reading what a study is compared with: a measured log placed as `--align` says, a slip table.

use crate::*;

/// The measured log placed as `--align` says, and the scenario adjusted for `run-from-log` (the
/// core's [`LogRun`](tracksim_core::log_run::LogRun) with the scenario's own input); the notes say
/// how.
pub(crate) fn placed_measurement(
    sc: &mut tracksim_core::Scenario,
    m: &args::MeasuredArgs,
) -> Result<(tracksim_core::measurement::Measurement, Vec<String>), (String, u8)> {
    use tracksim_core::log_run::{DriveFromLog, LogRun};
    let meas = args::read_measured(&m.measured, &m.columns).map_err(|e| (e.to_string(), 2))?;
    let lr = LogRun::new(
        sc,
        &meas,
        m.placement.unwrap_or_default(),
        DriveFromLog::Scenario,
        false,
    )
    .map_err(|e| (e, 2))?;
    *sc = lr.scenario;
    let mut notes = meas.notes.clone();
    notes.extend(lr.notes);
    Ok((lr.measurement, notes))
}

/// The slip table at `path`, motor speeds divided by the configuration's gear ratio where it gives
/// those (said on stderr).
pub(crate) fn read_slip(
    path: &str,
    config: &tracksim_core::Config,
) -> Result<tracksim_core::slip::SlipTable, String> {
    let text = args::read(path).map_err(|e| e.to_string())?;
    let t =
        tracksim_core::slip::SlipTable::from_csv(&text, config.params.drive_train.motor.gear_ratio)
            .map_err(|e| format!("{}: {e}", tracksim_core::text_table::quote(path)))?;
    if let Some(n) = t.note() {
        eprintln!("note: {n} (--set N=... for another)");
    }
    Ok(t)
}
