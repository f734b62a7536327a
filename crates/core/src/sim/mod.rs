//! The run loop: a configuration and a drive integrated to samples (kept, or streamed), below
//! the controller and [`crate::scenario`], which build the drive from what the user asks for.

mod ode;
mod simulation;

use simulation::expected_samples;

pub use ode::VehicleOde;
pub use simulation::{OwnedDrive, Simulation};

use alloc::vec::Vec;

use crate::{
    config::{Config, IntegratorKind},
    drive::{Drive, SprocketLoads, SprocketSchedule},
    dynamics::{pose_rates, Model, PSI, U, V, VEHICLE_STATES, W},
    error::{FailedState, SimError},
    integrate::{rk4, rosenbrock, DenseStep, OdeSystem, StepFailure, MAX_STATES},
    sample::{Run, Sample},
};

/// Body speeds beyond which a run is declared diverged, in m/s (and rad/s for the yaw rate).
pub const RUNAWAY_SPEED: f64 = 1.0e3;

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

/// Largest number of samples a run kept in memory ([`Scenario::simulate`](crate::scenario::Scenario::simulate), [`Simulation::advance`])
/// may hold: 2 million samples, about 450 MB. Streamed runs ([`Simulation::advance_with`], the
/// CLI) have no such limit; they are bounded by [`crate::config::MAX_WORK`] like every run.
pub const MAX_SAMPLES_IN_MEMORY: f64 = 2.0e6;

/// Where a run stands: the state reached, the samples kept so far, the work done.
#[derive(Clone, Debug)]
struct RunState {
    y: [f64; MAX_STATES],
    t: f64,
    /// Samples kept in memory (empty for a streamed run).
    samples: Vec<Sample>,
    /// The first sample, held until the first advance delivers it (kept or streamed).
    first: Option<Sample>,
    /// Time of the last sample delivered, in s.
    last_sample_t: f64,
    next: usize,
    stats: crate::integrate::Stats,
    n: usize,
}

fn start_state<D: Drive + ?Sized>(
    config: &Config,
    sys: &VehicleOde<'_, D>,
) -> Result<RunState, SimError> {
    config.validate()?;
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
    let mut y = [0.0; MAX_STATES];
    y[U] = config.params.initial_speed_m_s;
    y[V] = config.params.initial_lateral_m_s;
    y[W] = config.params.initial_yaw_rate_rad_s;
    let [x0, y0, psi0] = config.params.initial_pose;
    y[0] = x0;
    y[1] = y0;
    y[PSI] = psi0;
    sys.drive.initial_state(&mut y[VEHICLE_STATES..n]);
    Ok(RunState {
        y,
        t: 0.0,
        samples: Vec::new(),
        first: Some(sys.sample(0.0, &y[..n])),
        last_sample_t: 0.0,
        next: 1,
        stats: crate::integrate::Stats::default(),
        n,
    })
}

/// Integrate from the state reached to `t_stop` (at most the run's end), handing each sample to
/// `emit` on the way.
fn run_span<D: Drive + ?Sized>(
    config: &Config,
    sys: &VehicleOde<'_, D>,
    rs: &mut RunState,
    t_stop: f64,
    sink: &mut Sink<'_>,
) -> Result<(), SimError> {
    if let Some(first) = rs.first.take() {
        sink.put(&first)?;
    }
    let r = &config.run;
    let (out_dt, t_end, n) = (r.out_dt_s, r.t_end_s, rs.n);
    let t_stop = t_stop.min(t_end);
    if rs.t >= t_stop {
        return Ok(());
    }
    let n_grid = libm::floor(t_end / out_dt + 1e-9) as usize;
    let mut yi = [0.0; MAX_STATES];
    let mut last = rs.y;
    let (next, last_t) = (&mut rs.next, &mut rs.last_sample_t);
    let mut on_step = |st: &DenseStep| -> Result<(), SimError> {
        check_state(st.t1, &st.y1[..n])?;
        last = st.y1;
        let tol = 1e-9 * out_dt;
        // the pose of the last sample inside this step: the next one continues from it
        let mut cursor = None;
        while *next <= n_grid {
            let ts = *next as f64 * out_dt;
            if ts > st.t1 + tol {
                break;
            }
            if (ts - st.t1).abs() <= tol {
                sink.sample(sys, ts, &st.y1[..n])?;
            } else {
                let cur = cursor.get_or_insert_with(|| st.sampler(sys));
                st.sample(sys, cur, ts, &mut yi);
                sink.sample(sys, ts, &yi[..n])?;
            }
            *last_t = ts;
            *next += 1;
        }
        if st.t1 >= t_end && *last_t < t_end - tol {
            sink.sample(sys, t_end, &st.y1[..n])?;
            *last_t = t_end;
        }
        Ok(())
    };
    let y0 = rs.y;
    let stats = match r.integrator {
        IntegratorKind::Rk4 => rk4::integrate(sys, rs.t, &y0[..n], t_stop, r.dt_s, &mut on_step)?,
        IntegratorKind::Adaptive => {
            let opt = rosenbrock::Options {
                rtol: r.rtol,
                atol: r.atol,
                h_init: r.dt_s,
                h_max: r.h_max_s,
                h_min: 1e-12 * t_end.max(1.0),
                max_steps: r.max_steps as u64,
            };
            rosenbrock::integrate(sys, rs.t, &y0[..n], t_stop, &opt, &mut on_step)?
        }
    };
    rs.y = last;
    rs.t = t_stop;
    rs.stats.steps += stats.steps;
    rs.stats.rejected += stats.rejected;
    rs.stats.rhs_evals += stats.rhs_evals;
    Ok(())
}

