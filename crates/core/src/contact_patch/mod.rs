//! A contact-patch track model after Wong and Chiang's general theory of skid steering (J. Y. Wong,
//! *Theory of Ground Vehicles*, 4th ed., ch. 7: "A general theory for skid steering of tracked
//! vehicles"), selectable beside paper A's lumped model (`track_model = 1`).
//!
//! Each track is a line of contact points `s` in `[-l, l]` along the body x axis at `y = +-b`
//! (width `B = A / 2l`). In the body frame the belt moves backwards at the sprocket surface speed
//! `r w`, so a point of the belt slides over the ground with the velocity
//!
//! ```text
//! v_sx(s) = u - w y - r w_sprocket,    v_sy(s) = v + w s
//! ```
//!
//! A belt point enters the contact at the front (`s = l`) when `r w > 0`, at the rear when
//! `r w < 0`, and has been in contact for `t(s) = |s_in - s| / max(|r w|, v_eps)`. Its shear
//! displacement is the integral of its sliding velocity over that time (Wong's eqs 7.40-7.41, for
//! velocities constant over the contact time, the quasi-steady reading used here in the dynamics):
//!
//! ```text
//! j_x(s) = v_sx t(s),   j_y(s) = (v (s_in - s) + w (s_in^2 - s^2) / 2) / max(|r w|, v_eps)
//! ```
//!
//! and it carries the Janosi-Hanamoto shear stress of its displacement and its normal pressure
//! `p(s)`, against its sliding direction:
//!
//! ```text
//! tau(s) = (c + p(s) tan(phi)) (1 + k_v |v_s|) (1 - exp(-|j| / K)),   tau_vec = -tau v_s / |v_s|
//! ```
//!
//! with `k_v` (s/m) a slip-speed dependence of the friction (rubber on a hard floor; 0 is Wong's
//! law). Integrated over both patches this gives each track's longitudinal force, the lateral force
//! and the yaw moment about the centre of gravity. The normal load per unit length is linear with
//! a longitudinal centre-of-gravity offset `e` (the centre of pressure), `p(s) B = W_t / (2 l) (1 +
//! 3 e s / l^2)` (`|e| <= l / 3`), optionally modulated by peaks under `n_w` road wheels,
//! `(1 + a cos(2 pi n_w (s + l) / 2 l - pi))` (Wong's fig. 7.21 shapes).
//!
//! Quadrature: 3-point Gauss-Legendre on pieces of the patch, graded geometrically (ratio 3) out
//! of each boundary layer of the integrand: from the entry point, where the stress rises over the
//! first `K |r w| / |v_s|` of travel; from `s0 = -v / w`, where the lateral sliding changes sign
//! and the stress direction turns over a width `max(|v_sx|, v_eps) / |w|` (the stick band's kinks
//! are cut too); and from `s1 = 2 s0 - s_in`, where the lateral displacement returns to zero and,
//! unless `j_x` keeps it mobilised, the stress dips over `K |r w| / |v_sy(s1)|` (graded also when
//! `s1` lies just beyond the patch, whose end then sits in the dip's tail). With road-wheel peaks
//! no piece is longer than a quarter of their period. The rule was chosen by a convergence test
//! (`converges_with_the_number_of_points`): over 1600 seeded random patches, pressure shapes and
//! motions it agrees with a 100 000-point midpoint rule to 1e-4 of the largest stress force
//! (16 000 cases over four seeds: worst 7.2e-5).
//! `1 - exp(-j / K)` uses [`exp_neg`], a polynomial exponential in basic
//! IEEE operations, and the road-wheel peaks `crate::float::cos_pi`, a polynomial cosine.
//!
//! Departures: the displacement uses the current velocities (steady state over the contact time,
//! as in Wong's steady-state theory), not a history per belt point; the motion resistance stays
//! `mu_x W_t` per track (Wong adds it separately too).

mod quadrature;

use libm::fabs;
use quadrature::{sort_small, Chunk, Stress, CHUNK};

pub use crate::float::exp_neg;
use crate::float::{cos_pi, sqrt};

/// Gauss-Legendre points per piece of a patch.
pub const POINTS_PER_PIECE: usize = GL3.len();

/// The most cut points of a patch's quadrature.
const MAX_CUTS: usize = 64;

/// 3-point Gauss-Legendre nodes and weights on [-1, 1].
const GL3: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];

/// Growth ratio of the geometric grading of the pieces from each boundary layer.
const GRADING_RATIO: f64 = 3.0;

