//! The registry of settable keys: each key's unit, meaning, valid range and where it lives in
//! the configuration (`tracksim params`, the app's sliders, the hook and the readers all use it).

use alloc::{format, string::String};

use super::{num, Config};
use crate::error::ParamError;

/// One settable key.
#[derive(Clone, Copy)]
pub struct ParamSpec {
    /// The key (a symbol of docs/model.md).
    pub key: &'static str,
    /// Unit, as text (`-` for dimensionless).
    pub unit: &'static str,
    /// What it is.
    pub description: &'static str,
    /// Smallest valid value.
    pub min: f64,
    /// Largest valid value.
    pub max: f64,
    /// Only 0 or 1 are valid (a switch).
    pub flag: bool,
    /// Read the value.
    pub get: fn(&Config) -> f64,
    /// Write the value (unchecked; [`Config::set`] checks).
    pub put: fn(&mut Config, f64),
}

impl core::fmt::Debug for ParamSpec {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("ParamSpec")
            .field("key", &self.key)
            .field("unit", &self.unit)
            .finish()
    }
}

impl ParamSpec {
    /// The valid range as text, with the unit: `[0.1, 1e7] kg`.
    pub fn range_text(&self) -> String {
        if self.flag {
            return String::from("0 or 1");
        }
        let unit = if self.unit == "-" { "" } else { self.unit };
        format!("[{}, {}] {}", num(self.min), num(self.max), unit)
            .trim_end()
            .into()
    }

    /// Check one value against this key's range.
    pub fn check(&self, value: f64) -> Result<(), ParamError> {
        let ok = if self.flag {
            value == 0.0 || value == 1.0
        } else {
            value >= self.min && value <= self.max
        };
        check_value(self.key, value, ok, || self.range_text())
    }
}

/// The check of every key's value (a parameter's or an input's): finite, and `in_range`; the
/// error names the key and its valid range.
pub fn check_value(
    key: &'static str,
    value: f64,
    in_range: bool,
    range: impl FnOnce() -> String,
) -> Result<(), ParamError> {
    if !value.is_finite() {
        return Err(ParamError::NotFinite {
            key,
            range: range(),
        });
    }
    if in_range {
        Ok(())
    } else {
        Err(ParamError::OutOfRange {
            key,
            value,
            range: range(),
        })
    }
}

macro_rules! spec {
    ($key:literal, $unit:literal, $desc:literal, $min:expr, $max:expr, |$c:ident| $field:expr) => {
        ParamSpec {
            key: $key,
            unit: $unit,
            description: $desc,
            min: $min,
            max: $max,
            flag: false,
            get: |$c: &Config| $field,
            put: |$c: &mut Config, x: f64| $field = x,
        }
    };
}

