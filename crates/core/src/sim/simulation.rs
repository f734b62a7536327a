//! A run advanced a piece at a time, owning its drive (the app computes long runs across frames;
//! the live driver and the follower write inputs as it goes).

use super::*;

/// The drives a [`Scenario`](crate::scenario::Scenario) can have, owned, so that a run can be kept and advanced in pieces.
#[derive(Clone, Debug)]
pub enum OwnedDrive {
    /// Prescribed sprocket speeds.
    Sprockets(SprocketSchedule),
    /// Channel bytes to DC motors.
    Channel(crate::drive::ChannelDrive),
    /// Paper B's induction motors.
    Induction(crate::drive::InductionDrive),
    /// Commanded speeds through a wheel-speed loop.
    SpeedLoop(crate::drive::SpeedLoopDrive),
}

macro_rules! delegate {
    ($self:ident, $d:ident => $e:expr) => {
        match $self {
            OwnedDrive::Sprockets($d) => $e,
            OwnedDrive::Channel($d) => $e,
            OwnedDrive::Induction($d) => $e,
            OwnedDrive::SpeedLoop($d) => $e,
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
    fn output_units(&self) -> &'static [&'static str] {
        delegate!(self, d => d.output_units())
    }
    fn outputs(&self, t_s: f64, z: &[f64], out: &mut [f64]) {
        delegate!(self, d => d.outputs(t_s, z, out))
    }
}

pub(super) fn expected_samples(config: &Config) -> usize {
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
        let mut shown = Sample::default();
        self.run_to(self.state.t + span_s, &mut Sink::Stream(emit, &mut shown))
    }

    /// Integrate to `t_stop` (at most the end), handing each sample to `sink`.
    fn run_to(&mut self, t_stop: f64, sink: &mut Sink<'_>) -> Result<bool, SimError> {
        let sys = VehicleOde {
            model: Model::new(&self.config.params),
            drive: &self.drive,
            ground: self.ground.as_ref(),
        };
        run_span(&self.config, &sys, &mut self.state, t_stop, sink)?;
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

    /// Every column's unit, one a name of [`Simulation::columns`].
    pub fn units(&self) -> alloc::vec::Vec<&'static str> {
        crate::sample::UNITS
            .iter()
            .chain(self.drive.output_units())
            .copied()
            .collect()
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
        let r = self.run_to(t_s, &mut Sink::Keep(&mut samples));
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