/// Settings of the contact-patch model (the soil's `c`, `phi`, `K` come from the soil).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ContactPatch {
    /// Longitudinal offset of the centre of pressure ahead of the centre of gravity `e`, in m.
    pub cg_offset_m: f64,
    /// Number of road wheels `n_w` (0: no peaks).
    pub road_wheels: f64,
    /// Relative amplitude `a` of the pressure peaks under the road wheels (0..1).
    pub peak_amplitude: f64,
    /// Slip-speed dependence of the friction `k_v`, in s/m.
    pub slip_speed_gain_s_m: f64,
}

impl Default for ContactPatch {
    /// Uniform pressure, no slip-speed dependence: Wong and Chiang's basic case.
    fn default() -> Self {
        Self {
            cg_offset_m: 0.0,
            road_wheels: 0.0,
            peak_amplitude: 0.0,
            slip_speed_gain_s_m: 0.0,
        }
    }
}

/// One track's forces from its patch.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PatchForces {
    /// Longitudinal force on the vehicle (forward positive), in N.
    pub fx_n: f64,
    /// Lateral force (left positive), in N.
    pub fy_n: f64,
    /// Yaw moment of the lateral stresses about the centre of gravity, `int s tau_y`, in N m.
    pub mz_n_m: f64,
}

/// What one contact point of a patch carries: where it is, how it slides and the stress on it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointState {
    /// Position along the body x axis, m (`-l` rear to `l` front).
    pub s_m: f64,
    /// Sliding velocity of the belt over the ground `[v_sx, v_sy]`, m/s.
    pub sliding_m_s: [f64; 2],
    /// Shear displacement gathered since entry `[j_x, j_y]`, m.
    pub displacement_m: [f64; 2],
    /// Shear stress of the ground on the track `[tau_x, tau_y]`, Pa (against the sliding).
    pub stress_pa: [f64; 2],
}

/// The inputs of one track's patch.
#[derive(Clone, Copy, Debug)]
pub struct Track {
    /// Lateral position of the track `y` (`+b` left, `-b` right), in m.
    pub y_m: f64,
    /// Sprocket surface speed `r w`, in m/s.
    pub belt_m_s: f64,
    /// Normal load on the track `W_t`, in N.
    pub load_n: f64,
}

/// The constants of the patches: half length, soil and settings.
#[derive(Clone, Copy, Debug)]
pub struct Patch {
    /// Half contact length `l`, in m.
    pub half_length_m: f64,
    /// Contact area of one track, in m^2 (cohesion acts on it).
    pub area_m2: f64,
    /// Cohesion `c`, in Pa.
    pub cohesion_pa: f64,
    /// `tan(phi)`.
    pub tan_phi: f64,
    /// Shear deformation modulus `K`, in m.
    pub shear_modulus_m: f64,
    /// Stick-band speed, in m/s (the smallest belt speed in the contact-time denominator, and the
    /// speed below which the sliding direction is blended out).
    pub stick_speed_m_s: f64,
    /// Pressure shape and friction settings.
    pub settings: ContactPatch,
}

/// The pressure shape of a patch with its constants worked out once (a quadrature evaluates it
/// at every point): `(1 + 3 e s / l^2) (1 - a cos(pi n_w (s + l) / l))`, never below 0.
#[derive(Clone, Copy, Debug)]
struct Shape {
    inv_l: f64,
    half_length_m: f64,
    lin_gain: f64,
    /// `(n_w, a)` of the road-wheel peaks, if any.
    peaks: Option<(f64, f64)>,
}

impl Shape {
    fn at(&self, s: f64) -> f64 {
        let lin = 1.0 + self.lin_gain * s;
        let peaks = match self.peaks {
            // cos(2 pi n (s + l) / 2l - pi) = -cos(pi n (s + l) / l)
            Some((n, a)) => 1.0 - a * cos_pi(n * (s + self.half_length_m) * self.inv_l),
            None => 1.0,
        };
        (lin * peaks).max(0.0)
    }
}

impl Patch {
    /// The pressure shape's constants.
    fn shape(&self) -> Shape {
        let l = self.half_length_m;
        let st = &self.settings;
        let e = st.cg_offset_m.clamp(-l / 3.0, l / 3.0);
        Shape {
            inv_l: 1.0 / l,
            half_length_m: l,
            lin_gain: 3.0 * e / (l * l),
            peaks: (st.road_wheels >= 1.0 && st.peak_amplitude > 0.0)
                .then(|| (libm::round(st.road_wheels), st.peak_amplitude.min(1.0))),
        }
    }

    /// Normal load per unit length at `s`, as a fraction of the uniform `W_t / 2l` (integrates to
    /// `2 l` over the patch).
    pub fn pressure_shape(&self, s: f64) -> f64 {
        self.shape().at(s)
    }

