//! What a fit minimises: the residuals of a parameter point (scaled into its bounds) against a
//! measured path or a slip table, their Jacobian, and the checks of a request.

use alloc::{format, string::String, vec::Vec};

use super::{segments::SegmentsFit, FitOptions, FreeParam};
use crate::{
    error::SimError,
    metrics::{position_at, PathPoint},
    scenario::Scenario,
};

/// The most free parameters (and clock offset) of one fit: the dense solver's size.
pub const MAX_FREE: usize = crate::lu::MAX_DIM;

pub(super) struct Problem<'a> {
    pub(super) base: &'a Scenario,
    pub(super) free: &'a [FreeParam],
    pub(super) meas: &'a [PathPoint],
    pub(super) slip: Option<&'a SlipFit>,
    pub(super) segments: Option<&'a SegmentsFit>,
    pub(super) offset: Option<f64>,
    pub(super) path_aligned: bool,
    pub(super) sims: usize,
}

impl Problem<'_> {
    pub(super) fn bounds(&self, k: usize) -> (f64, f64) {
        match self.free.get(k) {
            Some(f) => (f.lo, f.hi),
            None => {
                let m = self.offset.unwrap_or(0.0);
                (-m, m)
            }
        }
    }

    pub(super) fn value(&self, k: usize, s: f64) -> f64 {
        let (lo, hi) = self.bounds(k);
        lo + s * (hi - lo)
    }

    /// Residuals `[dx_1, dy_1, ...]` at the measured times for scaled parameters `s`; `None` if the
    /// run fails.
    pub(super) fn residuals(&mut self, s: &[f64]) -> Option<Vec<f64>> {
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
        if let Some(segs) = self.segments {
            self.sims += segs.runs.len() - 1;
            let values: Vec<f64> = (0..self.free.len()).map(|k| self.value(k, s[k])).collect();
            return segs.residuals(self.free, &values);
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

pub(super) fn ssr(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

pub(super) fn jacobian(pb: &mut Problem<'_>, s: &[f64], r0: &[f64]) -> Option<Vec<Vec<f64>>> {
    let mut cols = Vec::with_capacity(s.len());
    for k in 0..s.len() {
        // a step into the box; where the run fails there (a stiff corner), the other side
        let mut h = if s[k] > 0.5 { -1e-4 } else { 1e-4 };
        let mut t = s.to_vec();
        t[k] += h;
        let r = match pb.residuals(&t) {
            Some(r) => r,
            None => {
                h = -h;
                t[k] = (s[k] + h).clamp(0.0, 1.0);
                h = t[k] - s[k];
                if h == 0.0 {
                    return None;
                }
                pb.residuals(&t)?
            }
        };
        cols.push(
            r.iter()
                .zip(r0)
                .map(|(a, b)| (a - b) / h)
                .collect::<Vec<f64>>(),
        );
    }
    Some(cols)
}

pub(super) fn normal_matrix(cols: &[Vec<f64>]) -> Vec<Vec<f64>> {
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
pub(super) struct SlipFit {
    pub(super) table: crate::slip::SlipTable,
    pub(super) weights: crate::slip::SlipWeights,
    pub(super) warm: core::cell::RefCell<Vec<Option<[f64; 3]>>>,
}

impl<'a> Problem<'a> {
    /// The problem of a job's fields (borrowed one by one, so the job's other fields stay free).
    pub(super) fn of(
        base: &'a Scenario,
        free: &'a [FreeParam],
        meas: &'a [PathPoint],
        slip: Option<&'a SlipFit>,
        segments: Option<&'a SegmentsFit>,
        opt: &FitOptions,
    ) -> Self {
        Problem {
            base,
            free,
            meas,
            slip,
            segments,
            offset: opt.max_time_offset_s,
            path_aligned: opt.path_aligned,
            sims: 0,
        }
    }
}

/// Every free key known, its bounds valid and ordered.
pub(super) fn check_free(free: &[FreeParam]) -> Result<(), SimError> {
    let bad = |what: String| SimError::Input { what };
    if free.len() + 1 > MAX_FREE {
        return Err(bad(format!(
            "{} free parameters: a fit takes at most {}",
            free.len(),
            MAX_FREE - 1
        )));
    }
    for f in free {
        let spec = crate::config::spec(&f.key)
            .ok_or_else(|| bad(format!("unknown parameter `{}`", f.key)))?;
        if spec.flag {
            return Err(bad(format!(
                "`{}` is a switch (0 or 1), not a value a fit can move",
                f.key
            )));
        }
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
