//! Dense output of one accepted step: the dynamic states by a cubic given by its values and end
//! slopes (the rates for RK4, the continuous extension's slopes for RODAS4: see
//! [`DenseStep::f0`]), the quadratures (the pose) by integrating their rates over that cubic, so
//! that samples can fall anywhere inside a step.

// Index loops over several parallel state arrays read more plainly than zipped iterators here.
#![allow(clippy::needless_range_loop)]

use super::{OdeSystem, MAX_STATES};

/// The most quadratures whose jet a [`Sampler`] carries (more: samples by 3-point Gauss).
pub const MAX_JET: usize = 4;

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
}

/// The quadrature rates and their first two derivatives, `g[i] = [g_i, g_i', g_i'']`.
type QuadratureJet = [[f64; 3]; MAX_JET];

/// Derivatives of the interpolant at one instant (`y'`, `y''`) and the quadrature rates' jet
/// there: scratch space of a [`Sampler`].
#[derive(Clone, Copy, Debug)]
struct Slopes {
    dy: [f64; MAX_STATES],
    ddy: [f64; MAX_STATES],
    g: QuadratureJet,
}

/// Samples inside one step, each continuing the quadratures from the last
/// ([`DenseStep::sampler`], [`DenseStep::sample`]).
#[derive(Clone, Copy, Debug)]
pub struct Sampler {
    /// Time of the last sample (the step's start at first), in s.
    t: f64,
    /// The quadratures there.
    q: [f64; MAX_STATES],
    /// The quadrature rates' jet there.
    g: QuadratureJet,
    /// Whether the system provides the jet ([`OdeSystem::quadrature_jet`]).
    has_jet: bool,
    work: Slopes,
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
    fn hermite(&self, t: f64, from: usize, out: &mut [f64]) {
        self.hermite_of(t, from..self.n, out);
    }

    /// The Hermite interpolant of components `range` at `t` into `out[range]`.
    fn hermite_of(&self, t: f64, range: core::ops::Range<usize>, out: &mut [f64]) {
        let h = self.t1 - self.t0;
        let s = if h > 0.0 { (t - self.t0) / h } else { 1.0 };
        let [h00, h10, h01, h11] = hermite_basis(s);
        for i in range {
            out[i] =
                h00 * self.y0[i] + h10 * h * self.f0[i] + h01 * self.y1[i] + h11 * h * self.f1[i];
        }
    }

    /// The Hermite interpolant of the dynamic components at `t` into `y[q..n]`, its first two
    /// derivatives (`y' = 6 s (s - 1) (y0 - y1) / h + (3 s^2 - 4 s + 1) f0 + (3 s^2 - 2 s) f1`,
    /// `y'' = (12 s - 6) (y0 - y1) / h^2 + ((6 s - 4) f0 + (6 s - 2) f1) / h`, `s = (t - t0) / h`)
    /// and the quadrature rates' jet there into `jet`. False when the system does not provide
    /// the jet.
    fn jet_at<S: OdeSystem + ?Sized>(
        &self,
        sys: &S,
        t: f64,
        y: &mut [f64],
        work: &mut Slopes,
    ) -> bool {
        let q = self.quadrature;
        let h = self.t1 - self.t0;
        if h <= 0.0 {
            self.hermite(t, q, y);
            return false;
        }
        let s = (t - self.t0) / h;
        // the value's basis as in `hermite` (the same bits), its derivatives' beside it
        let [h00, h10, h01, h11] = hermite_basis(s);
        // (by the reciprocal of h: one division a sample instead of four)
        let inv_h = 1.0 / h;
        let (a1, b1, c1) = (
            6.0 * s * (s - 1.0) * inv_h,
            (3.0 * s - 4.0) * s + 1.0,
            (3.0 * s - 2.0) * s,
        );
        let (a2, b2, c2) = (
            (12.0 * s - 6.0) * (inv_h * inv_h),
            (6.0 * s - 4.0) * inv_h,
            (6.0 * s - 2.0) * inv_h,
        );
        for i in q..self.n {
            let (y0, f0, y1, f1) = (self.y0[i], self.f0[i], self.y1[i], self.f1[i]);
            y[i] = h00 * y0 + h10 * h * f0 + h01 * y1 + h11 * h * f1;
        }
        // the derivatives of what the quadrature rates read only
        for i in sys.quadrature_inputs() {
            let (y0, f0, y1, f1) = (self.y0[i], self.f0[i], self.y1[i], self.f1[i]);
            let d = y0 - y1;
            work.dy[i] = a1 * d + b1 * f0 + c1 * f1;
            work.ddy[i] = a2 * d + b2 * f0 + c2 * f1;
        }
        let n = self.n;
        sys.quadrature_jet(t, &y[..n], &work.dy[..n], &work.ddy[..n], &mut work.g[..q])
    }

