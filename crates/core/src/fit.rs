//! Calibration: fit chosen parameters of a scenario to a measured path, and the sensitivity of the
//! path to each parameter.
//!
//! The fitter minimises the time-aligned position residuals (model.md section 6), or the
//! path-aligned ones (each measured point to the nearest point of the predicted path) for logs whose
//! clocks do not line up, with a bounded
//! Levenberg-Marquardt from several starts (the given values, then points spread through the bounds),
//! optionally with a free clock offset between the log and the run. Parameters are moved in a
//! scaled space where each bound maps to [0, 1] and steps are clamped to it. The uncertainty is
//! the usual linearised one, `cov = s^2 (J^T J)^-1` with `s^2 = SSR / (n - p)`; a parameter whose
//! relative standard error exceeds [`IDENTIFIABLE_REL_SE`] (or whose column of `J` vanishes) is
//! reported as not identifiable from this path instead of with a confident number.

use alloc::{format, string::String, vec::Vec};

use crate::{
    error::SimError,
    metrics::{position_at, PathPoint},
    scenario::Scenario,
};

/// Relative standard error above which a fitted parameter is called not identifiable.
pub const IDENTIFIABLE_REL_SE: f64 = 0.25;

/// A parameter to fit: a key of [`crate::config::PARAMS`] with bounds.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FreeParam {
    /// The key.
    pub key: String,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

impl FreeParam {
    /// The default bounds of a key around its value in `config`: a quarter to four times the
    /// value, within the key's valid range; a value of zero or below (cohesion 0, a negative
    /// speed) gets the key's whole valid range. The one rule the CLI and the app both use.
    ///
    /// Offsets along the body, which may be 0 or negative, are bounded by the vehicle instead:
    /// the centre of pressure `e_cp` within `+-l/3` (the model's own limit), the measurement
    /// reference point `x_ref` within `+-l` (on the vehicle).
    pub fn around(key: &str, config: &crate::Config) -> Option<FreeParam> {
        let spec = crate::config::spec(key)?;
        let v = (spec.get)(config);
        let l = config.params.vehicle.half_length_m;
        let (lo, hi) = match key {
            "e_cp" => (-l / 3.0, l / 3.0),
            "x_ref" => (-l, l),
            _ if v > 0.0 => ((v * 0.25).max(spec.min), (v * 4.0).min(spec.max)),
            _ => (spec.min, spec.max),
        };
        Some(FreeParam {
            key: key.into(),
            lo,
            hi,
        })
    }
}

/// Fitter settings.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FitOptions {
    /// Also fit a clock offset (s) added to the measured times, within `[-max, max]`.
    pub max_time_offset_s: Option<f64>,
    /// Number of starts (the first is the scenario's own values).
    pub starts: usize,
    /// Levenberg-Marquardt iterations per start.
    pub iterations: usize,
    /// Minimise the path-aligned error (each measured point to the nearest point of the predicted
    /// path, whatever the clocks say) instead of the time-aligned one.
    #[cfg_attr(feature = "serde", serde(default))]
    pub path_aligned: bool,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            max_time_offset_s: None,
            starts: 3,
            iterations: 25,
            path_aligned: false,
        }
    }
}

/// The parameters a sensitivity study varies (the CLI and the app both use this list): the
/// vehicle, soil and friction keys and the initial speed.
pub const SENSITIVITY_KEYS: [&str; 12] = [
    "m", "I", "b", "l", "r", "A", "c", "phi", "K", "mu_x", "mu_y", "V0",
];

/// The largest clock offset a fit may search, in s.
pub const MAX_TIME_OFFSET_S: f64 = 60.0;

/// One fitted value.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Fitted {
    /// The key (`t_offset` for the clock offset).
    pub key: String,
    /// The value before the fit.
    pub initial: f64,
    /// The fitted value.
    pub value: f64,
    /// Linearised standard error (infinite when not identifiable).
    pub std_error: f64,
    /// Whether the path determines it (relative standard error below [`IDENTIFIABLE_REL_SE`]).
    pub identifiable: bool,
}

