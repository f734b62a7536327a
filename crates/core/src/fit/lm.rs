//! The bounded Levenberg-Marquardt job: one iteration per `step`, several starts, the best point
//! kept, and the linearised uncertainty of the result.

use alloc::{format, string::String, vec::Vec};

use super::{
    iteration::{iteration, start_point},
    problem::{check_free, jacobian, ssr, Problem, SlipFit},
    segments::{SegmentRun, SegmentsFit},
    uncertainty, FitOptions, FitResult, Fitted, FreeParam, MAX_TIME_OFFSET_S,
};
use crate::{error::SimError, metrics::PathPoint, scenario::Scenario};

/// The best point so far: its sum of squared residuals, scaled parameters and residuals, and the
/// Jacobian of its start's last iteration where that stands for the point's own (see
/// [`FitJob::result`]).
#[derive(Clone, Debug)]
struct Best {
    ssr: f64,
    s: Vec<f64>,
    r: Vec<f64>,
    j: Option<Vec<Vec<f64>>>,
}

/// The start being iterated: its point, residuals, damping and iteration count.
#[derive(Clone, Debug)]
struct Start {
    s: Vec<f64>,
    r: Vec<f64>,
    lambda: f64,
    iteration: usize,
}

/// A fit that can be advanced one Levenberg-Marquardt iteration at a time (the app runs it across
/// frames); [`fit`](super::fit) runs it to the end.
#[derive(Clone, Debug)]
pub struct FitJob {
    base: Scenario,
    free: Vec<FreeParam>,
    meas: Vec<PathPoint>,
    slip: Option<SlipFit>,
    segments: Option<SegmentsFit>,
    opt: FitOptions,
    sims: usize,
    n_res: usize,
    rms_before_m: f64,
    s0: Vec<f64>,
    best: Best,
    start: usize,
    current: Option<Start>,
    iterations: usize,
    done: bool,
}

