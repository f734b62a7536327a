//! Repeated and nested k-fold cross-validation of the models on the MAXXII slip table
//! (docs/validation-real.md):
//!
//!     cargo run --release -p tracksim-core --example validate_real -- data/maxxii-indoor/slip-train.csv [REPEATS]
//!
//! Each model's parameters are fitted on four fifths of the rows and scored on the fifth it was
//! not fitted on; the RMS is over all held-out rows (m/s for beta, rad for alpha over the rows
//! moving at >= 0.05 m/s). Every repeat shuffles the rows into other folds (REPEATS, default 5):
//! the table prints the mean over the repeats and their range. The last line is the nested
//! cross-validation of the choice itself: in every outer fold the model is chosen by an inner
//! 5-fold cross-validation on the outer training rows alone (by the fit's own weighted score),
//! then fitted there and scored on the outer fold, so that the figure does not flatter the
//! choice.
#![allow(missing_docs)]

use tracksim_core::{
    fit::{FitJob, FitOptions, FreeParam},
    presets,
    slip::{alpha_counts, angle_diff, score, SlipRow, SlipTable, SlipWeights},
    Config, Scenario,
};

const FOLDS: usize = 5;

/// A model to cross-validate: its name, base scenario, free keys with bounds and the fit's weight
/// of the slip velocities' common part ([`SlipWeights::common`]).
type Variant<'a> = (&'a str, Scenario, Vec<(&'a str, f64, f64)>, f64);

fn folds(n: usize, seed: u64) -> Vec<Vec<usize>> {
    // a seeded shuffle (xorshift), then round-robin
    let mut idx: Vec<usize> = (0..n).collect();
    let mut s = 0x2545_f491_4f6c_dd1du64 ^ seed.wrapping_mul(0x9e37_79b9_7f4a_7c15);
    for i in (1..n).rev() {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        idx.swap(i, (s % (i as u64 + 1)) as usize);
    }
    (0..FOLDS)
        .map(|f| idx.iter().copied().skip(f).step_by(FOLDS).collect())
        .collect()
}

struct Sums {
    l: f64,
    r: f64,
    a: f64,
    n: usize,
    na: usize,
}

impl Sums {
    fn new() -> Self {
        Self {
            l: 0.0,
            r: 0.0,
            a: 0.0,
            n: 0,
            na: 0,
        }
    }
    fn add(&mut self, c: &Config, row: &SlipRow, beta: [f64; 2], alpha: f64) {
        self.l += (beta[0] - row.beta_m_s[0]).powi(2);
        self.r += (beta[1] - row.beta_m_s[1]).powi(2);
        self.n += 1;
        if alpha_counts(c, row) {
            self.a += angle_diff(alpha, row.alpha_rad).powi(2);
            self.na += 1;
        }
    }
    fn rms(&self) -> [f64; 3] {
        [
            (self.l / self.n as f64).sqrt(),
            (self.r / self.n as f64).sqrt(),
            (self.a / self.na.max(1) as f64).sqrt(),
        ]
    }
}

/// Kinematic prediction with a yaw efficiency `chi` (1: no slip at all), the forward speed taken
/// at a point `y_ref` left of the centre line.
fn kinematic(c: &Config, row: &SlipRow, [chi, y_ref]: [f64; 2]) -> ([f64; 2], f64) {
    let (r, b) = (
        c.params.vehicle.sprocket_radius_m,
        c.params.vehicle.half_track_m,
    );
    let [wl, wr] = row.omega_rad_s;
    let u = r * (wl + wr) / 2.0;
    let w = chi * r * (wr - wl) / (2.0 * b);
    let u_p = u - w * y_ref;
    (
        [r * wl - (u_p - b * w), r * wr - (u_p + b * w)],
        (0.0f64).atan2(u_p),
    )
}

/// The yaw efficiency and the measured point's lateral offset by least squares: with
/// `w_k = r (w_R - w_L) / 2b`, `beta_l - (r w_L - u) = chi w_k (b + y_ref)` and
/// `beta_r - (r w_R - u) = chi w_k (y_ref - b)`, linear in `chi b` and `chi y_ref`.
fn fit_chi_y(c: &Config, rows: &[SlipRow]) -> [f64; 2] {
    let (r, b) = (
        c.params.vehicle.sprocket_radius_m,
        c.params.vehicle.half_track_m,
    );
    let (mut sl, mut sr, mut den) = (0.0, 0.0, 0.0);
    for row in rows {
        let [wl, wr] = row.omega_rad_s;
        let u = r * (wl + wr) / 2.0;
        let wk = r * (wr - wl) / (2.0 * b);
        sl += (row.beta_m_s[0] - (r * wl - u)) * wk;
        sr += (row.beta_m_s[1] - (r * wr - u)) * wk;
        den += wk * wk;
    }
    let (pl, pr) = (sl / den, sr / den);
    let chi = (pl - pr) / (2.0 * b);
    [chi, (pl + pr) / (2.0 * chi)]
}

fn fit_chi(c: &Config, rows: &[SlipRow]) -> f64 {
    // beta_l = r wl - u + b chi w_k, beta_r = r wr - u - b chi w_k: least squares in chi
    let (r, b) = (
        c.params.vehicle.sprocket_radius_m,
        c.params.vehicle.half_track_m,
    );
    let (mut num, mut den) = (0.0, 0.0);
    for row in rows {
        let [wl, wr] = row.omega_rad_s;
        let u = r * (wl + wr) / 2.0;
        let wk = r * (wr - wl) / (2.0 * b);
        let (al, ar) = (
            row.beta_m_s[0] - (r * wl - u),
            row.beta_m_s[1] - (r * wr - u),
        );
        num += al * b * wk - ar * b * wk;
        den += 2.0 * (b * wk).powi(2);
    }
    num / den
}

fn fitted(base: &Scenario, keys: &[(&str, f64, f64)], common: f64, train: &SlipTable) -> Scenario {
    let free: Vec<FreeParam> = keys
        .iter()
        .map(|&(k, lo, hi)| FreeParam {
            key: k.into(),
            lo,
            hi,
        })
        .collect();
    let opt = FitOptions {
        starts: 2,
        iterations: 15,
        ..FitOptions::default()
    };
    let weights = SlipWeights {
        common,
        ..SlipWeights::default()
    };
    let mut job = FitJob::new_slip(base, &free, train, &weights, &opt).unwrap();
    while !job.step() {}
    job.best_scenario()
}

/// Held-out RMS of a model over the folds `parts` of `table`.
fn cv(
    sc: &Scenario,
    keys: &[(&str, f64, f64)],
    common: f64,
    table: &SlipTable,
    parts: &[Vec<usize>],
) -> [f64; 3] {
    let mut s = Sums::new();
    for f in parts {
        let test = table.subset(f);
        let train_idx: Vec<usize> = (0..table.rows.len()).filter(|k| !f.contains(k)).collect();
        let train = table.subset(&train_idx);
        let fit = fitted(sc, keys, common, &train);
        let pred = tracksim_core::slip::predict(&fit.config, &test).unwrap();
        for (row, p) in test.rows.iter().zip(&pred) {
            s.add(&fit.config, row, p.beta_m_s, p.alpha_rad);
        }
    }
    s.rms()
}

/// The fit's own weighted score of three RMS figures (beta in m/s, alpha at 0.1 m/s per rad).
fn weighted(r: [f64; 3]) -> f64 {
    let w = SlipWeights::default();
    (w.beta * (r[0] * r[0] + r[1] * r[1]) + (w.alpha_m_s_per_rad * r[2]).powi(2)).sqrt()
}

/// Mean and range over the repeats, as table cells.
fn cells(runs: &[[f64; 3]]) -> String {
    (0..3)
        .map(|k| {
            let v: Vec<f64> = runs.iter().map(|r| r[k]).collect();
            let mean = v.iter().sum::<f64>() / v.len() as f64;
            let (lo, hi) = (
                v.iter().copied().fold(f64::INFINITY, f64::min),
                v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            );
            let d = if k == 2 { 3 } else { 4 };
            format!("{mean:.d$} ({lo:.d$}-{hi:.d$})")
        })
        .collect::<Vec<_>>()
        .join(" | ")
}

fn main() {
    let path = std::env::args().nth(1).expect("the slip table's path");
    let table = SlipTable::from_csv(
        &std::fs::read_to_string(path).unwrap(),
        presets::MAXXII_GEAR_RATIO,
    )
    .unwrap();
    // every fit starts from generic values, not the preset's calibrated ones (those come from all
    // of these rows: starting there would leak the held-out fold into the fit)
    let base = presets::maxxii_generic_start();
    let variants = variants(&base);
    let repeats: u64 = std::env::args()
        .nth(2)
        .map_or(5, |v| v.parse().expect("REPEATS is a count"));
    println!(
        "{FOLDS}-fold cross-validation, {repeats} repeats: mean over the repeats (their range)"
    );
    println!("| model | fitted on all rows | CV beta_l m/s | CV beta_r m/s | CV alpha rad |");
    println!("|---|---|---|---|---|");
    baselines(&base.config, &table, repeats);
    for v in &variants {
        variant_row(v, &table, repeats);
    }
    // the choice among the contact-patch variants
    nested(&variants[1..], &table, repeats);
}

/// The bounds of every key a variant fits: the preset's calibration's, the slip-speed friction's
/// and paper A's lateral friction's.
fn bounds(keys: &str) -> Vec<(&'static str, f64, f64)> {
    let extra = [("k_v", 0.0, 50.0), ("mu_y", 0.05, 2.0)];
    keys.split(' ')
        .map(|k| {
            *presets::MAXXII_CALIBRATION
                .iter()
                .chain(&extra)
                .find(|b| b.0 == k)
                .unwrap_or_else(|| panic!("no bounds for `{k}`"))
        })
        .collect()
}

/// The models compared: paper A's lumped model and the contact patch with more and more keys.
fn variants(base: &Scenario) -> Vec<Variant<'static>> {
    // mu_x goes to 0 in every fit of the contact patch to these rows: the variants without it
    let mut no_rolling = base.clone();
    no_rolling.config.set("mu_x", 0.0).unwrap();
    let mut paper_a = base.clone();
    paper_a.config.set("track_model", 0.0).unwrap();
    let calibration: String = presets::MAXXII_CALIBRATION
        .iter()
        .map(|b| b.0)
        .collect::<Vec<_>>()
        .join(" ");
    [
        (
            "paper A's model: mu_y, K, mu_x, phi",
            &paper_a,
            "mu_y K mu_x phi",
        ),
        ("contact patch: phi, K, mu_x", base, "phi K mu_x"),
        (
            "contact patch + slip-speed friction k_v",
            base,
            "phi K mu_x k_v",
        ),
        (
            "contact patch + k_v + centre of pressure e_cp",
            base,
            "phi K mu_x k_v e_cp",
        ),
        (
            "contact patch + e_cp + x_ref (no k_v, mu_x 0)",
            &no_rolling,
            "phi K e_cp x_ref",
        ),
        (
            "contact patch + e_cp + x_ref + y_ref (no k_v, mu_x 0)",
            &no_rolling,
            "phi K e_cp x_ref y_ref",
        ),
        (
            "contact patch + k_v + e_cp + x_ref + y_ref (mu_x 0)",
            &no_rolling,
            "phi K k_v e_cp x_ref y_ref",
        ),
        (
            "the preset's calibration: phi, K, mu_x, e_cp, x_ref, y_ref",
            base,
            &calibration,
        ),
        (
            "contact patch, all seven keys",
            base,
            "phi K mu_x k_v e_cp x_ref y_ref",
        ),
    ]
    .into_iter()
    .map(|(name, sc, keys)| (name, sc.clone(), bounds(keys), 1.0))
    .collect()
}