/// The result of a fit.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FitResult {
    /// The fitted values.
    pub params: Vec<Fitted>,
    /// RMS position error before the fit (time- or path-aligned, as fitted), m.
    pub rms_before_m: f64,
    /// RMS position error after the fit, m.
    pub rms_after_m: f64,
    /// Levenberg-Marquardt iterations over all starts.
    pub iterations: usize,
    /// Simulations run.
    pub simulations: usize,
    /// Warnings (parameters not identifiable, bounds reached).
    pub notes: Vec<String>,
}

struct Problem<'a> {
    base: &'a Scenario,
    free: &'a [FreeParam],
    meas: &'a [PathPoint],
    slip: Option<&'a SlipFit>,
    offset: Option<f64>,
    path_aligned: bool,
    sims: usize,
}

impl Problem<'_> {
    fn bounds(&self, k: usize) -> (f64, f64) {
        match self.free.get(k) {
            Some(f) => (f.lo, f.hi),
            None => {
                let m = self.offset.unwrap_or(0.0);
                (-m, m)
            }
        }
    }

    fn value(&self, k: usize, s: f64) -> f64 {
        let (lo, hi) = self.bounds(k);
        lo + s * (hi - lo)
    }

    /// Residuals `[dx_1, dy_1, ...]` at the measured times for scaled parameters `s`; `None` if the
    /// run fails.
    fn residuals(&mut self, s: &[f64]) -> Option<Vec<f64>> {
        let mut sc = self.base.clone();
        for (k, f) in self.free.iter().enumerate() {
            sc.config.set(&f.key, self.value(k, s[k])).ok()?;
        }
        let offset = if self.offset.is_some() {
            self.value(self.free.len(), s[self.free.len()])
        } else {
            0.0
        };
        self.sims += 1;
        if let Some(f) = self.slip {
            let mut warm = f.warm.borrow_mut();
            return crate::slip::residuals_from(&sc.config, &f.table, &f.weights, &mut warm);
        }
        let run = sc.simulate().ok()?;
        let pred: Vec<PathPoint> = run.samples.iter().map(|p| [p.t, p.x, p.y]).collect();
        let mut r = Vec::with_capacity(2 * self.meas.len());
        if self.path_aligned {
            // one distance per point, and a zero to keep the two-per-point layout
            for m in self.meas {
                r.push(crate::metrics::distance_to_path([m[1], m[2]], &pred));
                r.push(0.0);
            }
            return Some(r);
        }
        for m in self.meas {
            // points outside the run's span keep a fixed zero residual so the vector length is stable
            match position_at(&pred, m[0] + offset) {
                Some(p) => {
                    r.push(p[0] - m[1]);
                    r.push(p[1] - m[2]);
                }
                None => {
                    r.push(0.0);
                    r.push(0.0);
                }
            }
        }
        Some(r)
    }
}

fn ssr(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

/// Solve the small symmetric system `a x = b` (Gauss-Jordan with partial pivoting); `None` if singular.
// Row operations read one row while writing another: index loops are the plain way here.
#[allow(clippy::needless_range_loop)]
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() < 1e-300 {
            return None;
        }
        a.swap(p, c);
        b.swap(p, c);
        for r in 0..n {
            if r != c {
                let f = a[r][c] / a[c][c];
                for k in c..n {
                    a[r][k] -= f * a[c][k];
                }
                b[r] -= f * b[c];
            }
        }
    }
    Some((0..n).map(|i| b[i] / a[i][i]).collect())
}

fn jacobian(pb: &mut Problem<'_>, s: &[f64], r0: &[f64]) -> Option<Vec<Vec<f64>>> {
    let mut cols = Vec::with_capacity(s.len());
    for k in 0..s.len() {
        let h = if s[k] > 0.5 { -1e-4 } else { 1e-4 };
        let mut t = s.to_vec();
        t[k] += h;
        let r = pb.residuals(&t)?;
        cols.push(
            r.iter()
                .zip(r0)
                .map(|(a, b)| (a - b) / h)
                .collect::<Vec<f64>>(),
        );
    }
    Some(cols)
}

fn normal_matrix(cols: &[Vec<f64>]) -> Vec<Vec<f64>> {
    cols.iter()
        .map(|a| {
            cols.iter()
                .map(|b| a.iter().zip(b).map(|(x, y)| x * y).sum())
                .collect()
        })
        .collect()
}

