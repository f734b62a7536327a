//! Golden digests: the exact bits of whole runs. All float math in the core goes through libm,
//! correctly rounded IEEE operations (`float::sqrt`) or polynomials in basic IEEE operations
//! (`float::exp_neg`, `float::cos_pi`), so the same digests must come out of every
//! target; `scripts/wasm-digest.sh` checks the same
//! runs compiled to wasm32 and executed by node.

use tracksim_core::digest::{golden_case_digest, run_digest, GOLDEN_CASES};
use tracksim_tests::{preset, run};

/// `(preset, integrator, digest)` in the order of [`GOLDEN_CASES`]; change only with a reviewed
/// physics or numerics change (the git log says why each moved), after looking at the whole-run
/// snapshots it also moves.
pub const GOLDEN: &[(&str, &str, u64)] = &[
    ("paper-a-right-turn", "rk4", 0x97af_64b5_b6c2_757c),
    ("paper-a-right-turn", "adaptive", 0x3331_d61d_52d3_0082),
    (
        "paper-a-bytes-right-turn",
        "adaptive",
        0xafd9_a907_4817_4a0d,
    ),
    // the contact-patch model with its graded quadrature (reviewed in the snapshot
    // `maxxii-indoor-turn`)
    ("maxxii-indoor-turn", "adaptive", 0x8f92_6ef0_ab71_ffef),
    // the road-wheel pressure peaks and their polynomial cosine (reviewed in the snapshot
    // `warthog`)
    ("warthog", "adaptive", 0xadff_e6cf_5da0_dab0),
];

#[test]
fn golden_digests() {
    assert_eq!(GOLDEN.len(), GOLDEN_CASES.len());
    for (i, (&(name, integ, want), &(case_name, case_integ))) in
        GOLDEN.iter().zip(GOLDEN_CASES).enumerate()
    {
        assert_eq!((name, integ), (case_name, case_integ.name()));
        let mut sc = preset(name);
        sc.config.run.integrator = case_integ;
        let got = run_digest(&run(&sc));
        assert_eq!(got, want, "{name} {integ}: digest {got:#018x}");
        assert_eq!(golden_case_digest(i), Some(want));
    }
}
