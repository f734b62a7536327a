//! Named scenarios. Each starts at the origin heading +X; paper A's runs start at `u = V0 = 0.79 m/s`.

use crate::{
    config::{Config, IntegratorKind},
    drive::{ByteSchedule, SprocketSchedule},
    scenario::{Input, Scenario},
};

/// A named, documented scenario.
#[derive(Clone, Copy)]
pub struct Preset {
    /// Machine name (`tracksim simulate --preset NAME`).
    pub name: &'static str,
    /// What it does.
    pub description: &'static str,
    /// The keys a fit to this vehicle's logs calibrates when none are named, with their bounds
    /// (`tracksim fit` without `--free`); empty where the preset is no real vehicle's.
    pub calibrate: &'static [(&'static str, f64, f64)],
    build: fn() -> Scenario,
}

impl core::fmt::Debug for Preset {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Preset").field("name", &self.name).finish()
    }
}

impl Preset {
    /// The free parameters of [`Preset::calibrate`].
    pub fn calibration(&self) -> alloc::vec::Vec<crate::fit::FreeParam> {
        self.calibrate
            .iter()
            .map(|&(key, lo, hi)| crate::fit::FreeParam {
                key: key.into(),
                lo,
                hi,
            })
            .collect()
    }

    /// The free parameters of [`Preset::calibrate`] that a run driven as `drive` feels: the
    /// wheel-speed loop's keys (`tau_w`, `delay_w`, `w_max`) only where it is driven by commanded
    /// speeds.
    pub fn calibration_for(
        &self,
        drive: crate::log_run::DriveFromLog,
    ) -> alloc::vec::Vec<crate::fit::FreeParam> {
        let commanded = drive == crate::log_run::DriveFromLog::Commanded;
        self.calibration()
            .into_iter()
            .filter(|f| commanded || !crate::drive::speed_loop::KEYS.contains(&f.key.as_str()))
            .collect()
    }

    /// A fresh copy of the scenario.
    pub fn scenario(&self) -> Scenario {
        (self.build)()
    }
}

fn sprockets(omega_l: f64, omega_r: f64, edit: fn(&mut Config)) -> Scenario {
    let mut config = Config::default();
    edit(&mut config);
    Scenario {
        config,
        input: Input::Sprockets(SprocketSchedule::constant(omega_l, omega_r)),
        ground: None,
    }
}

/// Constant channel bytes through the default drive train, with the adaptive (implicit)
/// integrator: the motor current and the sprocket inertia against the thrust-slip slope are stiff
/// (time constants well under a millisecond).
fn bytes(ch2: f64, ch4: f64) -> Scenario {
    let mut config = Config::default();
    config.run.integrator = IntegratorKind::Adaptive;
    Scenario {
        config,
        input: Input::Bytes(ByteSchedule::constant(ch2, ch4)),
        ground: None,
    }
}

/// Paper B's heavy crawler (a mining spreader) on the 3-DOF model: `G` 2.15 MN (eq 1 with Table 2's
/// P_e), track centre distance 10 m, contact length 8.6 m, driving wheel 0.84 m, ground adhesion 0.6
/// (`phi = atan 0.6`, no cohesion), rolling resistance 0.2, lateral friction 0.6; assumed: track
/// width 1.5 m (`A = 12.9 m^2`), `K` 0.025 m, `I = m (L^2 + B^2) / 12`, stick band 1 mm/s (the
/// crawler moves at a few cm/s).
pub fn heavy_crawler_config() -> Config {
    let mut c = Config::default();
    let p = &mut c.params;
    let m = 2.15e6 / 9.81;
    p.vehicle.mass_kg = m;
    p.vehicle.yaw_inertia_kg_m2 = m * (8.6 * 8.6 + 10.0 * 10.0) / 12.0;
    p.vehicle.half_track_m = 5.0;
    p.vehicle.half_length_m = 4.3;
    p.vehicle.sprocket_radius_m = 0.84;
    p.vehicle.contact_area_m2 = 1.5 * 8.6;
    p.soil = crate::soil::Soil {
        cohesion_pa: 0.0,
        friction_angle_rad: libm::atan(0.6),
        shear_modulus_m: 0.025,
        bekker: None,
    };
    p.friction.mu_x = 0.2;
    p.friction.mu_y = 0.6;
    p.friction.stick_speed_m_s = 1e-3;
    p.initial_speed_m_s = 0.0;
    c.run.integrator = IntegratorKind::Adaptive;
    c
}

