//! What a user asks to run: the parameters and an input (prescribed sprocket speeds, channel
//! bytes, a desired speed and radius, paper B's drive), and how it is started. It sits above the
//! controller (a target run is turned into bytes by the inverse database) and the run loop in
//! [`crate::sim`] below both.

use alloc::vec::Vec;

use crate::{
    config::Config,
    controller::{characterise, CharTable, InverseDatabase, Sweep},
    drive::{ByteSchedule, ChannelDrive, SprocketSchedule},
    error::SimError,
    sample::Run,
    sim::{OwnedDrive, Simulation},
};

/// What drives the sprockets (paper A's input modes, docs/model.md section 10, paper B's motors and a robot's commanded speeds).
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
    /// Commanded sprocket speeds (a robot's logged wheel-speed commands) through the wheel-speed
    /// loop of `params.speed_loop` ([`crate::drive::speed_loop`]).
    Commanded(crate::drive::Commanded),
}

impl Input {
    /// Whether runs of this input need the implicit (adaptive) integrator at practical steps: the
    /// DC motors' and the induction motors' electrical states are stiff, so RK4 holds them only
    /// with steps of microseconds (it refuses, naming the step, when it cannot). The one rule the
    /// app (which then always uses the adaptive integrator) and the CLI's hints share.
    pub fn needs_implicit(&self) -> bool {
        !matches!(self, Input::Sprockets(_) | Input::Commanded(_))
    }
}

/// A desired steady motion for input mode (c).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Target {
    /// Desired speed `V`, in m/s.
    pub speed_m_s: f64,
    /// Desired turning radius `rho`, in m (positive right; infinite or 0 straight, as the input
    /// key `rho` says).
    pub radius_m: f64,
    /// The characterisation to invert; `None` runs the default [`Sweep`] on this configuration.
    pub table: Option<CharTable>,
}

/// The largest target speed, in m/s: the input key `v`'s maximum (one rule for the CLI, the app,
/// the share link, Python and the follower).
pub const MAX_TARGET_SPEED_M_S: f64 = crate::input_keys::MAX_TARGET_SPEED_M_S;
/// The smallest target turning radius, in m, other than 0 (straight).
pub const MIN_TARGET_RADIUS_M: f64 = 1.0e-3;

impl Target {
    /// Check the request against the input keys `v` and `rho` (their ranges and messages), and
    /// a radius of at least [`MIN_TARGET_RADIUS_M`] in size unless it is 0 or infinite (straight).
    pub fn check(speed_m_s: f64, radius_m: f64) -> Result<(), SimError> {
        let key = |k: &str, x: f64| {
            crate::input_keys::input_key(k)
                .map_or(Ok(()), |spec| spec.check(x))
                .map_err(|e| SimError::Input {
                    what: alloc::string::ToString::to_string(&e),
                })
        };
        key("v", speed_m_s)?;
        if radius_m.is_infinite() || radius_m == 0.0 {
            return Ok(());
        }
        key("rho", radius_m)?;
        if radius_m.abs() < MIN_TARGET_RADIUS_M {
            return Err(SimError::Input {
                what: alloc::format!(
                    "`rho` = {} m is too tight: its size must be at least {MIN_TARGET_RADIUS_M} m (0 or inf for straight; positive turns right)",
                    crate::config::num(radius_m)
                ),
            });
        }
        Ok(())
    }

    /// The radius the inverse database looks up: 0 (the input key's "straight") as infinite.
    pub fn lookup_radius_m(&self) -> f64 {
        if self.radius_m == 0.0 {
            f64::INFINITY
        } else {
            self.radius_m
        }
    }
}

/// A complete run description.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Scenario {
    /// Parameters and solver settings.
    pub config: Config,
    /// The input.
    pub input: Input,
    /// Regions of other soil on the ground (none: the configuration's soil everywhere).
    #[cfg_attr(feature = "serde", serde(default))]
    pub ground: Option<crate::ground::Ground>,
}

impl Scenario {
    /// Run it.
    pub fn simulate(&self) -> Result<Run, SimError> {
        let mut sim = self.start()?;
        sim.advance(f64::INFINITY)?;
        Ok(sim.finish())
    }

    /// Prepare a run to be advanced in pieces ([`Simulation::advance`]). A target run builds its
    /// inverse database here (characterising first if the scenario has no table).
    pub fn start(&self) -> Result<Simulation, SimError> {
        let config = self.config;
        let mut notes = Vec::new();
        let drive = match &self.input {
            Input::Sprockets(s) => OwnedDrive::Sprockets(s.clone()),
            Input::Bytes(b) => OwnedDrive::Channel(ChannelDrive::for_config(&config, b.clone())),
            Input::Commanded(c) => OwnedDrive::SpeedLoop(crate::drive::SpeedLoopDrive {
                input: c.clone(),
                speed_loop: config.params.speed_loop,
            }),
            Input::Induction(d) => {
                let mut d = d.clone();
                d.wheel_radius_m = config.params.vehicle.sprocket_radius_m;
                OwnedDrive::Induction(d)
            }
            Input::Target(t) => {
                config.validate()?;
                Target::check(t.speed_m_s, t.radius_m)?;
                let owned;
                let table = match &t.table {
                    Some(table) => table,
                    None => {
                        owned = characterise(&config, &Sweep::default())?;
                        &owned
                    }
                };
                let r = InverseDatabase::new(table).lookup(t.speed_m_s, t.lookup_radius_m());
                notes.push(alloc::format!(
                    "inverse database: V = {} m/s, rho = {} m -> ch2 = {:.2}, ch4 = {:.2}",
                    t.speed_m_s,
                    t.radius_m,
                    r.ch2,
                    r.ch4
                ));
                if r.clamped {
                    notes.push(alloc::format!(
                        "the request is outside the characterisation table: clamped to the nearest point it covers, V = {:.4} m/s, rho = {:.4} m",
                        r.speed_m_s, r.radius_m
                    ));
                }
                OwnedDrive::Channel(ChannelDrive::for_config(
                    &config,
                    ByteSchedule::constant(r.ch2, r.ch4),
                ))
            }
        };
        let sim = Simulation::new(config, drive, notes)?;
        match &self.ground {
            Some(g) => sim.on_ground(g),
            None => Ok(sim),
        }
    }
}