    /// The state of the contact point at `s` (in `[-l, l]`) of track `t` moving with body
    /// velocities `(u, v, w)`: the integrand of [`Patch::forces`] at one point, for showing it
    /// (`tau = (c + p(s) tan(phi)) (1 + k_v |v_s|) (1 - exp(-|j| / K))` against
    /// `v_s / max(|v_s|, v_eps)`, the module's equations).
    pub fn point(&self, t: &Track, u: f64, v: f64, w: f64, s: f64) -> PointState {
        let l = self.half_length_m;
        let eps = self.stick_speed_m_s;
        let vsx = u - w * t.y_m - t.belt_m_s;
        let vsy = v + w * s;
        let s_in = if t.belt_m_s >= 0.0 { l } else { -l };
        let belt = fabs(t.belt_m_s).max(eps);
        let jx = vsx * fabs(s_in - s) / belt;
        let jy = (v * (s_in - s) + w * (s_in * s_in - s * s) / 2.0) / belt;
        let j = sqrt(jx * jx + jy * jy);
        let width_m = self.area_m2 / (2.0 * l);
        let pressure_pa = t.load_n / (2.0 * l) * self.pressure_shape(s) / width_m;
        let vs = sqrt(vsx * vsx + vsy * vsy);
        let tau = (self.cohesion_pa + pressure_pa * self.tan_phi)
            * (1.0 + self.settings.slip_speed_gain_s_m * vs)
            * (1.0 - exp_neg((j / self.shear_modulus_m).min(40.0)));
        let inv = if vs > 0.0 { 1.0 / vs.max(eps) } else { 0.0 };
        PointState {
            s_m: s,
            sliding_m_s: [vsx, vsy],
            displacement_m: [jx, jy],
            stress_pa: [-tau * vsx * inv, -tau * vsy * inv],
        }
    }

    /// Forces of one track moving with body velocities `(u, v, w)`.
    pub fn forces(&self, t: &Track, u: f64, v: f64, w: f64) -> PatchForces {
        let l = self.half_length_m;
        self.forces_between(t, u, v, w, -l, l)
    }

    /// The part of [`Patch::forces`] from the points `s` in `[a, b]` (`-l <= a < b <= l`) with
    /// this patch's soil: a patch across soils is the sum of its pieces, each point's stress from
    /// the soil under it with the shear displacement it has gathered since it entered the contact
    /// (on whatever soil). The quadrature's pieces are those of the whole patch cut at `a` and `b`.
    pub fn forces_between(&self, t: &Track, u: f64, v: f64, w: f64, a: f64, b: f64) -> PatchForces {
        let l = self.half_length_m;
        let (lo, hi) = (a.max(-l), b.min(l));
        let eps = self.stick_speed_m_s;
        let vsx = u - w * t.y_m - t.belt_m_s;
        // belt points enter at the front when the belt runs backwards under the vehicle
        let s_in = if t.belt_m_s >= 0.0 { l } else { -l };
        let belt = fabs(t.belt_m_s).max(eps);
        let sliding = Sliding {
            vsx,
            v,
            w,
            s_in,
            belt,
            eps,
        };
        let (mut cuts, n) = self.piece_cuts(&sliding, lo, hi);
        let cuts = &mut cuts[..n];
        sort_small(cuts);
        let per_length = t.load_n / (2.0 * l);
        let cohesion_per_length = self.cohesion_pa * self.area_m2 / (2.0 * l);
        let st = &self.settings;
        let shape = self.shape();
        let peaks = shape.peaks.is_some();
        // no piece longer than a quarter period of the road-wheel peaks (half a period leaves
        // 3-point Gauss 7e-4 off on a cosine's arch)
        let h_max = match shape.peaks {
            Some((n, _)) => 0.5 * l / n,
            None => 2.0 * l,
        };
        // j / K = |s_in - s| sqrt(v_sx^2 + v_m^2) / (K |r w|), with v_m = v + w (s_in + s) / 2 the
        // mean lateral sliding since entry (s_in^2 - s^2 = (s_in - s)(s_in + s))
        let inv_kb = 1.0 / (self.shear_modulus_m * belt);
        let vsx2 = vsx * vsx;
        let load_friction = per_length * self.tan_phi;
        let kv = st.slip_speed_gain_s_m;
        // The points in chunks: first each point's stress factor `g` (a loop without
        // dependencies between points, so the compiler can keep several in flight or in SIMD
        // lanes), then the sums in the points' order (the same bits as one loop).
        let stress = Stress {
            v,
            w,
            s_in,
            vsx2,
            inv_kb,
            eps,
            cohesion_per_length,
            load_friction,
            kv,
        };
        let mut chunk = Chunk {
            s: [0.0; CHUNK],
            weight: [0.0; CHUNK],
            shape: [0.0; CHUNK],
            n: 0,
        };
        let mut sums = [0.0f64; 3];
        for k in 0..n - 1 {
            let (a0, b0) = (cuts[k], cuts[k + 1]);
            if b0 <= a0 {
                continue;
            }
            // without peaks a piece is never longer than the patch: one part
            let parts = if peaks {
                libm::ceil((b0 - a0) / h_max - 1e-9).max(1.0)
            } else {
                1.0
            };
            let half = 0.5 * (b0 - a0) / parts;
            for q in 0..parts as usize {
                let mid = a0 + (2 * q + 1) as f64 * half;
                for &(x, wgt) in &GL3 {
                    let s = mid + half * x;
                    if chunk.push(s, -wgt * half, shape.at(s)) {
                        chunk.flush(&stress, &mut sums);
                    }
                }
            }
        }
        chunk.flush(&stress, &mut sums);
        let [sum_g, fy, mz] = sums;
        PatchForces {
            fx_n: sum_g * vsx,
            fy_n: fy,
            mz_n_m: mz,
        }
    }