impl FitJob {
    fn problem(&self) -> Problem<'_> {
        Problem::of(
            &self.base,
            &self.free,
            &self.meas,
            self.slip.as_ref(),
            self.segments.as_ref(),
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

    /// A fit of `free` over many runs at once ([`super::segments`]): the sum of every segment's
    /// squared residuals, each run started and driven from its own segment. The first segment's
    /// scenario gives the starting values (the free keys are common to all); its RMS figures are
    /// of the residuals per measured sample (m; a heading residual counts
    /// [`super::segments::YAW_WEIGHT_M_PER_RAD`] m per rad).
    pub fn new_segments(
        runs: Vec<SegmentRun>,
        free: &[FreeParam],
        opt: &FitOptions,
    ) -> Result<Self, SimError> {
        let bad = |what: String| SimError::Input { what };
        let Some(first) = runs.first() else {
            return Err(bad("no segment to fit".into()));
        };
        if free.is_empty() {
            return Err(bad("no parameter to fit".into()));
        }
        if opt.max_time_offset_s.is_some() || opt.path_aligned {
            return Err(bad(
                "a fit over segments compares each at its own times: no time offset, not path-aligned".into(),
            ));
        }
        check_free(free)?;
        for (k, r) in runs.iter().enumerate() {
            let t_end = r.scenario.config.run.t_end_s;
            if r.path.is_empty()
                || r.path.windows(2).any(|w| w[1][0] <= w[0][0])
                || r.path[0][0] < 0.0
                || r.path[r.path.len() - 1][0] > t_end + 1e-9
                || r.psi.as_ref().is_some_and(|p| p.len() != r.path.len())
            {
                return Err(bad(format!(
                    "segment {}: its samples must increase in time inside its run (0 to {t_end} s), one heading per sample",
                    k + 1
                )));
            }
        }
        let base = first.scenario.clone();
        Self::start_with(
            &base,
            free,
            Vec::new(),
            None,
            Some(SegmentsFit { runs }),
            opt,
            "a segment's run at the starting values fails",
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
            && weights.common.is_finite()
            && weights.beta >= 0.0
            && weights.alpha_m_s_per_rad >= 0.0
            && weights.common >= 0.0
            && weights.beta + weights.alpha_m_s_per_rad > 0.0)
        {
            return Err(bad(
                "slip weights must be finite, non-negative and beta and alpha not both 0".into(),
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
        Self::start_with(base, free, meas, slip, None, opt, fails)
    }

    /// [`FitJob::start`] with the segments of a fit over many runs.
    fn start_with(
        base: &Scenario,
        free: &[FreeParam],
        meas: Vec<PathPoint>,
        slip: Option<SlipFit>,
        segments: Option<SegmentsFit>,
        opt: &FitOptions,
        fails: &str,
    ) -> Result<Self, SimError> {
        let mut job = Self {
            base: base.clone(),
            free: free.to_vec(),
            meas,
            slip,
            segments,
            opt: opt.clone(),
            sims: 0,
            n_res: 0,
            rms_before_m: 0.0,
            s0: Vec::new(),
            best: Best {
                ssr: f64::INFINITY,
                s: Vec::new(),
                r: Vec::new(),
                j: None,
            },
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
        job.best = Best {
            ssr: ssr(&r_init),
            s: s0.clone(),
            r: r_init,
            j: None,
        };
        job.s0 = s0;
        Ok(job)
    }

    /// The RMS per measured point (two residuals per path point, three per slip-table row) of a
    /// sum of squared residuals.
    fn rms_of(&self, ssr: f64) -> f64 {
        let per_point = match (&self.slip, &self.segments) {
            (Some(_), _) => 3,
            (None, Some(s)) => s.per_point(),
            (None, None) => 2,
        };
        crate::float::sqrt(ssr / (self.n_res / per_point).max(1) as f64)
    }

    /// The scenario with the best values found so far.
    pub fn best_scenario(&self) -> Scenario {
        let mut sc = self.base.clone();
        let pb = self.problem();
        for (k, f) in self.free.iter().enumerate() {
            if let Some(&s) = self.best.s.get(k) {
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
        let it = self.current.as_ref().map_or(0.0, |c| c.iteration as f64);
        ((self.start as f64 + it / per) / self.opt.starts.max(1) as f64).min(0.999)
    }

    /// Whether the fit has finished.
    pub fn is_done(&self) -> bool {
        self.done
    }

    /// Iterate while `more()` says so (checked after each iteration: a frame's time budget);
    /// true once the fit has finished.
    pub fn step_while(&mut self, mut more: impl FnMut() -> bool) -> bool {
        while !self.step() {
            if !more() {
                return false;
            }
        }
        true
    }

    /// One Levenberg-Marquardt iteration (or the next start); true once the fit has finished.
    pub fn step(&mut self) -> bool {
        if self.done {
            return true;
        }
        let starts = self.opt.starts.max(1);
        let mut pb = Problem::of(
            &self.base,
            &self.free,
            &self.meas,
            self.slip.as_ref(),
            self.segments.as_ref(),
            &self.opt,
        );
        if self.current.is_none() {
            let s = start_point(&self.s0, self.start);
            match pb.residuals(&s) {
                Some(r) => {
                    self.current = Some(Start {
                        s,
                        r,
                        lambda: 1e-3,
                        iteration: 0,
                    })
                }
                None => self.start += 1,
            }
        } else if let Some(Start {
            mut s,
            mut r,
            mut lambda,
            iteration: it,
        }) = self.current.take()
        {
            self.iterations += 1;
            let it_out = iteration(&mut pb, s, r, lambda, self.opt.min_gain);
            let (improved, j) = (it_out.improved, it_out.jacobian);
            (s, r, lambda) = (it_out.s, it_out.r, it_out.lambda);
            if improved && it + 1 < self.opt.iterations {
                self.current = Some(Start {
                    s,
                    r,
                    lambda,
                    iteration: it + 1,
                });
            } else {
                if ssr(&r) < self.best.ssr {
                    // the start converged: its last step (if any) gained less than `min_gain`
                    // of the sum, and the Jacobian it was taken with stands for the point's
                    let j = if improved { None } else { j };
                    self.best = Best {
                        ssr: ssr(&r),
                        s,
                        r,
                        j,
                    };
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
        let Best {
            ssr: best_ssr,
            s,
            r,
            j,
        } = self.best.clone();
        let p = s.len();
        let mut pb = self.problem();
        let mut notes = Vec::new();
        // linearised uncertainty in the parameters' own units, from the Jacobian of the
        // converged start's last iteration (taken where it stood, at most a step gaining less
        // than `min_gain` of the sum away: a fit over many runs saves as many evaluations as it
        // has parameters) or else computed here
        let j = j.or_else(|| jacobian(&mut pb, &s, &r)).unwrap_or_default();
        let se = uncertainty::standard_errors(p, &j, best_ssr, self.n_res, |k| {
            let (lo, hi) = pb.bounds(k);
            hi - lo
        });
        let from = match (&self.slip, &self.segments) {
            (Some(_), _) => "this table",
            (None, Some(_)) => "these segments",
            (None, None) => "this path",
        };
        let mut params = Vec::with_capacity(p);
        for k in 0..p {
            let (key, initial) = match self.free.get(k) {
                Some(f) => (
                    f.key.clone(),
                    self.base.config.get(&f.key).unwrap_or(f64::NAN),
                ),
                None => (super::TIME_OFFSET_KEY.into(), 0.0),
            };
            let value = pb.value(k, s[k]);
            let scale = if key == super::TIME_OFFSET_KEY {
                1.0
            } else {
                value.abs().max(1e-12)
            };
            let identifiable = uncertainty::identifiable(se[k], scale);
            notes.extend(uncertainty::notes(
                &key,
                value,
                se[k],
                identifiable,
                s[k],
                from,
            ));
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
