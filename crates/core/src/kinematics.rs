//! No-slip (kinematic) relations between sprocket speeds and vehicle motion: paper A eqs 19-20,
//! printed without the sprocket radius and with `B = 2 b`, restored here (docs/model.md section 10).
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

/// The path a vehicle would drive without any slip on a run's own sprocket speeds: `[t, X, Y]`
/// at each sample, from the run's start pose, integrating `X' = V cos psi`, `Y' = V sin psi`,
/// `psi' = -r (w_L - w_R) / 2b` (eqs 19-20, counter-clockwise positive) by the trapezoidal rule
/// between samples. The gap between it and the simulated path is what slip and the turning
/// centre's shift cost.
pub fn no_slip_path(
    samples: &[crate::Sample],
    sprocket_radius_m: f64,
    half_track_m: f64,
) -> alloc::vec::Vec<[f64; 3]> {
    let mut out = alloc::vec::Vec::with_capacity(samples.len());
    let Some(first) = samples.first() else {
        return out;
    };
    let rates = |s: &crate::Sample| {
        (
            speed_m_s(sprocket_radius_m, s.omega_l, s.omega_r),
            sprocket_radius_m * (s.omega_r - s.omega_l) / (2.0 * half_track_m),
        )
    };
    let (mut x, mut y, mut psi) = (first.x, first.y, first.psi);
    out.push([first.t, x, y]);
    for pair in samples.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let dt = b.t - a.t;
        let ((va, wa), (vb, wb)) = (rates(a), rates(b));
        let psi_b = psi + 0.5 * (wa + wb) * dt;
        x += 0.5 * dt * (va * libm::cos(psi) + vb * libm::cos(psi_b));
        y += 0.5 * dt * (va * libm::sin(psi) + vb * libm::sin(psi_b));
        psi = psi_b;
        out.push([b.t, x, y]);
    }
    out
}

/// Instantaneous centres of rotation in the body frame (x forward, y left, from the centre of
/// gravity), m: the body's, where its velocity `(u - w y, v + w x)` vanishes, at
/// `(-v / w, u / w)`, and each track's, where the track's belt (moving back along the body at
/// `r w_s`) is at rest on the ground: `(-v / w, (u - r w_s) / w)` (the instantaneous centres of
/// the tracks of Wong and Chiang's skid-steering kinematics; Wong, Theory of Ground Vehicles,
/// ch. 7). Without slip each track's centre lies on the track's own centre line (`y = +-b`);
/// slip moves it off that line by the track's slip velocity `r w_s - (u -/+ b w)` over the yaw
/// rate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InstantCentres {
    /// The body's centre `[x, y]`, m.
    pub body_m: [f64; 2],
    /// The left track's centre `[x, y]`, m.
    pub left_m: [f64; 2],
    /// The right track's centre `[x, y]`, m.
    pub right_m: [f64; 2],
}

/// The instantaneous centres of a sample (`None` when the yaw rate is below `1e-6` rad/s: the
/// centres are at infinity).
pub fn instant_centres(s: &crate::Sample, sprocket_radius_m: f64) -> Option<InstantCentres> {
    if s.w.abs() < 1e-6 {
        return None;
    }
    let x = -s.v / s.w;
    Some(InstantCentres {
        body_m: [x, s.u / s.w],
        left_m: [x, (s.u - sprocket_radius_m * s.omega_l) / s.w],
        right_m: [x, (s.u - sprocket_radius_m * s.omega_r) / s.w],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn without_slip_each_track_centre_is_on_its_track_and_the_path_is_the_kinematic_circle() {
        // a vehicle that moves exactly as its tracks say
        let (r, b) = (0.15, 0.369);
        let (wl, wr) = (7.65, 2.83);
        let v = speed_m_s(r, wl, wr);
        let w = r * (wr - wl) / (2.0 * b);
        let s = crate::Sample {
            u: v,
            w,
            omega_l: wl,
            omega_r: wr,
            ..crate::Sample::default()
        };
        let c = instant_centres(&s, r).unwrap();
        // each track's centre on its own centre line, the body's one radius to the right
        assert!((c.left_m[1] - b).abs() < 1e-12, "{c:?}");
        assert!((c.right_m[1] + b).abs() < 1e-12, "{c:?}");
        assert!((c.body_m[1] + radius_m(b, wl, wr)).abs() < 1e-9, "{c:?}");
        // a left track slipping by 0.1 m/s moves its centre off the line by 0.1 / w
        let slipping = crate::Sample {
            u: v - 0.05,
            w: w + 0.05 / b,
            ..s
        };
        let c = instant_centres(&slipping, r).unwrap();
        let beta_l = r * wl - (slipping.u - b * slipping.w);
        assert!((beta_l - 0.1).abs() < 1e-12);
        assert!(
            (c.left_m[1] - (b - beta_l / slipping.w)).abs() < 1e-12,
            "{c:?}"
        );
        // the no-slip path of constant speeds is a circle of the kinematic radius
        let samples: alloc::vec::Vec<crate::Sample> = (0..=2000)
            .map(|k| crate::Sample {
                t: k as f64 * 0.005,
                omega_l: wl,
                omega_r: wr,
                ..crate::Sample::default()
            })
            .collect();
        let p = no_slip_path(&samples, r, b);
        let rho = radius_m(b, wl, wr);
        // centre at (0, -rho): every point rho from it
        for q in p.iter().step_by(100) {
            let d = libm::hypot(q[1], q[2] + rho);
            assert!((d - rho).abs() < 1e-4, "{q:?}: {d}");
        }
    }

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
