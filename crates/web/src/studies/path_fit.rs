//! The path fit and the sensitivity study: the model's keys fitted to a measured run, a few
//! iterations per frame, and the end point's change when each key moves by `+-percent`. No UI
//! here (`views/fit.rs` draws them) and no physics (the core's `fit` computes them).

use super::fit_task::{FitTask, Slice};
use tracksim_core::{
    fit::{FitJob, FitOptions, FitResult, FreeParam, Sensitivity},
    metrics::PathPoint,
    Scenario,
};

/// A finished fit of the run to a measured log.
#[derive(Clone, Debug)]
pub struct PathFit {
    /// What the fit found.
    pub result: FitResult,
    /// The overlay it was fitted to; `None` once that overlay is removed.
    pub overlay: Option<usize>,
    /// The fitted run's path `[t, x, y]`.
    pub path: Vec<[f64; 3]>,
}

/// A finished sensitivity study.
#[derive(Clone, Debug)]
pub struct SensitivityStudy {
    /// How far each key moved, either way, %.
    pub percent: f64,
    /// One row per key, the largest change first.
    pub rows: Vec<Sensitivity>,
}

/// The path fit in progress, the last finished one and the last sensitivity study.
#[derive(Debug, Default)]
pub struct PathFitStudy {
    /// A fit being computed, with the overlay it fits (`None` once removed).
    task: FitTask<Option<usize>>,
    /// The last finished fit.
    pub result: Option<PathFit>,
    /// The last sensitivity study.
    pub sensitivity: Option<SensitivityStudy>,
}

impl PathFitStudy {
    /// Start fitting `keys` of `base` (the core's default bounds around the current values) to
    /// `measured`, the path of overlay `overlay`; optionally with a clock offset of up to 1 s, or
    /// the shape alone (`path_aligned`).
    pub fn start(
        &mut self,
        base: &Scenario,
        overlay: usize,
        measured: &[PathPoint],
        keys: &[&str],
        clock_offset: bool,
        path_aligned: bool,
    ) -> Result<(), String> {
        let free = keys
            .iter()
            .map(|&key| {
                FreeParam::around(key, &base.config)
                    .ok_or_else(|| format!("unknown parameter `{key}`"))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let opt = FitOptions {
            max_time_offset_s: clock_offset.then_some(1.0),
            path_aligned,
            ..Default::default()
        };
        let job = FitJob::new(base, &free, measured, &opt).map_err(|e| e.to_string())?;
        self.task.start(Some(overlay), job);
        self.result = None;
        Ok(())
    }

    /// Advance the fit within `budget_ms`; when it finishes, run the fitted model from `base`
    /// (asked only then) for the before/after comparison. True while it runs.
    pub fn step(
        &mut self,
        budget_ms: f64,
        now_ms: fn() -> f64,
        base: impl FnOnce() -> Option<Scenario>,
    ) -> bool {
        let (overlay, job) = match self.task.step(budget_ms, now_ms) {
            Slice::Idle => return false,
            Slice::Running => return true,
            Slice::Done(overlay, job) => (overlay, job),
        };
        let result = job.result();
        let mut path = Vec::new();
        if let Some(mut sc) = base() {
            for (key, value) in result.model_values() {
                let _ = sc.config.set(&key, value);
            }
            if let Ok(run) = sc.simulate() {
                let off = result.time_offset_s();
                path = run.samples.iter().map(|s| [s.t - off, s.x, s.y]).collect();
            }
        }
        self.result = Some(PathFit {
            result,
            overlay,
            path,
        });
        false
    }

    /// Fraction of the fit done, if one runs.
    pub fn progress(&self) -> Option<f64> {
        self.task.progress()
    }

    /// Stop the fit (nothing changes).
    pub fn cancel(&mut self) {
        self.task.cancel();
    }

    /// Overlay `i` was removed: the fit in progress and the last fit keep pointing at the log
    /// they fit (an index after `i` moves up; `i` itself becomes `None`). The fit itself goes
    /// on, on its own copy of the log.
    pub fn overlay_removed(&mut self, i: usize) {
        self.follow_overlays(|k| super::index_after_removal(k, i));
    }

    /// Every overlay was removed: the fits point at none.
    pub fn overlays_cleared(&mut self) {
        self.follow_overlays(|_| None);
    }

    /// Overlay `i` was read again with other columns: the fits of the log as it was read
    /// before point at none.
    pub fn overlay_replaced(&mut self, i: usize) {
        self.follow_overlays(|k| (k != i).then_some(k));
    }

    /// Map the overlay the fit in progress and the last fit point at.
    fn follow_overlays(&mut self, map: impl Fn(usize) -> Option<usize>) {
        let follow = |o: &mut Option<usize>| *o = o.and_then(&map);
        if let Some(tag) = self.task.tag_mut() {
            follow(tag);
        }
        if let Some(r) = self.result.as_mut() {
            follow(&mut r.overlay);
        }
    }

    /// The last fit's values of the model's keys (the clock offset is a property of the log,
    /// not of the model).
    pub fn fitted_values(&self) -> Option<Vec<(String, f64)>> {
        Some(self.result.as_ref()?.result.model_values())
    }

    /// Vary each of the core's [`tracksim_core::fit::SENSITIVITY_KEYS`] of `base` by
    /// `+-percent` and keep the rows with their fans of paths.
    pub fn run_sensitivity(&mut self, base: &Scenario, percent: f64) -> Result<(), String> {
        let keys = tracksim_core::fit::SENSITIVITY_KEYS;
        let rows =
            tracksim_core::fit::sensitivity(base, &keys, percent).map_err(|e| e.to_string())?;
        self.sensitivity = Some(SensitivityStudy { percent, rows });
        Ok(())
    }
}
