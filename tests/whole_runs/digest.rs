//! Golden digests: the exact bits of whole runs. All float math in the core goes through libm or
//! correctly rounded IEEE operations (`float::sqrt`), so the same digests must come out of every
//! target; `scripts/wasm-digest.sh` checks the same
//! runs compiled to wasm32 and executed by node.

use tracksim_core::digest::{golden_case_digest, run_digest, GOLDEN_CASES};
use tracksim_tests::{preset, run};

/// `(preset, integrator, digest)` in the order of [`GOLDEN_CASES`]; change only with a reviewed
/// physics change.
///
/// Session 4: the Janosi-Hanamoto bracket's `expm1` is the core's own (`float::expm1_neg`, basic
/// IEEE operations, 2e-14 relative; libm's was a fifth of a paper A run), which moved the last
/// bits of paper A's three runs (were 0x34cc_149f_30dd_47d4, 0xfe22_07ba_7450_c9d2,
/// 0xda26_fb01_0dbf_cb30; the whole-run snapshots are unchanged to their printed digits).
///
/// Session 5: the adaptive integrator's samples between steps continue the pose by the two-point
/// Hermite (Obreshkov) rule over the pose rates' jet instead of 2-point Gauss (one evaluation a
/// sample instead of two; `integrate::dense`), which moved the last bits of the three adaptive
/// runs' sampled poses (were 0x4b44_c3ae_5b82_2df5, 0x6d7a_6fe6_60e0_09fc,
/// 0xfdcf_a41b_a0c5_5fb2; RK4's is unchanged; the whole-run snapshots unchanged).
///
/// Session 6: the forces multiply by reciprocals where they divided by constants (the thrust's
/// `|i| L / K` by the soil's `L / K`, the stick band's `1 / v_eps`, one division for the lateral
/// integrals' two cut points) and the samples' Hermite derivatives by `1 / h` (fewer divisions on
/// the critical path: 4 % of a paper A run with dense output). This moved the last bits of paper
/// A's three runs (were 0xd265_ec30_4b43_5d49, 0x90fb_4c8a_6dc1_2b99, 0x7da6_8aef_47c5_0272; the
/// contact-patch run's is unchanged; one whole-run snapshot moved by one unit in its last printed
/// digit: a thrust of 213890.235 N printed to two decimals).
///
/// Session 6, later: the adaptive integrator is RODAS4 (order 4, stiffly accurate) instead of
/// `ode23s`, which moved the three adaptive runs (were 0x5d03_0ae8_01b0_92d6,
/// 0xbf33_caeb_8b9f_867e, 0x9825_9068_9cb4_411d; RK4's unchanged); the whole-run snapshots moved
/// in their last printed digit (0.0001 m, 0.01 N) and, for paper B's single-side turns, in the
/// stopped track's braking force (docs/model.md section 7: -48 600 to -65 200 N around
/// -60 500 N before, within 8 % now). Then its
/// samples between steps from RODAS4's own continuous extension instead of the Hermite cubic over
/// the end rates (were 0xda25_a643_7525_7fdf, 0x0da3_30a0_fead_72e2, 0x9762_4c16_4411_6012): that
/// braking force within 0.2 % of a converged run, the paper A snapshots unchanged.
///
/// Session 7: samples between adaptive steps take the pose from the integral of the polynomial
/// through the pose rates at the step's eleven nodes (its ends and the Gauss nodes where the
/// step's error control evaluates them anyway; `integrate::step_nodes`) instead of the two-point
/// Hermite rule over the rates' jet at every sample, which moved the last bits of the three
/// adaptive runs' sampled poses (were 0x65ed_a274_f3a7_37a6, 0x6798_cfd7_6532_ff89,
/// 0x21ca_80ad_31c9_1780; RK4's unchanged; the whole-run snapshots unchanged; the step ends
/// unchanged to the bit). The polynomial is evaluated by Estrin's scheme (first pinned with
/// Horner's: 0x50d4_940c_fe6c_a329, 0x6684_a657_f751_359e, 0x8e7d_ccab_5670_5f74). Then the LU
/// factors keep the reciprocals of `U`'s diagonal, and the solves multiply by them instead of
/// dividing (the back substitution's chain of divisions was a sixth of a run of many short
/// steps), which moved the three adaptive runs' last bits (were 0xc901_5e0e_fd1a_ee88,
/// 0xd293_3f3f_b7b4_3283, 0xe710_51cf_3fe9_fdeb; the whole-run snapshots unchanged).
pub const GOLDEN: &[(&str, &str, u64)] = &[
    ("paper-a-right-turn", "rk4", 0x97af_64b5_b6c2_757c),
    ("paper-a-right-turn", "adaptive", 0x3331_d61d_52d3_0082),
    (
        "paper-a-bytes-right-turn",
        "adaptive",
        0xafd9_a907_4817_4a0d,
    ),
    // the contact-patch model (added with its graded quadrature, reviewed in the snapshot
    // `maxxii-indoor-turn`; session 4: the s1 dip graded also when s1 lies just beyond the
    // patch, and road-wheel pieces capped at a quarter period, after a 16 000-case test found
    // 2.7e-4 errors: was 0x0670_d9dd_84f6_9523)
    ("maxxii-indoor-turn", "adaptive", 0xa853_e89a_43b3_ad40),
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
