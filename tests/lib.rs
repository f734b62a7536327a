//! Helpers shared by the whole-run tests: build a preset's scenario with edits, run it,
//! summarise a run as rounded text for snapshots, and the seeded tests' first seed and generator.

use core::fmt::Write;

use tracksim_core::{presets, Run, Sample, Scenario};

/// The first seed of the seeded randomised tests: `TRACKSIM_TEST_SEED` if it is set (so that
/// they can be run over other seeds: `TRACKSIM_TEST_SEED=1000 cargo test`), else 0.
///
/// # Panics
/// If `TRACKSIM_TEST_SEED` is set and not a whole number.
pub fn first_seed() -> u64 {
    std::env::var("TRACKSIM_TEST_SEED").map_or(0, |s| {
        s.trim()
            .parse()
            .unwrap_or_else(|_| panic!("TRACKSIM_TEST_SEED `{s}` is not a whole number"))
    })
}

/// A generator state of a seeded test: its own constant `base` mixed with [`first_seed`]
/// (never 0, which a xorshift generator cannot leave).
pub fn seeded_state(base: u64) -> u64 {
    (base ^ first_seed().wrapping_mul(0x9e37_79b9_7f4a_7c15)) | 1
}

/// The seeded tests' generator: the core's, so that every crate's seeded cases replay alike.
pub use tracksim_core::rng::Rng;

/// The scenario of a preset (panics on an unknown name: tests name real presets).
pub fn preset(name: &str) -> Scenario {
    presets::find(name)
        .unwrap_or_else(|| panic!("no preset {name}"))
        .scenario()
}

/// Run a scenario, panicking with the error text if it fails.
pub fn run(sc: &Scenario) -> Run {
    sc.simulate().unwrap_or_else(|e| panic!("run failed: {e}"))
}

/// The last sample.
pub fn end(run: &Run) -> Sample {
    *run.samples.last().expect("a run has samples")
}

/// Distance between the end points of two runs, in m.
pub fn end_distance(a: &Run, b: &Run) -> f64 {
    let (a, b) = (end(a), end(b));
    ((a.x - b.x).powi(2) + (a.y - b.y).powi(2)).sqrt()
}

/// Length of the sampled path, in m.
pub fn path_length(run: &Run) -> f64 {
    run.samples
        .windows(2)
        .map(|w| ((w[1].x - w[0].x).powi(2) + (w[1].y - w[0].y).powi(2)).sqrt())
        .sum()
}

/// A whole run as text for a snapshot: every `every_s` seconds a row of the main columns,
/// rounded so that the snapshot is stable across harmless last-bit changes yet catches any
/// change a user could see (0.1 mm, 1e-4 rad, 1e-4 m/s, 0.01 N).
pub fn snapshot_text(run: &Run, every_s: f64) -> String {
    let mut s = String::from("t,x,y,psi,u,v,w,slip_l,slip_r,f_l,f_r,d_s\n");
    let mut next = 0.0;
    for smp in &run.samples {
        if smp.t + 1e-9 < next {
            continue;
        }
        next += every_s;
        let r = |v: f64, d: usize| {
            let t = format!("{v:.d$}");
            // no "-0.000"
            if t.trim_start_matches('-')
                .chars()
                .all(|c| c == '0' || c == '.')
            {
                t.trim_start_matches('-').to_string()
            } else {
                t
            }
        };
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{}",
            r(smp.t, 2),
            r(smp.x, 4),
            r(smp.y, 4),
            r(smp.psi, 4),
            r(smp.u, 4),
            r(smp.v, 4),
            r(smp.w, 4),
            r(smp.slip_l, 4),
            r(smp.slip_r, 4),
            r(smp.f_l, 2),
            r(smp.f_r, 2),
            r(smp.d_s, 4),
        );
    }
    s
}

/// Deterministic pseudo-random texts for parser fuzzing: fully random bytes (as lossy UTF-8),
/// and CSV-shaped texts with random headers, delimiters, numbers, garbage cells, ragged rows,
/// comments, huge and non-finite values.
pub fn fuzz_texts(n: usize) -> Vec<String> {
    let mut rng = Rng::new(seeded_state(0x9e37_79b9_7f4a_7c15));
    let mut next = move || rng.next_u64();
    const TOKENS: &[&str] = &[
        "t",
        "time",
        "x",
        "y",
        "psi",
        "psi_deg",
        "w_l",
        "w_r",
        "ch2",
        "ch4",
        "v",
        "rho",
        "x [m]",
        "time (s)",
        "0",
        "1",
        "-1",
        "0.5",
        "1e308",
        "-1e308",
        "inf",
        "-inf",
        "nan",
        "NaN",
        "1e-320",
        "abc",
        "",
        " ",
        "\"1\"",
        "255",
        "256",
        "-0",
        "1,5",
        "#",
        "\u{fffd}",
        "9999999999999999999999",
    ];
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let mut s = String::new();
        if k % 5 == 0 {
            let len = (next() % 200) as usize;
            let bytes: Vec<u8> = (0..len).map(|_| (next() % 256) as u8).collect();
            s = String::from_utf8_lossy(&bytes).into_owned();
        } else {
            let delim = [",", ";", "\t"][(next() % 3) as usize];
            let rows = (next() % 8) as usize;
            let cols = 1 + (next() % 6) as usize;
            for r in 0..=rows {
                if next() % 10 == 0 {
                    s.push_str("# comment\n");
                }
                let c = if next() % 6 == 0 { cols + 1 } else { cols };
                for j in 0..c {
                    if j > 0 {
                        s.push_str(delim);
                    }
                    let tok = TOKENS[(next() % TOKENS.len() as u64) as usize];
                    if r > 0 && next() % 3 == 0 {
                        s.push_str(&format!("{}", (next() % 1000) as f64 / 10.0 - 20.0));
                    } else {
                        s.push_str(tok);
                    }
                }
                s.push(if next() % 7 == 0 { '\r' } else { '\n' });
            }
        }
        out.push(s);
    }
    out
}
