//! Float functions the core needs beyond `libm`'s defaults: a square root that is an instruction
//! on wasm, and a fast `exp(-x)` and `cos(pi x)` for the contact patch's quadrature.
//!
//! `libm` computes `sqrt` in software on wasm32 unless built with a nightly feature, which made
//! the contact-patch model three times slower in the browser than natively (a quarter of its time
//! in `libm::sqrt` and its 128-bit multiplies). IEEE 754 square roots are correctly rounded, so
//! the standard library's (wasm's `f64.sqrt` instruction, the processor's elsewhere) and
//! `libm::sqrt` give the same bits: the golden digests check it, native against wasm.

/// The correctly rounded square root: the standard library's with the `std` feature (the app and
/// the CLI), `libm::sqrt` without it.
#[inline]
pub fn sqrt(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        f64::sqrt(x)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::sqrt(x)
    }
}

/// `exp(-x)` for `0 <= x <= 40`, to about 1e-15 relative, in basic IEEE operations only (the same
/// bits natively and in wasm): `x = k ln 2 + r` (`k` the nearest integer, Cody-Waite,
/// `|r| <= ln 2 / 2`), the degree-11
/// Taylor polynomial of `exp(-r)` evaluated by Estrin's scheme (four dependent multiply-adds
/// instead of Horner's eleven: the quadrature's points overlap), scaled by `2^-k`. Several times
/// faster than `libm::exp` here, where the quadrature calls it most.
pub fn exp_neg(x: f64) -> f64 {
    const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
    const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
    // k = round(x / ln 2) by the 1.5 2^52 trick: the sum's low mantissa bits are k (integer
    // operations only, no saturating float-to-int conversion, so the points' loop vectorises)
    const ROUND: f64 = 6_755_399_441_055_744.0;
    let t = x * core::f64::consts::LOG2_E + ROUND;
    let kf = t - ROUND;
    let k = t.to_bits() & 0xffff;
    let r = -((x - kf * LN2_HI) - kf * LN2_LO);
    let (r2, c) = (r * r, |n: f64| 1.0 / n);
    let r4 = r2 * r2;
    let r8 = r4 * r4;
    // pairs c_i + c_{i+1} r, with c_i = 1 / i!
    let p01 = 1.0 + r;
    let p23 = 0.5 + c(6.0) * r;
    let p45 = c(24.0) + c(120.0) * r;
    let p67 = c(720.0) + c(5040.0) * r;
    let p89 = c(40_320.0) + c(362_880.0) * r;
    let p1011 = c(3_628_800.0) + c(39_916_800.0) * r;
    let q0 = p01 + p23 * r2;
    let q1 = p45 + p67 * r2;
    let q2 = p89 + p1011 * r2;
    let p = (q0 + q1 * r4) + q2 * r8;
    p * f64::from_bits((1023 - k) << 52)
}

/// `expm1(-x) = exp(-x) - 1` for `x >= 0`, to 2e-14 relative, in basic IEEE operations
/// (the Janosi-Hanamoto bracket calls it for each track at each evaluation; `libm::expm1` was a
/// fifth of a paper A run with dense output): below 0.35 the series
/// `-x (1 - x/2! + x^2/3! - ... + x^12/13!)` by Estrin's scheme (no cancellation near 0); up to 40
/// `exp_neg(x) - 1` (its 6e-15 at the edge of its reduced range, and two bits lost to the
/// subtraction just above 0.35: 1e-14 there); beyond, -1. Inlined: called as a function it
/// cost a spill and reload of a dozen registers around each call in the forces.
#[inline(always)]
pub fn expm1_neg(x: f64) -> f64 {
    if x >= 40.0 {
        return -1.0;
    }
    if x >= 0.35 {
        return exp_neg(x) - 1.0;
    }
    // coefficients (-1)^k / (k + 1)!, k = 0..12
    let y = -x;
    let c = |n: f64| 1.0 / n;
    let (y2, y4) = (y * y, y * y * y * y);
    let y8 = y4 * y4;
    let p01 = 1.0 + c(2.0) * y;
    let p23 = c(6.0) + c(24.0) * y;
    let p45 = c(120.0) + c(720.0) * y;
    let p67 = c(5040.0) + c(40_320.0) * y;
    let p89 = c(362_880.0) + c(3_628_800.0) * y;
    let p1011 = c(39_916_800.0) + c(479_001_600.0) * y;
    let p12 = c(6_227_020_800.0);
    let q0 = p01 + p23 * y2;
    let q1 = p45 + p67 * y2;
    let q2 = p89 + p1011 * y2;
    let p = (q0 + q1 * y4) + (q2 + p12 * y4) * y8;
    y * p
}

