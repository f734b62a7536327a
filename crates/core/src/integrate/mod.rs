//! Time integration: fixed-step RK4 and an adaptive L-stable Rosenbrock method, both with dense
//! output so that samples can fall anywhere inside a step.
//!
//! A system's state is split in two: the first [`OdeSystem::quadrature_len`] components are pure
//! quadratures (their rates depend on the other components only, like the global pose X, Y), the
//! rest are the dynamic states. RK4 integrates everything together; the Rosenbrock method integrates
//! the dynamic states and then the quadratures by 3-point Gauss-Legendre over its dense output, so
//! that a steady turn (constant body velocities) costs a few large steps yet traces exact circles.

// Index loops over several parallel state arrays read more plainly than zipped iterators here.
#![allow(clippy::needless_range_loop)]

pub mod rk4;
pub mod rosenbrock;

/// The largest state dimension the integrators handle (vehicle 6 + drives).
pub const MAX_STATES: usize = crate::lu::MAX_DIM;

/// A first-order ODE `y' = f(t, y)`.
pub trait OdeSystem {
    /// State dimension (at most [`MAX_STATES`]).
    fn dim(&self) -> usize;
    /// Number of leading quadrature components.
    fn quadrature_len(&self) -> usize;
    /// Rates of the dynamic components: fill `dy[q..dim]` (the rest is ignored).
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]);
    /// Rates of the quadrature components: fill `dq[..q]` from `y[q..]`.
    fn quadrature_rates(&self, t: f64, y: &[f64], dq: &mut [f64]);
    /// Whether `f` depends on `t` explicitly (inside a segment between breakpoints).
    fn time_dependent(&self) -> bool;
    /// The first input breakpoint after `t`, which the adaptive integrator steps onto exactly.
    fn next_breakpoint(&self, t: f64) -> Option<f64>;
    /// Whether no rate depends on component `i` (its Jacobian column is zero, so the implicit
    /// integrator need not difference it: the heading on level ground). False unless known.
    fn rates_ignore(&self, i: usize) -> bool {
        let _ = i;
        false
    }
}

/// Why integration stopped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepFailure {
    /// Time reached, in s.
    pub t: f64,
    /// The state there.
    pub y: [f64; MAX_STATES],
    /// What went wrong.
    pub reason: &'static str,
}

/// Work counters of one integration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Stats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (adaptive only).
    pub rejected: u64,
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
}

/// One accepted step with what is needed to evaluate the state anywhere inside it.
#[derive(Clone, Copy, Debug)]
pub struct DenseStep {
    /// Start time, in s.
    pub t0: f64,
    /// End time, in s.
    pub t1: f64,
    /// Dimension.
    pub n: usize,
    /// Leading components evaluated by quadrature (0: all by Hermite interpolation).
    pub quadrature: usize,
    /// State at `t0`.
    pub y0: [f64; MAX_STATES],
    /// Rates at `t0`.
    pub f0: [f64; MAX_STATES],
    /// State at `t1`.
    pub y1: [f64; MAX_STATES],
    /// Rates at `t1`.
    pub f1: [f64; MAX_STATES],
}

/// 2-point Gauss-Legendre nodes on [-1, 1] and their weights.
const GAUSS2: [(f64, f64); 2] = [
    (-0.577_350_269_189_625_8, 1.0),
    (0.577_350_269_189_625_8, 1.0),
];

/// 3-point Gauss-Legendre nodes on [-1, 1] and their weights.
const GAUSS3: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];

impl DenseStep {
    fn hermite(&self, t: f64, from: usize, out: &mut [f64]) {
        let h = self.t1 - self.t0;
        let s = if h > 0.0 { (t - self.t0) / h } else { 1.0 };
        let s2 = s * s;
        let s3 = s2 * s;
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        for i in from..self.n {
            out[i] =
                h00 * self.y0[i] + h10 * h * self.f0[i] + h01 * self.y1[i] + h11 * h * self.f1[i];
        }
    }

    /// The state at `t` (within `[t0, t1]`) into `out[..n]`; exactly `y1` at `t1`.
    pub fn eval<S: OdeSystem + ?Sized>(&self, sys: &S, t: f64, out: &mut [f64]) {
        if t >= self.t1 {
            out[..self.n].copy_from_slice(&self.y1[..self.n]);
            return;
        }
        let q = self.quadrature;
        self.hermite(t, q, out);
        if q > 0 {
            let acc = self.quadrature_increment(sys, t);
            for i in 0..q {
                out[i] = self.y0[i] + acc[i];
            }
        }
    }