/// The kinematic baselines: zero slip, the yaw efficiency, and the yaw efficiency with `y_ref`.
fn baselines(c: &Config, table: &SlipTable, repeats: u64) {
    let (mut zeros, mut chis, mut chis_y) = (Vec::new(), Vec::new(), Vec::new());
    for rep in 0..repeats {
        let mut zero = Sums::new();
        let mut chi = Sums::new();
        let mut chi_y = Sums::new();
        for f in &folds(table.rows.len(), rep) {
            let test: Vec<SlipRow> = f.iter().map(|&k| table.rows[k]).collect();
            let train: Vec<SlipRow> = (0..table.rows.len())
                .filter(|k| !f.contains(k))
                .map(|k| table.rows[k])
                .collect();
            let x = fit_chi(c, &train);
            let xy = fit_chi_y(c, &train);
            for row in &test {
                let (b0, a0) = kinematic(c, row, [1.0, 0.0]);
                zero.add(c, row, b0, a0);
                let (b1, a1) = kinematic(c, row, [x, 0.0]);
                chi.add(c, row, b1, a1);
                let (b2, a2) = kinematic(c, row, xy);
                chi_y.add(c, row, b2, a2);
            }
        }
        zeros.push(zero.rms());
        chis.push(chi.rms());
        chis_y.push(chi_y.rms());
    }
    println!("| zero slip (kinematic) | - | {} |", cells(&zeros));
    println!(
        "| one-parameter yaw efficiency | chi = {:.3} | {} |",
        fit_chi(c, &table.rows),
        cells(&chis)
    );
    let [chi, y_ref] = fit_chi_y(c, &table.rows);
    println!(
        "| yaw efficiency + lateral point y_ref | chi = {chi:.3}, y_ref {y_ref:.4} m | {} |",
        cells(&chis_y)
    );
}

