//! The run loop: a scenario (configuration + input) integrated to samples.

use alloc::vec::Vec;

use crate::{
    config::{Config, IntegratorKind},
    controller::{characterise, CharTable, InverseDatabase, Sweep},
    drive::{ByteSchedule, Drive, SprocketLoads, SprocketSchedule},
    dynamics::{pose_rates, Model, PSI, U, V, VEHICLE_STATES, W},
    error::{FailedState, SimError},
    integrate::{rk4, rosenbrock, DenseStep, OdeSystem, StepFailure, MAX_STATES},
    sample::{Run, Sample},
};

/// Body speeds beyond which a run is declared diverged, in m/s (and rad/s for the yaw rate).
pub const RUNAWAY_SPEED: f64 = 1.0e3;

/// What drives the sprockets (model.md section 4's three input modes).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Input {
    /// (a) Prescribed sprocket speeds (paper A's validation runs).
    Sprockets(SprocketSchedule),
    /// (b) Channel bytes through the mixer to the DC motors of `params.drive_train`.
    Bytes(ByteSchedule),
    /// (c) A desired speed and turning radius, turned into bytes by the inverse database, then (b).
    Target(Target),
    /// Paper B's drive: speed-controlled induction motors per side (the drive's wheel radius is
    /// replaced by the vehicle's `r`).
    Induction(crate::drive::InductionDrive),
}

/// A desired steady motion for input mode (c).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Target {
    /// Desired speed `V`, in m/s.
    pub speed_m_s: f64,
    /// Desired turning radius `rho`, in m (positive right, infinite straight).
    pub radius_m: f64,
    /// The characterisation to invert; `None` runs the default [`Sweep`] on this configuration.
    pub table: Option<CharTable>,
}

/// A complete run description.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Scenario {
    /// Parameters and solver settings.
    pub config: Config,
    /// The input.
    pub input: Input,
}

/// The vehicle plus a drive as one ODE: states `[X, Y, psi, u, v, w, drive...]`.
pub struct VehicleOde<'a, D: Drive + ?Sized> {
    /// Forces and constants.
    pub model: Model,
    /// The drive.
    pub drive: &'a D,
}

impl<D: Drive + ?Sized> VehicleOde<'_, D> {
    /// Sprocket speeds and forces at a state.
    pub fn forces_at(&self, t: f64, y: &[f64]) -> ([f64; 2], crate::dynamics::Forces) {
        let om = self.drive.sprocket_speeds(t, &y[VEHICLE_STATES..]);
        let f = self.model.forces(y[PSI], y[U], y[V], y[W], om[0], om[1]);
        (om, f)
    }

    /// The output sample at a state.
    pub fn sample(&self, t: f64, y: &[f64]) -> Sample {
        let (om, f) = self.forces_at(t, y);
        let mut extra = [0.0; crate::drive::MAX_OUTPUTS];
        self.drive.outputs(t, &y[VEHICLE_STATES..], &mut extra);
        Sample {
            t,
            x: y[0],
            y: y[1],
            psi: y[PSI],
            u: y[U],
            v: y[V],
            w: y[W],
            slip_l: f.left.slip,
            slip_r: f.right.slip,
            f_l: f.left.thrust_n,
            f_r: f.right.thrust_n,
            d_s: f.turning_centre_offset_m,
            omega_l: om[0],
            omega_r: om[1],
            r_l: f.left.resistance_n,
            r_r: f.right.resistance_n,
            f_lat: f.lateral_n,
            m_lat: f.lateral_moment_n_m,
            p_l: f.left.thrust_n * f.left.sprocket_speed_m_s,
            p_r: f.right.thrust_n * f.right.sprocket_speed_m_s,
            extra,
        }
    }
}

impl<D: Drive + ?Sized> OdeSystem for VehicleOde<'_, D> {
    fn dim(&self) -> usize {
        VEHICLE_STATES + self.drive.state_len()
    }

    fn quadrature_len(&self) -> usize {
        2
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let (_, f) = self.forces_at(t, y);
        let a = self.model.accelerations(y[U], y[V], y[W], &f);
        dy[PSI] = y[W];
        dy[U] = a[0];
        dy[V] = a[1];
        dy[W] = a[2];
        if self.drive.state_len() > 0 {
            let loads = SprocketLoads {
                thrust_n: [f.left.thrust_n, f.right.thrust_n],
                ground_speed_m_s: [f.left.ground_speed_m_s, f.right.ground_speed_m_s],
            };
            self.drive
                .derivatives(t, &y[VEHICLE_STATES..], &loads, &mut dy[VEHICLE_STATES..]);
        }
    }

    fn quadrature_rates(&self, _t: f64, y: &[f64], dq: &mut [f64]) {
        let p = pose_rates(y[PSI], y[U], y[V]);
        dq[0] = p[0];
        dq[1] = p[1];
    }

    fn time_dependent(&self) -> bool {
        self.drive.time_dependent()
    }

    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        self.drive.next_breakpoint(t)
    }
}

fn failed_state(y: &[f64]) -> FailedState {
    FailedState {
        x: y[0],
        y: y[1],
        psi: y[PSI],
        u: y[U],
        v: y[V],
        w: y[W],
    }
}

impl From<StepFailure> for SimError {
    fn from(f: StepFailure) -> Self {
        SimError::Diverged {
            t_s: f.t,
            state: failed_state(&f.y),
            reason: f.reason,
        }
    }
}

