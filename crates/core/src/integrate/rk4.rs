//! Classical fixed-step Runge-Kutta 4.

use super::{DenseStep, OdeSystem, Stats, MAX_STATES};

fn full_rhs<S: OdeSystem + ?Sized>(sys: &S, t: f64, y: &[f64], dy: &mut [f64]) {
    let q = sys.quadrature_len();
    sys.rhs(t, y, dy);
    sys.quadrature_rates(t, y, &mut dy[..q]);
}

/// Integrate from `t0` to `t_end` with step `dt` (the last step is shortened to land on `t_end`),
/// calling `on_step` after every step. The step number `k` ends at `t0 + (k + 1) dt` computed by
/// multiplication, so step times do not drift.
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
{
    let n = sys.dim();
    let mut st = DenseStep {
        t0,
        t1: t0,
        n,
        quadrature: 0,
        y0: [0.0; MAX_STATES],
        f0: [0.0; MAX_STATES],
        y1: [0.0; MAX_STATES],
        f1: [0.0; MAX_STATES],
    };
    st.y1[..n].copy_from_slice(&y0[..n]);
    full_rhs(sys, t0, &st.y1[..n], &mut st.f1[..n]);
    let mut stats = Stats {
        rhs_evals: 1,
        ..Stats::default()
    };
    let steps = libm::ceil((t_end - t0) / dt - 1e-9).max(0.0) as u64;
    let (mut k2, mut k3, mut k4, mut tmp) = ([0.0; MAX_STATES], [0.0; MAX_STATES], [0.0; MAX_STATES], [0.0; MAX_STATES]);
    for k in 0..steps {
        st.t0 = st.t1;
        st.y0 = st.y1;
        st.f0 = st.f1;
        let t = st.t0;
        let t1 = if k + 1 == steps { t_end } else { t0 + (k + 1) as f64 * dt };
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
        stats.steps += 1;
        stats.rhs_evals += 4;
        on_step(&st)?;
    }
    Ok(stats)
}
