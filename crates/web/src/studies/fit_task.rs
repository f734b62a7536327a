//! A fit computed a slice per frame, which the path, slip and segment studies share: start it,
//! advance it within a frame's budget, read its progress, cancel it. What a finished fit means
//! (its before/after runs, its prediction) stays with each study.

use tracksim_core::fit::FitJob;

/// A fit in progress, with what it belongs to (`T`: the overlay a path fit fits, or nothing).
#[derive(Debug)]
pub struct FitTask<T = ()> {
    job: Option<(T, FitJob)>,
}

impl<T> Default for FitTask<T> {
    fn default() -> Self {
        Self { job: None }
    }
}

/// What one frame's slice of a fit came to.
#[derive(Debug)]
pub enum Slice<T> {
    /// No fit runs.
    Idle,
    /// The fit goes on next frame.
    Running,
    /// The fit finished in this slice: the job (ask it for its result) and what it belongs to.
    Done(T, Box<FitJob>),
}

impl<T> FitTask<T> {
    /// Start `job` (replacing any fit in progress).
    pub fn start(&mut self, tag: T, job: FitJob) {
        self.job = Some((tag, job));
    }

    /// Advance the fit until `now_ms()` passes `budget_ms` from the call.
    pub fn step(&mut self, budget_ms: f64, now_ms: fn() -> f64) -> Slice<T> {
        let Some((_, job)) = self.job.as_mut() else {
            return Slice::Idle;
        };
        let t0 = now_ms();
        if !job.step_while(|| now_ms() - t0 <= budget_ms) {
            return Slice::Running;
        }
        match self.job.take() {
            Some((tag, job)) => Slice::Done(tag, Box::new(job)),
            None => Slice::Idle,
        }
    }

    /// Fraction of the fit done, while one runs.
    pub fn progress(&self) -> Option<f64> {
        self.job.as_ref().map(|(_, j)| j.progress())
    }

    /// Stop the fit (nothing changes).
    pub fn cancel(&mut self) {
        self.job = None;
    }

    /// What the fit in progress belongs to, to change it (an overlay's index after a removal).
    pub fn tag_mut(&mut self) -> Option<&mut T> {
        self.job.as_mut().map(|(tag, _)| tag)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tracksim_core::fit::{FitOptions, FreeParam};
    use tracksim_core::slip::{SlipTable, SlipWeights};

    fn job() -> FitJob {
        let text = include_str!("../../../../data/maxxii-indoor/slip-train.csv");
        let rows: String = text.lines().take(21).map(|l| format!("{l}\n")).collect();
        let table = SlipTable::from_csv(&rows, tracksim_core::presets::MAXXII_GEAR_RATIO).unwrap();
        let mut robot = tracksim_core::presets::find("maxxii-indoor-turn")
            .unwrap()
            .scenario();
        robot.config.set("x_ref", 0.0).unwrap();
        let free = [FreeParam::around("x_ref", &robot.config).unwrap()];
        let opt = FitOptions::default();
        FitJob::new_slip(&robot, &free, &table, &SlipWeights::default(), &opt).unwrap()
    }

    #[test]
    fn a_fit_runs_in_slices_until_done_and_stops_when_cancelled() {
        let mut task = FitTask::<u8>::default();
        assert!(matches!(task.step(10.0, || 0.0), Slice::Idle));
        assert_eq!(task.progress(), None);
        // a spent budget: one iteration, then the fit waits for the next frame
        task.start(7, job());
        assert!(matches!(task.step(-1.0, || 0.0), Slice::Running));
        assert!(task.progress().is_some());
        task.cancel();
        assert!(matches!(task.step(10.0, || 0.0), Slice::Idle));
        // a budget that never runs out: the fit finishes in one slice, once
        task.start(7, job());
        match task.step(10.0, || 0.0) {
            Slice::Done(tag, job) => {
                assert_eq!(tag, 7);
                let r = job.result();
                assert!(r.rms_after_m < r.rms_before_m, "{r:?}");
            }
            other => panic!("not finished: {other:?}"),
        }
        assert!(matches!(task.step(10.0, || 0.0), Slice::Idle));
        assert_eq!(task.progress(), None);
    }
}
