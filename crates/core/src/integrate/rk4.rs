//! Classical fixed-step Runge-Kutta 4.

use super::{DenseStep, OdeSystem, Stats, StepFailure, MAX_STATES};

/// Consecutive steps whose state increments reverse direction (a step-to-step, period-2
/// oscillation) before the run is declared numerically unstable.
pub const PERIOD2_STEPS: u32 = 8;
/// Relative defect above which a checked step counts as unresolved.
pub const DEFECT_LIMIT: f64 = 0.5;
/// Relative defect below which a checked step counts as resolved (and clears the count).
pub const DEFECT_RESOLVED: f64 = 0.25;
/// Consecutive unresolved checks before the run is declared numerically unstable.
pub const UNSTABLE_CHECKS: u32 = 4;

fn full_rhs<S: OdeSystem + ?Sized>(sys: &S, t: f64, y: &[f64], dy: &mut [f64]) {
    let q = sys.quadrature_len();
    sys.rhs(t, y, dy);
    sys.quadrature_rates(t, y, &mut dy[..q]);
}

/// Integrate from `t0` to `t_end` with step `dt` (the last step is shortened to land on `t_end`),
/// calling `on_step` after every step. The step number `k` ends at `t0 + (k + 1) dt` computed by
/// multiplication, so step times do not drift.
///
/// A fixed step that is too large for a stiff system does not always blow up: with saturating
/// forces it can settle on a bounded, wrong answer (a spurious fixed point of the RK4 map where
/// the rates are far from zero), or on a bounded oscillation from one step to the next. So every
/// step is checked twice:
/// - the defect of its Hermite dense output at the midpoint, `f(t_m, y_h(t_m)) - y_h'(t_m)`,
///   relative to the mean rate; it is `O(h^3)` on a resolved step and of order 1 on an unresolved
///   one. [`UNSTABLE_CHECKS`] steps above [`DEFECT_LIMIT`], with no step below [`DEFECT_RESOLVED`]
///   between them, fail the run;
/// - the direction of its increment `y_{k+1} - y_k` of the dynamic states against the previous
///   one: [`PERIOD2_STEPS`] consecutive reversals (cosine below -0.5) of increments that are not
///   round-off fail the run. A resolved solution never turns back on itself every step, so this
///   catches the period-2 oscillation that the defect of single steps can miss (the defect of
///   alternate steps may be small).
pub fn integrate<S, E, F>(
    sys: &S,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    dt: f64,
    mut on_step: F,
) -> Result<Stats, E>
where
    S: OdeSystem + ?Sized,
    F: FnMut(&DenseStep) -> Result<(), E>,
    E: From<StepFailure>,
{
    let n = sys.dim();
    // every state through the stages (the pose too): no quadratures
    let mut st = DenseStep::holding(t0, y0, n, 0);
    full_rhs(sys, t0, &st.y1[..n], &mut st.f1[..n]);
    let mut stats = Stats {
        rhs_evals: 1,
        ..Stats::default()
    };
    let steps = libm::ceil((t_end - t0) / dt - 1e-9).max(0.0) as u64;
    let mut watch = Stability::default();
    let mut scratch = [[0.0; MAX_STATES]; 4];
    for k in 0..steps {
        st.t0 = st.t1;
        st.y0 = st.y1;
        st.f0 = st.f1;
        let t = st.t0;
        let t1 = if k + 1 == steps {
            t_end
        } else {
            t0 + (k + 1) as f64 * dt
        };
        step(sys, &mut st, t1, &mut scratch);
        stats.steps += 1;
        stats.rhs_evals += 4;
        stats.rhs_evals += 1;
        let [_, k2, _, tmp] = &mut scratch;
        if let Some(reason) = watch.check(sys, &st, tmp, k2) {
            return Err(StepFailure {
                t,
                y: st.y0,
                reason,
            }
            .into());
        }
        on_step(&st)?;
    }
    Ok(stats)
}

