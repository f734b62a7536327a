//! Regularised Coulomb friction: the sign function with a linear stick band, and its exact integrals
//! along a track for the lateral friction of paper A (eqs 2, 3, 10-13).

/// Regularised sign: `clamp(speed / v_eps, -1, 1)`.
///
/// This is the stick band that stands in for paper A's eq 16: inside `|speed| < v_eps` friction acts
/// like a stiff viscous damper, outside it is Coulomb's constant magnitude.
#[inline]
pub fn regularised_sign(speed_m_s: f64, stick_speed_m_s: f64) -> f64 {
    // by the reciprocal: the constant's division is off the forces' critical path
    (speed_m_s * (1.0 / stick_speed_m_s)).clamp(-1.0, 1.0)
}

/// Integrals of the regularised sign of the lateral sliding speed `v + w s` along a track,
/// `s` from `-l` to `l`: returns `(I0, I1)` with
/// `I0 = int sign_eps(v + w s) ds` (m) and `I1 = int s sign_eps(v + w s) ds` (m^2).
///
/// Exact for the piecewise-linear regularisation (no quadrature), finite for every input, and
/// continuous through `w = 0`. In the Coulomb limit (`v_eps -> 0`) with `d_s = -v / w` inside the
/// track, `I0 = -2 d_s sign(w)` and `I1 = (l^2 - d_s^2) sign(w)`, which give paper A's
/// `F_lat = 4 f_y d_s` and `M_lat = -2 f_y (l^2 - d_s^2) sign(w)`.
pub fn lateral_integrals(
    v_m_s: f64,
    w_rad_s: f64,
    half_length_m: f64,
    stick_speed_m_s: f64,
) -> (f64, f64) {
    let l = half_length_m;
    // z(s) = a + k s is the sliding speed in units of the stick speed.
    // (by reciprocals: the constant's is off the critical path, and one division of the state
    // instead of four)
    let inv_eps = 1.0 / stick_speed_m_s;
    let a = v_m_s * inv_eps;
    let k = w_rad_s * inv_eps;
    if k == 0.0 {
        let c = a.clamp(-1.0, 1.0);
        return (2.0 * l * c, 0.0);
    }
    // Where z = -1 and z = +1, ordered along s and clamped to the track.
    let inv_k = 1.0 / k;
    let s_m = (-1.0 - a) * inv_k;
    let s_p = (1.0 - a) * inv_k;
    let (lo, hi, first, last) = if k > 0.0 {
        (s_m, s_p, -1.0, 1.0)
    } else {
        (s_p, s_m, 1.0, -1.0)
    };
    let lo = lo.clamp(-l, l);
    let hi = hi.clamp(-l, l);
    let mut i0 = 0.0;
    let mut i1 = 0.0;
    // saturated piece [-l, lo]
    i0 += first * (lo + l);
    i1 += first * 0.5 * (lo * lo - l * l);
    // linear piece [lo, hi]: z = a + k s
    let d1 = hi - lo;
    let d2 = hi * hi - lo * lo;
    let d3 = hi * hi * hi - lo * lo * lo;
    i0 += a * d1 + 0.5 * k * d2;
    i1 += 0.5 * a * d2 + k * d3 * (1.0 / 3.0);
    // saturated piece [hi, l]
    i0 += last * (l - hi);
    i1 += last * 0.5 * (l * l - hi * hi);
    (i0, i1)
}

/// Turning-centre offset `d_s = clamp(-v / w, -l, l)` (paper A's `d_s`, docs/model.md section 3), in m:
/// the x-coordinate of the instantaneous centre of rotation, clamped to the track. Without a turn
/// there is no centre and the function returns 0: at `w = 0`, and where the yaw rate is rounding
/// noise, `|w| l <= 1e-9 max(|u|, |v|)` (a radius over a billion half-lengths). A straight run
/// whose yaw rate is 1e-14 rad/s from the rounding of its two sides otherwise reported `-v / w`
/// of two noises, anything up to `l` (4.3 m in paper B's slope run).
pub fn turning_centre_offset_m(u_m_s: f64, v_m_s: f64, w_rad_s: f64, half_length_m: f64) -> f64 {
    // (plain comparisons: `f64::max`'s NaN rule costs a dozen instructions at every sample)
    let (au, av) = (u_m_s.abs(), v_m_s.abs());
    let speed = if au > av { au } else { av };
    if w_rad_s.abs() * half_length_m <= 1e-9 * speed || w_rad_s == 0.0 {
        0.0
    } else {
        (-v_m_s / w_rad_s).clamp(-half_length_m, half_length_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(v: f64, w: f64, l: f64, eps: f64) -> (f64, f64) {
        let n = 400_000;
        let (mut a, mut b) = (0.0, 0.0);
        for j in 0..n {
            let s = -l + (j as f64 + 0.5) * 2.0 * l / n as f64;
            let g = regularised_sign(v + w * s, eps);
            a += g;
            b += s * g;
        }
        let ds = 2.0 * l / n as f64;
        (a * ds, b * ds)
    }

    #[test]
    fn integrals_match_brute_force() {
        let l = 0.58;
        for &(v, w) in &[
            (0.0, 0.0),
            (0.003, 0.0),
            (-0.2, 1.0),
            (0.1, -0.7),
            (0.001, 0.004),
            (2.0, 0.1),
            (-0.004, -0.02),
            (0.0, 1e-300),
        ] {
            let (i0, i1) = lateral_integrals(v, w, l, 0.01);
            let (b0, b1) = brute(v, w, l, 0.01);
            assert!((i0 - b0).abs() < 1e-6, "v={v} w={w}: {i0} vs {b0}");
            assert!((i1 - b1).abs() < 1e-6, "v={v} w={w}: {i1} vs {b1}");
        }
    }

    #[test]
    fn coulomb_limit_gives_paper_a_formulas() {
        let l = 0.58;
        let (v, w) = (-0.1, 0.8);
        let ds = -v / w;
        let (i0, i1) = lateral_integrals(v, w, l, 1e-9);
        assert!((i0 - (-2.0 * ds)).abs() < 1e-8);
        assert!((i1 - (l * l - ds * ds)).abs() < 1e-8);
        assert!((turning_centre_offset_m(0.5, v, w, l) - ds).abs() < 1e-15);
        assert_eq!(turning_centre_offset_m(0.5, 0.3, 0.0, l), 0.0);
        // a yaw rate of rounding noise is no turn
        assert_eq!(turning_centre_offset_m(0.13, 2e-22, 1e-14, l), 0.0);
        // a gentle turn (radius 500 km) still has its centre
        assert!(turning_centre_offset_m(0.13, -1e-8, 0.13 / 5e5, l) > 0.0);
        assert_eq!(turning_centre_offset_m(0.5, -10.0, 0.5, l), l);
    }

    #[test]
    fn integrals_are_odd() {
        for &(v, w) in &[(0.01, 0.3), (-0.2, 0.05), (0.0, 0.7)] {
            let (a0, a1) = lateral_integrals(v, w, 0.58, 0.01);
            let (b0, b1) = lateral_integrals(-v, -w, 0.58, 0.01);
            assert!((a0 + b0).abs() < 1e-15 && (a1 + b1).abs() < 1e-15);
        }
    }
}
