//! Paper B's drive: one three-phase induction motor per side, field-oriented speed control, through
//! the gearbox to the driving wheel.
//!
//! Motor (paper B eq 8 with the sign slips corrected as docs/paper-b.md says), rotor-flux model
//! in the synchronous frame, amplitude-invariant dq quantities, mechanical speed `w_m`,
//! electrical rotor speed `w_r = n_p w_m`, synchronous speed `w_s`:
//!
//! ```text
//! psi_rd' = -psi_rd / T_r + (w_s - w_r) psi_rq + L_m / T_r i_sd
//! psi_rq' = -psi_rq / T_r - (w_s - w_r) psi_rd + L_m / T_r i_sq
//! i_sd'   =  L_m / (s L_s L_r T_r) psi_rd + L_m / (s L_s L_r) w_r psi_rq - R_e / (s L_s) i_sd + w_s i_sq + u_sd / (s L_s)
//! i_sq'   =  L_m / (s L_s L_r T_r) psi_rq - L_m / (s L_s L_r) w_r psi_rd - R_e / (s L_s) i_sq - w_s i_sd + u_sq / (s L_s)
//! J w_m'  =  3/2 n_p L_m / L_r (psi_rd i_sq - psi_rq i_sd) - B w_m - T_load
//! ```
//! with `s = 1 - L_m^2 / (L_s L_r)`, `T_r = L_r / R_r`, `R_e = R_s + R_r L_m^2 / L_r^2`.
//! Departure: paper B's torque line lacks the 3/2 of the amplitude-invariant transform (it uses the
//! power-invariant one); the physics is the same.
//!
//! Control (an averaged model of paper B's hysteresis-PWM current control): indirect field
//! orientation (`w_s = w_r + L_m i_sq / (T_r psi_rd)`), a PI speed loop giving `i_sq*` within the
//! current limit, `i_sd* = psi* / L_m` with field weakening `psi* = psi_rated min(1, w_base / |w_m|)`,
//! and PI current loops with decoupling feed-forward and the inverter's voltage limit (the flux axis served first), all with
//! back-calculation anti-windup (continuous, so the implicit integrator meets no jumps). The motors
//! start magnetised (rated flux) and at rest.

use super::{Drive, SprocketLoads};

/// Motor parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct InductionMotor {
    /// Pole pairs `n_p`.
    pub pole_pairs: f64,
    /// Stator resistance `R_s`, ohm.
    pub r_s_ohm: f64,
    /// Rotor resistance `R_r` (referred to the stator), ohm.
    pub r_r_ohm: f64,
    /// Stator inductance `L_s = L_ls + L_m`, H.
    pub l_s_h: f64,
    /// Rotor inductance `L_r = L_lr + L_m`, H.
    pub l_r_h: f64,
    /// Mutual inductance `L_m`, H.
    pub l_m_h: f64,
    /// Rotor inertia, kg m^2.
    pub inertia_kg_m2: f64,
    /// Viscous loss, N m s/rad.
    pub viscous_n_m_s: f64,
    /// Inverter voltage limit (peak phase voltage, dq amplitude), V.
    pub max_voltage_v: f64,
    /// Current limit (peak phase current, dq amplitude), A.
    pub max_current_a: f64,
    /// Rated rotor flux, Wb.
    pub rated_flux_wb: f64,
    /// Base speed above which the flux is weakened, rad/s (mechanical).
    pub base_speed_rad_s: f64,
}

impl Default for InductionMotor {
    /// Krause's 50 hp (37 kW) 460 V, 4-pole induction motor (Krause, Wasynczuk, Sudhoff, *Analysis of
    /// Electric Machinery*): `R_s` 0.087, `R_r` 0.228 ohm, `L_ls = L_lr` 0.8 mH, `L_m` 34.7 mH,
    /// `J` 1.662 kg m^2, `n_p` 2: a published motor of paper B's 35.5 kW class. Rated flux 0.96 Wb
    /// (460 V, 60 Hz), base speed 178.5 rad/s (1705 rpm), current limit 380 A peak so that the
    /// torque limit `3/2 n_p L_m / L_r psi i_q,max` is about paper B's T_max of 1035 N m.
    fn default() -> Self {
        Self {
            pole_pairs: 2.0,
            r_s_ohm: 0.087,
            r_r_ohm: 0.228,
            l_s_h: 0.0355,
            l_r_h: 0.0355,
            l_m_h: 0.0347,
            inertia_kg_m2: 1.662,
            viscous_n_m_s: 0.01,
            max_voltage_v: 460.0 * core::f64::consts::SQRT_2 / 1.732_050_807_568_877_2,
            max_current_a: 380.0,
            rated_flux_wb: 0.96,
            base_speed_rad_s: 178.5,
        }
    }
}