/// What a slip fit compares with, and each row's last steady state: the next solve of a row
/// starts from it (parameters change little between evaluations, so Newton takes one or two
/// iterations instead of five or more from the previous row).
#[derive(Clone, Debug)]
struct SlipFit {
    table: crate::slip::SlipTable,
    weights: crate::slip::SlipWeights,
    warm: core::cell::RefCell<Vec<Option<[f64; 3]>>>,
}

/// A fit that can be advanced one Levenberg-Marquardt iteration at a time (the app runs it across
/// frames); [`fit`] runs it to the end.
#[derive(Clone, Debug)]
pub struct FitJob {
    base: Scenario,
    free: Vec<FreeParam>,
    meas: Vec<PathPoint>,
    slip: Option<SlipFit>,
    opt: FitOptions,
    sims: usize,
    n_res: usize,
    rms_before_m: f64,
    s0: Vec<f64>,
    best: (f64, Vec<f64>, Vec<f64>),
    start: usize,
    /// The current start's point, residuals, damping and iteration count.
    current: Option<(Vec<f64>, Vec<f64>, f64, usize)>,
    iterations: usize,
    done: bool,
}

impl<'a> Problem<'a> {
    /// The problem of a job's fields (borrowed one by one, so the job's other fields stay free).
    fn of(
        base: &'a Scenario,
        free: &'a [FreeParam],
        meas: &'a [PathPoint],
        slip: Option<&'a SlipFit>,
        opt: &FitOptions,
    ) -> Self {
        Problem {
            base,
            free,
            meas,
            slip,
            offset: opt.max_time_offset_s,
            path_aligned: opt.path_aligned,
            sims: 0,
        }
    }
}

/// Every free key known, its bounds valid and ordered.
fn check_free(free: &[FreeParam]) -> Result<(), SimError> {
    let bad = |what: String| SimError::Input { what };
    for f in free {
        let spec = crate::config::spec(&f.key)
            .ok_or_else(|| bad(format!("unknown parameter `{}`", f.key)))?;
        spec.check(f.lo)
            .and_then(|()| spec.check(f.hi))
            .map_err(SimError::Param)?;
        if f.lo >= f.hi {
            return Err(bad(format!(
                "bounds of `{}`: {} is not below {}",
                f.key, f.lo, f.hi
            )));
        }
    }
    Ok(())
}

