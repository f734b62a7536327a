//! Paper A's drive train: channel bytes through the mixer to one DC motor per track.

use alloc::{format, vec::Vec};

use super::{dc_motor::DcMotor, mixer::Mixer, Drive, SprocketLoads};
use crate::error::SimError;

/// One knot of a byte schedule.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BytePoint {
    /// Time from which these bytes hold, in s.
    pub t_s: f64,
    /// Channel 2 (throttle) byte, 0..=255.
    pub ch2: f64,
    /// Channel 4 (steering) byte, 0..=255.
    pub ch4: f64,
}

/// Channel bytes over time, held from each knot to the next (as an RC receiver holds its last
/// frame); before the first knot the first bytes hold.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ByteSchedule {
    points: Vec<BytePoint>,
    /// Where the last lookup ended.
    #[cfg_attr(feature = "serde", serde(skip))]
    cursor: super::knot_cursor::KnotCursor,
}

impl ByteSchedule {
    /// Both sticks centred for all time (the neutral byte on both channels).
    pub fn neutral() -> Self {
        Self::constant(
            crate::input_keys::NEUTRAL_BYTE,
            crate::input_keys::NEUTRAL_BYTE,
        )
    }

    /// Constant bytes.
    pub fn constant(ch2: f64, ch4: f64) -> Self {
        Self {
            points: alloc::vec![BytePoint { t_s: 0.0, ch2, ch4 }],
            cursor: Default::default(),
        }
    }

    /// Hold `ch2`, `ch4` from `t_s` on: a new last knot, or the last one replaced when it is at
    /// `t_s` (how a closed-loop controller writes its output each control period). Refused for a
    /// time before the last knot or a value that is not a byte.
    pub fn hold_from(&mut self, t_s: f64, ch2: f64, ch4: f64) -> Result<(), SimError> {
        for (name, v) in [("ch2", ch2), ("ch4", ch4)] {
            if let Some(what) = crate::input_keys::not_a_byte(name, v) {
                return Err(SimError::Input { what });
            }
        }
        let last = self.points.len() - 1;
        let p = BytePoint { t_s, ch2, ch4 };
        if t_s == self.points[last].t_s {
            self.points[last] = p;
        } else if t_s > self.points[last].t_s {
            self.points.push(p);
        } else {
            return Err(SimError::Input {
                what: format!("byte time {t_s} s is before the last one"),
            });
        }
        Ok(())
    }

    /// A schedule from knots: times finite and strictly increasing, bytes within 0..=255.
    pub fn new(points: Vec<BytePoint>) -> Result<Self, SimError> {
        Self::new_at_lines(points, None)
    }

    /// [`ByteSchedule::new`], naming `lines[k]` (the file line of knot `k`) in errors.
    fn new_at_lines(points: Vec<BytePoint>, lines: Option<&[usize]>) -> Result<Self, SimError> {
        let place = |k: usize| match lines {
            Some(l) => format!("line {}", l[k]),
            None => format!("point {}", k + 1),
        };
        if points.is_empty() {
            return Err(SimError::Input {
                what: "byte schedule has no points".into(),
            });
        }
        for (k, p) in points.iter().enumerate() {
            for (name, v) in [("ch2", p.ch2), ("ch4", p.ch4)] {
                if let Some(e) = crate::input_keys::not_a_byte(name, v) {
                    return Err(SimError::Input {
                        what: format!("byte schedule {}: {e}", place(k)),
                    });
                }
            }
            if !p.t_s.is_finite() || (k > 0 && p.t_s <= points[k - 1].t_s) {
                return Err(SimError::Input {
                    what: format!(
                        "byte schedule {}: time {} s is not after the previous one",
                        place(k),
                        p.t_s
                    ),
                });
            }
        }
        Ok(Self {
            points,
            cursor: Default::default(),
        })
    }

    /// A schedule from CSV text with columns `t` (or `time`, s), `ch2`, `ch4`.
    pub fn from_csv(text: &str) -> Result<Self, SimError> {
        let c = crate::csv::NumericCsv::parse(text)?;
        let (t, a, b) = (
            c.require(&["t", "time"], "time in s")?,
            c.require(&["ch2"], "throttle byte")?,
            c.require(&["ch4"], "steering byte")?,
        );
        Self::new_at_lines(
            c.rows
                .iter()
                .map(|r| BytePoint {
                    t_s: r[t],
                    ch2: r[a],
                    ch4: r[b],
                })
                .collect(),
            Some(&c.lines),
        )
    }

    /// The knots.
    pub fn points(&self) -> &[BytePoint] {
        &self.points
    }

    /// Bytes `[ch2, ch4]` at time `t_s`.
    pub fn at(&self, t_s: f64) -> [f64; 2] {
        let k = self.cursor.after(&self.points, |p| p.t_s, t_s);
        let p = self.points[k.saturating_sub(1)];
        [p.ch2, p.ch4]
    }
}

