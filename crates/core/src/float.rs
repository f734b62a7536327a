//! Float functions the core needs beyond `libm`'s defaults.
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

#[cfg(test)]
mod tests {
    #[test]
    fn agrees_with_libm() {
        for k in 0..10_000 {
            let x = (k as f64 * 0.37).exp() * 1e-30;
            assert_eq!(super::sqrt(x).to_bits(), libm::sqrt(x).to_bits());
        }
    }
}
