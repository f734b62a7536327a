//! The slip study: a measured slip table (the real-robot data set's layout: commanded sprocket
//! speeds with measured slip velocities and side-slip angle), the model's steady states for its
//! rows, and a fit to it advanced a few iterations per frame. No UI here (`views/slip.rs` draws
//! it) and no physics (the core's `slip`, `steady` and `fit` do it).

use super::fit_task::{FitTask, Slice};
use tracksim_core::{
    fit::{FitJob, FitOptions, FitResult, FreeParam},
    slip::{SlipScore, SlipTable, SlipWeights},
    steady::SteadyState,
    Config, Scenario,
};

/// The keys offered for a slip fit: the contact-patch model's and the soil's.
pub const SLIP_FIT_KEYS: &[&str] = &["phi", "K", "mu_x", "mu_y", "k_v", "e_cp", "x_ref", "y_ref"];

/// The model's steady states for one configuration.
#[derive(Clone, Debug)]
pub struct Prediction {
    /// The configuration predicted.
    pub config: Config,
    /// One steady state per row, or why there is none.
    pub states: Result<Vec<SteadyState>, String>,
}

/// A loaded slip table with its prediction and fit.
#[derive(Debug)]
pub struct SlipStudy {
    /// File name.
    pub name: String,
    /// The measured rows.
    pub table: SlipTable,
    /// The prediction for the configuration last asked about.
    prediction: Option<Prediction>,
    /// Each row's last steady state `[u, v, w]`: the next prediction starts from it.
    warm: Vec<Option<[f64; 3]>>,
    /// A fit being computed.
    task: FitTask,
    /// The last finished fit, with the fitted model's prediction.
    pub result: Option<(FitResult, Prediction)>,
}

impl SlipStudy {
    /// Read a slip table, motor speeds divided by `gear_ratio` where it gives those
    /// ([`SlipTable::from_csv`]); the error names the line and column.
    pub fn read(name: &str, text: &str, gear_ratio: f64) -> Result<Self, String> {
        let table = SlipTable::from_csv(text, gear_ratio).map_err(|e| format!("{name}: {e}"))?;
        Ok(Self {
            name: name.into(),
            warm: vec![None; table.rows.len()],
            table,
            prediction: None,
            task: FitTask::default(),
            result: None,
        })
    }

    /// Bring the prediction up to date with `config` (computed once per configuration, each row's
    /// Newton solve warm-started from the last prediction); a table of motor speeds is first
    /// divided by the configuration's gear ratio, so that loading it before the robot's preset
    /// reads it as well as after.
    pub fn refresh(&mut self, config: &Config) {
        let n = config.params.drive_train.motor.gear_ratio;
        if self.table.motor_gear_ratio.is_some_and(|g| g != n) {
            self.table = self.table.regeared(n);
            self.warm.fill(None);
            self.prediction = None;
            // a finished fit's prediction was of the speeds as they were
            self.result = None;
        }
        let stale = self.prediction.as_ref().is_none_or(|p| p.config != *config);
        if stale {
            let states = tracksim_core::slip::predict_from(config, &self.table, &mut self.warm)
                .map_err(|e| e.to_string());
            self.prediction = Some(Prediction {
                config: *config,
                states,
            });
        }
    }

    /// The model's steady states for the configuration of the last [`SlipStudy::refresh`].
    pub fn prediction(&self) -> Option<&Prediction> {
        self.prediction.as_ref()
    }

    /// The current prediction as CSV, one row a table row, with its errors against the table
    /// (`tracksim steady --slip`'s output, [`tracksim_core::slip::prediction_csv`]); `None`
    /// while there are no steady states.
    pub fn prediction_csv(&self) -> Option<String> {
        let p = self.prediction()?;
        let states = p.states.as_ref().ok()?;
        Some(tracksim_core::slip::prediction_csv(states, &self.score(p)?))
    }

    /// The file name the prediction is exported under: the table's name with
    /// `-prediction.csv` in place of its extension.
    pub fn prediction_file_name(&self) -> String {
        super::export_file_name(&self.name, "-prediction.csv")
    }

    /// RMS errors of a prediction against the table (`None` without steady states).
    pub fn score(&self, p: &Prediction) -> Option<SlipScore> {
        p.states
            .as_ref()
            .ok()
            .map(|s| tracksim_core::slip::score_of(&p.config, &self.table, s))
    }

