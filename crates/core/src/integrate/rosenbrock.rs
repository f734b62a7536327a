//! Adaptive Rosenbrock 4(3) (Hairer & Wanner's RODAS4): stiffly accurate and L-stable, one LU
//! per step, a numerical Jacobian, an embedded third-order error estimate. Suited to this model's
//! stiffness (the thrust-slip slope and the stick band give time constants of a millisecond and
//! less while the manoeuvre evolves over seconds), and it takes large steps once a turn is steady.
//! Being stiffly accurate it keeps its order where the stick band holds the lateral speed like an
//! algebraic constraint: a paper A turn takes 140 steps in 10 s (an order-2 method, 330).
//!
//! Error control covers every state: the dynamic states by the embedded estimate, the
//! quadratures (the pose X, Y) by the difference between 3-point Gauss over the whole step and
//! over its two halves ([`DenseStep::quadrature_with_error`]), scaled by `atol + rtol |dX|` with
//! `dX` the step's displacement. A step is accepted only when both are within tolerance, so a
//! steady turn still takes large steps (its body velocities are constant) but never so large that
//! the chord of the arc misses the circle.
//!
//! Inputs may jump at breakpoints (a byte schedule holds each row until the next): the integrator
//! lands on each breakpoint, evaluates the stages at the step's end and its end rates just before
//! it (the segment's own input) and starts the next step with the rates just after it, so a jump
//! is never inside a step.

use crate::lu;

use super::rodas4::{A, ALPHA, C, DENSE, GAMMA, GAMMA_SUM, M, STAGES};
use super::{just_before, DenseStep, OdeSystem, Stats, StepFailure, MAX_STATES};

/// Tolerances and step limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// First step, in s.
    pub h_init: f64,
    /// Largest step, in s.
    pub h_max: f64,
    /// Smallest step before giving up, in s.
    pub h_min: f64,
    /// Most steps (accepted + rejected) before giving up.
    pub max_steps: u64,
}

/// The sizes of a system: states `n`, the leading quadratures `q`, the dynamic block `m = n - q`;
/// whether its rates depend on time and read the quadratures.
#[derive(Clone, Copy)]
struct Dims {
    n: usize,
    q: usize,
    m: usize,
    timed: bool,
    reads_q: bool,
}

/// The Jacobian of the step's start: `jac` of the dynamic block by forward differences (the
/// quadratures' columns are zero), and `tder = df/dt` where the rates depend on time.
#[allow(clippy::too_many_arguments)]
fn jacobian<S: OdeSystem + ?Sized>(
    sys: &S,
    d: Dims,
    t: f64,
    y: &[f64; MAX_STATES],
    f0: &[f64; MAX_STATES],
    jac: &mut lu::Matrix,
    tder: &mut [f64; MAX_STATES],
    stats: &mut Stats,
) {
    let (n, q, m) = (d.n, d.q, d.m);
    let mut fa = [0.0; MAX_STATES];
    // each column perturbs one component of a copy of the state and puts it back
    let mut ytmp = *y;
    for j in 0..m {
        if sys.rates_ignore(q + j) {
            for row in jac.iter_mut().take(m) {
                row[j] = 0.0;
            }
            continue;
        }
        stats.rhs_evals += 1;
        let yj = y[q + j];
        // sqrt(eps)-sized, relative to the state but not below 1e-3 of its unit: a floor of
        // 1 (as for states of order one) makes the columns of slow speeds (a few cm/s on
        // very stiff soil) so inaccurate that the step collapses to microseconds.
        let del = 1.5e-8 * yj.abs().max(1e-3);
        ytmp[q + j] = yj + del;
        sys.rhs(t, &ytmp[..n], &mut fa[..n]);
        ytmp[q + j] = yj;
        for i in 0..m {
            jac[i][j] = (fa[q + i] - f0[q + i]) / del;
        }
    }
    if d.timed {
        let del = 1.5e-8 * t.abs().max(1.0);
        sys.rhs(t + del, &y[..n], &mut fa[..n]);
        for i in 0..m {
            tder[i] = (fa[q + i] - f0[q + i]) / del;
        }
        stats.rhs_evals += 1;
    }
}

/// The step's matrix `W = I / (h gamma) - J`, factored in place; false when singular.
fn factor_w(
    jac: &lu::Matrix,
    m: usize,
    h: f64,
    w: &mut lu::Matrix,
    piv: &mut [usize; MAX_STATES],
) -> bool {
    let inv_hg = 1.0 / (h * GAMMA);
    for i in 0..m {
        for j in 0..m {
            w[i][j] = -jac[i][j];
        }
        w[i][i] += inv_hg;
    }
    lu::factor(w, m, piv)
}

