//! Time integration: fixed-step RK4 and an adaptive L-stable Rosenbrock method, both with dense
//! output so that samples can fall anywhere inside a step.
//!
//! A system's state is split in two: the first [`OdeSystem::quadrature_len`] components are pure
//! quadratures (their rates depend on the other components only, like the global pose X, Y), the
//! rest are the dynamic states. RK4 integrates everything together; the Rosenbrock method integrates
//! the dynamic states and then the quadratures by 3-point Gauss-Legendre over its dense output, so
//! that a steady turn (constant body velocities) costs a few large steps yet traces exact circles;
//! samples between its steps integrate the interpolant of the rates at the step's nodes
//! ([`dense`], [`step_nodes`]).

// Index loops over several parallel state arrays read more plainly than zipped iterators here.
#![allow(clippy::needless_range_loop)]

pub mod dense;
pub mod rk4;
mod rodas4;
pub mod rosenbrock;
pub mod step_nodes;

pub use dense::{DenseStep, Sampler};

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
    /// Rates of the quadrature components: fill `dq[..q]` from `y`'s [`OdeSystem::quadrature_inputs`].
    fn quadrature_rates(&self, t: f64, y: &[f64], dq: &mut [f64]);
    /// The components (inside `quadrature_len()..dim()`) the quadrature rates read: the dense
    /// output interpolates only these at the quadrature's nodes (a drive's states need not be).
    /// All dynamic components unless known.
    fn quadrature_inputs(&self) -> core::ops::Range<usize> {
        self.quadrature_len()..self.dim()
    }
    /// Whether `f` depends on `t` explicitly (inside a segment between breakpoints).
    fn time_dependent(&self) -> bool;
    /// The first input breakpoint after `t`, which the adaptive integrator steps onto exactly.
    fn next_breakpoint(&self, t: f64) -> Option<f64>;
    /// Whether the dynamic rates read the quadratures (a vehicle on a ground map: the soil under
    /// it depends on where it is). The adaptive integrator then evaluates its stages with the
    /// quadratures predicted to the stage's time (the dynamic states alone are implicit); without
    /// it they would see the ground where the step began. False unless known.
    fn rates_read_quadratures(&self) -> bool {
        false
    }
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