impl InductionMotor {
    /// Leakage coefficient `sigma = 1 - L_m^2 / (L_s L_r)`.
    pub fn sigma(&self) -> f64 {
        1.0 - self.l_m_h * self.l_m_h / (self.l_s_h * self.l_r_h)
    }

    /// Rotor time constant `T_r = L_r / R_r`, s.
    pub fn t_r_s(&self) -> f64 {
        self.l_r_h / self.r_r_ohm
    }

    /// Torque per ampere of `i_sq` at flux `psi_rd`: `3/2 n_p L_m / L_r psi_rd`, N m/A.
    pub fn torque_per_amp(&self, psi_rd: f64) -> f64 {
        1.5 * self.pole_pairs * self.l_m_h / self.l_r_h * psi_rd
    }

    /// Steady slip frequency for torque current `i_sq` at flux `psi_rd`: `L_m i_sq / (T_r psi_rd)`,
    /// rad/s (electrical).
    pub fn slip_rad_s(&self, i_sq: f64, psi_rd: f64) -> f64 {
        self.l_m_h * i_sq / (self.t_r_s() * psi_rd)
    }
}

/// Speed and current loop gains.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FocGains {
    /// Speed loop proportional gain, A per rad/s.
    pub kp_speed: f64,
    /// Speed loop integral gain, A per rad.
    pub ki_speed: f64,
    /// Current loop proportional gain, V/A.
    pub kp_current: f64,
    /// Current loop integral gain, V/(A s).
    pub ki_current: f64,
}

impl Default for FocGains {
    /// Current loops at about 200 Hz (`kp = w_c sigma L_s`, `ki = w_c R_e`), speed loop at about
    /// 20 rad/s with damping 0.9 for the motor plus its share of the crawler reflected through the
    /// gearbox (`J` about 1.74 kg m^2, 2.8 N m/A).
    fn default() -> Self {
        Self {
            kp_speed: 22.0,
            ki_speed: 250.0,
            kp_current: 2.0,
            ki_current: 380.0,
        }
    }
}

/// One side's command.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SideCommand {
    /// Driving-wheel speed reference, rad/s (the motor's is `i` times it).
    pub wheel_ref_rad_s: f64,
    /// Whether this side's motor is powered (false: zero torque, free-wheeling).
    pub powered: bool,
}

/// Two induction motors under speed control, through gearboxes to the driving wheels.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct InductionDrive {
    /// The motor of each side.
    pub motor: InductionMotor,
    /// Loop gains.
    pub gains: FocGains,
    /// Gearbox ratio `i` (motor turns per wheel turn).
    pub gear_ratio: f64,
    /// Efficiency motor to track `eta_ch eta_x`.
    pub efficiency: f64,
    /// Driving-wheel radius `r`, m (the vehicle's sprocket radius).
    pub wheel_radius_m: f64,
    /// Left and right commands.
    pub sides: [SideCommand; 2],
}

/// States per motor: `[w_m, psi_rd, psi_rq, i_sd, i_sq, z_speed, z_d, z_q]`.
pub const STATES_PER_MOTOR: usize = 8;

/// What one motor's controller and plant give at an instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MotorPoint {
    /// State rates.
    pub rates: [f64; STATES_PER_MOTOR],
    /// Stator voltages `(u_sd, u_sq)`, V.
    pub u: [f64; 2],
    /// Electromagnetic torque, N m.
    pub torque_n_m: f64,
}