    /// Start sampling inside this step: the cursor at `t0`.
    pub fn sampler<S: OdeSystem + ?Sized>(&self, sys: &S) -> Sampler {
        let mut cur = Sampler {
            t: self.t0,
            q: self.y0,
            g: [[0.0; 3]; MAX_JET],
            has_jet: false,
            work: Slopes {
                dy: [0.0; MAX_STATES],
                ddy: [0.0; MAX_STATES],
                g: [[0.0; 3]; MAX_JET],
            },
        };
        let q = self.quadrature;
        if q > 0 && q <= MAX_JET {
            let mut y = [0.0; MAX_STATES];
            cur.has_jet = self.jet_at(sys, self.t0, &mut y, &mut cur.work);
            cur.g = cur.work.g;
        }
        cur
    }

    /// The state at `t` (inside the step, not before the cursor's time) into `out[..n]`, its
    /// quadratures continued from the cursor's last sample, which moves to `t`.
    ///
    /// Over a span `d = t - t_a` of at most half the step, with the quadrature rates' jet
    /// (`g, g', g''`) at both ends, the two-point Hermite (Obreshkov) rule
    /// `int g = d/2 (g_a + g_b) + d^2/10 (g'_a - g'_b) + d^3/120 (g''_a + g''_b)`, whose error
    /// `d^7 g^(6) / 100800`, summed over the spans of a step, is at most
    /// `(1/2)^6 2016000 / 100800 = 0.31` times the 3-point Gauss rule's over the whole step
    /// (`h^7 g^(6) / 2016000`, which the step's error control bounds). One evaluation of the jet
    /// a sample, shared with the next. Longer spans (and systems without the jet) use 3-point
    /// Gauss over the span.
    pub fn sample<S: OdeSystem + ?Sized>(
        &self,
        sys: &S,
        cur: &mut Sampler,
        t: f64,
        out: &mut [f64],
    ) {
        let q = self.quadrature;
        if t >= self.t1 {
            out[..self.n].copy_from_slice(&self.y1[..self.n]);
            cur.t = self.t1;
            cur.q[..q].copy_from_slice(&self.y1[..q]);
            return;
        }
        if q == 0 {
            self.hermite(t, 0, out);
            cur.t = t;
            return;
        }
        let d = t - cur.t;
        let has_jet = cur.has_jet && self.jet_at(sys, t, out, &mut cur.work);
        if has_jet && 2.0 * d <= self.t1 - self.t0 {
            let (c1, c2, c3) = (0.5 * d, d * d * 0.1, d * d * d * (1.0 / 120.0));
            for i in 0..q.min(MAX_JET) {
                let (a, b) = (cur.g[i], cur.work.g[i]);
                out[i] = cur.q[i] + (c1 * (a[0] + b[0]) + c2 * (a[1] - b[1]) + c3 * (a[2] + b[2]));
                cur.q[i] = out[i];
            }
        } else {
            if !cur.has_jet {
                self.hermite(t, q, out);
            }
            let mut acc = [0.0; MAX_STATES];
            self.gauss3_into(sys, cur.t, t, &mut acc);
            for i in 0..q {
                out[i] = cur.q[i] + acc[i];
                cur.q[i] = out[i];
            }
        }
        cur.t = t;
        cur.g = cur.work.g;
        cur.has_jet = has_jet;
    }

