//! Dense output of one accepted step: the dynamic states by a cubic given by its values and end
//! slopes (the rates for RK4, the continuous extension's slopes for RODAS4: see
//! [`DenseStep::f0`]), the quadratures (the pose) by integrating their rates' interpolant over
//! the step's nodes ([`super::step_nodes`]), so that samples can fall anywhere inside a step.

// Index loops over several parallel state arrays read more plainly than zipped iterators here.
#![allow(clippy::needless_range_loop)]

use super::step_nodes::{integral_at, integral_coefficients, NODES};
use super::{OdeSystem, MAX_STATES};

/// The most quadratures whose rates a [`DenseStep`] keeps at its nodes (more: samples by 3-point
/// Gauss from the step's start).
pub const MAX_NODE_QUADRATURES: usize = 4;

/// The quadrature rates at a step's nodes, `[quadrature][node]` in
/// [`super::step_nodes::NODE_Z`]'s order.
pub type NodeRates = [[f64; NODES]; MAX_NODE_QUADRATURES];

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
    /// The interpolant's slopes at `t0`: the rates for RK4; for the adaptive method the dynamic
    /// states' are its continuous extension's (a stiff state's rate would bend a Hermite cubic by
    /// `|lambda| h` times its distance from equilibrium), the quadratures' their rates.
    pub f0: [f64; MAX_STATES],
    /// State at `t1`.
    pub y1: [f64; MAX_STATES],
    /// The interpolant's slopes at `t1` (as [`DenseStep::f0`]).
    pub f1: [f64; MAX_STATES],
    /// The quadrature rates at the step's nodes, recorded by
    /// [`DenseStep::quadrature_with_error`] (None: [`DenseStep::sampler`] evaluates them).
    pub node_rates: Option<NodeRates>,
}

/// Samples inside one step ([`DenseStep::sampler`], [`DenseStep::sample`]): the integrated
/// interpolant of each quadrature's rates.
#[derive(Clone, Copy, Debug)]
pub struct Sampler {
    /// `Q`'s coefficients for each quadrature ([`super::step_nodes::integral_coefficients`]).
    coefficients: NodeRates,
    /// `Q(-1)`, where the step starts.
    start: [f64; MAX_NODE_QUADRATURES],
}

/// 3-point Gauss-Legendre nodes on [-1, 1] and their weights.
const GAUSS3: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];

/// The cubic Hermite basis at `s` in [0, 1]: `[h00, h10, h01, h11]`, the weights of `y0`,
/// `h f0`, `y1` and `h f1`.
fn hermite_basis(s: f64) -> [f64; 4] {
    let s2 = s * s;
    let s3 = s2 * s;
    [
        2.0 * s3 - 3.0 * s2 + 1.0,
        s3 - 2.0 * s2 + s,
        -2.0 * s3 + 3.0 * s2,
        s3 - s2,
    ]
}

impl DenseStep {
    /// The zero-length step at `(t0, y0)` of `n` states, the first `quadrature` of them
    /// quadratures, with no rates yet.
    pub(crate) fn holding(t0: f64, y0: &[f64], n: usize, quadrature: usize) -> Self {
        let mut st = DenseStep {
            t0,
            t1: t0,
            n,
            quadrature,
            y0: [0.0; MAX_STATES],
            f0: [0.0; MAX_STATES],
            y1: [0.0; MAX_STATES],
            f1: [0.0; MAX_STATES],
            node_rates: None,
        };
        st.y1[..n].copy_from_slice(&y0[..n]);
        st
    }

    /// The zero-length step at the start `(t0, y0)` of an integration of `sys`, its end rates
    /// evaluated (the dynamic states' and the quadratures').
    pub(crate) fn at_start<S: OdeSystem + ?Sized>(sys: &S, t0: f64, y0: &[f64]) -> Self {
        let (n, q) = (sys.dim(), sys.quadrature_len());
        let mut st = Self::holding(t0, y0, n, q);
        sys.rhs(t0, &st.y1[..n], &mut st.f1[..n]);
        sys.quadrature_rates(t0, &st.y1[..n], &mut st.f1[..q]);
        st
    }

    /// The Hermite interpolant of components `range` at `t` into `out[range]`.
    fn hermite_of(&self, t: f64, range: core::ops::Range<usize>, out: &mut [f64]) {
        let h = self.t1 - self.t0;
        let s = if h > 0.0 { (t - self.t0) / h } else { 1.0 };
        self.hermite_at(s, range, out);
    }

