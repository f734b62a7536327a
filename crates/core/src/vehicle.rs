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
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_a_table_1() {
        let v = Vehicle::default();
        assert_eq!(
            (v.mass_kg, v.half_track_m, v.half_length_m),
            (150.0, 0.369, 0.58)
        );
        assert!((v.contact_length_m() - 1.16).abs() < 1e-12);
    }
}
