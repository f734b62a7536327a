//! A speed-controlled wheel or sprocket: commanded speeds through a dead time, the limits of a
//! robot's velocity controller, a first-order lag and an acceleration limit, the usual reduced
//! model of a closed wheel-speed loop (a PI loop around a motor whose electrical and mechanical
//! poles are faster than the loop's bandwidth):
//!
//! `w' = clamp((target(w_cmd(t - T_d)) - w) / tau, -a_max, a_max)` per side, where the target
//! pair is each command clamped to `+-w_max`, then their half-difference `d = (w_R - w_L) / 2`
//! clamped to `+-d_max` about their mean (a limit on the turn, as a skid-steer robot's controller
//! limits its yaw rate, keeping the speed),
//!
//! with `tau` ([`SpeedLoop::tau_s`], key `tau_w`), `T_d` ([`SpeedLoop::delay_s`], `delay_w`),
//! `w_max` ([`SpeedLoop::limit_rad_s`], `w_max`), `d_max` ([`SpeedLoop::turn_limit_rad_s`],
//! `dw_max`) and `a_max` ([`SpeedLoop::accel_max_rad_s2`], `acc_w`). Before the first command the first command holds
//! (a log that starts in motion was commanded as it starts). The loop does not see the track
//! loads: a stiff loop holds its speed whatever the ground asks, up to its limits. Neither paper
//! has it; it is how a robot's logged commands reach its wheels.

use super::{Drive, SprocketSchedule};

/// The configuration keys of the loop's settings.
pub const KEYS: [&str; 5] = ["tau_w", "delay_w", "w_max", "dw_max", "acc_w"];

/// The settings of the wheel-speed loop.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SpeedLoop {
    /// Time constant `tau` of the first-order lag, in s.
    pub tau_s: f64,
    /// Dead time `T_d` between a command and the start of the response, in s.
    pub delay_s: f64,
    /// Largest sprocket speed `w_max` the loop reaches, in rad/s.
    pub limit_rad_s: f64,
    /// Largest half-difference `d_max` of the two sides' targets, in rad/s.
    #[cfg_attr(feature = "serde", serde(default = "no_limit"))]
    pub turn_limit_rad_s: f64,
    /// Largest wheel acceleration `a_max` the loop asks for, in rad/s^2.
    #[cfg_attr(feature = "serde", serde(default = "no_limit"))]
    pub accel_max_rad_s2: f64,
}

/// The acceleration limit that never acts, rad/s^2 (the top of its key's range).
pub const NO_ACCEL_LIMIT_RAD_S2: f64 = 1.0e9;

#[cfg(feature = "serde")]
fn no_limit() -> f64 {
    NO_ACCEL_LIMIT_RAD_S2
}

impl Default for SpeedLoop {
    /// A fast loop with no dead time, no saturation inside the schedules' range and no
    /// acceleration limit.
    fn default() -> Self {
        Self {
            tau_s: 0.1,
            delay_s: 0.0,
            limit_rad_s: super::schedule::MAX_SPROCKET_RAD_S,
            turn_limit_rad_s: NO_ACCEL_LIMIT_RAD_S2,
            accel_max_rad_s2: NO_ACCEL_LIMIT_RAD_S2,
        }
    }
}

impl SpeedLoop {
    /// A command through the saturation.
    pub fn saturate(&self, w_cmd_rad_s: f64) -> f64 {
        w_cmd_rad_s.clamp(-self.limit_rad_s, self.limit_rad_s)
    }

    /// The pair of targets a pair of commands `[w_L, w_R]` becomes: each saturated, then the
    /// half-difference limited about their mean.
    pub fn targets(&self, cmd: [f64; 2]) -> [f64; 2] {
        let (l, r) = (self.saturate(cmd[0]), self.saturate(cmd[1]));
        let (m, d) = (0.5 * (l + r), 0.5 * (r - l));
        let d = d.clamp(-self.turn_limit_rad_s, self.turn_limit_rad_s);
        [m - d, m + d]
    }
}

/// What a commanded-speed run is given: the commands and, where known (a log's measured wheel
/// speeds), the speeds the wheels have at the start.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Commanded {
    /// Commanded sprocket speeds over time.
    pub commands: SprocketSchedule,
    /// Sprocket speeds at `t = 0`, rad/s; `None`: the loop settled on its first command.
    pub initial_rad_s: Option<[f64; 2]>,
}

/// The drive of a commanded-speed run: [`Commanded`] through a [`SpeedLoop`]. Its two states are
/// the sprocket speeds.
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedLoopDrive {
    /// The commands and the start.
    pub input: Commanded,
    /// The loop.
    pub speed_loop: SpeedLoop,
}

impl SpeedLoopDrive {
    /// The saturated command that acts at `t_s`.
    fn acting(&self, t_s: f64) -> [f64; 2] {
        let c = self.input.commands.at(t_s - self.speed_loop.delay_s);
        self.speed_loop.targets(c)
    }
}

impl Drive for SpeedLoopDrive {
    fn state_len(&self) -> usize {
        2
    }

    fn initial_state(&self, z: &mut [f64]) {
        let w = self.input.initial_rad_s.unwrap_or_else(|| self.acting(0.0));
        z[0] = self.speed_loop.saturate(w[0]);
        z[1] = self.speed_loop.saturate(w[1]);
    }