/// The MAXXII's gearbox, motor turns per sprocket turn (the source's `constants.py`): what a slip
/// table's motor speeds (`wheel_l`, `wheel_r`) are divided by.
pub const MAXXII_GEAR_RATIO: f64 = 34.45;

/// The MAXXII rubber-tracked robot of the indoor slip data set (`shared/data/maxxii-indoor/`,
/// from Focchi et al., "Fast and accurate tracked vehicle model with learned slippage",
/// arXiv:2409.18641, and their repository mfocchi/tracked_robot_simulator, `constants.py`): mass
/// 61.05 kg, yaw inertia 4.5 kg m^2, track width 0.606 m (`b` 0.303 m), sprocket radius 0.0856 m,
/// contact length 0.7 m (`l` 0.35 m), belt width 0.1 m (`A` 0.07 m^2), no cohesion. On the
/// contact-patch model (rubber on an indoor floor). The floor's friction (`phi`), the shear
/// modulus `K`, the rolling resistance `mu_x`, the centre of pressure's offset `e_cp` and the
/// measured point (`x_ref`, `y_ref`) are the fit of [`MAXXII_CALIBRATION`] to the 135 rows of the
/// training table (`data/maxxii-indoor/slip-train.csv`; docs/validation-real.md), not
/// measurements: `phi`, `K` and `mu_x` are not identifiable from steady slip on their own (the
/// fit's report says so), `e_cp`, `x_ref` and `y_ref` are.
pub fn maxxii_config() -> Config {
    let mut c = Config::default();
    let p = &mut c.params;
    p.vehicle.mass_kg = 61.05;
    p.vehicle.yaw_inertia_kg_m2 = 4.5;
    p.vehicle.half_track_m = 0.303;
    p.vehicle.half_length_m = 0.35;
    p.vehicle.sprocket_radius_m = 0.0856;
    p.vehicle.contact_area_m2 = 0.07;
    p.drive_train.motor.gear_ratio = MAXXII_GEAR_RATIO;
    // the floor and the contact as fitted to the 135 training rows (docs/validation-real.md)
    p.soil = crate::soil::Soil {
        cohesion_pa: 0.0,
        friction_angle_rad: 0.4387,
        shear_modulus_m: 1e-4,
        bekker: None,
    };
    p.friction.mu_x = 0.0;
    p.friction.stick_speed_m_s = 0.005;
    p.initial_speed_m_s = 0.0;
    p.track_model = crate::params::TrackModel::ContactPatch;
    p.contact.cg_offset_m = 0.0879;
    p.reference_point_m = 0.069;
    p.reference_lateral_m = -0.0142;
    c
}

