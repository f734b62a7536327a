//! A plane slope: grade and uphill direction, and the gravity components it gives in the body frame.

use libm::{atan, cos, sin};

/// A plane of constant grade rising along a fixed global direction.
///
/// X and Y are measured in the slope plane, so the flat model holds unchanged when `grade = 0`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Slope {
    /// Grade as rise over run (dimensionless): 0.1 is paper B's 1:10 slope, `alpha = atan(grade)`.
    pub grade: f64,
    /// Global direction in which the plane rises, in rad from +X (counter-clockwise).
    pub uphill_dir_rad: f64,
}

/// Gravity resolved for a slope: its in-plane part in the body frame and the normal part.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlopeGravity {
    /// Body-frame x component of the in-plane gravity, in m/s^2.
    pub g_x: f64,
    /// Body-frame y component of the in-plane gravity, in m/s^2.
    pub g_y: f64,
}

impl Slope {
    /// Grade angle `alpha = atan(grade)`, in rad.
    pub fn angle_rad(&self) -> f64 {
        atan(self.grade)
    }

    /// `cos(alpha)`: the factor on the normal load `m g cos(alpha)`.
    pub fn normal_factor(&self) -> f64 {
        cos(self.angle_rad())
    }

    /// Body-frame components of the in-plane gravity for heading `psi`:
    /// `g_x = -g sin(alpha) cos(theta - psi)`, `g_y = -g sin(alpha) sin(theta - psi)` with `theta`
    /// the uphill direction (downhill pulls towards `-theta`).
    pub fn gravity_body(&self, g_m_s2: f64, psi_rad: f64) -> SlopeGravity {
        if self.grade == 0.0 {
            return SlopeGravity { g_x: 0.0, g_y: 0.0 };
        }
        let down = -g_m_s2 * sin(self.angle_rad());
        let rel = self.uphill_dir_rad - psi_rad;
        SlopeGravity {
            g_x: down * cos(rel),
            g_y: down * sin(rel),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn facing_uphill_gravity_pulls_backwards() {
        let s = Slope {
            grade: 0.1,
            uphill_dir_rad: 0.0,
        };
        let g = s.gravity_body(9.81, 0.0);
        assert!((g.g_x + 9.81 * sin(atan(0.1))).abs() < 1e-12);
        assert!(g.g_y.abs() < 1e-12);
        // Heading +Y on a slope rising along +X: the body's left (+y) points along -X, downhill.
        let g = s.gravity_body(9.81, core::f64::consts::FRAC_PI_2);
        assert!(g.g_x.abs() < 1e-12);
        assert!(g.g_y > 0.0);
    }
}
