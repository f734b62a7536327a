//! The run loop: a configuration and a drive integrated to samples (kept, or streamed), below
//! the controller and [`crate::scenario`], which build the drive from what the user asks for.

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

/// The vehicle plus a drive as one ODE: states `[X, Y, psi, u, v, w, drive...]`.
pub struct VehicleOde<'a, D: Drive + ?Sized> {
    /// Forces and constants.
    pub model: Model,
    /// The drive.
    pub drive: &'a D,
    /// Regions of other soil, if any.
    pub ground: Option<&'a crate::ground::GroundModel>,
}

impl<D: Drive + ?Sized> VehicleOde<'_, D> {
    /// Sprocket speeds and forces at a state.
    pub fn forces_at(&self, t: f64, y: &[f64]) -> ([f64; 2], crate::dynamics::Forces) {
        let om = self.drive.sprocket_speeds(t, &y[VEHICLE_STATES..]);
        let f = match self.ground {
            None => self.model.forces(y[PSI], y[U], y[V], y[W], om[0], om[1]),
            Some(g) => {
                let patch =
                    self.model.params.track_model == crate::params::TrackModel::ContactPatch;
                let store = g.footing([y[0], y[1], y[PSI]], patch);
                self.model
                    .forces_on(&store.footing(), y[PSI], y[U], y[V], y[W], om[0], om[1])
            }
        };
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

    fn rates_ignore(&self, i: usize) -> bool {
        // the heading enters the rates only through the slope's gravity (and where the tracks
        // are on a ground map)
        i == PSI && self.model.params.slope.grade == 0.0 && self.ground.is_none()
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
    emit: &mut dyn FnMut(&Sample) -> Result<(), SimError>,
) -> Result<(), SimError> {
    if let Some(first) = rs.first.take() {
        emit(&first)?;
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
        let mut from_t = st.t0;
        let mut from = st.y0;
        while *next <= n_grid {
            let ts = *next as f64 * out_dt;
            if ts > st.t1 + tol {
                break;
            }
            if (ts - st.t1).abs() <= tol {
                emit(&sys.sample(ts, &st.y1[..n]))?;
            } else {
                st.eval_continued(sys, from_t, &from, ts, &mut yi);
                emit(&sys.sample(ts, &yi[..n]))?;
                from_t = ts;
                from = yi;
            }
            *last_t = ts;
            *next += 1;
        }
        if st.t1 >= t_end && *last_t < t_end - tol {
            emit(&sys.sample(t_end, &st.y1[..n]))?;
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

/// Collect samples into a vector.
fn keep(samples: &mut Vec<Sample>) -> impl FnMut(&Sample) -> Result<(), SimError> + '_ {
    |s: &Sample| {
        samples.push(*s);
        Ok(())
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
        &mut keep(&mut samples),
    )?;
    rs.samples = samples;
    Ok(finish_run(drive, rs, Vec::new()))
}

/// The drives a [`Scenario`](crate::scenario::Scenario) can have, owned, so that a run can be kept and advanced in pieces.
#[derive(Clone, Debug)]
pub enum OwnedDrive {
    /// Prescribed sprocket speeds.
    Sprockets(SprocketSchedule),
    /// Channel bytes to DC motors.
    Channel(crate::drive::ChannelDrive),
    /// Paper B's induction motors.
    Induction(crate::drive::InductionDrive),
}

macro_rules! delegate {
    ($self:ident, $d:ident => $e:expr) => {
        match $self {
            OwnedDrive::Sprockets($d) => $e,
            OwnedDrive::Channel($d) => $e,
            OwnedDrive::Induction($d) => $e,
        }
    };
}

impl Drive for OwnedDrive {
    fn state_len(&self) -> usize {
        delegate!(self, d => d.state_len())
    }
    fn initial_state(&self, z: &mut [f64]) {
        delegate!(self, d => d.initial_state(z))
    }
    fn sprocket_speeds(&self, t_s: f64, z: &[f64]) -> [f64; 2] {
        delegate!(self, d => d.sprocket_speeds(t_s, z))
    }
    fn derivatives(&self, t_s: f64, z: &[f64], loads: &SprocketLoads, dz: &mut [f64]) {
        delegate!(self, d => d.derivatives(t_s, z, loads, dz))
    }
    fn time_dependent(&self) -> bool {
        delegate!(self, d => d.time_dependent())
    }
    fn next_breakpoint(&self, t_s: f64) -> Option<f64> {
        delegate!(self, d => d.next_breakpoint(t_s))
    }
    fn output_names(&self) -> &'static [&'static str] {
        delegate!(self, d => d.output_names())
    }
    fn outputs(&self, t_s: f64, z: &[f64], out: &mut [f64]) {
        delegate!(self, d => d.outputs(t_s, z, out))
    }
}

fn expected_samples(config: &Config) -> usize {
    (libm::floor(config.run.t_end_s / config.run.out_dt_s + 1e-9) as usize).saturating_add(2)
}

/// A run that can be advanced a piece at a time (the app computes long runs across frames).
/// Advancing in pieces gives the same result as one call, within the integrator's tolerance (the
/// adaptive scheme restarts its step size at each piece; RK4's steps stay on the same grid).
#[derive(Clone, Debug)]
pub struct Simulation {
    config: Config,
    drive: OwnedDrive,
    ground: Option<crate::ground::GroundModel>,
    state: RunState,
    notes: Vec<alloc::string::String>,
}

impl Simulation {
    /// A run of `drive` from `config`'s initial state (what [`Scenario::start`](crate::scenario::Scenario::start) builds).
    pub fn new(
        config: Config,
        drive: OwnedDrive,
        notes: Vec<alloc::string::String>,
    ) -> Result<Self, SimError> {
        let sys = VehicleOde {
            model: Model::new(&config.params),
            drive: &drive,
            ground: None,
        };
        let state = start_state(&config, &sys)?;
        Ok(Simulation {
            config,
            drive,
            ground: None,
            state,
            notes,
        })
    }

    /// Run on `ground` (checked): each track on the soil under it. The adaptive step is capped at
    /// [`GROUND_H_MAX_S`](crate::ground::GROUND_H_MAX_S) so that boundaries are crossed on time.
    pub fn on_ground(mut self, ground: &crate::ground::Ground) -> Result<Self, SimError> {
        ground.check()?;
        if ground.regions.is_empty() {
            return Ok(self);
        }
        self.config.run.h_max_s = self.config.run.h_max_s.min(crate::ground::GROUND_H_MAX_S);
        let model = Model::new(&self.config.params);
        self.ground = Some(crate::ground::GroundModel::new(ground, &model));
        self.notes.push(alloc::format!(
            "ground map: {} region(s); each track on the soil under it, the slope under the centre of gravity",
            ground.regions.len()
        ));
        // the first sample's forces on the ground it starts on
        let sys = VehicleOde {
            model,
            drive: &self.drive,
            ground: self.ground.as_ref(),
        };
        self.state.first = Some(sys.sample(0.0, &self.state.y[..self.state.n]));
        Ok(self)
    }

    /// Advance by up to `span_s` seconds of simulated time, keeping the samples (see
    /// [`Simulation::finish`]); true once the run is complete. Refused (before any work) when the
    /// run's samples would not fit in memory ([`MAX_SAMPLES_IN_MEMORY`]).
    pub fn advance(&mut self, span_s: f64) -> Result<bool, SimError> {
        self.advance_to(self.state.t + span_s)
    }

    /// Advance by up to `span_s` seconds of simulated time, handing each sample to `emit` as it
    /// is computed instead of keeping it (a streamed run: memory stays flat however long the
    /// run). An error from `emit` stops the run and is returned. True once the run is complete.
    pub fn advance_with(
        &mut self,
        span_s: f64,
        emit: &mut dyn FnMut(&Sample) -> Result<(), SimError>,
    ) -> Result<bool, SimError> {
        self.run_to(self.state.t + span_s, emit)
    }

    /// Integrate to `t_stop` (at most the end), handing each sample to `emit`.
    fn run_to(
        &mut self,
        t_stop: f64,
        emit: &mut dyn FnMut(&Sample) -> Result<(), SimError>,
    ) -> Result<bool, SimError> {
        let sys = VehicleOde {
            model: Model::new(&self.config.params),
            drive: &self.drive,
            ground: self.ground.as_ref(),
        };
        run_span(&self.config, &sys, &mut self.state, t_stop, emit)?;
        Ok(self.is_done())
    }

    /// The output columns of this run: [`crate::sample::COLUMNS`] then the drive's extra columns.
    pub fn columns(&self) -> Vec<alloc::string::String> {
        crate::sample::COLUMNS
            .iter()
            .copied()
            .chain(self.drive.output_names().iter().copied())
            .map(alloc::string::String::from)
            .collect()
    }

    /// Names of the drive's extra columns.
    pub fn extra_columns(&self) -> &'static [&'static str] {
        self.drive.output_names()
    }

    /// The configuration being run.
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// Notes about this run (an inverse-database clamp, ...), known from the start.
    pub fn notes(&self) -> &[alloc::string::String] {
        &self.notes
    }

    /// Integrator work so far.
    pub fn stats(&self) -> crate::integrate::Stats {
        self.state.stats
    }

    /// Whether the run has reached its end.
    pub fn is_done(&self) -> bool {
        self.state.t >= self.config.run.t_end_s
    }

    /// Fraction of the simulated time done.
    pub fn progress(&self) -> f64 {
        self.state.t / self.config.run.t_end_s
    }

    /// The time, the state vector (pose, body velocities, drive states) and the drive reached so
    /// far (steady-state polishing works on them).
    pub(crate) fn raw_state(&self) -> (f64, &[f64], &OwnedDrive) {
        (self.state.t, &self.state.y[..self.state.n], &self.drive)
    }

    /// Advance to simulated time `t_s` exactly (no later than the end), keeping the samples: a
    /// closed-loop controller's period ends on its own grid, not on sums of periods.
    pub fn advance_to(&mut self, t_s: f64) -> Result<bool, SimError> {
        check_in_memory(&self.config)?;
        let mut samples = core::mem::take(&mut self.state.samples);
        if samples.capacity() == 0 {
            samples.reserve(expected_samples(&self.config));
        }
        let r = self.run_to(t_s, &mut keep(&mut samples));
        self.state.samples = samples;
        r
    }

    /// Recompute the sample at the current time, if one was taken there, with the drive as it is
    /// now: after a controller changes the bytes from this instant on, the sample at the instant
    /// shows the new bytes (as one run of the whole schedule does: inputs hold from their knot).
    pub fn refresh_sample_now(&mut self) {
        let sys = VehicleOde {
            model: Model::new(&self.config.params),
            drive: &self.drive,
            ground: self.ground.as_ref(),
        };
        let (t, y) = (self.state.t, &self.state.y[..self.state.n]);
        // a grid time within the run loop's tolerance of the step's end was sampled from the
        // state there (`run_span`): the same test here
        let tol = 1e-9 * self.config.run.out_dt_s;
        if let Some(first) = self.state.first.as_mut() {
            if (first.t - t).abs() <= tol {
                *first = sys.sample(first.t, y);
            }
        }
        if let Some(last) = self.state.samples.last_mut() {
            if (last.t - t).abs() <= tol {
                *last = sys.sample(last.t, y);
            }
        }
    }

    /// The samples kept so far.
    pub fn samples(&self) -> &[Sample] {
        &self.state.samples
    }

    /// The channel bytes driving this run, for a controller to change from now on (`None` for
    /// other drives).
    pub fn bytes_mut(&mut self) -> Option<&mut crate::drive::ByteSchedule> {
        match &mut self.drive {
            OwnedDrive::Channel(d) => Some(&mut d.bytes),
            _ => None,
        }
    }

    /// The finished (or partial) run.
    pub fn finish(self) -> Run {
        finish_run(&self.drive, self.state, self.notes)
    }
}