    /// Start fitting `keys` (the core's default bounds around the current values) to the table.
    pub fn start_fit(&mut self, base: &Scenario, keys: &[&str]) -> Result<(), String> {
        if keys.is_empty() {
            return Err("choose at least one key to fit".into());
        }
        let free: Vec<FreeParam> = keys
            .iter()
            .map(|k| {
                FreeParam::around(k, &base.config).ok_or_else(|| format!("unknown parameter `{k}`"))
            })
            .collect::<Result<_, _>>()?;
        let job = FitJob::new_slip(
            base,
            &free,
            &self.table,
            &SlipWeights::default(),
            &FitOptions::default(),
        )
        .map_err(|e| e.to_string())?;
        self.task.start((), job);
        self.result = None;
        Ok(())
    }

    /// Advance the fit until `now_ms()` passes `budget_ms` from the call; true while it runs.
    pub fn step(&mut self, budget_ms: f64, now_ms: fn() -> f64) -> bool {
        let job = match self.task.step(budget_ms, now_ms) {
            Slice::Idle => return false,
            Slice::Running => return true,
            Slice::Done((), job) => job,
        };
        let result = job.result();
        let fitted = job.best_scenario().config;
        let states = tracksim_core::slip::predict_from(&fitted, &self.table, &mut self.warm)
            .map_err(|e| e.to_string());
        self.result = Some((
            result,
            Prediction {
                config: fitted,
                states,
            },
        ));
        false
    }

    /// Fraction of the fit done, while one runs.
    pub fn progress(&self) -> Option<f64> {
        self.task.progress()
    }

    /// Stop the fit (nothing changes).
    pub fn cancel(&mut self) {
        self.task.cancel();
    }

    /// The fitted keys and values of the last fit.
    pub fn fitted_values(&self) -> Option<Vec<(String, f64)>> {
        self.result.as_ref().map(|(r, _)| r.model_values())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TABLE: &str = include_str!("../../../../data/maxxii-indoor/slip-train.csv");

    #[test]
    fn predicts_scores_and_fits_the_robot_table() {
        let mut st = SlipStudy::read("slip-train.csv", TABLE, 34.45).unwrap();
        let robot = tracksim_core::presets::find("maxxii-indoor-turn")
            .unwrap()
            .scenario();
        st.refresh(&robot.config);
        let p = st.prediction().unwrap().clone();
        let before = st.score(&p).unwrap();
        // the same figures as the core's own score
        let core = tracksim_core::slip::score(&robot.config, &st.table).unwrap();
        assert!((before.beta_l_m_s - core.beta_l_m_s).abs() < 1e-9);
        st.start_fit(&robot, &["k_v", "x_ref"]).unwrap();
        while st.step(5.0, || 0.0) {}
        let (r, fitted) = st.result.clone().unwrap();
        let after = st.score(&fitted).unwrap();
        assert!(r.rms_after_m < r.rms_before_m, "{r:?}");
        assert!(
            after.alpha_rad.unwrap() < before.alpha_rad.unwrap(),
            "{before:?} -> {after:?}"
        );
        assert_eq!(st.fitted_values().unwrap().len(), 2);
        // the source's layout, motor speeds, loaded before the robot's preset (another gear
        // ratio): once the robot's configuration is asked about, the same sprocket speeds
        let motor: String = TABLE
            .lines()
            .map(|l| l.split(',').take(5).collect::<Vec<_>>().join(",") + "\n")
            .collect();
        let mut m = SlipStudy::read("motor.csv", &motor, 20.6).unwrap();
        m.refresh(&robot.config);
        assert_eq!(m.table.motor_gear_ratio, Some(34.45));
        for (a, b) in m.table.rows.iter().zip(&st.table.rows) {
            assert!(
                (a.omega_rad_s[1] - b.omega_rad_s[1]).abs() < 1e-5,
                "{a:?} {b:?}"
            );
        }
        let s = m.score(&m.prediction().unwrap().clone()).unwrap();
        assert!(
            (s.beta_r_m_s - before.beta_r_m_s).abs() < 1e-5,
            "{s:?} {before:?}"
        );
        // a bad file keeps nothing half-read and says where
        let e = SlipStudy::read(
            "bad.csv",
            "omega_l,omega_r,beta_l,beta_r,alpha\n1,2,x,0,0\n",
            34.45,
        )
        .unwrap_err();
        assert!(e.starts_with("bad.csv") && e.contains("line 2"), "{e}");
    }
}