    /// Integral of the quadrature rates from `t0` to `t` by 3-point Gauss over the dense output.
    pub fn quadrature_increment<S: OdeSystem + ?Sized>(
        &self,
        sys: &S,
        t: f64,
    ) -> [f64; MAX_STATES] {
        let mut acc = [0.0; MAX_STATES];
        self.gauss3_into(sys, self.t0, t, &mut acc);
        acc
    }

    /// Add the 3-point Gauss integral of the quadrature rates over `[a, b]` (inside the step) to `acc`.
    fn gauss3_into<S: OdeSystem + ?Sized>(&self, sys: &S, a: f64, b: f64, acc: &mut [f64]) {
        self.gauss_into(&GAUSS3, sys, a, b, acc);
    }

    /// The state at `t` into `out[..n]`, its quadratures continued from `from` (their values at
    /// `t_from`, inside this step, earlier than `t`). Over a span of at most a quarter of the
    /// step a 2-point Gauss rule is used (its error, `O(span^5)`, is then below 1/1000 of the
    /// 3-point rule's over the step, which the step's error control bounds); otherwise
    /// 3 points. Samples on a fine grid inside a long step cost two rate evaluations each.
    pub fn eval_continued<S: OdeSystem + ?Sized>(
        &self,
        sys: &S,
        t_from: f64,
        from: &[f64],
        t: f64,
        out: &mut [f64],
    ) {
        if t >= self.t1 {
            out[..self.n].copy_from_slice(&self.y1[..self.n]);
            return;
        }
        let q = self.quadrature;
        self.hermite(t, q, out);
        if q > 0 {
            let mut acc = [0.0; MAX_STATES];
            if 4.0 * (t - t_from) <= self.t1 - self.t0 {
                self.gauss_into(&GAUSS2, sys, t_from, t, &mut acc);
            } else {
                self.gauss_into(&GAUSS3, sys, t_from, t, &mut acc);
            }
            for i in 0..q {
                out[i] = from[i] + acc[i];
            }
        }
    }

    fn gauss_into<S: OdeSystem + ?Sized>(
        &self,
        rule: &[(f64, f64)],
        sys: &S,
        a: f64,
        b: f64,
        acc: &mut [f64],
    ) {
        let q = self.quadrature;
        let half = 0.5 * (b - a);
        let mid = a + half;
        let mut yi = [0.0; MAX_STATES];
        let mut dq = [0.0; MAX_STATES];
        for &(x, wgt) in rule {
            let tau = mid + half * x;
            self.hermite(tau, q, &mut yi);
            sys.quadrature_rates(tau, &yi[..self.n], &mut dq[..q]);
            for i in 0..q {
                acc[i] += wgt * half * dq[i];
            }
        }
    }

    /// The quadrature increment over the whole step by composite 3-point Gauss on its two halves,
    /// and an estimate of the error of the plain 3-point rule over the whole step (the difference
    /// of the two). The composite value is at least as accurate as the estimate says (its own error
    /// is about 1/64 of it for a smooth integrand), so the estimate bounds the error of the value
    /// kept and of any sample inside the step (evaluated by [`DenseStep::eval`] over a shorter span).
    pub fn quadrature_with_error<S: OdeSystem + ?Sized>(
        &self,
        sys: &S,
    ) -> ([f64; MAX_STATES], [f64; MAX_STATES]) {
        let mid = 0.5 * (self.t0 + self.t1);
        let mut whole = [0.0; MAX_STATES];
        self.gauss3_into(sys, self.t0, self.t1, &mut whole);
        let mut halves = [0.0; MAX_STATES];
        self.gauss3_into(sys, self.t0, mid, &mut halves);
        self.gauss3_into(sys, mid, self.t1, &mut halves);
        let mut err = [0.0; MAX_STATES];
        for i in 0..self.quadrature {
            err[i] = halves[i] - whole[i];
        }
        (halves, err)
    }
}

/// The largest float below `t` (for `t > 0`): where an input jumps at a breakpoint, the step that
/// ends there evaluates its end rates just before it (the segment's own input, its left limit).
pub fn just_before(t: f64) -> f64 {
    if t > 0.0 && t.is_finite() {
        f64::from_bits(t.to_bits() - 1)
    } else if t < 0.0 && t.is_finite() {
        f64::from_bits(t.to_bits() + 1)
    } else {
        t
    }
}