impl InductionDrive {
    /// Controller and plant of one motor with states `z` under shaft load `load_n_m`.
    pub fn motor_point(&self, side: usize, z: &[f64], load_n_m: f64) -> MotorPoint {
        let m = &self.motor;
        let g = &self.gains;
        let cmd = self.sides[side];
        let [w_m, psi_d, psi_q, i_d, i_q, z_w, z_d, z_q] =
            [z[0], z[1], z[2], z[3], z[4], z[5], z[6], z[7]];
        let sigma = m.sigma();
        let sls = sigma * m.l_s_h;
        let t_r = m.t_r_s();
        let r_e = m.r_s_ohm + m.r_r_ohm * m.l_m_h * m.l_m_h / (m.l_r_h * m.l_r_h);
        let w_r = m.pole_pairs * w_m;
        // field: rated flux below base speed, weakened above
        let psi_ref = m.rated_flux_wb * (m.base_speed_rad_s / w_m.abs().max(1e-9)).min(1.0);
        let i_d_ref = psi_ref / m.l_m_h;
        let i_q_max =
            crate::float::sqrt((m.max_current_a * m.max_current_a - i_d_ref * i_d_ref).max(0.0));
        // speed loop
        // anti-windup by back-calculation (continuous, so the implicit integrator sees no jumps)
        let (i_q_ref, dz_w) = if cmd.powered {
            let e = cmd.wheel_ref_rad_s * self.gear_ratio - w_m;
            let raw = g.kp_speed * e + z_w;
            let lim = raw.clamp(-i_q_max, i_q_max);
            (lim, g.ki_speed * e + (lim - raw) * g.ki_speed / g.kp_speed)
        } else {
            (0.0, -z_w * g.ki_speed / g.kp_speed)
        };
        // indirect field orientation
        let w_s = w_r + m.l_m_h * i_q / (t_r * psi_d.abs().max(1e-3));
        // current loops with decoupling feed-forward and the voltage limit
        let (e_d, e_q) = (i_d_ref - i_d, i_q_ref - i_q);
        let raw_d = g.kp_current * e_d + z_d - w_s * sls * i_q;
        let raw_q = g.kp_current * e_q + z_q + w_s * (sls * i_d + m.l_m_h / m.l_r_h * psi_d);
        // the voltage limit keeps the flux axis first: u_d within the limit, u_q gets what is left
        let u_max = m.max_voltage_v;
        let u_d = raw_d.clamp(-u_max, u_max);
        let u_q_max = crate::float::sqrt((u_max * u_max - u_d * u_d).max(0.0));
        let u_q = raw_q.clamp(-u_q_max, u_q_max);
        let back = g.ki_current / g.kp_current;
        let dz_d = g.ki_current * e_d + (u_d - raw_d) * back;
        let dz_q = g.ki_current * e_q + (u_q - raw_q) * back;
        // plant (eq 8, corrected)
        let a = m.l_m_h / (sls * m.l_r_h);
        let dpsi_d = -psi_d / t_r + (w_s - w_r) * psi_q + m.l_m_h / t_r * i_d;
        let dpsi_q = -psi_q / t_r - (w_s - w_r) * psi_d + m.l_m_h / t_r * i_q;
        let di_d = a / t_r * psi_d + a * w_r * psi_q - r_e / sls * i_d + w_s * i_q + u_d / sls;
        let di_q = a / t_r * psi_q - a * w_r * psi_d - r_e / sls * i_q - w_s * i_d + u_q / sls;
        let torque = 1.5 * m.pole_pairs * m.l_m_h / m.l_r_h * (psi_d * i_q - psi_q * i_d);
        let dw = (torque - m.viscous_n_m_s * w_m - load_n_m) / m.inertia_kg_m2;
        MotorPoint {
            rates: [dw, dpsi_d, dpsi_q, di_d, di_q, dz_w, dz_d, dz_q],
            u: [u_d, u_q],
            torque_n_m: torque,
        }
    }