    /// Add the 3-point Gauss integral of the quadrature rates over `[a, b]` (inside the step) to `acc`.
    fn gauss3_into<S: OdeSystem + ?Sized>(&self, sys: &S, a: f64, b: f64, acc: &mut [f64]) {
        let q = self.quadrature;
        let half = 0.5 * (b - a);
        let mid = a + half;
        let mut yi = [0.0; MAX_STATES];
        let mut dq = [0.0; MAX_STATES];
        for &(x, wgt) in &GAUSS3 {
            let tau = mid + half * x;
            self.hermite_of(tau, sys.quadrature_inputs(), &mut yi);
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
    /// kept and of any sample inside the step ([`DenseStep::sample`]).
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
        fn quadrature_jet(
            &self,
            _t: f64,
            y: &[f64],
            dy: &[f64],
            ddy: &[f64],
            g: &mut [[f64; 3]],
        ) -> bool {
            // the vehicle's formulas with psi = y[2], u = y[3], v = y[4]
            let [gx, gy] = crate::dynamics::pose_jet(
                y[2],
                y[3],
                y[4],
                [dy[2], dy[3], dy[4]],
                [ddy[2], ddy[3], ddy[4]],
            );
            g[0] = gx;
            g[1] = gy;
            true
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
        };
        st.y0[..5].copy_from_slice(&[1.0, -2.0, 0.7, 0.8, 0.05]);
        // any end state will do: the samples integrate the step's own interpolant
        st.y1[..5].copy_from_slice(&[0.0, 0.0, 0.7 + sys.omega * h * 1.15, 0.75, 0.06]);
        sys.rhs(st.t0, &st.y0[..5], &mut st.f0[..5]);
        sys.rhs(st.t1, &st.y1[..5], &mut st.f1[..5]);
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
        for (omega, h) in [(0.5, 0.2), (0.5, 1.0), (3.0, 0.3), (3.0, 1.0), (8.0, 0.1)] {
            let sys = Turn { omega };
            let st = step(&sys, h);
            let (_, est) = st.quadrature_with_error(&sys);
            let bound = est[0].abs().max(est[1].abs());
            // spans of a half, a third, a tenth, a hundredth of the step; 0.8 of it (3-point
            // Gauss, then the jet continued from there)
            for times in [
                &[0.5][..],
                &[1.0 / 3.0, 2.0 / 3.0],
                &[0.8, 0.9],
                &[0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9],
                &(1..100)
                    .map(|k| k as f64 / 100.0)
                    .collect::<alloc::vec::Vec<_>>()[..],
            ] {
                let samples = times.len();
                let mut cur = st.sampler(&sys);
                let mut worst: f64 = 0.0;
                for &f in times {
                    let t = st.t0 + h * f;
                    let mut out = [0.0; MAX_STATES];
                    st.sample(&sys, &mut cur, t, &mut out);
                    let want = reference(&st, &sys, t);
                    worst = worst
                        .max((out[0] - want[0]).abs())
                        .max((out[1] - want[1]).abs());
                    // the dynamic states are the interpolant's
                    let mut y = [0.0; MAX_STATES];
                    st.hermite(t, 2, &mut y);
                    assert_eq!(&out[2..5], &y[2..5]);
                }
                // (0.31: the rule's bound for spans of half the step, docs of `sample`; seen:
                // at most 0.02 of the estimate)
                assert!(
                    worst <= 0.31 * bound + 1e-15,
                    "omega {omega}, h {h}, {samples} samples: {worst:e} against the step's estimate {bound:e}"
                );
            }
            // at the step's end the sample is the step's end state
            let mut cur = st.sampler(&sys);
            let mut out = [0.0; MAX_STATES];
            st.sample(&sys, &mut cur, st.t1, &mut out);
            assert_eq!(&out[..5], &st.y1[..5]);
        }
    }
}