    fn sprocket_speeds(&self, _t_s: f64, z: &[f64]) -> [f64; 2] {
        [z[0], z[1]]
    }

    fn derivatives(&self, t_s: f64, z: &[f64], _loads: &super::SprocketLoads, dz: &mut [f64]) {
        let target = self.acting(t_s);
        let lp = &self.speed_loop;
        let k = 1.0 / lp.tau_s;
        for side in 0..2 {
            dz[side] =
                ((target[side] - z[side]) * k).clamp(-lp.accel_max_rad_s2, lp.accel_max_rad_s2);
        }
    }

    fn time_dependent(&self) -> bool {
        self.input.commands.time_dependent()
    }

    fn next_breakpoint(&self, t_s: f64) -> Option<f64> {
        // a knot k acts at k + d; (t - d) + d may round below t, so the first knot whose time
        // lands strictly after t
        let d = self.speed_loop.delay_s;
        let mut knot = self.input.commands.next_breakpoint(t_s - d)?;
        while knot + d <= t_s {
            knot = self.input.commands.next_breakpoint(knot)?;
        }
        Some(knot + d)
    }

    fn output_names(&self) -> &'static [&'static str] {
        &["w_cmd_l", "w_cmd_r"]
    }

    fn output_units(&self) -> &'static [&'static str] {
        &["rad/s", "rad/s"]
    }

    fn outputs(&self, t_s: f64, _z: &[f64], out: &mut [f64]) {
        let a = self.acting(t_s);
        out[0] = a[0];
        out[1] = a[1];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::drive::SchedulePoint;

    fn step_at_1s() -> Commanded {
        Commanded {
            commands: SprocketSchedule::new(alloc::vec![
                SchedulePoint {
                    t_s: 0.0,
                    omega_l_rad_s: 0.0,
                    omega_r_rad_s: 0.0
                },
                SchedulePoint {
                    t_s: 1.0,
                    omega_l_rad_s: 0.0,
                    omega_r_rad_s: 0.0
                },
                SchedulePoint {
                    t_s: 1.0 + 1e-9,
                    omega_l_rad_s: 20.0,
                    omega_r_rad_s: -5.0
                },
            ])
            .unwrap(),
            initial_rad_s: None,
        }
    }

    #[test]
    fn lags_waits_and_saturates() {
        let d = SpeedLoopDrive {
            input: step_at_1s(),
            speed_loop: SpeedLoop {
                tau_s: 0.2,
                delay_s: 0.1,
                limit_rad_s: 13.0,
                ..SpeedLoop::default()
            },
        };
        let mut z = [1.0, 1.0];
        d.initial_state(&mut z);
        assert_eq!(z, [0.0, 0.0]);
        let mut dz = [0.0; 2];
        let loads = crate::drive::SprocketLoads::default();
        d.derivatives(1.05, &z, &loads, &mut dz);
        assert_eq!(dz, [0.0, 0.0], "the dead time holds the old command");
        d.derivatives(1.2, &z, &loads, &mut dz);
        assert_eq!(dz, [13.0 / 0.2, -5.0 / 0.2], "saturated at 13, lag 0.2 s");
        let b = d.next_breakpoint(0.5).unwrap();
        assert!(
            (b - 1.1).abs() < 1e-12,
            "breakpoints move with the delay: {b}"
        );
        // the acceleration limit: 65 rad/s^2 asked, 20 given
        let limited = SpeedLoopDrive {
            speed_loop: SpeedLoop {
                accel_max_rad_s2: 20.0,
                ..d.speed_loop
            },
            ..d.clone()
        };
        limited.derivatives(1.2, &z, &loads, &mut dz);
        assert_eq!(dz, [20.0, -20.0]);
        // the turn limit: targets 13 and -5 (half-difference -9) held to a half-difference of 3
        // about their mean 4
        let turning = SpeedLoop {
            turn_limit_rad_s: 3.0,
            ..d.speed_loop
        };
        assert_eq!(turning.targets([20.0, -5.0]), [7.0, 1.0]);
        assert_eq!(turning.targets([2.0, 4.0]), [2.0, 4.0]);
    }

    #[test]
    fn a_run_reaches_the_saturated_command_with_the_lags_time_constant() {
        let mut sc = crate::presets::find("paper-a-right-turn")
            .unwrap()
            .scenario();
        sc.config.params.speed_loop = SpeedLoop {
            tau_s: 0.3,
            delay_s: 0.2,
            limit_rad_s: 13.0,
            ..SpeedLoop::default()
        };
        sc.config.run.t_end_s = 2.5;
        sc.config.run.out_dt_s = 0.01;
        sc.config.params.initial_speed_m_s = 0.0;
        sc.input = crate::scenario::Input::Commanded(step_at_1s());
        let run = sc.simulate().unwrap();
        let omega_l = |t: f64| {
            let s = run
                .samples
                .iter()
                .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
                .unwrap();
            s.omega_l
        };
        assert_eq!(omega_l(1.15), 0.0);
        // one time constant after the dead time: 1 - 1/e of the way
        let w = omega_l(1.0 + 0.2 + 0.3);
        let want = 13.0 * (1.0 - libm::exp(-1.0));
        assert!((w - want).abs() < 0.05, "{w} against {want}");
    }
}