impl FitJob {
    fn problem(&self) -> Problem<'_> {
        Problem::of(
            &self.base,
            &self.free,
            &self.meas,
            self.slip.as_ref(),
            &self.opt,
        )
    }

    /// Check the request and evaluate the starting point.
    pub fn new(
        base: &Scenario,
        free: &[FreeParam],
        meas: &[PathPoint],
        opt: &FitOptions,
    ) -> Result<Self, SimError> {
        let bad = |what: String| SimError::Input { what };
        if meas.len() < 3 {
            return Err(bad("the measured path needs at least 3 points".into()));
        }
        check_free(free)?;
        if free.is_empty() && opt.max_time_offset_s.is_none() {
            return Err(bad("no parameter to fit".into()));
        }
        if let Some(o) = opt.max_time_offset_s {
            if !(o.is_finite() && o > 0.0 && o <= MAX_TIME_OFFSET_S) {
                return Err(bad(format!(
                    "the clock offset bound {} s is out of range; valid range (0, {MAX_TIME_OFFSET_S}] s",
                    crate::config::num(o)
                )));
            }
        }
        if meas
            .iter()
            .any(|p| !(p[0].is_finite() && p[1].is_finite() && p[2].is_finite()))
        {
            return Err(bad("the measured path has a non-finite value".into()));
        }
        if meas.windows(2).any(|w| w[1][0] <= w[0][0]) {
            return Err(bad("the measured times must increase strictly".into()));
        }
        if !opt.path_aligned {
            // every measured time must fall inside the run (with the clock offset allowed)
            let slack = opt.max_time_offset_s.unwrap_or(0.0);
            let t_end = base.config.run.t_end_s;
            let (first, last) = (meas[0][0], meas[meas.len() - 1][0]);
            if first < -slack - 1e-9 || last > t_end + slack + 1e-9 {
                let lo = first.max(0.0);
                let hi = last.min(t_end);
                let overlap = if hi > lo {
                    format!("they overlap from {lo} s to {hi} s")
                } else {
                    "they do not overlap".into()
                };
                return Err(bad(format!(
                    "the measured times run from {first} s to {last} s but the run from 0 to {t_end} s ({overlap}); set t_end to at least {} s, or fit the path's shape alone (path-aligned)",
                    libm::ceil(last + slack)
                )));
            }
        }
        if opt.path_aligned && opt.max_time_offset_s.is_some() {
            return Err(bad(
                "a path-aligned fit ignores the clocks: it has no clock offset to fit".into(),
            ));
        }
        Self::start(
            base,
            free,
            meas.to_vec(),
            None,
            opt,
            "the run at the starting values fails",
        )
    }

    /// A fit of `free` to a table of measured steady states (slip velocities and side-slip
    /// angles, weighted by `weights`) with the same Levenberg-Marquardt, bounds, standard errors
    /// and identifiability report as the path fit. Its RMS figures are of the weighted residuals
    /// per row (m/s).
    pub fn new_slip(
        base: &Scenario,
        free: &[FreeParam],
        table: &crate::slip::SlipTable,
        weights: &crate::slip::SlipWeights,
        opt: &FitOptions,
    ) -> Result<Self, SimError> {
        let bad = |what: String| SimError::Input { what };
        if free.is_empty() {
            return Err(bad("no parameter to fit".into()));
        }
        if opt.max_time_offset_s.is_some() || opt.path_aligned {
            return Err(bad(
                "a slip fit has no clocks or path: no time offset, not path-aligned".into(),
            ));
        }
        check_free(free)?;
        if !(weights.beta.is_finite()
            && weights.alpha_m_s_per_rad.is_finite()
            && weights.beta >= 0.0
            && weights.alpha_m_s_per_rad >= 0.0
            && weights.beta + weights.alpha_m_s_per_rad > 0.0)
        {
            return Err(bad(
                "slip weights must be finite, non-negative and not both 0".into(),
            ));
        }
        Self::start(
            base,
            free,
            Vec::new(),
            Some(SlipFit {
                table: table.clone(),
                weights: *weights,
                warm: core::cell::RefCell::new(alloc::vec![None; table.rows.len()]),
            }),
            opt,
            "no steady state at the starting values",
        )
    }

    /// The job of a checked request: evaluate the starting point (the scenario's values clamped
    /// into the bounds, a clock offset of 0) and keep it as the best so far.
    fn start(
        base: &Scenario,
        free: &[FreeParam],
        meas: Vec<PathPoint>,
        slip: Option<SlipFit>,
        opt: &FitOptions,
        fails: &str,
    ) -> Result<Self, SimError> {
        let mut job = Self {
            base: base.clone(),
            free: free.to_vec(),
            meas,
            slip,
            opt: opt.clone(),
            sims: 0,
            n_res: 0,
            rms_before_m: 0.0,
            s0: Vec::new(),
            best: (f64::INFINITY, Vec::new(), Vec::new()),
            start: 0,
            current: None,
            iterations: 0,
            done: false,
        };
        let mut s0: Vec<f64> = free
            .iter()
            .map(|f| {
                let v = base.config.get(&f.key).unwrap_or(f.lo);
                ((v - f.lo) / (f.hi - f.lo)).clamp(0.0, 1.0)
            })
            .collect();
        if opt.max_time_offset_s.is_some() {
            s0.push(0.5);
        }
        let mut pb = job.problem();
        let r_init = pb
            .residuals(&s0)
            .ok_or_else(|| SimError::Input { what: fails.into() })?;
        job.sims += pb.sims;
        job.n_res = r_init.len();
        job.rms_before_m = job.rms_of(ssr(&r_init));
        job.best = (ssr(&r_init), s0.clone(), r_init);
        job.s0 = s0;
        Ok(job)
    }

    /// The RMS per measured point (two residuals per path point, three per slip-table row) of a
    /// sum of squared residuals.
    fn rms_of(&self, ssr: f64) -> f64 {
        let per_point = if self.slip.is_some() { 3 } else { 2 };
        crate::float::sqrt(ssr / (self.n_res / per_point).max(1) as f64)
    }

    /// The scenario with the best values found so far.
    pub fn best_scenario(&self) -> Scenario {
        let mut sc = self.base.clone();
        let pb = self.problem();
        for (k, f) in self.free.iter().enumerate() {
            if let Some(&s) = self.best.1.get(k) {
                let _ = sc.config.set(&f.key, pb.value(k, s));
            }
        }
        sc
    }

    /// Fraction done (by iterations budgeted).
    pub fn progress(&self) -> f64 {
        if self.done {
            return 1.0;
        }
        let per = self.opt.iterations.max(1) as f64;
        let it = self.current.as_ref().map_or(0.0, |c| c.3 as f64);
        ((self.start as f64 + it / per) / self.opt.starts.max(1) as f64).min(0.999)
    }

    /// Whether the fit has finished.
    pub fn is_done(&self) -> bool {
        self.done
    }

    /// One Levenberg-Marquardt iteration (or the next start); true once the fit has finished.
    pub fn step(&mut self) -> bool {
        if self.done {
            return true;
        }
        let p = self.s0.len();
        let starts = self.opt.starts.max(1);
        let mut pb = Problem::of(
            &self.base,
            &self.free,
            &self.meas,
            self.slip.as_ref(),
            &self.opt,
        );
        if self.current.is_none() {
            let s = if self.start == 0 {
                self.s0.clone()
            } else {
                // further starts spread through the box (a fixed, golden-ratio sequence per axis)
                (0..p)
                    .map(|k| {
                        libm::fmod(
                            0.5 + (self.start as f64) * 0.618_034 * (k as f64 + 1.0),
                            1.0,
                        )
                    })
                    .collect()
            };
            match pb.residuals(&s) {
                Some(r) => self.current = Some((s, r, 1e-3, 0)),
                None => self.start += 1,
            }
        } else if let Some((mut s, mut r, mut lambda, it)) = self.current.take() {
            self.iterations += 1;
            let mut improved = false;
            if let Some(j) = jacobian(&mut pb, &s, &r) {
                let a = normal_matrix(&j);
                let g: Vec<f64> = j
                    .iter()
                    .map(|c| c.iter().zip(&r).map(|(x, y)| x * y).sum())
                    .collect();
                for _ in 0..8 {
                    let mut damped = a.clone();
                    for k in 0..p {
                        damped[k][k] += lambda * (a[k][k] + 1e-12);
                    }
                    let Some(step) = solve(damped, g.iter().map(|v| -v).collect()) else {
                        break;
                    };
                    let t: Vec<f64> = s
                        .iter()
                        .zip(&step)
                        .map(|(x, d)| (x + d).clamp(0.0, 1.0))
                        .collect();
                    if let Some(rt) = pb.residuals(&t) {
                        if ssr(&rt) < ssr(&r) {
                            let gain = (ssr(&r) - ssr(&rt)) / ssr(&r).max(1e-300);
                            s = t;
                            r = rt;
                            lambda = (lambda * 0.3).max(1e-9);
                            improved = gain > 1e-10;
                            break;
                        }
                    }
                    lambda *= 10.0;
                }
            }
            if improved && it + 1 < self.opt.iterations {
                self.current = Some((s, r, lambda, it + 1));
            } else {
                if ssr(&r) < self.best.0 {
                    self.best = (ssr(&r), s, r);
                }
                self.start += 1;
            }
        }
        self.sims += pb.sims;
        if self.current.is_none() && self.start >= starts {
            self.done = true;
        }
        self.done
    }

    /// The result (the best point found so far, if not finished).
    pub fn result(&self) -> FitResult {
        let (best_ssr, s, r) = self.best.clone();
        let p = s.len();
        let mut pb = self.problem();
        let mut notes = Vec::new();
        // linearised uncertainty in the parameters' own units
        let j = jacobian(&mut pb, &s, &r).unwrap_or_default();
        let dof = (self.n_res as f64 - p as f64).max(1.0);
        let s2 = best_ssr / dof;
        let a = normal_matrix(&j);
        let mut se = alloc::vec![f64::INFINITY; p];
        for k in 0..p {
            let mut e = alloc::vec![0.0; p];
            e[k] = 1.0;
            if let Some(col) = solve(a.clone(), e) {
                if col[k] > 0.0 && col[k].is_finite() {
                    let (lo, hi) = pb.bounds(k);
                    se[k] = crate::float::sqrt(s2 * col[k]) * (hi - lo);
                }
            }
        }
        let mut params = Vec::with_capacity(p);
        for k in 0..p {
            let (key, initial) = match self.free.get(k) {
                Some(f) => (
                    f.key.clone(),
                    self.base.config.get(&f.key).unwrap_or(f64::NAN),
                ),
                None => ("t_offset".into(), 0.0),
            };
            let value = pb.value(k, s[k]);
            let scale = if key == "t_offset" {
                1.0
            } else {
                value.abs().max(1e-12)
            };
            let identifiable = se[k].is_finite() && se[k] / scale < IDENTIFIABLE_REL_SE;
            if !identifiable {
                let from = if self.slip.is_some() {
                    "this table"
                } else {
                    "this path"
                };
                notes.push(format!(
                    "`{key}` is not identifiable from {from} (standard error {:.3e} against a value of {:.3e}): do not trust its fitted value",
                    se[k], value
                ));
            }
            if s[k] <= 1e-9 || s[k] >= 1.0 - 1e-9 {
                notes.push(format!(
                    "`{key}` ended on a bound ({value}); widen the bounds if that is not physical"
                ));
            }
            params.push(Fitted {
                key,
                initial,
                value,
                std_error: se[k],
                identifiable,
            });
        }
        FitResult {
            params,
            rms_before_m: self.rms_before_m,
            rms_after_m: self.rms_of(best_ssr),
            iterations: self.iterations,
            simulations: self.sims + pb.sims,
            notes,
        }
    }
}