    /// [`DenseStep::hermite_of`] at the step's fraction `s = (t - t0) / h`.
    fn hermite_at(&self, s: f64, range: core::ops::Range<usize>, out: &mut [f64]) {
        let h = self.t1 - self.t0;
        let [h00, h10, h01, h11] = hermite_basis(s);
        for i in range {
            out[i] =
                h00 * self.y0[i] + h10 * h * self.f0[i] + h01 * self.y1[i] + h11 * h * self.f1[i];
        }
    }

    /// Start sampling inside this step: the quadrature rates' interpolant integrated once, from
    /// the rates recorded at the nodes (or evaluated now, for a step that has none).
    pub fn sampler<S: OdeSystem + ?Sized>(&self, sys: &S) -> Sampler {
        let q = self.quadrature;
        let mut cur = Sampler {
            coefficients: [[0.0; NODES]; MAX_NODE_QUADRATURES],
            start: [0.0; MAX_NODE_QUADRATURES],
        };
        if q == 0 || q > MAX_NODE_QUADRATURES {
            return cur;
        }
        let rates = match self.node_rates {
            Some(r) => r,
            None => {
                let mut sums = [0.0; MAX_STATES];
                self.node_rates_of(sys, &mut sums, &mut [0.0; MAX_STATES])
            }
        };
        for i in 0..q {
            cur.coefficients[i] = integral_coefficients(&rates[i]);
            cur.start[i] = integral_at(&cur.coefficients[i], -1.0);
        }
        cur
    }

    /// The state at `t` (inside the step) into `out[..n]`: the dynamic states by the Hermite
    /// interpolant, each quadrature by `q0 + h/2 (Q(z) - Q(-1))`, `z = 2 (t - t0) / h - 1`,
    /// `Q` the integral of the degree-10 polynomial through its rates at the step's eleven nodes
    /// ([`super::step_nodes`]). For rates as smooth as a turning vehicle's pose rates that
    /// polynomial is far more accurate than the 3-point Gauss rule whose error the step's
    /// control bounds (a unit test: within 1e-2 of the step's estimate, 4.3e-4 seen, for turns of
    /// up to 9 rad a step). More quadratures than a step keeps ([`MAX_NODE_QUADRATURES`]): 3-point
    /// Gauss from the step's start. At `t1` the sample is the step's end state.
    pub fn sample<S: OdeSystem + ?Sized>(&self, sys: &S, cur: &Sampler, t: f64, out: &mut [f64]) {
        let q = self.quadrature;
        let h = self.t1 - self.t0;
        if t >= self.t1 || h <= 0.0 {
            out[..self.n].copy_from_slice(&self.y1[..self.n]);
            return;
        }
        let s = (t - self.t0) / h;
        self.hermite_at(s, q..self.n, out);
        if q <= MAX_NODE_QUADRATURES {
            let z = 2.0 * s - 1.0;
            for i in 0..q {
                out[i] =
                    self.y0[i] + 0.5 * h * (integral_at(&cur.coefficients[i], z) - cur.start[i]);
            }
        } else {
            let mut acc = [0.0; MAX_STATES];
            self.gauss3_into(sys, self.t0, t, &mut acc);
            for i in 0..q {
                out[i] = self.y0[i] + acc[i];
            }
        }
    }

    /// Add the 3-point Gauss integral of the quadrature rates over `[a, b]` (inside the step) to
    /// `acc`; the rates at the three nodes into `at[node][quadrature]`.
    fn gauss3_rates_into<S: OdeSystem + ?Sized>(
        &self,
        sys: &S,
        a: f64,
        b: f64,
        acc: &mut [f64],
        at: &mut [[f64; MAX_STATES]; 3],
    ) {
        let q = self.quadrature;
        let half = 0.5 * (b - a);
        let mid = a + half;
        let mut yi = [0.0; MAX_STATES];
        for (k, &(x, wgt)) in GAUSS3.iter().enumerate() {
            let tau = mid + half * x;
            self.hermite_of(tau, sys.quadrature_inputs(), &mut yi);
            let dq = &mut at[k];
            sys.quadrature_rates(tau, &yi[..self.n], &mut dq[..q]);
            for i in 0..q {
                acc[i] += wgt * half * dq[i];
            }
        }
    }