/// Every settable key, in the order `tracksim params` lists them.
pub const PARAMS: &[ParamSpec] = &[
    spec!("m", "kg", "vehicle mass", 0.1, 1.0e7, |c| c
        .params
        .vehicle
        .mass_kg),
    spec!(
        "I",
        "kg m^2",
        "yaw moment of inertia",
        1.0e-3,
        1.0e10,
        |c| c.params.vehicle.yaw_inertia_kg_m2
    ),
    spec!(
        "b",
        "m",
        "half the track centre distance",
        0.01,
        20.0,
        |c| c.params.vehicle.half_track_m
    ),
    spec!("l", "m", "half the track contact length", 0.01, 20.0, |c| c
        .params
        .vehicle
        .half_length_m),
    spec!("r", "m", "sprocket radius", 0.005, 5.0, |c| c
        .params
        .vehicle
        .sprocket_radius_m),
    spec!(
        "A",
        "m^2",
        "contact area of one track",
        1.0e-4,
        200.0,
        |c| c.params.vehicle.contact_area_m2
    ),
    spec!("c", "Pa", "soil apparent cohesion", 0.0, 1.0e6, |c| c
        .params
        .soil
        .cohesion_pa),
    spec!(
        "phi",
        "rad",
        "soil angle of internal shearing resistance",
        0.0,
        1.4,
        |c| c.params.soil.friction_angle_rad
    ),
    spec!(
        "K",
        "m",
        "Janosi-Hanamoto shear deformation modulus",
        1.0e-4,
        1.0,
        |c| c.params.soil.shear_modulus_m
    ),
    spec!(
        "mu_x",
        "-",
        "longitudinal motion-resistance coefficient",
        0.0,
        2.0,
        |c| c.params.friction.mu_x
    ),
    spec!("mu_y", "-", "lateral friction coefficient", 0.0, 2.0, |c| c
        .params
        .friction
        .mu_y),
    spec!(
        "v_eps",
        "m/s",
        "stick-band speed of the regularised Coulomb terms",
        1.0e-5,
        0.5,
        |c| c.params.friction.stick_speed_m_s
    ),
    spec!(
        "grade",
        "-",
        "slope grade, rise over run (0.1 = 1:10)",
        -1.0,
        1.0,
        |c| c.params.slope.grade
    ),
    spec!(
        "grade_dir",
        "rad",
        "global direction in which the slope rises (0 = +X)",
        -7.0,
        7.0,
        |c| c.params.slope.uphill_dir_rad
    ),
    spec!("g", "m/s^2", "gravitational acceleration", 0.1, 30.0, |c| c
        .params
        .gravity_m_s2),
    spec!(
        "V0",
        "m/s",
        "initial forward speed u(0)",
        -20.0,
        20.0,
        |c| c.params.initial_speed_m_s
    ),
    spec!(
        "Vy0",
        "m/s",
        "initial lateral speed v(0), body frame, positive left",
        -20.0,
        20.0,
        |c| c.params.initial_lateral_m_s
    ),
    spec!(
        "w0",
        "rad/s",
        "initial yaw rate w(0), counter-clockwise positive",
        -20.0,
        20.0,
        |c| c.params.initial_yaw_rate_rad_s
    ),
    spec!(
        "X0",
        "m",
        "initial global X of the centre of gravity",
        -1.0e7,
        1.0e7,
        |c| c.params.initial_pose[0]
    ),
    spec!(
        "Y0",
        "m",
        "initial global Y of the centre of gravity",
        -1.0e7,
        1.0e7,
        |c| c.params.initial_pose[1]
    ),
    spec!(
        "psi0",
        "rad",
        "initial heading (counter-clockwise from +X)",
        -1.0e3,
        1.0e3,
        |c| c.params.initial_pose[2]
    ),
    spec!("V_batt", "V", "drive battery voltage", 0.1, 2000.0, |c| c
        .params
        .drive_train
        .motor
        .battery_v),
    spec!(
        "R_a",
        "ohm",
        "DC motor armature resistance",
        1.0e-4,
        1.0e3,
        |c| c.params.drive_train.motor.resistance_ohm
    ),
    spec!(
        "L_a",
        "H",
        "DC motor armature inductance",
        1.0e-7,
        10.0,
        |c| c.params.drive_train.motor.inductance_h
    ),
    spec!(
        "k_e",
        "V s/rad",
        "DC motor back-EMF constant",
        1.0e-4,
        100.0,
        |c| c.params.drive_train.motor.k_e
    ),
    spec!(
        "k_t",
        "N m/A",
        "DC motor torque constant",
        1.0e-4,
        100.0,
        |c| c.params.drive_train.motor.k_t
    ),
    spec!(
        "B_m",
        "N m s/rad",
        "DC motor viscous loss at the shaft",
        0.0,
        100.0,
        |c| c.params.drive_train.motor.viscous_n_m_s
    ),
    spec!(
        "J_m",
        "kg m^2",
        "DC motor rotor inertia",
        1.0e-8,
        100.0,
        |c| c.params.drive_train.motor.rotor_inertia_kg_m2
    ),
    spec!(
        "J_s",
        "kg m^2",
        "sprocket and track inertia about the sprocket axis",
        0.0,
        1.0e6,
        |c| c.params.drive_train.motor.sprocket_inertia_kg_m2
    ),
    spec!(
        "N",
        "-",
        "gear ratio (motor turns per sprocket turn)",
        0.1,
        1000.0,
        |c| c.params.drive_train.motor.gear_ratio
    ),
    spec!("eta", "-", "gearbox efficiency", 0.05, 1.0, |c| c
        .params
        .drive_train
        .motor
        .gear_efficiency),
    spec!(
        "tau_w",
        "s",
        "wheel-speed loop: time constant of the first-order lag (commanded-speed runs)",
        1.0e-3,
        10.0,
        |c| c.params.speed_loop.tau_s
    ),
    spec!(
        "delay_w",
        "s",
        "wheel-speed loop: dead time between a command and the wheel's response",
        0.0,
        2.0,
        |c| c.params.speed_loop.delay_s
    ),
    spec!(
        "w_max",
        "rad/s",
        "wheel-speed loop: largest sprocket speed it reaches (saturation)",
        0.01,
        1.0e4,
        |c| c.params.speed_loop.limit_rad_s
    ),
    spec!(
        "dw_max",
        "rad/s",
        "wheel-speed loop: largest half-difference of the two sides' targets (1e9: no limit)",
        0.01,
        1.0e9,
        |c| c.params.speed_loop.turn_limit_rad_s
    ),
    spec!(
        "acc_w",
        "rad/s^2",
        "wheel-speed loop: largest wheel acceleration it asks for (1e9: no limit)",
        0.01,
        1.0e9,
        |c| c.params.speed_loop.accel_max_rad_s2
    ),
    spec!(
        "dead_band",
        "byte",
        "mixer dead band around neutral, in counts",
        0.0,
        100.0,
        |c| c.params.drive_train.mixer.dead_band
    ),
    ParamSpec {
        key: "track_model",
        unit: "-",
        description:
            "track-terrain model: 0 paper A's lumped model, 1 Wong and Chiang's contact patch",
        min: 0.0,
        max: 1.0,
        flag: true,
        get: |c| match c.params.track_model {
            crate::params::TrackModel::PaperA => 0.0,
            crate::params::TrackModel::ContactPatch => 1.0,
        },
        put: |c, x| {
            c.params.track_model = if x == 0.0 {
                crate::params::TrackModel::PaperA
            } else {
                crate::params::TrackModel::ContactPatch
            }
        },
    },
    spec!(
        "e_cp",
        "m",
        "contact patch: centre of pressure ahead of the centre of gravity (at most l/3)",
        -7.0,
        7.0,
        |c| c.params.contact.cg_offset_m
    ),
    spec!(
        "n_wheels",
        "-",
        "contact patch: road wheels under each track (pressure peaks; 0 none)",
        0.0,
        30.0,
        |c| c.params.contact.road_wheels
    ),
    spec!(
        "peak",
        "-",
        "contact patch: relative amplitude of the road-wheel pressure peaks",
        0.0,
        1.0,
        |c| c.params.contact.peak_amplitude
    ),
    spec!(
        "k_v",
        "s/m",
        "contact patch: slip-speed dependence of the friction, tau_max (1 + k_v |v_s|)",
        0.0,
        100.0,
        |c| c.params.contact.slip_speed_gain_s_m
    ),
    spec!(
        "x_ref",
        "m",
        "measurement reference point ahead of the centre of gravity (side-slip angle there)",
        -20.0,
        20.0,
        |c| c.params.reference_point_m
    ),
    spec!(
        "y_ref",
        "m",
        "measurement reference point left of the centre of gravity (slip velocities and side slip there)",
        -20.0,
        20.0,
        |c| c.params.reference_lateral_m
    ),
    ParamSpec {
        key: "as_printed",
        unit: "-",
        description:
            "1 drops the velocity-coupling terms (paper A eqs 1-2 as printed); teaching option",
        min: 0.0,
        max: 1.0,
        flag: true,
        get: |c| if c.params.velocity_coupling { 0.0 } else { 1.0 },
        put: |c, x| c.params.velocity_coupling = x == 0.0,
    },
    spec!("t_end", "s", "duration", 1.0e-3, 1.0e5, |c| c.run.t_end_s),
    spec!(
        "dt",
        "s",
        "RK4 step (first step of the adaptive integrator)",
        1.0e-6,
        0.1,
        |c| c.run.dt_s
    ),
    spec!(
        "out_dt",
        "s",
        "output sample interval",
        1.0e-4,
        100.0,
        |c| c.run.out_dt_s
    ),
    spec!(
        "rtol",
        "-",
        "adaptive integrator relative tolerance",
        1.0e-12,
        1.0e-2,
        |c| c.run.rtol
    ),
    spec!(
        "atol",
        "-",
        "adaptive integrator absolute tolerance (m/s, rad, A)",
        1.0e-14,
        1.0e-2,
        |c| c.run.atol
    ),
    spec!(
        "h_max",
        "s",
        "adaptive integrator largest step",
        1.0e-4,
        10.0,
        |c| c.run.h_max_s
    ),
    spec!(
        "max_steps",
        "-",
        "adaptive integrator: most steps in one run before it stops",
        1.0e3,
        1.0e9,
        |c| c.run.max_steps
    ),
];

/// The spec of a key.
pub fn spec(key: &str) -> Option<&'static ParamSpec> {
    PARAMS.iter().find(|s| s.key == key)
}
