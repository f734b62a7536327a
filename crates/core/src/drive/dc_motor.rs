//! A brushed DC motor per track with averaged PWM, through a gearbox to the sprocket (docs/model.md
//! section 10):
//!
//! ```text
//! V_a = duty V_batt
//! L di/dt   = V_a - R i - k_e w_m
//! J dw_m/dt = k_t i - B w_m - T_load
//! w_sprocket = w_m / N,   T_load = r F / (N eta)   (motoring; r F eta / N when the track drives back)
//! ```
//!
//! `J` is the rotor inertia plus the sprocket-and-track inertia reflected through the gearbox. The
//! load is the track's thrust `F`, so slip on soft soil slows the motor.

/// Motor, gearbox and battery.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DcMotor {
    /// Battery voltage `V_batt`, in V.
    pub battery_v: f64,
    /// Armature resistance `R`, in ohm.
    pub resistance_ohm: f64,
    /// Armature inductance `L`, in H.
    pub inductance_h: f64,
    /// Back-EMF constant `k_e`, in V s/rad.
    pub k_e: f64,
    /// Torque constant `k_t`, in N m/A.
    pub k_t: f64,
    /// Viscous loss `B` at the motor shaft, in N m s/rad.
    pub viscous_n_m_s: f64,
    /// Rotor inertia, in kg m^2.
    pub rotor_inertia_kg_m2: f64,
    /// Sprocket and track inertia about the sprocket axis, in kg m^2 (reflected as `/ N^2`).
    pub sprocket_inertia_kg_m2: f64,
    /// Gear ratio `N` (motor turns per sprocket turn).
    pub gear_ratio: f64,
    /// Gearbox efficiency `eta`.
    pub gear_efficiency: f64,
}

impl Default for DcMotor {
    /// A 24 V brushed motor able to drive paper A's manoeuvres (docs/model.md section 10): the outer
    /// sprocket of paper A's right turn needs about 530 W (thrust ~464 N at ~1.15 m/s) on paper
    /// A's soil, so `R = 0.15 ohm` (`V^2 / 4R = 960 W` at the shaft), `k_e = k_t = 0.127`,
    /// `N = 20.6`, so the no-load sprocket speed at full duty is `24 / (0.127 * 20.6) = 9.2 rad/s`,
    /// 1.2 times paper A's fastest 7.65 rad/s. (A "~250 W" motor, `R = 0.35 ohm` and `N = 22`,
    /// cannot make paper A's turns: 411 W at most.) Inductance (0.25 mH),
    /// inertias, viscous loss and efficiency (0.9) are our assumptions for a motor of that class;
    /// paper A gives none of them.
    fn default() -> Self {
        Self {
            battery_v: 24.0,
            resistance_ohm: 0.15,
            inductance_h: 0.25e-3,
            k_e: 0.127,
            k_t: 0.127,
            viscous_n_m_s: 2.0e-4,
            rotor_inertia_kg_m2: 2.0e-4,
            sprocket_inertia_kg_m2: 0.1,
            gear_ratio: 20.6,
            gear_efficiency: 0.9,
        }
    }
}

impl DcMotor {
    /// Total inertia at the motor shaft, in kg m^2.
    pub fn shaft_inertia_kg_m2(&self) -> f64 {
        self.rotor_inertia_kg_m2 + self.sprocket_inertia_kg_m2 / (self.gear_ratio * self.gear_ratio)
    }

    /// Load torque at the motor shaft for a track thrust `thrust_n` on a sprocket of radius `r_m` at
    /// shaft speed `w_m`: `r F / (N eta)` while the motor delivers power to the track
    /// (`F w_m > 0`), `r F eta / N` while the track drives the motor (see [`efficiency_factor`]).
    pub fn load_torque_n_m(
        &self,
        thrust_n: f64,
        sprocket_radius_m: f64,
        shaft_speed_rad_s: f64,
    ) -> f64 {
        sprocket_radius_m * thrust_n / self.gear_ratio
            * efficiency_factor(thrust_n, shaft_speed_rad_s, self.gear_efficiency)
    }

    /// Rates `[di/dt, dw_m/dt]` for duty `duty`, current `i` (A), shaft speed `w_m` (rad/s) and
    /// shaft load torque `load_n_m`.
    pub fn rates(
        &self,
        duty: f64,
        current_a: f64,
        shaft_speed_rad_s: f64,
        load_n_m: f64,
    ) -> [f64; 2] {
        let v = duty * self.battery_v;
        [
            (v - self.resistance_ohm * current_a - self.k_e * shaft_speed_rad_s)
                / self.inductance_h,
            (self.k_t * current_a - self.viscous_n_m_s * shaft_speed_rad_s - load_n_m)
                / self.shaft_inertia_kg_m2(),
        ]
    }

    /// Steady shaft speed under a constant shaft load, in rad/s: the torque-speed line
    /// `w_m = (V_a k_t - R T_load) / (k_e k_t + R B)`.
    pub fn steady_speed_rad_s(&self, duty: f64, load_n_m: f64) -> f64 {
        let v = duty * self.battery_v;
        (v * self.k_t - self.resistance_ohm * load_n_m)
            / (self.k_e * self.k_t + self.resistance_ohm * self.viscous_n_m_s)
    }

    /// No-load shaft speed at duty `duty` (zero load torque, with the viscous loss), in rad/s.
    pub fn no_load_speed_rad_s(&self, duty: f64) -> f64 {
        self.steady_speed_rad_s(duty, 0.0)
    }

    /// Stall torque at duty `duty` (shaft held at zero speed), in N m: `k_t V_a / R`.
    pub fn stall_torque_n_m(&self, duty: f64) -> f64 {
        self.k_t * duty * self.battery_v / self.resistance_ohm
    }
}

/// Shaft speed over which the gearbox efficiency blends from driving to driven, rad/s.
pub const EFFICIENCY_BLEND_RAD_S: f64 = 1.0;

/// The gearbox factor on the load torque: `1 / eta` while the motor drives the track (power
/// `F w_m > 0`), `eta` while the track drives the motor, blended linearly over
/// `|w_m| < EFFICIENCY_BLEND_RAD_S` so that the load stays continuous through standstill (a jump
/// there would stall the implicit integrator).
pub fn efficiency_factor(thrust_n: f64, shaft_speed_rad_s: f64, eta: f64) -> f64 {
    let s = if thrust_n >= 0.0 { 1.0 } else { -1.0 }
        * (shaft_speed_rad_s / EFFICIENCY_BLEND_RAD_S).clamp(-1.0, 1.0);
    0.5 * ((1.0 + s) / eta + (1.0 - s) * eta)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_covers_paper_a_sprocket_speeds() {
        let m = DcMotor::default();
        let w = m.no_load_speed_rad_s(1.0) / m.gear_ratio;
        assert!(w > 1.1 * 7.65 && w < 1.3 * 7.65, "{w}");
    }

    #[test]
    fn rates_vanish_on_the_torque_speed_line() {
        let m = DcMotor::default();
        for &(duty, load) in &[(1.0, 0.0), (0.5, 1.0), (0.8, 3.0)] {
            let w = m.steady_speed_rad_s(duty, load);
            let i = (duty * m.battery_v - m.k_e * w) / m.resistance_ohm;
            let r = m.rates(duty, i, w, load);
            assert!(r[0].abs() < 1e-6 && r[1].abs() < 1e-6, "{r:?}");
        }
        // stall: zero speed at the stall torque (ignoring nothing: B w = 0 at w = 0)
        assert!(m.steady_speed_rad_s(1.0, m.stall_torque_n_m(1.0)).abs() < 1e-9);
    }
}