    /// Add the 3-point Gauss integral of the quadrature rates over `[a, b]` (inside the step) to `acc`.
    fn gauss3_into<S: OdeSystem + ?Sized>(&self, sys: &S, a: f64, b: f64, acc: &mut [f64]) {
        self.gauss3_rates_into(sys, a, b, acc, &mut [[0.0; MAX_STATES]; 3]);
    }

    /// 3-point Gauss over the whole step into `whole` and over its two halves into `halves`,
    /// and the quadrature rates at the step's nodes (the ends' from [`DenseStep::f0`] and
    /// [`DenseStep::f1`]).
    fn node_rates_of<S: OdeSystem + ?Sized>(
        &self,
        sys: &S,
        halves: &mut [f64; MAX_STATES],
        whole: &mut [f64; MAX_STATES],
    ) -> NodeRates {
        let mid = 0.5 * (self.t0 + self.t1);
        let mut at = [[[0.0; MAX_STATES]; 3]; 3];
        self.gauss3_rates_into(sys, self.t0, self.t1, whole, &mut at[0]);
        self.gauss3_rates_into(sys, self.t0, mid, halves, &mut at[1]);
        self.gauss3_rates_into(sys, mid, self.t1, halves, &mut at[2]);
        let mut rates = [[0.0; NODES]; MAX_NODE_QUADRATURES];
        for i in 0..self.quadrature.min(MAX_NODE_QUADRATURES) {
            let r = &mut rates[i];
            r[0] = self.f0[i];
            for (piece, nodes) in at.iter().enumerate() {
                for (k, node) in nodes.iter().enumerate() {
                    r[1 + 3 * piece + k] = node[i];
                }
            }
            r[NODES - 1] = self.f1[i];
        }
        rates
    }

