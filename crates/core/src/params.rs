//! The physical parameters of a run: vehicle, soil, friction, slope, gravity, initial speed.

use crate::{
    drive::{DcMotor, Mixer},
    slope::Slope,
    soil::Soil,
    vehicle::Vehicle,
};

/// Paper A's drive train: the channel mixer and one DC motor per track. Used by channel-byte and
/// target-speed runs; a prescribed sprocket schedule ignores it.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DriveTrain {
    /// Channel bytes to duties.
    pub mixer: Mixer,
    /// Each track's motor and gearbox.
    pub motor: DcMotor,
}

/// Track-ground friction coefficients (paper A eqs 9-10) and the stick-band speed that regularises them.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Friction {
    /// Longitudinal motion-resistance coefficient `mu_x`: `R = mu_x W_t` per track.
    pub mu_x: f64,
    /// Lateral friction coefficient `mu_y`: `f_y = mu_y W_t / (2 l)` per unit length per track.
    pub mu_y: f64,
    /// Stick-band speed `v_eps`, in m/s: below it every Coulomb term (resistance, lateral friction,
    /// the slip denominator) turns linear in speed. Stands in for paper A's eq 16.
    pub stick_speed_m_s: f64,
}

impl Default for Friction {
    /// Paper A Table 1 (`mu_x = 0.2`, `mu_y = 0.55`) and a 1 cm/s stick band.
    fn default() -> Self {
        Self {
            mu_x: 0.2,
            mu_y: 0.55,
            stick_speed_m_s: 0.01,
        }
    }
}

/// The track-terrain model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum TrackModel {
    /// Paper A's lumped model: Janosi-Hanamoto thrust of the slip ratio, lateral Coulomb friction
    /// `mu_y` (the default; the paper presets use it).
    #[default]
    PaperA,
    /// Wong and Chiang's contact patch ([`crate::contact_patch`]): shear stress at every contact
    /// point from its own shear displacement, in every direction (`mu_y` is not used: the soil's
    /// `c`, `phi`, `K` act laterally too).
    ContactPatch,
}

/// Everything physical that defines a run (the input schedule and solver settings are separate).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Params {
    /// Geometry and inertia.
    pub vehicle: Vehicle,
    /// Soil shear properties.
    pub soil: Soil,
    /// Track-ground friction.
    pub friction: Friction,
    /// Ground slope (flat by default).
    pub slope: Slope,
    /// Gravitational acceleration `g`, in m/s^2.
    pub gravity_m_s2: f64,
    /// The drive train for byte and target-speed runs.
    pub drive_train: DriveTrain,
    /// Initial forward speed `u(0) = V0`, in m/s (paper A Table 1: 0.79 m/s).
    pub initial_speed_m_s: f64,
    /// Initial lateral speed `v(0) = Vy0`, in m/s (body frame, positive left): a run started
    /// from a log's state begins sliding sideways as the log does.
    #[cfg_attr(feature = "serde", serde(default))]
    pub initial_lateral_m_s: f64,
    /// Initial yaw rate `w(0) = w0`, in rad/s (counter-clockwise positive).
    #[cfg_attr(feature = "serde", serde(default))]
    pub initial_yaw_rate_rad_s: f64,
    /// The wheel-speed loop that turns commanded sprocket speeds into actual ones
    /// ([`crate::drive::SpeedLoop`]; used only by runs driven by commanded speeds).
    #[cfg_attr(feature = "serde", serde(default))]
    pub speed_loop: crate::drive::SpeedLoop,
    /// Initial pose `[X0 (m), Y0 (m), psi0 (rad)]`: where the run starts (the origin heading +X by
    /// default; a measured log's first pose when a run is started from it).
    #[cfg_attr(feature = "serde", serde(default))]
    pub initial_pose: [f64; 3],
    /// Where along the body x axis side slip is measured (a measurement's reference point), m
    /// ahead of the centre of gravity; only the reported side-slip angle uses it.
    #[cfg_attr(feature = "serde", serde(default))]
    pub reference_point_m: f64,
    /// Where across the body side slip and slip velocities are measured, m left of the centre
    /// of gravity (`y_ref`): the measured velocity there is `(u - w y_ref, v + w x_ref)`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub reference_lateral_m: f64,
    /// Which track-terrain model gives the track forces.
    #[cfg_attr(feature = "serde", serde(default))]
    pub track_model: TrackModel,
    /// Settings of the contact-patch model (used when `track_model` is `ContactPatch`).
    #[cfg_attr(feature = "serde", serde(default))]
    pub contact: crate::contact_patch::ContactPatch,
    /// Keep the velocity-coupling terms `-m v w` and `m u w` of the body-frame equations (docs/model.md
    /// section 5). `false` reproduces paper A's eqs 1-2 as printed, where `v` decays to zero and the
    /// turning-centre shift never appears: a teaching option.
    pub velocity_coupling: bool,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            vehicle: Vehicle::default(),
            soil: Soil::default(),
            friction: Friction::default(),
            slope: Slope::default(),
            gravity_m_s2: 9.81,
            drive_train: DriveTrain::default(),
            initial_speed_m_s: 0.79,
            initial_lateral_m_s: 0.0,
            initial_yaw_rate_rad_s: 0.0,
            speed_loop: crate::drive::SpeedLoop::default(),
            initial_pose: [0.0; 3],
            reference_point_m: 0.0,
            reference_lateral_m: 0.0,
            track_model: TrackModel::PaperA,
            contact: crate::contact_patch::ContactPatch::default(),
            velocity_coupling: true,
        }
    }
}
