//! Cross-validation of the models on the Warthog's 2 s windows (docs/validation-real.md):
//!
//!     cargo run --release -p tracksim-core --example validate_warthog -- \
//!         data/warthog-drive/windows-train.csv [--repeats N] [--folds K] [--model NAME]
//!
//! The windows are grouped by their constant-command step (`calib_step`): a fold holds whole
//! steps, so no window of a step is fitted on while another of the same step is scored. Each model
//! is fitted (one fit over all the training folds' windows, every run started at its window's
//! first pose and velocity) and scored on the held-out fold by the end errors of every window
//! (position and heading at t = 1.95 s). The median over the held-out windows of each repeat
//! (a different shuffle of the steps into folds) is printed, with transient (`window_in_step` 0)
//! and steady windows apart, and the spread over the repeats.
#![allow(missing_docs)]

use tracksim_core::{
    fit::{FitJob, FitOptions, FreeParam, SegmentRun},
    log_run::{DriveFromLog, LogRun},
    measurement::{
        columns::ColumnChoice, placement::Placement, segments::read_segments, Measurement,
    },
    presets,
    segment_errors::{wrap_angle, SegmentErrors, Spread},
    Scenario,
};

struct Window {
    id: String,
    step: i64,
    transient: bool,
    m: Measurement,
}

fn load(path: &str) -> Vec<Window> {
    let text = std::fs::read_to_string(path).expect("read the windows");
    let segs = read_segments(&text, &ColumnChoice::default(), "window").expect("segments");
    // calib_step and window_in_step of each window, from the rows
    let mut header = Vec::new();
    let mut meta = std::collections::HashMap::new();
    for (k, line) in text.lines().enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        if k == 0 {
            header = cells.iter().map(|c| c.to_string()).collect();
            continue;
        }
        let col = |n: &str| cells[header.iter().position(|h| h == n).unwrap()];
        meta.entry(col("window").to_string()).or_insert((
            col("calib_step").parse::<i64>().unwrap(),
            col("window_in_step") == "0",
        ));
    }
    segs.into_iter()
        .map(|s| {
            let (step, transient) = meta[&s.id];
            Window {
                id: s.id,
                step,
                transient,
                m: s.measurement,
            }
        })
        .collect()
}

struct Model {
    name: &'static str,
    base: Scenario,
    drive: DriveFromLog,
    free: Vec<FreeParam>,
}

fn free(keys: &[(&str, f64, f64)]) -> Vec<FreeParam> {
    keys.iter()
        .map(|&(k, lo, hi)| FreeParam {
            key: k.into(),
            lo,
            hi,
        })
        .collect()
}

