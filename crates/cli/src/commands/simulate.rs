//! `tracksim simulate`: a run streamed to CSV or JSON, or the closed-loop path follower.

use crate::*;

pub(crate) fn simulate(a: &SimulateArgs) -> ExitCode {
    let scenario = match a.scenario() {
        Ok(s) => s,
        Err(e) => {
            eprintln!("tracksim: {e}");
            return ExitCode::from(2);
        }
    };
    if let Some(args::InputOverride::Follow(path)) = &a.input {
        return follow(a, &scenario, path);
    }
    // the destination first: an unwritable --out is refused before any work
    let (dest, mut sink) = match stream::Destination::open(&a.out) {
        Ok(d) => d,
        Err(e) => return fail(e, 2),
    };
    let mut sim = match scenario.start() {
        Ok(s) => s,
        Err(e) => {
            dest.abandon(0);
            return sim_fail(e, &scenario.config);
        }
    };
    for n in sim.notes() {
        eprintln!("tracksim: note: {n}");
    }
    let columns = sim.columns();
    let head = match a.format() {
        args::Format::Csv => columns.join(",") + "\n",
        args::Format::Json => {
            output::json_head(&a.preset, &scenario, &columns, &sim.units(), sim.notes())
        }
    };
    if let Err(e) = sink.write_all(head.as_bytes()) {
        dest.abandon(0);
        return fail(format!("cannot write: {e}"), 1);
    }
    let style = match a.format() {
        args::Format::Csv => stream::RowStyle::Csv,
        args::Format::Json => stream::RowStyle::Json,
    };
    let mut writer = stream::RowWriter::start(sink, columns.len(), style);
    let n_extra = sim.extra_columns().len();
    let t_end = scenario.config.run.t_end_s;
    let mut progress = output::Progress::new("the run");
    let result = sim.advance_with(f64::INFINITY, &mut |smp| {
        progress.update(smp.t / t_end);
        writer
            .push_parts(&smp.values(), &smp.extra[..n_extra])
            .map_err(|what| tracksim_core::SimError::Output { what })
    });
    progress.done();
    let rows = writer.rows;
    if let Err(e) = result {
        let _ = writer.finish();
        eprintln!("tracksim: {}", dest.abandon(rows));
        return sim_fail(e, &scenario.config);
    }
    finish_rows(a, writer, dest, rows, &sim.stats())
}

/// `simulate --follow FILE`: the path follower's run, its rows written as a run's are, the
/// cross-track figures on standard error (and in the JSON notes).
pub(crate) fn follow(a: &SimulateArgs, scenario: &tracksim_core::Scenario, path: &str) -> ExitCode {
    use tracksim_core::follower::{follow, FollowerSettings, Waypoints};
    let waypoints = match args::read(path).map_err(|e| e.to_string()).and_then(|t| {
        Waypoints::from_csv(&t)
            .map_err(|e| format!("{}: {e}", tracksim_core::text_table::quote(path)))
    }) {
        Ok(w) => w,
        Err(e) => return fail(e, 2),
    };
    let mut settings = FollowerSettings::default();
    if let Some(l) = a.lookahead {
        settings.lookahead_m = l;
    }
    if let Some(v) = a.speed {
        settings.speed_m_s = v;
    }
    if let Err(e) = settings.check() {
        return fail(e.to_string(), 2);
    }
    let (dest, mut sink) = match stream::Destination::open(&a.out) {
        Ok(d) => d,
        Err(e) => return fail(e, 2),
    };
    let table = match &a.table {
        Some(p) => match args::read_table(p) {
            Ok(t) => t,
            Err(e) => return fail(e.to_string(), 2),
        },
        None => match tracksim_core::controller::characterise(
            &scenario.config,
            &tracksim_core::controller::Sweep::default(),
        ) {
            Ok(t) => t,
            Err(e) => return sim_fail(e, &scenario.config),
        },
    };
    let f = match follow(&scenario.config, &table, &waypoints, &settings) {
        Ok(f) => f,
        Err(e) => {
            dest.abandon(0);
            return sim_fail(e, &scenario.config);
        }
    };
    let mut notes = vec![format!(
        "path follower (pure pursuit, look-ahead {} m, {} m/s, {} Hz, through the inverse database): cross-track error RMS {:.4} m, max {:.4} m; end {:.4} m from the last waypoint{}",
        settings.lookahead_m,
        settings.speed_m_s,
        settings.rate_hz,
        f.rms_cross_track_m,
        f.max_cross_track_m,
        f.end_gap_m,
        if f.reached_end { "" } else { " (the path was not finished)" }
    )];
    notes.extend(f.notes.iter().cloned());
    for n in &notes {
        eprintln!("tracksim: note: {n}");
    }
    let columns = f.run.columns();
    let head = match a.format() {
        args::Format::Csv => columns.join(",") + "\n",
        args::Format::Json => {
            output::json_head(&a.preset, scenario, &columns, &f.run.units(), &notes)
        }
    };
    if let Err(e) = sink.write_all(head.as_bytes()) {
        dest.abandon(0);
        return fail(format!("cannot write: {e}"), 1);
    }
    // the rows as a streamed run writes them
    let style = match a.format() {
        args::Format::Csv => stream::RowStyle::Csv,
        args::Format::Json => stream::RowStyle::Json,
    };
    let mut writer = stream::RowWriter::start(sink, columns.len(), style);
    let mut row = Vec::with_capacity(columns.len());
    for smp in &f.run.samples {
        row.clear();
        f.run.row_into(smp, &mut row);
        if let Err(e) = writer.push(&row) {
            let rows = writer.rows;
            let _ = writer.finish();
            eprintln!("tracksim: {}", dest.abandon(rows));
            return fail(e, 1);
        }
    }
    let rows = writer.rows;
    finish_rows(a, writer, dest, rows, &f.run.stats)
}

/// Finish the streamed rows: the JSON tail with the integrator's `stats` (nothing for CSV), then
/// the file renamed into place; on failure say what was written and exit 1.
fn finish_rows(
    a: &SimulateArgs,
    writer: stream::RowWriter,
    dest: stream::Destination,
    rows: u64,
    stats: &tracksim_core::integrate::Stats,
) -> ExitCode {
    let tail = match a.format() {
        args::Format::Csv => String::new(),
        args::Format::Json => output::json_tail(stats),
    };
    let finished = writer.finish().and_then(|mut w| {
        w.write_all(tail.as_bytes())
            .and_then(|_| w.flush())
            .map_err(|e| format!("cannot write: {e}"))
    });
    if let Err(e) = finished.and_then(|_| dest.commit()) {
        eprintln!("tracksim: {}", dest.abandon(rows));
        return fail(e, 1);
    }
    ExitCode::SUCCESS
}
