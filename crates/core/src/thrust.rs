//! Track slip and the Janosi-Hanamoto thrust (paper A eqs 4-8, docs/model.md section 2).

use libm::{exp, tan};

/// Slip of one track, driving positive: `i = (r w - V) / max(|r w|, |V|, v_eps)`, bounded to [-1, 1].
///
/// `sprocket_speed_m_s` is the sprocket surface speed `r w`, `ground_speed_m_s` the track's ground
/// speed `V`. Departures: paper A's eq 6-8 define `V_j = V - r w` (the opposite sign) and divide by
/// `r w` alone, which is infinite for a stopped sprocket. The extra `v_eps` (the stick-band speed,
/// about 1 cm/s) in the denominator makes the slip go smoothly to 0 when both speeds are near 0,
/// so a locked track on a slope behaves like regularised Coulomb friction instead of a sign jump.
pub fn slip(sprocket_speed_m_s: f64, ground_speed_m_s: f64, stick_speed_m_s: f64) -> f64 {
    // plain comparisons, not `f64::max` (whose NaN rule costs a dozen instructions a call at every
    // evaluation of the forces): the same value for any input, a NaN speed still gives NaN
    let larger = |a: f64, b: f64| if a > b { a } else { b };
    let den = larger(
        larger(sprocket_speed_m_s.abs(), ground_speed_m_s.abs()),
        stick_speed_m_s,
    );
    ((sprocket_speed_m_s - ground_speed_m_s) / den).clamp(-1.0, 1.0)
}

/// Janosi-Hanamoto thrust bracket `1 - K/(|i| L) (1 - exp(-|i| L / K))`, the fraction of `F_max`
/// that a track develops at slip magnitude `|i|` (the shear stress law `tau = tau_max (1 - exp(-j/K))`
/// with shear displacement `j = i x`, integrated over the contact length `L`).
pub fn janosi_bracket(slip_abs: f64, contact_length_m: f64, shear_modulus_m: f64) -> f64 {
    janosi_bracket_at(slip_abs * contact_length_m / shear_modulus_m)
}

/// [`janosi_bracket`] as a function of `x = |i| L / K` (the shear displacement at the track's
/// rear end over `K`): `1 - (1 - exp(-x)) / x`.
///
/// For small `x` it uses the series `x/2 - x^2/6 + x^3/24 - x^4/120`, so the value is
/// exact to rounding near zero slip; elsewhere `float::expm1_neg` (the crate's own `exp(-x) - 1` in basic IEEE operations).
#[inline(always)]
pub fn janosi_bracket_at(x: f64) -> f64 {
    if x < 1e-3 {
        x * (0.5 - x * (1.0 / 6.0 - x * (1.0 / 24.0 - x * (1.0 / 120.0))))
    } else {
        1.0 + crate::float::expm1_neg(x) / x
    }
}

/// Maximum thrust of one track `F_max = A c + W_t tan(phi)` (paper A eq 5, with `A p = W_t`), in N.
pub fn max_thrust_n(
    contact_area_m2: f64,
    cohesion_pa: f64,
    normal_load_n: f64,
    friction_angle_rad: f64,
) -> f64 {
    contact_area_m2 * cohesion_pa + normal_load_n * tan(friction_angle_rad)
}

/// Thrust of one track `F = F_max sign(i) bracket(|i|)` (paper A eq 4 as docs/model.md section 2 reads it), in N.
pub fn thrust_n(max_thrust_n: f64, slip: f64, contact_length_m: f64, shear_modulus_m: f64) -> f64 {
    thrust_at_n(max_thrust_n, slip, contact_length_m / shear_modulus_m)
}

/// [`thrust_n`] with the ratio `L / K` of the contact length to the shear modulus given (a
/// soil's constant: one multiplication a call instead of a division on the forces' critical path).
#[inline(always)]
pub fn thrust_at_n(max_thrust_n: f64, slip: f64, length_over_shear_modulus: f64) -> f64 {
    let b = janosi_bracket_at(slip.abs() * length_over_shear_modulus);
    if slip < 0.0 {
        -max_thrust_n * b
    } else {
        max_thrust_n * b
    }
}

/// The shear stress fraction at shear displacement `j`: `1 - exp(-j / K)` (the Janosi-Hanamoto law).
/// Used by tests to check [`janosi_bracket`] against a direct integration.
pub fn shear_fraction(shear_displacement_m: f64, shear_modulus_m: f64) -> f64 {
    1.0 - exp(-shear_displacement_m / shear_modulus_m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slip_signs_bounds_and_stopped_sprocket() {
        assert!((slip(1.0, 0.8, 0.01) - 0.2).abs() < 1e-12);
        assert!((slip(0.8, 1.0, 0.01) + 0.2).abs() < 1e-12);
        assert_eq!(slip(0.0, 0.0, 0.01), 0.0);
        assert_eq!(slip(0.0, 2.0, 0.01), -1.0);
        assert_eq!(slip(1.0, -1.0, 0.01), 1.0);
        // inside the stick band a locked sprocket gives a linear slip
        assert!((slip(0.0, 0.005, 0.01) + 0.5).abs() < 1e-12);
    }

    #[test]
    fn bracket_matches_direct_integration_and_series() {
        let (l, k) = (1.16, 0.006);
        for &i in &[1e-6, 1e-4, 0.003, 0.05, 0.4, 1.0] {
            // bracket = (1/L) int_0^L (1 - exp(-i x / K)) dx, midpoint rule with many points
            let n = 200_000;
            let mut s = 0.0;
            for j in 0..n {
                let x = (j as f64 + 0.5) * l / n as f64;
                s += shear_fraction(i * x, k);
            }
            let direct = s / n as f64;
            let b = janosi_bracket(i, l, k);
            assert!(
                (b - direct).abs() < 1e-8 * (1.0 + direct),
                "i={i}: {b} vs {direct}"
            );
        }
        // continuity across the series switch
        let x0 = 1e-3 * k / l;
        let lo = janosi_bracket(x0 * (1.0 - 1e-9), l, k);
        let hi = janosi_bracket(x0 * (1.0 + 1e-9), l, k);
        assert!((lo - hi).abs() < 1e-12);
        assert_eq!(janosi_bracket(0.0, l, k), 0.0);
    }

    #[test]
    fn thrust_is_odd_and_bounded() {
        for &i in &[0.0, 0.01, 0.3, 1.0] {
            let f = thrust_n(500.0, i, 1.16, 0.006);
            assert_eq!(f, -thrust_n(500.0, -i, 1.16, 0.006));
            assert!(f.abs() <= 500.0);
        }
    }
}