fn models() -> Vec<Model> {
    let warthog = presets::find("warthog").unwrap();
    // every fit starts from generic values, not the preset's calibrated ones (those come from all
    // of these windows: starting there would leak the held-out fold into the fit)
    let mut patch = warthog.scenario();
    for (k, v) in [
        ("phi", 0.6747),
        ("K", 0.02),
        ("mu_x", 0.05),
        ("k_v", 0.0),
        ("tau_w", 0.3),
        ("delay_w", 0.1),
    ] {
        patch.config.set(k, v).unwrap();
    }
    let mut lumped = patch.clone();
    // paper A's lumped model spreads the load over the wheelbase
    for (k, v) in [("track_model", 0.0), ("l", 0.46)] {
        lumped.config.set(k, v).unwrap();
    }
    let lumped_keys = [
        ("phi", 0.1, 1.2),
        ("K", 1e-3, 0.3),
        ("mu_y", 0.05, 1.5),
        ("mu_x", 0.0, 0.5),
    ];
    let patch_keys = [("phi", 0.05, 1.2), ("K", 1e-3, 0.3), ("mu_x", 0.0, 0.5)];
    let lag = [("tau_w", 0.02, 5.0), ("delay_w", 0.0, 0.5)];
    let turn = [("dw_max", 1.0, 13.0)];
    let k_v = [("k_v", 0.0, 5.0)];
    let cat = |parts: &[&[(&'static str, f64, f64)]]| free(&parts.concat());
    vec![
        Model {
            name: "lumped, measured speeds",
            base: lumped.clone(),
            drive: DriveFromLog::Measured,
            free: cat(&[&lumped_keys]),
        },
        Model {
            name: "contact patch, measured speeds",
            base: patch.clone(),
            drive: DriveFromLog::Measured,
            free: cat(&[&patch_keys]),
        },
        Model {
            name: "contact patch + k_v, measured speeds",
            base: patch.clone(),
            drive: DriveFromLog::Measured,
            free: cat(&[&patch_keys, &k_v]),
        },
        Model {
            name: "lumped, commanded speeds + lag",
            base: lumped,
            drive: DriveFromLog::Commanded,
            free: cat(&[&lumped_keys, &lag]),
        },
        Model {
            name: "contact patch, commanded speeds + lag",
            base: patch.clone(),
            drive: DriveFromLog::Commanded,
            free: cat(&[&patch_keys, &lag]),
        },
        Model {
            name: "contact patch + k_v, commanded speeds + lag",
            base: patch.clone(),
            drive: DriveFromLog::Commanded,
            free: cat(&[&patch_keys, &k_v, &lag]),
        },
        Model {
            name: "contact patch + k_v, commanded speeds + lag + turn limit",
            base: patch,
            drive: DriveFromLog::Commanded,
            free: cat(&[&patch_keys, &k_v, &lag, &turn]),
        },
    ]
}

fn runs(base: &Scenario, ws: &[&Window], drive: DriveFromLog) -> Vec<SegmentRun> {
    ws.iter()
        .map(|w| {
            LogRun::new(base, &w.m, Placement::RunFromLog, drive, true)
                .unwrap()
                .segment_run()
        })
        .collect()
}

fn fit(model: &Model, ws: &[&Window]) -> Scenario {
    let opt = FitOptions::for_segments();
    let mut job =
        FitJob::new_segments(runs(&model.base, ws, model.drive), &model.free, &opt).expect("fit");
    while !job.step() {}
    let mut best = model.base.clone();
    let fitted = job.best_scenario();
    for f in &model.free {
        best.config
            .set(&f.key, fitted.config.get(&f.key).unwrap())
            .unwrap();
    }
    best
}

fn score(base: &Scenario, ws: &[&Window], drive: DriveFromLog) -> Vec<SegmentErrors> {
    ws.iter()
        .map(|w| {
            let lr = LogRun::new(base, &w.m, Placement::RunFromLog, drive, true).unwrap();
            match lr.figures(&w.id) {
                Ok(e) => e,
                Err(_) => SegmentErrors {
                    id: w.id.clone(),
                    end_error_m: f64::INFINITY,
                    end_yaw_error_rad: Some(core::f64::consts::PI),
                    rms_m: f64::INFINITY,
                    points: 0,
                },
            }
        })
        .collect()
}

/// The ideal differential drive on the measured wheel speeds (r 0.3 m, DRIVE's effective b
/// 1.1652 m), from the window's first pose, integrated exactly over each 50 ms.
fn ideal(ws: &[&Window]) -> Vec<SegmentErrors> {
    ws.iter()
        .map(|w| {
            let m = &w.m;
            let (wl, wr) = m.omega.as_ref().unwrap();
            let psi = m.psi.as_ref().unwrap();
            let (mut x, mut y, mut h) = (m.path[0][1], m.path[0][2], psi[0]);
            for i in 1..m.path.len() {
                let dt = m.path[i][0] - m.path[i - 1][0];
                let u = 0.3 * (wl[i - 1] + wr[i - 1]) / 2.0;
                let r = 0.3 * (wr[i - 1] - wl[i - 1]) / 1.1652;
                let h2 = h + r * dt;
                if r.abs() > 1e-9 {
                    x += u / r * (h2.sin() - h.sin());
                    y -= u / r * (h2.cos() - h.cos());
                } else {
                    x += u * dt * h.cos();
                    y += u * dt * h.sin();
                }
                h = h2;
            }
            let last = m.path.len() - 1;
            SegmentErrors {
                id: w.id.clone(),
                end_error_m: (x - m.path[last][1]).hypot(y - m.path[last][2]),
                end_yaw_error_rad: Some(wrap_angle(h - psi[last]).abs()),
                rms_m: f64::NAN,
                points: m.path.len(),
            }
        })
        .collect()
}

fn folds(steps: &[i64], k: usize, seed: u64) -> Vec<Vec<i64>> {
    let mut s: Vec<i64> = steps.to_vec();
    s.sort();
    s.dedup();
    let mut x = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    for i in (1..s.len()).rev() {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        s.swap(i, (x % (i as u64 + 1)) as usize);
    }
    (0..k)
        .map(|f| s.iter().copied().skip(f).step_by(k).collect())
        .collect()
}

/// Median end position and heading errors of all, transient and steady windows.
type Medians = [(f64, f64); 3];

/// Medians of the end errors: all, transient, steady.
fn medians(ws: &[&Window], e: &[SegmentErrors]) -> Medians {
    let pick = |f: &dyn Fn(&Window) -> bool| {
        let (p, y): (Vec<f64>, Vec<f64>) = ws
            .iter()
            .zip(e)
            .filter(|(w, _)| f(w))
            .map(|(_, e)| (e.end_error_m, e.end_yaw_error_rad.unwrap_or(f64::NAN)))
            .unzip();
        (
            Spread::of(&p).map_or(f64::NAN, |s| s.median),
            Spread::of(&y).map_or(f64::NAN, |s| s.median),
        )
    };
    [
        pick(&|_| true),
        pick(&|w| w.transient),
        pick(&|w| !w.transient),
    ]
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = args.first().expect("the windows CSV");
    let opt = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|k| args.get(k + 1))
            .cloned()
    };
    let repeats: usize = opt("--repeats").map_or(3, |v| v.parse().unwrap());
    let k: usize = opt("--folds").map_or(5, |v| v.parse().unwrap());
    let only = opt("--model");
    let all = load(path);
    let steps: Vec<i64> = all.iter().map(|w| w.step).collect();
    println!(
        "{} windows of {} steps, {k}-fold cross-validation grouped by calib_step, {repeats} repeats",
        all.len(),
        {
            let mut s = steps.clone();
            s.sort();
            s.dedup();
            s.len()
        }
    );
    println!("| model | median end error m (all / transient / steady) | median end heading error rad (all / transient / steady) | repeats' range of the median (m / rad) |");
    println!("|---|---|---|---|");
    let mut rows: Vec<(String, Vec<Medians>)> = Vec::new();
    let mut ideal_meds = Vec::new();
    for rep in 0..repeats {
        let fs = folds(&steps, k, rep as u64 + 1);
        // held-out errors per model, in the order of `all`
        let mut per_model: Vec<Vec<SegmentErrors>> = Vec::new();
        let ms: Vec<Model> = models()
            .into_iter()
            .filter(|m| only.as_ref().is_none_or(|o| m.name.contains(o.as_str())))
            .collect();
        for model in &ms {
            per_model.push(held_out(model, &all, &fs, rep));
        }
        let refs: Vec<&Window> = all.iter().collect();
        ideal_meds.push(medians(&refs, &ideal(&refs)));
        for (model, e) in ms.iter().zip(per_model) {
            let m = medians(&refs, &e);
            match rows.iter_mut().find(|r| r.0 == model.name) {
                Some(r) => r.1.push(m),
                None => rows.push((model.name.into(), vec![m])),
            }
        }
    }
    rows.insert(
        0,
        (
            "ideal differential drive, measured speeds (no fit)".into(),
            ideal_meds,
        ),
    );
    for (name, meds) in rows {
        print_row(&name, &meds);
    }
}

/// Each window's errors when held out: `model` fitted on the other folds' windows, scored on the
/// windows of each fold in turn (in the order of `all`).
fn held_out(model: &Model, all: &[Window], folds: &[Vec<i64>], rep: usize) -> Vec<SegmentErrors> {
    let mut held: Vec<Option<SegmentErrors>> = vec![None; all.len()];
    for fold in folds {
        let train: Vec<&Window> = all.iter().filter(|w| !fold.contains(&w.step)).collect();
        let test_idx: Vec<usize> = (0..all.len())
            .filter(|&i| fold.contains(&all[i].step))
            .collect();
        let test: Vec<&Window> = test_idx.iter().map(|&i| &all[i]).collect();
        let t0 = std::time::Instant::now();
        let fitted = fit(model, &train);
        let vals: Vec<String> = model
            .free
            .iter()
            .map(|f| format!("{} {:.4}", f.key, fitted.config.get(&f.key).unwrap()))
            .collect();
        eprintln!(
            "{} rep {rep}: fitted in {:.1} s: {}",
            model.name,
            t0.elapsed().as_secs_f64(),
            vals.join(", ")
        );
        for (i, e) in test_idx.iter().zip(score(&fitted, &test, model.drive)) {
            held[*i] = Some(e);
        }
    }
    held.into_iter()
        .map(|e| e.expect("every window is in one fold"))
        .collect()
}

/// One model's row of the table: the mean over the repeats of its medians (all / transient /
/// steady windows) and the repeats' range of the median over all windows.
fn print_row(name: &str, meds: &[Medians]) {
    let mean = |f: &dyn Fn(&Medians) -> f64| meds.iter().map(f).sum::<f64>() / meds.len() as f64;
    let range = |f: &dyn Fn(&Medians) -> f64| {
        let v: Vec<f64> = meds.iter().map(f).collect();
        (
            v.iter().copied().fold(f64::INFINITY, f64::min),
            v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        )
    };
    let (plo, phi) = range(&|m| m[0].0);
    let (ylo, yhi) = range(&|m| m[0].1);
    println!(
        "| {name} | {:.3} / {:.3} / {:.3} | {:.3} / {:.3} / {:.3} | {plo:.3}-{phi:.3} / {ylo:.3}-{yhi:.3} |",
        mean(&|m| m[0].0),
        mean(&|m| m[1].0),
        mean(&|m| m[2].0),
        mean(&|m| m[0].1),
        mean(&|m| m[1].1),
        mean(&|m| m[2].1),
    );
}