/// Fit `free` (and the clock offset if asked) of `base` to the measured path `meas` (`[t, x, y]`).
pub fn fit(
    base: &Scenario,
    free: &[FreeParam],
    meas: &[PathPoint],
    opt: &FitOptions,
) -> Result<FitResult, SimError> {
    let mut job = FitJob::new(base, free, meas, opt)?;
    while !job.step() {}
    Ok(job.result())
}

/// The end-point change of a run when one parameter moves by `+-percent`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Sensitivity {
    /// The key.
    pub key: String,
    /// End-point displacement for `-percent`, m.
    pub minus_m: f64,
    /// End-point displacement for `+percent`, m.
    pub plus_m: f64,
    /// The two varied paths `[t, x, y]` (for drawing the fan), minus then plus.
    pub paths: [Vec<PathPoint>; 2],
}

/// Vary each key by `+-percent` % (clamped into its valid range) and record how far the end point
/// moves; sorted by the larger change, largest first (a tornado chart's order).
pub fn sensitivity(
    base: &Scenario,
    keys: &[&str],
    percent: f64,
) -> Result<Vec<Sensitivity>, SimError> {
    let nominal = base.simulate()?;
    let end = |r: &crate::Run| {
        let e = r.samples[r.samples.len() - 1];
        (e.x, e.y)
    };
    let (x0, y0) = end(&nominal);
    let mut out = Vec::new();
    for &key in keys {
        let spec = crate::config::spec(key).ok_or_else(|| SimError::Input {
            what: format!("unknown parameter `{key}`"),
        })?;
        let v = (spec.get)(&base.config);
        let mut moved = [0.0; 2];
        let mut paths = [Vec::new(), Vec::new()];
        for (k, sign) in [-1.0, 1.0].into_iter().enumerate() {
            let mut sc = base.clone();
            let val = (v * (1.0 + sign * percent / 100.0)).clamp(spec.min, spec.max);
            sc.config.set(key, val)?;
            let r = sc.simulate()?;
            let (x, y) = end(&r);
            moved[k] = libm::hypot(x - x0, y - y0);
            paths[k] = r.samples.iter().map(|s| [s.t, s.x, s.y]).collect();
        }
        out.push(Sensitivity {
            key: key.into(),
            minus_m: moved[0],
            plus_m: moved[1],
            paths,
        });
    }
    out.sort_by(|a, b| b.minus_m.max(b.plus_m).total_cmp(&a.minus_m.max(a.plus_m)));
    Ok(out)
}