/// The Clearpath Warthog of the DRIVE data set (`shared/data/warthog-drive/`; Baril et al.,
/// "DRIVE: Data-driven Robot Input Vector Exploration", arXiv:2309.10718): a wheeled skid-steer
/// robot, four wheels, two a side. Stated there: mass 280 kg (Clearpath's figure), wheel radius
/// 0.3 m, wheel separation 1.08 m (`b` 0.54 m), wheel speed limit 13 rad/s (`w_max`), body about
/// 1.52 m long and 1.38 m wide. Assumed: the yaw inertia of a uniform box of that footprint,
/// `I = m (L^2 + W^2) / 12` = 98 kg m^2; the wheelbase the body's length less one wheel
/// diameter, 0.92 m. On the contact-patch model with the load concentrated under the wheels
/// (docs/model.md): two pressure peaks a side (`n_wheels` 2, `peak` 1, zero pressure between and
/// at the ends) at `+-l/2`, so `l` = 0.92 m puts them under the axles at `+-0.46 m`. No cohesion;
/// the ground's friction, shear modulus and rolling resistance are starting values for a fit (the
/// terrain is not stated), as are the wheel-speed loop's lag and dead time.
pub fn warthog_config() -> Config {
    let mut c = Config::default();
    let p = &mut c.params;
    p.vehicle.mass_kg = 280.0;
    p.vehicle.yaw_inertia_kg_m2 = 280.0 * (1.52 * 1.52 + 1.38 * 1.38) / 12.0;
    p.vehicle.half_track_m = 0.54;
    p.vehicle.half_length_m = 0.92;
    p.vehicle.sprocket_radius_m = 0.3;
    p.vehicle.contact_area_m2 = 0.1;
    // the ground and the loop as fitted to the 178 training windows of the DRIVE data
    // (docs/validation-real.md): measured wheel speeds for the ground, commanded for the loop
    p.soil = crate::soil::Soil {
        cohesion_pa: 0.0,
        friction_angle_rad: 0.2143,
        shear_modulus_m: 0.0164,
        bekker: None,
    };
    p.friction.mu_x = 0.0;
    p.initial_speed_m_s = 0.0;
    p.track_model = crate::params::TrackModel::ContactPatch;
    p.contact.road_wheels = 2.0;
    p.contact.peak_amplitude = 1.0;
    p.contact.slip_speed_gain_s_m = 1.21;
    p.speed_loop = crate::drive::SpeedLoop {
        tau_s: 1.91,
        delay_s: 0.0,
        limit_rad_s: 13.0,
        turn_limit_rad_s: crate::drive::speed_loop::NO_ACCEL_LIMIT_RAD_S2,
        accel_max_rad_s2: crate::drive::speed_loop::NO_ACCEL_LIMIT_RAD_S2,
    };
    c.run.t_end_s = 2.0;
    c.run.out_dt_s = 0.05;
    // a log's positions are good to centimetres: tolerances of 1e-4 relative and 1e-5 absolute
    // move a 2 s run's end by micrometres and halve its steps; the first step after each of a
    // log's many wheel-speed knots need not start at a millisecond
    c.run.rtol = 1e-4;
    c.run.atol = 1e-5;
    c.run.dt_s = 0.02;
    c
}

/// Paper B's driving-wheel speeds for v1, v2, v3 (8, 5, 3 m/min), rad/s.
pub const PAPER_B_WHEEL_SPEEDS: [f64; 3] = [0.159, 0.0994, 0.0596];

fn heavy(level: usize, left: (f64, bool), right: (f64, bool), grade: f64) -> Scenario {
    let w = PAPER_B_WHEEL_SPEEDS[level];
    let mut config = heavy_crawler_config();
    config.params.slope.grade = grade;
    let motor = crate::drive::InductionMotor::default();
    Scenario {
        config,
        input: Input::Induction(crate::drive::InductionDrive {
            motor,
            gains: crate::drive::induction::FocGains::default(),
            gear_ratio: 1000.0,
            efficiency: 0.95 * 0.85,
            wheel_radius_m: 0.84,
            sides: [
                crate::drive::induction::SideCommand {
                    wheel_ref_rad_s: left.0 * w,
                    powered: left.1,
                },
                crate::drive::induction::SideCommand {
                    wheel_ref_rad_s: right.0 * w,
                    powered: right.1,
                },
            ],
        }),
        ground: None,
    }
}

macro_rules! paper_b {
    ($name:literal, $desc:literal, $level:expr, $l:expr, $r:expr, $grade:expr) => {
        Preset {
            name: $name,
            description: $desc,
            calibrate: &[],
            build: || heavy($level, $l, $r, $grade),
        }
    };
}

/// What a fit of the MAXXII calibrates: the contact patch's friction, shear modulus and rolling
/// resistance, the centre of pressure and the measurement reference point, along and across the
/// body (the slip-speed friction left out: cross-validation gains nothing from it,
/// docs/validation-real.md).
pub const MAXXII_CALIBRATION: &[(&str, f64, f64)] = &[
    ("phi", 0.05, 1.4),
    ("K", 1e-4, 0.1),
    ("mu_x", 0.0, 0.5),
    ("e_cp", -0.11, 0.11),
    ("x_ref", -0.3, 0.3),
    ("y_ref", -0.1, 0.1),
];