    /// The quadrature increment over the whole step by composite 3-point Gauss on its two halves,
    /// and an estimate of the error of the plain 3-point rule over the whole step (the difference
    /// of the two). The composite value is at least as accurate as the estimate says (its own error
    /// is about 1/64 of it for a smooth integrand), so the estimate bounds the error of the value
    /// kept and of any sample inside the step ([`DenseStep::sample`]). The rates at the nodes are
    /// kept for the samples ([`DenseStep::node_rates`]).
    pub fn quadrature_with_error<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &S,
    ) -> ([f64; MAX_STATES], [f64; MAX_STATES]) {
        let mut whole = [0.0; MAX_STATES];
        let mut halves = [0.0; MAX_STATES];
        let rates = self.node_rates_of(sys, &mut halves, &mut whole);
        self.node_rates = (self.quadrature <= MAX_NODE_QUADRATURES).then_some(rates);
        let mut err = [0.0; MAX_STATES];
        for i in 0..self.quadrature {
            err[i] = halves[i] - whole[i];
        }
        (halves, err)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pose of a body turning at `omega` (rad/s) with decaying speeds: `[X, Y, psi, u, v]`.
    struct Turn {
        omega: f64,
    }

    impl OdeSystem for Turn {
        fn dim(&self) -> usize {
            5
        }
        fn quadrature_len(&self) -> usize {
            2
        }
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[2] = self.omega * (1.0 + 0.2 * y[3]);
            dy[3] = -0.3 * y[3] + 0.1;
            dy[4] = -0.5 * y[4] + 0.05;
        }
        fn quadrature_rates(&self, _t: f64, y: &[f64], dq: &mut [f64]) {
            let (s, c) = libm::sincos(y[2]);
            dq[0] = y[3] * c - y[4] * s;
            dq[1] = y[3] * s + y[4] * c;
        }
        fn time_dependent(&self) -> bool {
            false
        }
        fn next_breakpoint(&self, _t: f64) -> Option<f64> {
            None
        }
    }

    fn step(sys: &Turn, h: f64) -> DenseStep {
        let mut st = DenseStep {
            t0: 2.0,
            t1: 2.0 + h,
            n: 5,
            quadrature: 2,
            y0: [0.0; MAX_STATES],
            f0: [0.0; MAX_STATES],
            y1: [0.0; MAX_STATES],
            f1: [0.0; MAX_STATES],
            node_rates: None,
        };
        st.y0[..5].copy_from_slice(&[1.0, -2.0, 0.7, 0.8, 0.05]);
        // any end state will do: the samples integrate the step's own interpolant
        st.y1[..5].copy_from_slice(&[0.0, 0.0, 0.7 + sys.omega * h * 1.15, 0.75, 0.06]);
        sys.rhs(st.t0, &st.y0[..5], &mut st.f0[..5]);
        sys.rhs(st.t1, &st.y1[..5], &mut st.f1[..5]);
        // the quadratures' slopes are their rates
        sys.quadrature_rates(st.t0, &st.y0[..5], &mut st.f0[..2]);
        sys.quadrature_rates(st.t1, &st.y1[..5], &mut st.f1[..2]);
        st
    }

    /// The quadratures at `t` by composite 3-point Gauss over 4000 pieces of the interpolant.
    fn reference(st: &DenseStep, sys: &Turn, t: f64) -> [f64; 2] {
        let mut acc = [0.0; MAX_STATES];
        let n = 4000;
        for k in 0..n {
            let a = st.t0 + (t - st.t0) * k as f64 / n as f64;
            let b = st.t0 + (t - st.t0) * (k + 1) as f64 / n as f64;
            st.gauss3_into(sys, a, b, &mut acc);
        }
        [st.y0[0] + acc[0], st.y0[1] + acc[1]]
    }

    #[test]
    fn samples_are_within_the_steps_own_error_estimate() {
        for (omega, h) in [
            (0.5, 0.2),
            (0.5, 1.0),
            (3.0, 0.3),
            (3.0, 1.0),
            (8.0, 0.1),
            (8.0, 1.0),
        ] {
            let sys = Turn { omega };
            let unrecorded = step(&sys, h);
            let mut st = unrecorded;
            let (_, est) = st.quadrature_with_error(&sys);
            assert!(st.node_rates.is_some() && unrecorded.node_rates.is_none());
            let bound = est[0].abs().max(est[1].abs());
            let cur = st.sampler(&sys);
            // a step without recorded rates evaluates them: the same samples
            let cur_unrecorded = unrecorded.sampler(&sys);
            let mut worst: f64 = 0.0;
            for k in 0..=200 {
                let t = st.t0 + h * k as f64 / 200.0;
                let mut out = [0.0; MAX_STATES];
                st.sample(&sys, &cur, t, &mut out);
                let mut again = [0.0; MAX_STATES];
                unrecorded.sample(&sys, &cur_unrecorded, t, &mut again);
                assert_eq!(out, again);
                if k == 200 {
                    // at the step's end the sample is the step's end state
                    assert_eq!(&out[..5], &st.y1[..5]);
                    continue;
                }
                let want = reference(&st, &sys, t);
                worst = worst
                    .max((out[0] - want[0]).abs())
                    .max((out[1] - want[1]).abs());
                // the dynamic states are the interpolant's
                let mut y = [0.0; MAX_STATES];
                st.hermite_of(t, 2..5, &mut y);
                assert_eq!(&out[2..5], &y[2..5]);
            }
            // (the rates' polynomial is far more accurate than the 3-point rule whose error
            // the estimate bounds: at most 4.3e-4 of it, 9 rad in a step, where a jet rule over
            // the end rates gives 0.02)
            assert!(
                worst <= 1e-2 * bound + 1e-14,
                "omega {omega}, h {h}: {worst:e} against the step's estimate {bound:e}"
            );
        }
    }

    #[test]
    fn with_more_quadratures_than_a_step_keeps_samples_take_gauss_from_the_start() {
        let sys = Turn { omega: 3.0 };
        let mut st = step(&sys, 0.3);
        st.quadrature_with_error(&sys);
        let cur = st.sampler(&sys);
        let mut many = st;
        many.quadrature = MAX_NODE_QUADRATURES + 1;
        let wide = many.sampler(&sys);
        let t = st.t0 + 0.1;
        let (mut a, mut b) = ([0.0; MAX_STATES], [0.0; MAX_STATES]);
        st.sample(&sys, &cur, t, &mut a);
        // (the Turn's rates fill two quadratures; the rest stay at their start)
        many.sample(&sys, &wide, t, &mut b);
        let want = reference(&st, &sys, t);
        for i in 0..2 {
            assert!((a[i] - want[i]).abs() < 1e-12, "{} {}", a[i], want[i]);
            assert!((b[i] - want[i]).abs() < 1e-6, "{} {}", b[i], want[i]);
        }
    }
}
