//! The vehicle and its drive as one ODE for the integrators: the forces on the ground it stands
//! on, the equations of motion, the pose as a quadrature, and the output sample.

use super::*;

/// The vehicle plus a drive as one ODE: states `[X, Y, psi, u, v, w, drive...]`.
pub struct VehicleOde<'a, D: Drive + ?Sized> {
    /// Forces and constants.
    pub model: Model,
    /// The drive.
    pub drive: &'a D,
    /// Regions of other soil, if any.
    pub ground: Option<&'a crate::ground::GroundModel>,
}

impl<D: Drive + ?Sized> VehicleOde<'_, D> {
    /// Sprocket speeds and forces at a state.
    pub fn forces_at(&self, t: f64, y: &[f64]) -> ([f64; 2], crate::dynamics::Forces) {
        let om = self.drive.sprocket_speeds(t, &y[VEHICLE_STATES..]);
        let f = match self.ground {
            None => self.model.forces(y[PSI], y[U], y[V], y[W], om[0], om[1]),
            Some(g) => {
                let patch =
                    self.model.params.track_model == crate::params::TrackModel::ContactPatch;
                let store = g.footing([y[0], y[1], y[PSI]], patch);
                self.model
                    .forces_on(&store.footing(), y[PSI], y[U], y[V], y[W], om[0], om[1])
            }
        };
        (om, f)
    }

    /// The output sample at a state.
    pub fn sample(&self, t: f64, y: &[f64]) -> Sample {
        let mut s = Sample::default();
        self.sample_into(t, y, &mut s);
        s
    }

    /// The output sample at a state, written into `out` (a run kept in memory writes it in
    /// place: building it aside and copying it in cost a sixth of a paper A run with dense
    /// output).
    pub fn sample_into(&self, t: f64, y: &[f64], out: &mut Sample) {
        let (om, f) = self.forces_at(t, y);
        let mut extra = [0.0; crate::drive::MAX_OUTPUTS];
        self.drive.outputs(t, &y[VEHICLE_STATES..], &mut extra);
        *out = Sample {
            t,
            x: y[0],
            y: y[1],
            psi: y[PSI],
            u: y[U],
            v: y[V],
            w: y[W],
            slip_l: f.left.slip,
            slip_r: f.right.slip,
            f_l: f.left.thrust_n,
            f_r: f.right.thrust_n,
            d_s: f.turning_centre_offset_m,
            omega_l: om[0],
            omega_r: om[1],
            r_l: f.left.resistance_n,
            r_r: f.right.resistance_n,
            f_lat: f.lateral_n,
            m_lat: f.lateral_moment_n_m,
            p_l: f.left.thrust_n * f.left.sprocket_speed_m_s,
            p_r: f.right.thrust_n * f.right.sprocket_speed_m_s,
            extra,
        };
    }
}

impl<D: Drive + ?Sized> OdeSystem for VehicleOde<'_, D> {
    fn dim(&self) -> usize {
        VEHICLE_STATES + self.drive.state_len()
    }

    fn quadrature_len(&self) -> usize {
        2
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let (_, f) = self.forces_at(t, y);
        let a = self.model.accelerations(y[U], y[V], y[W], &f);
        dy[PSI] = y[W];
        dy[U] = a[0];
        dy[V] = a[1];
        dy[W] = a[2];
        if self.drive.state_len() > 0 {
            let loads = SprocketLoads {
                thrust_n: [f.left.thrust_n, f.right.thrust_n],
                ground_speed_m_s: [f.left.ground_speed_m_s, f.right.ground_speed_m_s],
            };
            self.drive
                .derivatives(t, &y[VEHICLE_STATES..], &loads, &mut dy[VEHICLE_STATES..]);
        }
    }

    fn rates_read_quadratures(&self) -> bool {
        // the soil and slope under the tracks depend on X, Y
        self.ground.is_some()
    }

    fn rates_ignore(&self, i: usize) -> bool {
        // the heading enters the rates only through the slope's gravity (and where the tracks
        // are on a ground map)
        i == PSI && self.model.params.slope.grade == 0.0 && self.ground.is_none()
    }

    fn quadrature_inputs(&self) -> core::ops::Range<usize> {
        // X' and Y' read psi, u and v
        PSI..V + 1
    }

    fn quadrature_rates(&self, _t: f64, y: &[f64], dq: &mut [f64]) {
        let p = pose_rates(y[PSI], y[U], y[V]);
        dq[0] = p[0];
        dq[1] = p[1];
    }

    fn time_dependent(&self) -> bool {
        self.drive.time_dependent()
    }

    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        self.drive.next_breakpoint(t)
    }
}
