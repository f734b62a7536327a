//! No-slip (kinematic) relations between sprocket speeds and vehicle motion: paper A eqs 19-20,
//! printed without the sprocket radius and with `B = 2 b`, restored here (model.md section 4).
//!
//! Turning radius sign: positive for a right (clockwise) turn, as paper A's Channel 4.

/// `V = r (w_L + w_R) / 2`, in m/s (eq 19 with the radius restored).
pub fn speed_m_s(sprocket_radius_m: f64, omega_l_rad_s: f64, omega_r_rad_s: f64) -> f64 {
    sprocket_radius_m * 0.5 * (omega_l_rad_s + omega_r_rad_s)
}

/// `rho = b (w_L + w_R) / (w_L - w_R)`, in m (eq 20 with `B = 2 b`); infinite when `w_L = w_R`.
pub fn radius_m(half_track_m: f64, omega_l_rad_s: f64, omega_r_rad_s: f64) -> f64 {
    let diff = omega_l_rad_s - omega_r_rad_s;
    if diff == 0.0 {
        f64::INFINITY
    } else {
        half_track_m * (omega_l_rad_s + omega_r_rad_s) / diff
    }
}

/// Curvature `1 / rho`, in 1/m (0 for a straight line, positive turning right).
pub fn curvature_1_m(radius_m: f64) -> f64 {
    if radius_m.is_infinite() {
        0.0
    } else {
        1.0 / radius_m
    }
}

/// Inverse of eqs 19-20: sprocket speeds `[w_L, w_R]` for speed `V` and radius `rho`:
/// `w_L = V / r (1 + b / rho)`, `w_R = V / r (1 - b / rho)`.
pub fn sprocket_speeds_rad_s(
    sprocket_radius_m: f64,
    half_track_m: f64,
    speed_m_s: f64,
    radius_m: f64,
) -> [f64; 2] {
    let base = speed_m_s / sprocket_radius_m;
    let k = half_track_m * curvature_1_m(radius_m);
    [base * (1.0 + k), base * (1.0 - k)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_a_manoeuvres_by_hand() {
        // (7.65 + 2.83) / 2 * 0.15 = 0.786 m/s; 0.369 * 10.48 / 4.82 = 0.802307 m
        assert!((speed_m_s(0.15, 7.65, 2.83) - 0.786).abs() < 1e-12);
        assert!((radius_m(0.369, 7.65, 2.83) - 0.802_307_05).abs() < 1e-6);
        // the other manoeuvre turns left: negative radius
        assert!((radius_m(0.369, 3.07, 7.47) + 0.883_922_7).abs() < 1e-6);
        assert!(radius_m(0.369, 5.0, 5.0).is_infinite());
        assert_eq!(curvature_1_m(f64::INFINITY), 0.0);
    }

    #[test]
    fn inverse_returns_the_sprocket_speeds() {
        for &(wl, wr) in &[(7.65, 2.83), (3.07, 7.47), (4.0, 4.0), (3.0, -3.0)] {
            let v = speed_m_s(0.15, wl, wr);
            let rho = radius_m(0.369, wl, wr);
            let [a, b] = sprocket_speeds_rad_s(0.15, 0.369, v, rho);
            if v != 0.0 {
                assert!(
                    (a - wl).abs() < 1e-12 && (b - wr).abs() < 1e-12,
                    "{wl} {wr}: {a} {b}"
                );
            }
        }
    }
}