/// One model's row: its keys fitted on all rows, and its repeated cross-validation.
fn variant_row((name, sc, keys, common): &Variant, table: &SlipTable, repeats: u64) {
    let t0 = std::time::Instant::now();
    let runs: Vec<[f64; 3]> = (0..repeats)
        .map(|rep| cv(sc, keys, *common, table, &folds(table.rows.len(), rep)))
        .collect();
    let all = fitted(sc, keys, *common, table);
    let values: Vec<String> = keys
        .iter()
        .map(|(k, ..)| format!("{k} {:.4}", all.config.get(k).unwrap()))
        .collect();
    let whole = score(&all.config, table).unwrap();
    println!(
        "| {name} | {} (in-sample {:.4} / {:.4} / {:.3}) | {} |",
        values.join(", "),
        whole.beta_l_m_s,
        whole.beta_r_m_s,
        whole.alpha_rad.unwrap_or(f64::NAN),
        cells(&runs)
    );
    eprintln!("{name}: {:.1} s", t0.elapsed().as_secs_f64());
}

/// Nested cross-validation: in each outer fold the model is chosen among `candidates` by an
/// inner cross-validation on the outer training rows alone, then fitted there and scored on the
/// outer fold.
fn nested(candidates: &[Variant], table: &SlipTable, repeats: u64) {
    let mut nested = Vec::new();
    let mut chosen: Vec<&str> = Vec::new();
    for rep in 0..repeats {
        let mut s = Sums::new();
        for f in &folds(table.rows.len(), 100 + rep) {
            let train_idx: Vec<usize> = (0..table.rows.len()).filter(|k| !f.contains(k)).collect();
            let train = table.subset(&train_idx);
            let inner = folds(train.rows.len(), 200 + rep);
            let (best, _) = candidates
                .iter()
                .map(|(name, sc, keys, common)| {
                    (name, weighted(cv(sc, keys, *common, &train, &inner)))
                })
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            let (name, sc, keys, common) = candidates.iter().find(|v| v.0 == *best).unwrap();
            chosen.push(name);
            let fit = fitted(sc, keys, *common, &train);
            let test = table.subset(f);
            let pred = tracksim_core::slip::predict(&fit.config, &test).unwrap();
            for (row, p) in test.rows.iter().zip(&pred) {
                s.add(&fit.config, row, p.beta_m_s, p.alpha_rad);
            }
        }
        nested.push(s.rms());
    }
    let mut counts: Vec<(&str, usize)> = Vec::new();
    for c in &chosen {
        match counts.iter_mut().find(|x| x.0 == *c) {
            Some(x) => x.1 += 1,
            None => counts.push((c, 1)),
        }
    }
    let picks: Vec<String> = counts.iter().map(|(n, k)| format!("{n} x{k}")).collect();
    println!(
        "| nested: the contact-patch variant chosen by inner CV | chosen: {} | {} |",
        picks.join("; "),
        cells(&nested)
    );
}
