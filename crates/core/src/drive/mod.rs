//! The input side: whatever turns the sprockets. A [`Drive`] owns its own states (motor currents,
//! speeds, controller integrators) and sees the track loads; the vehicle code never changes when a
//! new drive is added.

pub mod channel_drive;
pub mod dc_motor;
pub mod induction;
pub mod knot_cursor;
pub mod mixer;
pub mod schedule;
pub mod schedule_file;
pub mod speed_loop;
pub mod transmitter;

pub use channel_drive::{BytePoint, ByteSchedule, ChannelDrive};
pub use dc_motor::DcMotor;
pub use induction::{InductionDrive, InductionMotor};
pub use mixer::Mixer;
pub use schedule::{SchedulePoint, SprocketSchedule};
pub use schedule_file::TimedInput;
pub use speed_loop::{Commanded, SpeedLoop, SpeedLoopDrive};
pub use transmitter::Transmitter;

/// Most extra output columns a drive may add to each sample.
pub const MAX_OUTPUTS: usize = 8;

/// What the tracks put back on the drive at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SprocketLoads {
    /// Thrust of the left and right track, in N (the sprocket load torque is `r F`).
    pub thrust_n: [f64; 2],
    /// Track ground speeds, in m/s.
    pub ground_speed_m_s: [f64; 2],
}

/// A source of sprocket speeds, possibly with dynamics of its own.
pub trait Drive {
    /// Number of drive states (0 for a prescribed schedule).
    fn state_len(&self) -> usize {
        0
    }

    /// Write the initial drive states into `z` (length [`Drive::state_len`]).
    fn initial_state(&self, _z: &mut [f64]) {}

    /// Sprocket angular speeds `[w_L, w_R]`, in rad/s, at time `t_s` with drive states `z`.
    fn sprocket_speeds(&self, t_s: f64, z: &[f64]) -> [f64; 2];

    /// Rates of the drive states given the track loads.
    fn derivatives(&self, _t_s: f64, _z: &[f64], _loads: &SprocketLoads, _dz: &mut [f64]) {}

    /// Whether the drive's inputs change with time inside a segment (ramps).
    fn time_dependent(&self) -> bool;

    /// The first time after `t_s` where an input has a kink or jump (the adaptive integrator lands on it).
    fn next_breakpoint(&self, _t_s: f64) -> Option<f64> {
        None
    }

    /// Names of the extra output columns this drive adds (at most [`MAX_OUTPUTS`]).
    fn output_names(&self) -> &'static [&'static str] {
        &[]
    }

    /// Units of the extra output columns, one a name of [`Drive::output_names`] (SI, `byte` for
    /// a channel byte). No default, so that a drive wrapping another cannot forget to pass them on.
    fn output_units(&self) -> &'static [&'static str];

    /// Values of the extra output columns at time `t_s` with drive states `z`.
    fn outputs(&self, _t_s: f64, _z: &[f64], _out: &mut [f64]) {}
}
