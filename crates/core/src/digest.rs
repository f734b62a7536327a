//! Golden digests: a 64-bit FNV-1a hash of a run's sample bits, to prove that two builds (native,
//! wasm) compute the same numbers to the last bit.

use crate::sample::Run;

/// FNV-1a over the little-endian bytes of every value of every sample, in column order
/// (the extra columns included).
pub fn run_digest(run: &Run) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let n_extra = run.extra_columns.len();
    for s in &run.samples {
        for &v in s.values().iter().chain(&s.extra[..n_extra]) {
            for byte in v.to_bits().to_le_bytes() {
                h ^= u64::from(byte);
                h = h.wrapping_mul(0x0000_0100_0000_01b3);
            }
        }
    }
    h
}

/// The runs whose digests are pinned (tests) and compared across targets (`scripts/wasm-digest.sh`):
/// `(preset, integrator)`.
pub const GOLDEN_CASES: &[(&str, crate::config::IntegratorKind)] = &[
    ("paper-a-right-turn", crate::config::IntegratorKind::Rk4),
    (
        "paper-a-right-turn",
        crate::config::IntegratorKind::Adaptive,
    ),
    (
        "paper-a-bytes-right-turn",
        crate::config::IntegratorKind::Adaptive,
    ),
    // the contact-patch model: square roots, the polynomial exponential, the graded quadrature
    (
        "maxxii-indoor-turn",
        crate::config::IntegratorKind::Adaptive,
    ),
    // the road-wheel pressure peaks: the polynomial cosine
    ("warthog", crate::config::IntegratorKind::Adaptive),
];

/// Digest of golden case `i`, `None` past the end or if the run fails.
pub fn golden_case_digest(i: usize) -> Option<u64> {
    let &(name, integrator) = GOLDEN_CASES.get(i)?;
    let mut sc = crate::presets::find(name)?.scenario();
    sc.config.run.integrator = integrator;
    sc.simulate().ok().map(|r| run_digest(&r))
}