/// Check a state for NaN and runaway speeds.
fn check_state(t: f64, y: &[f64]) -> Result<(), SimError> {
    let reason = if y.iter().any(|v| !v.is_finite()) {
        "a state became NaN or infinite"
    } else if y[U].abs() > RUNAWAY_SPEED || y[V].abs() > RUNAWAY_SPEED || y[W].abs() > RUNAWAY_SPEED
    {
        "speeds ran away past 1000 m/s or rad/s"
    } else {
        return Ok(());
    };
    Err(SimError::Diverged {
        t_s: t,
        state: failed_state(y),
        reason,
    })
}

/// Integrate `config` with `drive` from `u(0) = V0`, everything else at rest at the origin.
pub fn simulate_with<D: Drive + ?Sized>(config: &Config, drive: &D) -> Result<Run, SimError> {
    config.validate()?;
    let sys = VehicleOde {
        model: Model::new(&config.params),
        drive,
    };
    let n = sys.dim();
    if n > MAX_STATES {
        return Err(SimError::Input {
            what: alloc::format!(
                "the drive has {} states, more than {}",
                n - VEHICLE_STATES,
                MAX_STATES - VEHICLE_STATES
            ),
        });
    }
    let mut y0 = [0.0; MAX_STATES];
    y0[U] = config.params.initial_speed_m_s;
    drive.initial_state(&mut y0[VEHICLE_STATES..n]);
    let r = &config.run;
    let out_dt = r.out_dt_s;
    let t_end = r.t_end_s;
    let n_grid = libm::floor(t_end / out_dt + 1e-9) as usize;
    let mut samples = Vec::with_capacity(n_grid + 2);
    samples.push(sys.sample(0.0, &y0[..n]));
    let mut next = 1usize;
    let mut yi = [0.0; MAX_STATES];
    let mut on_step = |st: &DenseStep| -> Result<(), SimError> {
        check_state(st.t1, &st.y1[..n])?;
        let tol = 1e-9 * out_dt;
        while next <= n_grid {
            let ts = next as f64 * out_dt;
            if ts > st.t1 + tol {
                break;
            }
            if (ts - st.t1).abs() <= tol {
                samples.push(sys.sample(ts, &st.y1[..n]));
            } else {
                st.eval(&sys, ts, &mut yi);
                samples.push(sys.sample(ts, &yi[..n]));
            }
            next += 1;
        }
        if st.t1 >= t_end && samples.last().is_some_and(|s| s.t < t_end - tol) {
            samples.push(sys.sample(t_end, &st.y1[..n]));
        }
        Ok(())
    };
    let stats = match r.integrator {
        IntegratorKind::Rk4 => rk4::integrate(&sys, 0.0, &y0[..n], t_end, r.dt_s, &mut on_step)?,
        IntegratorKind::Adaptive => {
            let opt = rosenbrock::Options {
                rtol: r.rtol,
                atol: r.atol,
                h_init: r.dt_s,
                h_max: r.h_max_s,
                h_min: 1e-12 * t_end.max(1.0),
            };
            rosenbrock::integrate(&sys, 0.0, &y0[..n], t_end, &opt, &mut on_step)?
        }
    };
    Ok(Run {
        samples,
        stats,
        extra_columns: drive.output_names().iter().map(|s| (*s).into()).collect(),
        notes: Vec::new(),
    })
}

impl Scenario {
    /// Run it.
    pub fn simulate(&self) -> Result<Run, SimError> {
        match &self.input {
            Input::Sprockets(s) => simulate_with(&self.config, s),
            Input::Bytes(b) => simulate_with(
                &self.config,
                &crate::controller::characterise::channel_drive(&self.config, b.clone()),
            ),
            Input::Induction(d) => {
                let mut d = d.clone();
                d.wheel_radius_m = self.config.params.vehicle.sprocket_radius_m;
                simulate_with(&self.config, &d)
            }
            Input::Target(t) => {
                self.config.validate()?;
                if !(t.speed_m_s.is_finite() && !t.radius_m.is_nan() && t.radius_m != 0.0) {
                    return Err(SimError::Input {
                        what: alloc::format!(
                            "target speed {} m/s and radius {} m: the speed must be finite and the radius non-zero",
                            t.speed_m_s, t.radius_m
                        ),
                    });
                }
                let owned;
                let table = match &t.table {
                    Some(table) => table,
                    None => {
                        owned = characterise(&self.config, &Sweep::default())?;
                        &owned
                    }
                };
                let r = InverseDatabase::new(table).lookup(t.speed_m_s, t.radius_m);
                let bytes = ByteSchedule::constant(r.ch2, r.ch4);
                let mut run = simulate_with(
                    &self.config,
                    &crate::controller::characterise::channel_drive(&self.config, bytes),
                )?;
                run.notes.push(alloc::format!(
                    "inverse database: V = {} m/s, rho = {} m -> ch2 = {:.2}, ch4 = {:.2}",
                    t.speed_m_s,
                    t.radius_m,
                    r.ch2,
                    r.ch4
                ));
                if r.clamped {
                    run.notes.push(alloc::format!(
                        "the request is outside the characterisation table: clamped to the nearest point it covers, V = {:.4} m/s, rho = {:.4} m",
                        r.speed_m_s, r.radius_m
                    ));
                }
                Ok(run)
            }
        }
    }
}
