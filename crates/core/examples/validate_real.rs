//! k-fold cross-validation of the models on the MAXXII slip table (docs/validation-real.md):
//!
//!     cargo run --release -p tracksim-core --example validate_real -- data/maxxii-indoor/slip-train.csv
//!
//! Each model's parameters are fitted on four fifths of the rows and scored on the fifth it was
//! not fitted on; the table prints the RMS over all held-out rows (m/s for beta, rad for alpha
//! over the rows moving at >= 0.05 m/s), and the fit on all rows.
#![allow(missing_docs)]

use tracksim_core::{
    fit::{FitJob, FitOptions, FreeParam},
    presets,
    slip::{alpha_counts, angle_diff, score, SlipRow, SlipTable, SlipWeights},
    Config, Scenario,
};

const FOLDS: usize = 5;

/// A model to cross-validate: its name, base scenario and free keys with bounds.
type Variant<'a> = (&'a str, Scenario, Vec<(&'a str, f64, f64)>);

fn folds(n: usize) -> Vec<Vec<usize>> {
    // a fixed shuffle (xorshift), then round-robin
    let mut idx: Vec<usize> = (0..n).collect();
    let mut s = 0x2545_f491_4f6c_dd1du64;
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
    fn text(&self) -> String {
        format!(
            "{:.4} | {:.4} | {:.3}",
            (self.l / self.n as f64).sqrt(),
            (self.r / self.n as f64).sqrt(),
            (self.a / self.na.max(1) as f64).sqrt()
        )
    }
}

/// Kinematic prediction with a yaw efficiency `chi` (1: no slip at all).
fn kinematic(c: &Config, row: &SlipRow, chi: f64) -> ([f64; 2], f64) {
    let (r, b) = (
        c.params.vehicle.sprocket_radius_m,
        c.params.vehicle.half_track_m,
    );
    let [wl, wr] = row.omega_rad_s;
    let u = r * (wl + wr) / 2.0;
    let w = chi * r * (wr - wl) / (2.0 * b);
    (
        [r * wl - (u - b * w), r * wr - (u + b * w)],
        (0.0f64).atan2(u),
    )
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

fn fitted(base: &Scenario, keys: &[(&str, f64, f64)], train: &SlipTable) -> Scenario {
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
    let mut job = FitJob::new_slip(base, &free, train, &SlipWeights::default(), &opt).unwrap();
    while !job.step() {}
    job.best_scenario()
}

fn main() {
    let path = std::env::args().nth(1).expect("the slip table's path");
    let table = SlipTable::from_csv(&std::fs::read_to_string(path).unwrap()).unwrap();
    let base = presets::find("maxxii-indoor-turn").unwrap().scenario();
    let c = base.config;
    let parts = folds(table.rows.len());
    let mut paper_a = base.clone();
    paper_a.config.set("track_model", 0.0).unwrap();
    let variants: Vec<Variant> = vec![
        (
            "paper A's model: mu_y, K, mu_x, phi",
            paper_a,
            vec![
                ("mu_y", 0.05, 2.0),
                ("K", 1e-4, 0.1),
                ("mu_x", 0.0, 0.5),
                ("phi", 0.05, 1.4),
            ],
        ),
        (
            "contact patch: phi, K, mu_x",
            base.clone(),
            vec![("phi", 0.05, 1.4), ("K", 1e-4, 0.1), ("mu_x", 0.0, 0.5)],
        ),
        (
            "contact patch + slip-speed friction k_v",
            base.clone(),
            vec![
                ("phi", 0.05, 1.4),
                ("K", 1e-4, 0.1),
                ("mu_x", 0.0, 0.5),
                ("k_v", 0.0, 50.0),
            ],
        ),
        (
            "contact patch + k_v + centre of pressure e_cp",
            base.clone(),
            vec![
                ("phi", 0.05, 1.4),
                ("K", 1e-4, 0.1),
                ("mu_x", 0.0, 0.5),
                ("k_v", 0.0, 50.0),
                ("e_cp", -0.11, 0.11),
            ],
        ),
        (
            "contact patch + k_v + e_cp + reference point x_ref",
            base.clone(),
            vec![
                ("phi", 0.05, 1.4),
                ("K", 1e-4, 0.1),
                ("mu_x", 0.0, 0.5),
                ("k_v", 0.0, 50.0),
                ("e_cp", -0.11, 0.11),
                ("x_ref", -0.3, 0.3),
            ],
        ),
    ];
    println!("| model | fitted | CV beta_l m/s | CV beta_r m/s | CV alpha rad |");
    println!("|---|---|---|---|---|");
    // baselines
    let mut zero = Sums::new();
    let mut chi = Sums::new();
    let mut chis = Vec::new();
    for f in &parts {
        let test: Vec<SlipRow> = f.iter().map(|&k| table.rows[k]).collect();
        let train: Vec<SlipRow> = (0..table.rows.len())
            .filter(|k| !f.contains(k))
            .map(|k| table.rows[k])
            .collect();
        let x = fit_chi(&c, &train);
        chis.push(x);
        for row in &test {
            let (b0, a0) = kinematic(&c, row, 1.0);
            zero.add(&c, row, b0, a0);
            let (b1, a1) = kinematic(&c, row, x);
            chi.add(&c, row, b1, a1);
        }
    }
    println!("| zero slip (kinematic) | - | {} |", zero.text());
    println!(
        "| one-parameter yaw efficiency | chi = {:.3} | {} |",
        chis.iter().sum::<f64>() / chis.len() as f64,
        chi.text()
    );
    for (name, sc, keys) in &variants {
        let t0 = std::time::Instant::now();
        let mut s = Sums::new();
        for f in &parts {
            let test = table.subset(f);
            let train_idx: Vec<usize> = (0..table.rows.len()).filter(|k| !f.contains(k)).collect();
            let train = table.subset(&train_idx);
            let fit = fitted(sc, keys, &train);
            let pred = tracksim_core::slip::predict(&fit.config, &test).unwrap();
            for (row, p) in test.rows.iter().zip(&pred) {
                s.add(&fit.config, row, p.beta_m_s, p.alpha_rad);
            }
        }
        let all = fitted(sc, keys, &table);
        let values: Vec<String> = keys
            .iter()
            .map(|(k, ..)| format!("{k} {:.4}", all.config.get(k).unwrap()))
            .collect();
        let whole = score(&all.config, &table).unwrap();
        println!(
            "| {name} | {} (all rows: {:.4} / {:.4} / {:.3}) | {} |",
            values.join(", "),
            whole.beta_l_m_s,
            whole.beta_r_m_s,
            whole.alpha_rad.unwrap_or(f64::NAN),
            s.text()
        );
        eprintln!("{name}: {:.1} s", t0.elapsed().as_secs_f64());
    }
}
