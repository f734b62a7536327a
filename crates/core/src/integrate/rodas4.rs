//! The RODAS4 tableau of the adaptive integrator ([`super::rosenbrock`]).
//!
//! RODAS4 (Hairer & Wanner, Solving Ordinary Differential Equations II, 2nd ed. 1996, section
//! VI.4, their code RODAS): six stages, stiffly accurate and L-stable, order 4 with an embedded
//! order-3 solution, of order 4 also in the limit of an index-1 algebraic component (here the
//! lateral and stuck-track speeds, held by the stick band within a millisecond). In the form
//! `(I / (h gamma) - J) K_i = f(t + alpha_i h, y + sum_j a_ij K_j) + sum_j (c_ij / h) K_j
//! + h gamma_i f_t`, `y1 = y + sum_i m_i K_i`; the error estimate is `K_6` (the difference of
//! the two solutions). Every stage time is inside the step (`alpha_i <= 1`).

/// Number of stages.
pub(super) const STAGES: usize = 6;
/// `gamma` (the diagonal, `gamma_1`).
pub(super) const GAMMA: f64 = 0.25;
/// Stage times `alpha_i`, in fractions of the step.
pub(super) const ALPHA: [f64; STAGES] = [0.0, 0.386, 0.21, 0.63, 1.0, 1.0];
/// `gamma_i = sum_j gamma_ij`, the weights of `h f_t`.
pub(super) const GAMMA_SUM: [f64; STAGES] =
    [0.25, -0.1043, 0.1035, -0.036_200_000_000_000_23, 0.0, 0.0];
/// `a_5j`, which stages 5 and 6 and the solution share (stage 6 adds `K_5`, the solution `K_5` and
/// `K_6`: stiffly accurate).
pub(super) const A5: [f64; 4] = [
    1.221_224_509_226_641,
    6.019_134_481_288_629,
    12.537_083_329_320_87,
    -0.687_886_036_105_895,
];
/// `a_ij` (strictly lower triangular).
pub(super) const A: [[f64; STAGES]; STAGES] = [
    [0.0; STAGES],
    [1.544, 0.0, 0.0, 0.0, 0.0, 0.0],
    [
        0.946_678_528_081_582_6,
        0.255_701_169_898_328_4,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        3.314_825_187_068_521,
        2.896_124_015_972_201,
        0.998_641_913_997_781_7,
        0.0,
        0.0,
        0.0,
    ],
    [A5[0], A5[1], A5[2], A5[3], 0.0, 0.0],
    [A5[0], A5[1], A5[2], A5[3], 1.0, 0.0],
];
/// `c_ij` (strictly lower triangular).
pub(super) const C: [[f64; STAGES]; STAGES] = [
    [0.0; STAGES],
    [-5.668_8, 0.0, 0.0, 0.0, 0.0, 0.0],
    [
        -2.430_093_356_833_875,
        -0.206_359_915_709_191_5,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        -0.107_352_905_815_137_5,
        -9.594_562_251_023_355,
        -20.470_286_148_096_16,
        0.0,
        0.0,
        0.0,
    ],
    [
        7.496_443_313_967_647,
        -10.246_804_314_643_52,
        -33.999_903_528_199_05,
        11.708_908_932_061_6,
        0.0,
        0.0,
    ],
    [
        8.083_246_795_921_522,
        -7.981_132_988_064_893,
        -31.521_594_328_743_71,
        16.319_305_431_231_36,
        -6.058_818_238_834_054,
        0.0,
    ],
];
/// The continuous extension's `d2j`, `d3j` (weights of `K_1..K_5`; Hairer & Wanner's RODAS).
pub(super) const DENSE: [[f64; STAGES - 1]; 2] = [
    [
        10.126_235_083_445_86,
        -7.487_995_877_610_167,
        -34.800_918_615_557_47,
        -7.992_771_707_568_823,
        1.025_137_723_295_662,
    ],
    [
        -0.676_280_339_280_125_3,
        6.087_714_651_680_015,
        16.430_843_208_924_78,
        24.767_225_114_183_86,
        -6.594_389_125_716_872,
    ],
];
/// `m_i`: the last stage's argument plus `K_6` (stiffly accurate).
pub(super) const M: [f64; STAGES] = [A5[0], A5[1], A5[2], A5[3], 1.0, 1.0];