/// A run kept in memory: refuse one whose samples would not fit.
fn check_in_memory(config: &Config) -> Result<(), SimError> {
    let n = config.run.t_end_s / config.run.out_dt_s;
    if n > MAX_SAMPLES_IN_MEMORY {
        return Err(SimError::Param(crate::ParamError::Inconsistent {
            what: alloc::format!(
                "t_end / out_dt = {n:.0} samples is more than the {MAX_SAMPLES_IN_MEMORY:.0} a run kept in memory may hold; raise `out_dt` (the command-line tool streams its output and has no such limit)"
            ),
        }));
    }
    Ok(())
}

/// Where a run's samples go: kept in memory (each written in place at the end of the vector) or
/// handed to a closure as they are computed.
pub(super) enum Sink<'a> {
    Keep(&'a mut Vec<Sample>),
    /// The closure, and the sample it is shown (written in place too).
    Stream(
        &'a mut dyn FnMut(&Sample) -> Result<(), SimError>,
        &'a mut Sample,
    ),
}

impl Sink<'_> {
    fn put(&mut self, s: &Sample) -> Result<(), SimError> {
        match self {
            Sink::Keep(v) => {
                v.push(*s);
                Ok(())
            }
            Sink::Stream(f, _) => f(s),
        }
    }

    /// The sample of `sys` at state `y`, time `t`.
    fn sample<D: Drive + ?Sized>(
        &mut self,
        sys: &VehicleOde<'_, D>,
        t: f64,
        y: &[f64],
    ) -> Result<(), SimError> {
        match self {
            Sink::Keep(v) => {
                v.push(Sample::default());
                if let Some(last) = v.last_mut() {
                    sys.sample_into(t, y, last);
                }
                Ok(())
            }
            Sink::Stream(f, scratch) => {
                sys.sample_into(t, y, scratch);
                f(scratch)
            }
        }
    }
}

fn finish_run<D: Drive + ?Sized>(
    drive: &D,
    rs: RunState,
    notes: Vec<alloc::string::String>,
) -> Run {
    Run {
        samples: rs.samples,
        stats: rs.stats,
        extra_columns: drive.output_names().iter().map(|s| (*s).into()).collect(),
        extra_units: drive.output_units().iter().map(|s| (*s).into()).collect(),
        notes,
    }
}

/// Integrate `config` with `drive` from `u(0) = V0`, everything else at rest at the origin.
pub fn simulate_with<D: Drive + ?Sized>(config: &Config, drive: &D) -> Result<Run, SimError> {
    let sys = VehicleOde {
        model: Model::new(&config.params),
        drive,
        ground: None,
    };
    check_in_memory(config)?;
    let mut rs = start_state(config, &sys)?;
    let mut samples = Vec::with_capacity(expected_samples(config));
    run_span(
        config,
        &sys,
        &mut rs,
        config.run.t_end_s,
        &mut Sink::Keep(&mut samples),
    )?;
    rs.samples = samples;
    Ok(finish_run(drive, rs, Vec::new()))
}