/// `cos(pi x)` for finite `|x| < 2^52`, to about 2e-16 absolute, in basic IEEE operations only
/// (the same bits natively and in wasm; the road-wheel pressure peaks call it at every quadrature
/// point, where `libm::cos` and its argument reduction take a third of a run): `x` is reduced
/// exactly to `r = x - 2 round(x / 2)` in `[-1, 1]`, then to `|r| <= 1/2` by
/// `cos(pi r) = -cos(pi (1 - |r|))`, and `cos(y)`, `y = pi r`, is the degree-22 Taylor polynomial
/// in `y^2` by Estrin's scheme (its truncation below 1e-19 at `|y| = pi / 2`).
pub fn cos_pi(x: f64) -> f64 {
    // the nearest even integer to x by the 1.5 2^52 trick (exact for |x| < 2^51)
    const ROUND: f64 = 6_755_399_441_055_744.0;
    let k2 = 2.0 * ((0.5 * x + ROUND) - ROUND);
    let r = libm::fabs(x - k2);
    let (sign, r) = if r > 0.5 { (-1.0, 1.0 - r) } else { (1.0, r) };
    let y = core::f64::consts::PI * r;
    let z = y * y;
    let c = |n: f64| 1.0 / n;
    let (z2, z4) = (z * z, z * z * z * z);
    let z8 = z4 * z4;
    // pairs of (-1)^k / (2k)!, k = 0..11
    let p01 = 1.0 - c(2.0) * z;
    let p23 = c(24.0) - c(720.0) * z;
    let p45 = c(40_320.0) - c(3_628_800.0) * z;
    let p67 = c(479_001_600.0) - c(87_178_291_200.0) * z;
    let p89 = c(20_922_789_888_000.0) - c(6_402_373_705_728_000.0) * z;
    let p1011 = c(2_432_902_008_176_640_000.0) - c(1_124_000_727_777_607_680_000.0) * z;
    let q0 = p01 + p23 * z2;
    let q1 = p45 + p67 * z2;
    let q2 = p89 + p1011 * z2;
    sign * ((q0 + q1 * z4) + q2 * z8)
}

#[cfg(test)]
mod tests {
    #[test]
    fn cos_pi_agrees_with_libm() {
        for k in -200_000..200_000 {
            // steps through [-25, 25], the exact half-integers and integers among them
            let x = k as f64 * 1.25e-4;
            let y = core::f64::consts::PI * x;
            // libm's argument pi x is itself rounded (half an ulp, 1.1e-16 |y|, and the rounding
            // of pi, 3.9e-17 |y|)
            let bound = 4e-16 + 1.6e-16 * y.abs();
            let d = (super::cos_pi(x) - libm::cos(y)).abs();
            assert!(d <= bound, "cos_pi({x}) is {d:e} off");
        }
        assert_eq!(super::cos_pi(0.0), 1.0);
        assert_eq!(super::cos_pi(1.0), -1.0);
        assert_eq!(super::cos_pi(-4.0), 1.0);
        assert!(super::cos_pi(0.5).abs() < 1e-16 && super::cos_pi(7.5).abs() < 1e-16);
    }

    #[test]
    fn expm1_neg_agrees_with_libm() {
        let mut worst = 0.0f64;
        let mut x = 1e-6;
        while x < 60.0 {
            let (a, b) = (super::expm1_neg(x), libm::expm1(-x));
            worst = worst.max(((a - b) / b).abs());
            x *= 1.0 + 1e-4;
        }
        assert!(worst < 2e-14, "{worst:e}");
        assert_eq!(super::expm1_neg(0.0), 0.0);
    }

    #[test]
    fn exp_neg_agrees_with_libm() {
        let mut worst = 0.0f64;
        for k in 0..400_000 {
            let x = k as f64 * 1e-4;
            let (a, b) = (super::exp_neg(x), libm::exp(-x));
            worst = worst.max(((a - b) / b).abs());
        }
        assert!(worst < 1e-14, "{worst:e}");
    }

    #[test]
    fn agrees_with_libm() {
        for k in 0..10_000 {
            let x = (k as f64 * 0.37).exp() * 1e-30;
            assert_eq!(super::sqrt(x).to_bits(), libm::sqrt(x).to_bits());
        }
    }
}