    /// The cut points of `[lo, hi]` (unsorted, the ends last) so that the integrand is smooth on
    /// each piece between them, and their count.
    fn piece_cuts(&self, sl: &Sliding, lo: f64, hi: f64) -> ([f64; MAX_CUTS], usize) {
        let l = self.half_length_m;
        let Sliding {
            vsx,
            v,
            w,
            s_in,
            belt,
            eps,
        } = *sl;
        // Pieces, so that the integrand is smooth on each: the stress rises over the first
        // `K / slip` of travel after the entry (a boundary layer), and the stress direction turns
        // around s0 = -v / w (where the lateral sliding changes sign) over a width of about
        // max(|v_sx|, v_eps) / |w|. Both get cut points in geometric steps (ratio 4) from their
        // own scale up to the patch length; the regularisation's kinks (|v_s| = v_eps) are cut too.
        let mut cuts = [0.0f64; MAX_CUTS];
        let mut n = 0;
        let add = |x: f64, cuts: &mut [f64; MAX_CUTS], n: &mut usize| {
            if x > lo && x < hi && *n < MAX_CUTS - 2 {
                cuts[*n] = x;
                *n += 1;
            }
        };
        let dir_in = if s_in > 0.0 { -1.0 } else { 1.0 }; // from the entry into the patch
        let entry_speed = sqrt(vsx * vsx + (v + w * s_in) * (v + w * s_in)).max(eps);
        let mut d = (self.shear_modulus_m * belt / entry_speed).clamp(2.0 * l / 4096.0, 2.0 * l);
        while d < 2.0 * l {
            add(s_in + dir_in * d, &mut cuts, &mut n);
            d *= GRADING_RATIO;
        }
        if w != 0.0 {
            let s0 = -v / w;
            add(s0, &mut cuts, &mut n);
            let r2 = eps * eps - vsx * vsx;
            if r2 > 0.0 {
                let k = sqrt(r2) / fabs(w);
                add(s0 - k, &mut cuts, &mut n);
                add(s0 + k, &mut cuts, &mut n);
            }
            let mut d = (fabs(vsx).max(eps) / fabs(w)).min(2.0 * l);
            while d < 2.0 * l {
                add(s0 - d, &mut cuts, &mut n);
                add(s0 + d, &mut cuts, &mut n);
                d *= GRADING_RATIO;
            }
            // the lateral displacement returns to zero at s1 = 2 s0 - s_in (the sliding reversed
            // at s0): a dip of the stress over K belt / |v_sy(s1)| unless j_x keeps it saturated;
            // graded also when s1 lies just beyond the patch, whose end then sits in the dip's
            // tail (cuts outside the patch are dropped)
            let s1 = 2.0 * s0 - s_in;
            if fabs(s1) < 3.0 * l
                && fabs(vsx) * fabs(s_in - s1) / belt < 40.0 * self.shear_modulus_m
            {
                add(s1, &mut cuts, &mut n);
                let slope = fabs(v + w * s1).max(eps);
                let mut d = (self.shear_modulus_m * belt / slope).clamp(2.0 * l / 4096.0, 2.0 * l);
                while d < 2.0 * l {
                    add(s1 - d, &mut cuts, &mut n);
                    add(s1 + d, &mut cuts, &mut n);
                    d *= GRADING_RATIO;
                }
            }
        }
        cuts[n] = lo;
        cuts[n + 1] = hi;
        n += 2;
        (cuts, n)
    }
}

/// How a track's belt slides over the ground: the longitudinal sliding `v_sx`, the body's `v` and
/// `w`, where belt points enter the contact, the belt's speed (at least the stick band) and the
/// stick band `eps`, m/s.
#[derive(Clone, Copy)]
struct Sliding {
    vsx: f64,
    v: f64,
    w: f64,
    s_in: f64,
    belt: f64,
    eps: f64,
}

#[cfg(test)]
mod tests;