/// One classical RK4 step of every state from `st`'s start (`t0`, `y0`, its rates `f0`) to `t1`:
/// writes its end `t1`, `y1` and the rates there `f1`. `scratch` holds `k2, k3, k4` and the
/// stages' argument.
fn step<S: OdeSystem + ?Sized>(
    sys: &S,
    st: &mut DenseStep,
    t1: f64,
    scratch: &mut [[f64; MAX_STATES]; 4],
) {
    let n = sys.dim();
    let [k2, k3, k4, tmp] = scratch;
    let t = st.t0;
    let h = t1 - t;
    let y = &st.y0;
    let k1 = &st.f0;
    for i in 0..n {
        tmp[i] = y[i] + 0.5 * h * k1[i];
    }
    full_rhs(sys, t + 0.5 * h, &tmp[..n], &mut k2[..n]);
    for i in 0..n {
        tmp[i] = y[i] + 0.5 * h * k2[i];
    }
    full_rhs(sys, t + 0.5 * h, &tmp[..n], &mut k3[..n]);
    for i in 0..n {
        tmp[i] = y[i] + h * k3[i];
    }
    full_rhs(sys, t1, &tmp[..n], &mut k4[..n]);
    for i in 0..n {
        st.y1[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    st.t1 = t1;
    full_rhs(sys, t1, &st.y1[..n], &mut st.f1[..n]);
}

/// The two signs that the step is too large for the stiffness, watched step by step: the step's
/// defect (its interpolant no longer follows the rates) for [`UNSTABLE_CHECKS`] steps running, or
/// the dynamic states' increments reversing from one step to the next (a period-2 oscillation)
/// for [`PERIOD2_STEPS`] steps running.
#[derive(Default)]
struct Stability {
    unstable: u32,
    reversals: u32,
    prev_inc: [f64; MAX_STATES],
}

impl Stability {
    /// Take the step `st` into account; why the run must stop, if it must. `ym`, `fm` are
    /// scratch.
    fn check<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &S,
        st: &DenseStep,
        ym: &mut [f64; MAX_STATES],
        fm: &mut [f64; MAX_STATES],
    ) -> Option<&'static str> {
        let ratio = defect_ratio(sys, st, ym, fm);
        if ratio > DEFECT_LIMIT {
            self.unstable += 1;
        } else if ratio < DEFECT_RESOLVED {
            self.unstable = 0;
        }
        // period-2 check on the dynamic states' increments
        let (q, n) = (sys.quadrature_len(), sys.dim());
        let (mut dot, mut nn, mut np, mut scaled) = (0.0, 0.0, 0.0, 0.0);
        for i in q..n {
            let d = st.y1[i] - st.y0[i];
            dot += d * self.prev_inc[i];
            nn += d * d;
            np += self.prev_inc[i] * self.prev_inc[i];
            let s = d / (1e-3 + st.y1[i].abs());
            scaled += s * s;
            self.prev_inc[i] = d;
        }
        if scaled > 1e-16 && np > 0.0 && dot < -0.5 * crate::float::sqrt(nn * np) {
            self.reversals += 1;
        } else {
            self.reversals = 0;
        }
        if self.reversals >= PERIOD2_STEPS {
            Some("RK4 step too large for the stiffness here: the state oscillates from one step to the next")
        } else if self.unstable >= UNSTABLE_CHECKS {
            Some("RK4 step too large for the stiffness here: the steps no longer follow the rates")
        } else {
            None
        }
    }
}

/// `|f(t_m, y_h(t_m)) - y_h'(t_m)| / (mean |f| + 1e-6)` over the dynamic components, with `y_h`
/// the cubic Hermite interpolant of the step and `t_m` its midpoint.
fn defect_ratio<S: OdeSystem + ?Sized>(
    sys: &S,
    st: &DenseStep,
    ym: &mut [f64; MAX_STATES],
    fm: &mut [f64; MAX_STATES],
) -> f64 {
    let (n, q) = (st.n, sys.quadrature_len());
    let h = st.t1 - st.t0;
    for i in 0..n {
        ym[i] = 0.5 * (st.y0[i] + st.y1[i]) + 0.125 * h * (st.f0[i] - st.f1[i]);
    }
    sys.rhs(st.t0 + 0.5 * h, &ym[..n], &mut fm[..n]);
    let (mut d2, mut f2) = (0.0, 0.0);
    for i in q..n {
        let slope = 1.5 * (st.y1[i] - st.y0[i]) / h - 0.25 * (st.f0[i] + st.f1[i]);
        let d = fm[i] - slope;
        d2 += d * d;
        let f = 0.5 * (st.f0[i].abs() + st.f1[i].abs());
        f2 += f * f;
    }
    crate::float::sqrt(d2) / (crate::float::sqrt(f2) + 1e-6)
}