    /// Shaft load torque for a track thrust at shaft speed `w_m`: `r F / (i eta)` while the motor
    /// delivers power to the track (`F w_m > 0`), `r F eta / i` while the track drives the motor; see
    /// [`super::dc_motor::efficiency_factor`] for the blend near `w_m = 0`.
    pub fn load_torque_n_m(&self, thrust_n: f64, shaft_speed_rad_s: f64) -> f64 {
        self.wheel_radius_m * thrust_n / self.gear_ratio
            * super::dc_motor::efficiency_factor(thrust_n, shaft_speed_rad_s, self.efficiency)
    }
}

impl Drive for InductionDrive {
    fn state_len(&self) -> usize {
        2 * STATES_PER_MOTOR
    }

    fn initial_state(&self, z: &mut [f64]) {
        for side in 0..2 {
            let s = &mut z[side * STATES_PER_MOTOR..(side + 1) * STATES_PER_MOTOR];
            s.fill(0.0);
            s[1] = self.motor.rated_flux_wb;
            s[3] = self.motor.rated_flux_wb / self.motor.l_m_h;
            // the d current loop's integrator holds the magnetising voltage R_s i_d
            s[6] = self.motor.r_s_ohm * s[3];
        }
    }

    fn sprocket_speeds(&self, _t_s: f64, z: &[f64]) -> [f64; 2] {
        [
            z[0] / self.gear_ratio,
            z[STATES_PER_MOTOR] / self.gear_ratio,
        ]
    }

    fn derivatives(&self, _t_s: f64, z: &[f64], loads: &SprocketLoads, dz: &mut [f64]) {
        for side in 0..2 {
            let o = side * STATES_PER_MOTOR;
            let load = self.load_torque_n_m(loads.thrust_n[side], z[o]);
            let p = self.motor_point(side, &z[o..o + STATES_PER_MOTOR], load);
            dz[o..o + STATES_PER_MOTOR].copy_from_slice(&p.rates);
        }
    }

    fn time_dependent(&self) -> bool {
        false
    }

    fn output_names(&self) -> &'static [&'static str] {
        &[
            "w_l", "w_r", "torque_l", "torque_r", "i_l", "i_r", "pe_l", "pe_r",
        ]
    }

    fn output_units(&self) -> &'static [&'static str] {
        // torque at the driving wheel; stator current amplitude; electrical input power
        &["rad/s", "rad/s", "N m", "N m", "A", "A", "W", "W"]
    }

    fn outputs(&self, _t_s: f64, z: &[f64], out: &mut [f64]) {
        let w = self.sprocket_speeds(0.0, z);
        out[0] = w[0];
        out[1] = w[1];
        for side in 0..2 {
            let o = side * STATES_PER_MOTOR;
            let s = &z[o..o + STATES_PER_MOTOR];
            // electromagnetic torque at the driving wheel through the gearbox (N m), as paper B's
            // "load torque (the driving wheel torque)"
            let p = self.motor_point(side, s, 0.0);
            out[2 + side] = p.torque_n_m * self.gear_ratio * self.efficiency;
            out[4 + side] = libm::hypot(s[3], s[4]);
            out[6 + side] = 1.5 * (p.u[0] * s[3] + p.u[1] * s[4]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn motor_class_checks() {
        let m = InductionMotor::default();
        // rated torque 385 N m (paper B Table 2) at rated flux needs i_sq = 385 / 2.815 = 136.8 A
        let kt = m.torque_per_amp(m.rated_flux_wb);
        assert!((kt - 2.8148).abs() < 1e-3, "{kt}");
        let i_rated = 385.0 / kt;
        assert!((i_rated - 136.78).abs() < 0.05);
        // the current limit gives about paper B's T_max (1035 N m)
        let i_d = m.rated_flux_wb / m.l_m_h;
        let t_max = kt * (m.max_current_a * m.max_current_a - i_d * i_d).sqrt();
        assert!((t_max - 1035.0).abs() < 0.05 * 1035.0, "{t_max}");
        // no-load (synchronous) speed at 60 Hz: 2 pi 60 / 2 = 188.5 rad/s; rated slip at 385 N m
        let slip = m.slip_rad_s(i_rated, m.rated_flux_wb);
        // L_m i / (T_r psi) = 0.0347 * 136.78 / (0.1557 * 0.96) = 31.75 rad/s electrical
        assert!((slip - 31.75).abs() < 0.05, "{slip}");
    }
}