/// The six stages `K_i` of a step of `h` from `s`: each from the rates at `y + sum_j a_ij K_j`
/// (the first: the step's start), solved with the factored `W`.
fn stages<S: OdeSystem + ?Sized>(
    sys: &S,
    d: Dims,
    s: &Start,
    h: f64,
    w: &lu::Matrix,
    piv: &[usize; MAX_STATES],
    stats: &mut Stats,
) -> [[f64; MAX_STATES]; STAGES] {
    let (n, q, m) = (d.n, d.q, d.m);
    let (t, y, f0) = (s.t, &s.y, &s.f0);
    let inv_h = 1.0 / h;
    let mut ks = [[0.0; MAX_STATES]; STAGES];
    let mut fs = [0.0; MAX_STATES];
    for st_i in 0..STAGES {
        if st_i == 0 {
            fs = *f0;
        } else {
            let mut ytmp = *y;
            for i in 0..m {
                let mut acc = 0.0;
                for j in 0..st_i {
                    acc += A[st_i][j] * ks[j][i];
                }
                ytmp[q + i] = y[q + i] + acc;
            }
            if d.reads_q {
                // the quadratures at the stage's time, from their rates at the start
                for i in 0..q {
                    ytmp[i] = y[i] + ALPHA[st_i] * h * f0[i];
                }
            }
            // (at the stop, just before it: where the input jumps there, the stage
            // belongs to this segment)
            let ts = t + ALPHA[st_i] * h;
            let ts = if ts >= s.t_stop {
                just_before(s.t_stop)
            } else {
                ts
            };
            sys.rhs(ts, &ytmp[..n], &mut fs[..n]);
            stats.rhs_evals += 1;
        }
        let mut k = [0.0; MAX_STATES];
        for i in 0..m {
            let mut acc = 0.0;
            for j in 0..st_i {
                acc += C[st_i][j] * ks[j][i];
            }
            k[i] = fs[q + i]
                + inv_h * acc
                + if d.timed {
                    h * GAMMA_SUM[st_i] * s.tder[i]
                } else {
                    0.0
                };
        }
        lu::solve(w, m, piv, &mut k[..m]);
        ks[st_i] = k;
    }
    ks
}

/// The largest of `|e_i| / scale_i` (NaN if any is: a NaN stays, since `NaN > x` is false).
fn worst_ratio(ratios: impl Iterator<Item = f64>) -> f64 {
    let mut worst: f64 = 0.0;
    for r in ratios {
        if r > worst || r.is_nan() {
            worst = r;
        }
    }
    worst
}

/// The step-size factor for an error ratio `err` of an estimate that scales as `h^order`:
/// `0.8 err^(-1/order)` within `[0.2, 5]` (below `tiny` it is 5 without the power).
fn step_factor(err: f64, order: f64, tiny: f64) -> f64 {
    if err < tiny {
        5.0
    } else {
        (0.8 * libm::pow(err, -1.0 / order)).clamp(0.2, 5.0)
    }
}

/// The dynamic states' slopes between the step's ends: RODAS4's own continuous extension
/// `y(s) = (1 - s) y0 + s (y1 + (1 - s) (a + s b))`, `a = sum_j d2j K_j`, `b = sum_j d3j K_j`, a
/// cubic built from the stages, written as the Hermite cubic with the same values and end slopes
/// (`y'(0) = (y1 - y0 + a) / h`, `y'(1) = (y1 - y0 - a - b) / h`). Not the Hermite cubic over
/// the end rates: a stiff state's rate is `lambda` times its distance from equilibrium, so rates
/// within the tolerance of it still bent the interpolant by `|lambda| h / 4` times that (a
/// free-rolling heavy track, `|lambda| h` about 1e4, showed a braking force 8 % off between steps
/// that were right).
fn dense_slopes(st: &mut DenseStep, d: Dims, ks: &[[f64; MAX_STATES]; STAGES], inv_h: f64) {
    let q = d.q;
    for i in 0..d.m {
        let (mut a, mut b) = (0.0, 0.0);
        for j in 0..STAGES - 1 {
            a += DENSE[0][j] * ks[j][i];
            b += DENSE[1][j] * ks[j][i];
        }
        let dy = st.y1[q + i] - st.y0[q + i];
        st.f0[q + i] = (dy + a) * inv_h;
        st.f1[q + i] = (dy - a - b) * inv_h;
    }
}

/// One step's start: where it is, how far it may go and the Jacobian there.
struct Start<'a> {
    t: f64,
    /// Where the step must stop (the end or a breakpoint), and the integration's end.
    t_stop: f64,
    t_end: f64,
    y: [f64; MAX_STATES],
    f0: [f64; MAX_STATES],
    jac: &'a lu::Matrix,
    tder: &'a [f64; MAX_STATES],
}