/// Generic starting values of [`MAXXII_CALIBRATION`]'s keys (a friction coefficient of 0.6, a
/// shear modulus of 5 mm, some rolling resistance, no offsets): where the cross-validation and
/// the benchmarks start a fit, since the preset's own values come from all the training rows.
pub const MAXXII_GENERIC_START: &[(&str, f64)] = &[
    ("phi", 0.5404),
    ("K", 0.005),
    ("mu_x", 0.05),
    ("e_cp", 0.0),
    ("x_ref", 0.0),
    ("y_ref", 0.0),
];

/// The MAXXII preset at [`MAXXII_GENERIC_START`] instead of its calibration: what a fit that must
/// not see the training rows through its starting point starts from.
pub fn maxxii_generic_start() -> Scenario {
    let mut s = find("maxxii-indoor-turn")
        .expect("the MAXXII preset is listed")
        .scenario();
    for &(k, v) in MAXXII_GENERIC_START {
        s.config
            .set(k, v)
            .expect("MAXXII_GENERIC_START's keys are the model's, in range");
    }
    s
}

/// What a fit of the Warthog calibrates (chosen by cross-validation, docs/validation-real.md):
/// the ground's friction, shear modulus, rolling resistance and slip-speed friction, and the
/// wheel-speed loop's lag and dead time (which only commanded-speed runs see;
/// [`Preset::calibration_for`]).
pub const WARTHOG_CALIBRATION: &[(&str, f64, f64)] = &[
    ("phi", 0.05, 1.2),
    ("K", 1e-3, 0.3),
    ("mu_x", 0.0, 0.5),
    ("k_v", 0.0, 5.0),
    ("tau_w", 0.02, 5.0),
    ("delay_w", 0.0, 0.5),
];

