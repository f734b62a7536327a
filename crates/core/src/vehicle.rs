//! Vehicle geometry and inertia (paper A Table 1 by default).

/// A tracked vehicle: rigid body with two identical tracks.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Vehicle {
    /// Mass `m`, in kg.
    pub mass_kg: f64,
    /// Yaw moment of inertia about the vertical axis through the centre of gravity `I`, in kg m^2.
    pub yaw_inertia_kg_m2: f64,
    /// Half the track centre distance `b`, in m (left track at `y = +b`, right at `y = -b`).
    pub half_track_m: f64,
    /// Half the track contact length `l`, in m (contact length `L = 2 l`).
    pub half_length_m: f64,
    /// Sprocket radius `r`, in m.
    pub sprocket_radius_m: f64,
    /// Ground contact area of one track `A`, in m^2.
    pub contact_area_m2: f64,
}

impl Default for Vehicle {
    /// Paper A, Table 1.
    fn default() -> Self {
        Self {
            mass_kg: 150.0,
            yaw_inertia_kg_m2: 54.55,
            half_track_m: 0.369,
            half_length_m: 0.58,
            sprocket_radius_m: 0.15,
            contact_area_m2: 0.129,
        }
    }
}

impl Vehicle {
    /// Contact length of one track `L = 2 l`, in m.
    pub fn contact_length_m(&self) -> f64 {
        2.0 * self.half_length_m
    }

    /// Kinematic (no-slip) turning radius `rho = b (w_L + w_R) / (w_L - w_R)` (model.md 4, eq 20
    /// with `B = 2 b`), in m; positive for a clockwise (right) turn, infinite when `w_L = w_R`.
    pub fn kinematic_radius_m(&self, omega_l_rad_s: f64, omega_r_rad_s: f64) -> f64 {
        let diff = omega_l_rad_s - omega_r_rad_s;
        if diff == 0.0 {
            f64::INFINITY
        } else {
            self.half_track_m * (omega_l_rad_s + omega_r_rad_s) / diff
        }
    }

    /// Kinematic (no-slip) speed `V = r (w_L + w_R) / 2` (paper A eq 19 with the radius restored), in m/s.
    pub fn kinematic_speed_m_s(&self, omega_l_rad_s: f64, omega_r_rad_s: f64) -> f64 {
        self.sprocket_radius_m * 0.5 * (omega_l_rad_s + omega_r_rad_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_a_right_turn_kinematic_radius_is_0_80_m() {
        let v = Vehicle::default();
        let rho = v.kinematic_radius_m(7.65, 2.83);
        assert!((rho - 0.8023).abs() < 1e-3, "{rho}");
        assert!(v.kinematic_radius_m(3.0, 3.0).is_infinite());
        assert!((v.kinematic_speed_m_s(7.65, 2.83) - 0.786).abs() < 1e-9);
    }
}