/// The pose's increment over the step `st` (3-point Gauss) and its error ratio: the difference
/// from the rule over the step's two halves, scaled by `atol + rtol |dX|` with `dX` the step's
/// displacement.
fn pose_error<S: OdeSystem + ?Sized>(
    sys: &S,
    st: &mut DenseStep,
    opt: &Options,
) -> ([f64; MAX_STATES], f64) {
    let q = st.quadrature;
    let (inc, qerr) = st.quadrature_with_error(sys);
    let mut disp2 = 0.0;
    for i in 0..q {
        disp2 += inc[i] * inc[i];
    }
    let qsc = opt.atol + opt.rtol * crate::float::sqrt(disp2);
    (inc, worst_ratio((0..q).map(|i| qerr[i].abs() / qsc)))
}

/// What an attempt writes besides the dense step: the factored `W` with its pivots, and on
/// success the rates at the step's end.
struct Work {
    w: lu::Matrix,
    piv: [usize; MAX_STATES],
    end_rates: [f64; MAX_STATES],
}

/// What an attempted step came to.
enum Attempt {
    /// Refused: try again with this step.
    Retry(f64),
    /// Taken (the dense step holds it, the rates at its end are written): the step used, the
    /// factor for the next and whether it ended at a breakpoint.
    Accepted {
        h: f64,
        fac: f64,
        at_breakpoint: bool,
    },
}

/// Attempt one step of `h` from `s` (shortened to land on the stop): the stages, the error
/// estimates of the dynamic states and of the pose, and on success the step in `st` and the
/// rates at its end in `end_rates`.
#[allow(clippy::too_many_arguments)]
fn attempt<S: OdeSystem + ?Sized>(
    sys: &S,
    d: Dims,
    opt: &Options,
    s: &Start,
    mut h: f64,
    st: &mut DenseStep,
    work: &mut Work,
    stats: &mut Stats,
) -> Attempt {
    let (n, q, m) = (d.n, d.q, d.m);
    let (t, t_stop, y, f0) = (s.t, s.t_stop, &s.y, &s.f0);
    let mut last = false;
    if t + h >= t_stop - 1e-12 * t_stop.abs().max(1.0) {
        h = t_stop - t;
        last = true;
    }
    let Work { w, piv, end_rates } = work;
    if !factor_w(s.jac, m, h, w, piv) {
        return Attempt::Retry(h * 0.5);
    }
    let inv_h = 1.0 / h;
    let ks = stages(sys, d, s, h, w, piv, stats);
    let mut ynew = *y;
    for i in 0..m {
        let mut acc = 0.0;
        for j in 0..STAGES {
            acc += M[j] * ks[j][i];
        }
        ynew[q + i] = y[q + i] + acc;
    }
    let t_new = if last { t_stop } else { t + h };
    // the error estimate: the last stage's increment
    let err = worst_ratio((0..m).map(|i| {
        let sc = opt.atol + opt.rtol * y[q + i].abs().max(ynew[q + i].abs());
        ks[STAGES - 1][i].abs() / sc
    }));
    if !err.is_finite() {
        return Attempt::Retry(h * 0.25);
    }
    // from the embedded third-order solution's error, which scales as h^4 (below 6.5e-4 the
    // factor is over 5)
    let fac = step_factor(err, 4.0, 6.5e-4);
    if err > 1.0 {
        return Attempt::Retry(h * fac);
    }
    // the end rates, for the next step and the pose's rates there (at a breakpoint, just before
    // it: they belong to this segment)
    let at_breakpoint = last && t_stop < s.t_end;
    let t_rates = if at_breakpoint {
        just_before(t_new)
    } else {
        t_new
    };
    if d.reads_q {
        // the quadratures at the step's end by the trapezoidal rule over their rates at both
        // ends (the end rates then see the ground where the step ends; the kept value is the
        // Gauss quadrature's below)
        let mut g1 = [0.0; MAX_STATES];
        sys.quadrature_rates(t + h, &ynew[..n], &mut g1[..q]);
        for i in 0..q {
            ynew[i] = y[i] + 0.5 * h * (f0[i] + g1[i]);
        }
    }
    let mut f2 = [0.0; MAX_STATES];
    sys.rhs(t_rates, &ynew[..n], &mut f2[..n]);
    stats.rhs_evals += 1;
    // the pose: quadrature over the candidate step, with its error
    sys.quadrature_rates(t_rates, &ynew[..n], &mut f2[..q]);
    st.t0 = t;
    st.t1 = t_new;
    st.y0 = *y;
    st.f0 = *f0;
    st.y1 = ynew;
    st.f1 = f2;
    dense_slopes(st, d, &ks, inv_h);
    let (inc, qe) = pose_error(sys, st, opt);
    if !qe.is_finite() {
        return Attempt::Retry(h * 0.25);
    }
    // 3-point Gauss is of order 6: the error estimate scales as h^7 (below 2.6e-6 the factor is
    // over 5)
    let qfac = step_factor(qe, 7.0, 2.6e-6);
    if qe > 1.0 {
        return Attempt::Retry(h * qfac);
    }
    for i in 0..q {
        st.y1[i] = y[i] + inc[i];
    }
    *end_rates = f2;
    Attempt::Accepted {
        h,
        fac: fac.min(qfac),
        at_breakpoint,
    }
}

