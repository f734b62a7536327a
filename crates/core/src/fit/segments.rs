//! A fit over many runs at once: every segment of a log is its own run (started and driven from
//! its own rows, [`crate::log_run`]), and the fit minimises the sum of their squared residuals:
//! per measured sample `dx`, `dy` and, where the log has a heading, `W_psi * d_psi` (the heading
//! difference wrapped into `(-pi, pi]`, weighted by [`YAW_WEIGHT_M_PER_RAD`], so that a heading
//! error counts as much as the position error it makes a metre later). The runs of one
//! evaluation are spread over all cores where the standard library has threads.

use alloc::vec::Vec;

use super::FreeParam;
use crate::{metrics::PathPoint, scenario::Scenario, segment_errors::wrap_angle};

/// Weight of a heading residual against a position residual, m per rad.
pub const YAW_WEIGHT_M_PER_RAD: f64 = 1.0;

/// One segment of a fit over many: its run and what it is compared with.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentRun {
    /// The run (started and driven from the segment).
    pub scenario: Scenario,
    /// The segment's `[t, x, y]`, placed for comparison.
    pub path: Vec<PathPoint>,
    /// The segment's heading per sample, rad, where the log has one.
    pub psi: Option<Vec<f64>>,
}

impl SegmentRun {
    /// Residuals per sample, `[dx, dy]` or `[dx, dy, W d_psi]`; `None` if the run fails.
    fn residuals(&self, free: &[FreeParam], values: &[f64]) -> Option<Vec<f64>> {
        let mut sc = self.scenario.clone();
        for (f, &v) in free.iter().zip(values) {
            sc.config.set(&f.key, v).ok()?;
        }
        let run = sc.simulate().ok()?;
        let s = &run.samples;
        let per = if self.psi.is_some() { 3 } else { 2 };
        let mut r = Vec::with_capacity(per * self.path.len());
        let mut k = 0;
        for (i, m) in self.path.iter().enumerate() {
            // the samples bracketing the measured time (both runs go forward in time)
            while k + 1 < s.len() && s[k + 1].t < m[0] {
                k += 1;
            }
            let (a, b) = (&s[k], &s[(k + 1).min(s.len() - 1)]);
            let f = if b.t > a.t {
                ((m[0] - a.t) / (b.t - a.t)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            r.push(a.x + f * (b.x - a.x) - m[1]);
            r.push(a.y + f * (b.y - a.y) - m[2]);
            if let Some(psi) = &self.psi {
                let h = a.psi + f * (b.psi - a.psi);
                r.push(YAW_WEIGHT_M_PER_RAD * wrap_angle(h - psi[i]));
            }
        }
        Some(r)
    }
}

/// The segments of a fit.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct SegmentsFit {
    pub(super) runs: Vec<SegmentRun>,
}

impl SegmentsFit {
    /// Residuals per measured sample in a residual vector.
    pub(super) fn per_point(&self) -> usize {
        if self.runs.iter().all(|r| r.psi.is_some()) {
            3
        } else {
            2
        }
    }

    /// Every segment's residuals, in segment order; `None` if any run fails.
    pub(super) fn residuals(&self, free: &[FreeParam], values: &[f64]) -> Option<Vec<f64>> {
        let parts = crate::parallel::map(&self.runs, |run| run.residuals(free, values));
        let mut out = Vec::new();
        for p in parts {
            out.extend(p?);
        }
        Some(out)
    }
}