/// Every preset.
pub const PRESETS: &[Preset] = &[
    Preset {
        name: "paper-a-right-turn",
        description: "w_L 7.65, w_R 2.83 rad/s for 10 s from u = 0.79 m/s: turns right (clockwise); paper A calls it its left manoeuvre",
        calibrate: &[],
        build: || sprockets(7.65, 2.83, |_| {}),
    },
    Preset {
        name: "paper-a-left-turn",
        description: "w_L 3.07, w_R 7.47 rad/s for 10 s from u = 0.79 m/s: turns left (counter-clockwise); paper A calls it its right manoeuvre",
        calibrate: &[],
        build: || sprockets(3.07, 7.47, |_| {}),
    },
    Preset {
        name: "paper-a-straight",
        description: "w_L = w_R = 5.27 rad/s (r w = 0.79 m/s) for 10 s from u = 0.79 m/s: straight ahead",
        calibrate: &[],
        build: || sprockets(5.27, 5.27, |_| {}),
    },
    Preset {
        name: "pivot-turn",
        description: "w_L 3, w_R -3 rad/s for 10 s from rest: turns on the spot, clockwise",
        calibrate: &[],
        build: || sprockets(3.0, -3.0, |c| c.params.initial_speed_m_s = 0.0),
    },
    Preset {
        name: "slope-climb",
        description: "w_L = w_R = 5.27 rad/s for 10 s from u = 0.79 m/s straight up a 1:10 grade rising along +X",
        calibrate: &[],
        build: || sprockets(5.27, 5.27, |c| c.params.slope.grade = 0.1),
    },
    Preset {
        name: "paper-a-bytes-right-turn",
        description: "Ch2 236, Ch4 208 for 10 s from u = 0.79 m/s: the inverse database's bytes for paper-a-right-turn's V and rho (clamped to 0.71 m/s at the table's Ch4 edge; the default motors make the 0.8 m turn, 10 % slower than paper A)",
        calibrate: &[],
        build: || bytes(236.0, 208.0),
    },
    Preset {
        name: "paper-a-bytes-left-turn",
        description: "Ch2 225, Ch4 64 for 10 s from u = 0.79 m/s: the inverse database's bytes for paper-a-left-turn's V and rho (clamped likewise)",
        calibrate: &[],
        build: || bytes(225.0, 64.0),
    },
    Preset {
        name: "maxxii-indoor-turn",
        description: "the MAXXII rubber-tracked robot of the indoor slip data set (61 kg; Focchi et al. 2024) on the contact-patch model: tracks at 0.1 and 0.2 m/s (w_L 1.17, w_R 2.34 rad/s) for 10 s from rest, turning left",
        calibrate: MAXXII_CALIBRATION,
        build: || Scenario {
            config: maxxii_config(),
            input: Input::Sprockets(SprocketSchedule::constant(0.1 / 0.0856, 0.2 / 0.0856)), ground: None, },
    },
    Preset {
        name: "warthog",
        description: "the Clearpath Warthog of the DRIVE data set (280 kg, four wheels, skid steering) on the contact-patch model with the load under its wheels: both sides at 5 rad/s for 2 s from rest; fit it to a log with --segment-by, --align run-from-log and --drive-from-log",
        calibrate: WARTHOG_CALIBRATION,
        build: || Scenario {
            config: warthog_config(),
            input: Input::Sprockets(SprocketSchedule::constant(5.0, 5.0)),
            ground: None,
        },
    },
    paper_b!("paper-b-straight-v1", "paper B's crawler, both induction motors at 0.159 rad/s wheel speed (8 m/min), flat, 10 s from rest", 0, (1.0, true), (1.0, true), 0.0),
    paper_b!("paper-b-straight-v2", "paper B's crawler straight at 0.0994 rad/s (5 m/min)", 1, (1.0, true), (1.0, true), 0.0),
    paper_b!("paper-b-straight-v3", "paper B's crawler straight at 0.0596 rad/s (3 m/min)", 2, (1.0, true), (1.0, true), 0.0),
    paper_b!("paper-b-single-side-turn-v1", "paper B's single-sided power turning: left motor at 0.159 rad/s, right motor unpowered", 0, (1.0, true), (0.0, false), 0.0),
    paper_b!("paper-b-single-side-turn-v2", "single-sided power turning at 0.0994 rad/s", 1, (1.0, true), (0.0, false), 0.0),
    paper_b!("paper-b-single-side-turn-v3", "single-sided power turning at 0.0596 rad/s", 2, (1.0, true), (0.0, false), 0.0),
    paper_b!("paper-b-pivot-turn-v1", "paper B's double-sided opposite-power turning: wheels at +0.159 and -0.159 rad/s", 0, (1.0, true), (-1.0, true), 0.0),
    paper_b!("paper-b-pivot-turn-v2", "pivot turning at +-0.0994 rad/s", 1, (1.0, true), (-1.0, true), 0.0),
    paper_b!("paper-b-pivot-turn-v3", "pivot turning at +-0.0596 rad/s", 2, (1.0, true), (-1.0, true), 0.0),
    paper_b!("paper-b-slope-v1", "paper B's crawler up a 1:10 slope at 0.159 rad/s", 0, (1.0, true), (1.0, true), 0.1),
    paper_b!("paper-b-slope-v2", "up the 1:10 slope at 0.0994 rad/s", 1, (1.0, true), (1.0, true), 0.1),
    paper_b!("paper-b-slope-v3", "up the 1:10 slope at 0.0596 rad/s", 2, (1.0, true), (1.0, true), 0.1),
];

/// The preset with this name.
pub fn find(name: &str) -> Option<&'static Preset> {
    PRESETS.iter().find(|p| p.name == name)
}

/// The preset with this name, or the message that lists the presets.
pub fn lookup(name: &str) -> Result<&'static Preset, alloc::string::String> {
    find(name).ok_or_else(|| {
        let names: alloc::vec::Vec<_> = PRESETS.iter().map(|p| p.name).collect();
        alloc::format!(
            "unknown preset `{}`; presets: {}",
            crate::text_table::quote(name),
            names.join(", ")
        )
    })
}