/// Integrate from `t0` to `t_end`, calling `on_step` after every accepted step.
/// Integration fails (with the state reached) when the step falls below `h_min` or the error
/// estimate stays non-finite.
pub fn integrate<S, E, F>(
    sys: &S,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    opt: &Options,
    mut on_step: F,
) -> Result<Stats, E>
where
    S: OdeSystem + ?Sized,
    F: FnMut(&DenseStep) -> Result<(), E>,
    E: From<StepFailure>,
{
    let n = sys.dim();
    let q = sys.quadrature_len();
    let d = Dims {
        n,
        q,
        m: n - q,
        timed: sys.time_dependent(),
        reads_q: q > 0 && sys.rates_read_quadratures(),
    };
    let mut st = DenseStep::at_start(sys, t0, y0);
    // the rates at the step's start (the step's own dense output keeps its interpolant's slopes)
    let mut rates = st.f1;
    let mut stats = Stats {
        rhs_evals: 1,
        ..Stats::default()
    };
    let mut h = opt.h_init.min(opt.h_max);
    let mut t = t0;
    let mut jac = [[0.0; MAX_STATES]; MAX_STATES];
    let mut tder = [0.0; MAX_STATES];
    let mut work = Work {
        w: [[0.0; MAX_STATES]; MAX_STATES],
        piv: [0usize; MAX_STATES],
        end_rates: [0.0; MAX_STATES],
    };
    while t < t_end {
        let y = st.y1;
        let f0 = rates;
        // Stop exactly at the end and at input breakpoints.
        let mut t_stop = t_end;
        if let Some(bp) = sys.next_breakpoint(t) {
            if bp < t_stop {
                t_stop = bp;
            }
        }
        jacobian(sys, d, t, &y, &f0, &mut jac, &mut tder, &mut stats);
        let start = Start {
            t,
            t_stop,
            t_end,
            y,
            f0,
            jac: &jac,
            tder: &tder,
        };
        let (h_used, fac, at_breakpoint) =
            accepted_step(sys, d, opt, &start, h, &mut st, &mut work, &mut stats)
                .map_err(|reason| StepFailure { t, y, reason })?;
        stats.steps += 1;
        rates = work.end_rates;
        on_step(&st)?;
        t = st.t1;
        h = (h_used * fac).min(opt.h_max);
        if at_breakpoint {
            // The next step starts from the rates just after the breakpoint (the input may
            // have jumped), afresh: the first step of a new integration, whatever the last
            // (perhaps shortened) step was. So a run that is stopped at an input's knots and
            // continued (a controller writing bytes each period, `Simulation::advance_to`)
            // takes the same steps, to the bit, as one run of the recorded schedule.
            sys.rhs(t, &st.y1[..n], &mut rates[..n]);
            sys.quadrature_rates(t, &st.y1[..n], &mut rates[..q]);
            stats.rhs_evals += 1;
            h = opt.h_init.min(opt.h_max);
        }
    }
    Ok(stats)
}

/// Attempt the step from `start` with `h`, shortening it until it is accepted: the step used,
/// the factor for the next and whether it ended at a breakpoint; or why the run must stop at the
/// step's start (the step budget spent, the step below its minimum).
#[allow(clippy::too_many_arguments)]
fn accepted_step<S: OdeSystem + ?Sized>(
    sys: &S,
    d: Dims,
    opt: &Options,
    start: &Start<'_>,
    mut h: f64,
    st: &mut DenseStep,
    work: &mut Work,
    stats: &mut Stats,
) -> Result<(f64, f64, bool), &'static str> {
    loop {
        if stats.steps + stats.rejected >= opt.max_steps {
            return Err("the step budget (`max_steps`) is spent: the model is too stiff here for the steps to grow; a larger K or stick band softens it");
        }
        if h < opt.h_min {
            return Err("step size fell below its minimum");
        }
        match attempt(sys, d, opt, start, h, st, work, stats) {
            Attempt::Retry(next) => {
                h = next;
                stats.rejected += 1;
            }
            Attempt::Accepted {
                h,
                fac,
                at_breakpoint,
            } => return Ok((h, fac, at_breakpoint)),
        }
    }
}
