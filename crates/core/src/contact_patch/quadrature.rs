//! The points of a patch's quadrature, in chunks: each point's stress factor first (a loop
//! without dependencies between points, which the compiler vectorises), then the sums in the
//! points' order (the same bits as one loop); and the small sort of the cut points.

use libm::fabs;

use super::exp_neg;
use crate::float::sqrt;

/// Quadrature points gathered before their stresses are computed.
pub(super) const CHUNK: usize = 48;

/// The constants of one track's stress integrand.
pub(super) struct Stress {
    pub(super) v: f64,
    pub(super) w: f64,
    pub(super) s_in: f64,
    pub(super) vsx2: f64,
    pub(super) inv_kb: f64,
    pub(super) eps: f64,
    pub(super) cohesion_per_length: f64,
    pub(super) load_friction: f64,
    pub(super) kv: f64,
}

/// A chunk of quadrature points: position `s` and signed weight `-w_i h` (then the point's `g`).
pub(super) struct Chunk {
    pub(super) s: [f64; CHUNK],
    pub(super) weight: [f64; CHUNK],
    pub(super) shape: [f64; CHUNK],
    pub(super) n: usize,
}

impl Chunk {
    /// Add a point; true when the chunk is full.
    pub(super) fn push(&mut self, s: f64, weight: f64, shape: f64) -> bool {
        self.s[self.n] = s;
        self.weight[self.n] = weight;
        self.shape[self.n] = shape;
        self.n += 1;
        self.n == CHUNK
    }

    /// Each point's `g = -w_i h tau_max (1 - exp(-j / K)) / max(|v_s|, v_eps)`, then the sums
    /// `[sum g, sum g v_sy, sum g v_sy s]` in the points' order; empties the chunk. Never inlined:
    /// inlined into [`super::Patch::forces_between`] (as the compiler chose after an unrelated
    /// change elsewhere) its first loop ran 20 % slower.
    #[inline(never)]
    pub(super) fn flush(&mut self, c: &Stress, sums: &mut [f64; 3]) {
        let n = self.n;
        for k in 0..n {
            let s = self.s[k];
            let vsy = c.v + c.w * s;
            let vm = c.v + 0.5 * c.w * (c.s_in + s);
            let x = fabs(c.s_in - s) * sqrt(c.vsx2 + vm * vm) * c.inv_kb;
            let vs = sqrt(c.vsx2 + vsy * vsy);
            // regularised direction: below the stick speed the stress fades linearly
            let inv_vs = if vs > 0.0 { 1.0 / vs.max(c.eps) } else { 0.0 };
            let tau_max =
                (c.cohesion_per_length + c.load_friction * self.shape[k]) * (1.0 + c.kv * vs);
            // exp(-x) < 2^-54 above x = 37.5, where 1 - exp(-x) rounds to 1 exactly
            let e = 1.0 - exp_neg(x.min(40.0));
            let mobilised = if x > 37.5 { 1.0 } else { e };
            self.weight[k] = self.weight[k] * tau_max * mobilised * inv_vs;
        }
        for k in 0..n {
            let (g, s) = (self.weight[k], self.s[k]);
            let vsy = c.v + c.w * s;
            sums[0] += g;
            sums[1] += g * vsy;
            sums[2] += g * vsy * s;
        }
        self.n = 0;
    }
}

/// Sort a few numbers in place (insertion sort: the cut points are a dozen or two).
pub(super) fn sort_small(a: &mut [f64]) {
    for i in 1..a.len() {
        let x = a[i];
        let mut j = i;
        while j > 0 && a[j - 1] > x {
            a[j] = a[j - 1];
            j -= 1;
        }
        a[j] = x;
    }
}