/// Index of the left motor current (A) among the drive states.
pub const I_L: usize = 0;
/// Index of the left motor shaft speed (rad/s).
pub const WM_L: usize = 1;
/// Index of the right motor current (A).
pub const I_R: usize = 2;
/// Index of the right motor shaft speed (rad/s).
pub const WM_R: usize = 3;

/// Channel bytes -> mixer -> two identical DC motors -> sprockets. Drive states
/// `[i_L, w_mL, i_R, w_mR]`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ChannelDrive {
    /// The mixer.
    pub mixer: Mixer,
    /// Each track's motor.
    pub motor: DcMotor,
    /// The bytes.
    pub bytes: ByteSchedule,
    /// Sprocket radius `r` (the vehicle's), in m: the load torque is `r F`.
    pub sprocket_radius_m: f64,
    /// Sprocket speeds at t = 0, in rad/s (the run's `V0 / r` on both sides); currents start at 0.
    pub initial_sprocket_rad_s: f64,
}

impl ChannelDrive {
    /// The drive of `bytes` with `config`'s mixer, motors and sprocket radius, the sprockets
    /// starting at the speed of `V0`.
    pub fn for_config(config: &crate::Config, bytes: ByteSchedule) -> Self {
        let p = &config.params;
        Self {
            mixer: p.drive_train.mixer,
            motor: p.drive_train.motor,
            bytes,
            sprocket_radius_m: p.vehicle.sprocket_radius_m,
            initial_sprocket_rad_s: p.initial_speed_m_s / p.vehicle.sprocket_radius_m,
        }
    }
}

impl Drive for ChannelDrive {
    fn state_len(&self) -> usize {
        4
    }

    fn initial_state(&self, z: &mut [f64]) {
        let wm = self.initial_sprocket_rad_s * self.motor.gear_ratio;
        z[I_L] = 0.0;
        z[WM_L] = wm;
        z[I_R] = 0.0;
        z[WM_R] = wm;
    }

    fn sprocket_speeds(&self, _t_s: f64, z: &[f64]) -> [f64; 2] {
        [
            z[WM_L] / self.motor.gear_ratio,
            z[WM_R] / self.motor.gear_ratio,
        ]
    }

    fn derivatives(&self, t_s: f64, z: &[f64], loads: &SprocketLoads, dz: &mut [f64]) {
        let [ch2, ch4] = self.bytes.at(t_s);
        let duty = self.mixer.duties(ch2, ch4);
        let r = self.sprocket_radius_m;
        let left = self.motor.rates(
            duty[0],
            z[I_L],
            z[WM_L],
            self.motor.load_torque_n_m(loads.thrust_n[0], r, z[WM_L]),
        );
        let right = self.motor.rates(
            duty[1],
            z[I_R],
            z[WM_R],
            self.motor.load_torque_n_m(loads.thrust_n[1], r, z[WM_R]),
        );
        dz[I_L] = left[0];
        dz[WM_L] = left[1];
        dz[I_R] = right[0];
        dz[WM_R] = right[1];
    }

    fn time_dependent(&self) -> bool {
        false
    }

    fn next_breakpoint(&self, t_s: f64) -> Option<f64> {
        let p = &self.bytes.points;
        p.get(self.bytes.cursor.after(p, |q| q.t_s, t_s))
            .map(|q| q.t_s)
    }

    fn output_names(&self) -> &'static [&'static str] {
        &["ch2", "ch4", "w_l", "w_r", "i_l", "i_r"]
    }

    fn output_units(&self) -> &'static [&'static str] {
        &["byte", "byte", "rad/s", "rad/s", "A", "A"]
    }

    fn outputs(&self, t_s: f64, z: &[f64], out: &mut [f64]) {
        let [ch2, ch4] = self.bytes.at(t_s);
        let w = self.sprocket_speeds(t_s, z);
        out[..6].copy_from_slice(&[ch2, ch4, w[0], w[1], z[I_L], z[I_R]]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_order_hold() {
        let s = ByteSchedule::new(alloc::vec![
            BytePoint {
                t_s: 0.0,
                ch2: 200.0,
                ch4: 128.0
            },
            BytePoint {
                t_s: 2.0,
                ch2: 200.0,
                ch4: 170.0
            },
        ])
        .unwrap();
        assert_eq!(s.at(1.999), [200.0, 128.0]);
        assert_eq!(s.at(2.0), [200.0, 170.0]);
        assert_eq!(s.at(-1.0), [200.0, 128.0]);
        assert!(ByteSchedule::new(alloc::vec![BytePoint {
            t_s: 0.0,
            ch2: 256.0,
            ch4: 0.0
        }])
        .is_err());
    }
}
