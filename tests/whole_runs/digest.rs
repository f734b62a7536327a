//! Golden digests: the exact bits of whole runs. All float math in the core goes through libm or
//! correctly rounded IEEE operations (`float::sqrt`), so the same digests must come out of every
//! target; `scripts/wasm-digest.sh` checks the same
//! runs compiled to wasm32 and executed by node.

use tracksim_core::digest::{golden_case_digest, run_digest, GOLDEN_CASES};
use tracksim_tests::{preset, run};

/// `(preset, integrator, digest)` in the order of [`GOLDEN_CASES`]; change only with a reviewed
/// physics change.
pub const GOLDEN: &[(&str, &str, u64)] = &[
    ("paper-a-right-turn", "rk4", 0x34cc_149f_30dd_47d4),
    ("paper-a-right-turn", "adaptive", 0xfe22_07ba_7450_c9d2),
    (
        "paper-a-bytes-right-turn",
        "adaptive",
        0xda26_fb01_0dbf_cb30,
    ),
    // the contact-patch model (added with its graded quadrature, reviewed in the snapshot
    // `maxxii-indoor-turn`; session 4: the s1 dip graded also when s1 lies just beyond the
    // patch, and road-wheel pieces capped at a quarter period, after a 16 000-case test found
    // 2.7e-4 errors: was 0x0670_d9dd_84f6_9523)
    ("maxxii-indoor-turn", "adaptive", 0xfdcf_a41b_a0c5_5fb2),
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
