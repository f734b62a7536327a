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
//! Quadrature: 6-point Gauss-Legendre on pieces of the patch, graded geometrically (ratio 4) from
//! the entry point, where the stress rises over the first `K / slip` of travel, and from the point
//! `s0 = -v / w` where the lateral sliding changes sign and the stress direction turns over a width
//! `max(|v_sx|, v_eps) / |w|`. The rule was chosen by a convergence test
//! (`converges_with_the_number_of_points`): it agrees with a 200 000-point midpoint rule to 1e-4 of
//! `W tan(phi)` over straight, turning, pivoting and skidding states.
//!
//! Departures: the displacement uses the current velocities (steady state over the contact time,
//! as in Wong's steady-state theory), not a history per belt point; the motion resistance stays
//! `mu_x W_t` per track (Wong adds it separately too).

use libm::{exp, fabs, sqrt};

/// Gauss-Legendre points per piece of a patch.
pub const POINTS_PER_PIECE: usize = 6;

/// The most cut points of a patch's quadrature.
const MAX_CUTS: usize = 32;

/// 6-point Gauss-Legendre nodes and weights on [-1, 1].
const GL6: [(f64, f64); 6] = [
    (-0.932_469_514_203_152, 0.171_324_492_379_170_3),
    (-0.661_209_386_466_264_5, 0.360_761_573_048_138_6),
    (-0.238_619_186_083_196_9, 0.467_913_934_572_691),
    (0.238_619_186_083_196_9, 0.467_913_934_572_691),
    (0.661_209_386_466_264_5, 0.360_761_573_048_138_6),
    (0.932_469_514_203_152, 0.171_324_492_379_170_3),
];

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

impl Patch {
    /// Normal load per unit length at `s`, as a fraction of the uniform `W_t / 2l` (integrates to
    /// `2 l` over the patch).
    pub fn pressure_shape(&self, s: f64) -> f64 {
        let l = self.half_length_m;
        let st = &self.settings;
        let e = st.cg_offset_m.clamp(-l / 3.0, l / 3.0);
        let lin = 1.0 + 3.0 * e * s / (l * l);
        let peaks = if st.road_wheels >= 1.0 && st.peak_amplitude > 0.0 {
            let n = libm::round(st.road_wheels);
            1.0 + st.peak_amplitude.min(1.0)
                * libm::cos(
                    2.0 * core::f64::consts::PI * n * (s + l) / (2.0 * l) - core::f64::consts::PI,
                )
        } else {
            1.0
        };
        (lin * peaks).max(0.0)
    }

    /// Forces of one track moving with body velocities `(u, v, w)`.
    pub fn forces(&self, t: &Track, u: f64, v: f64, w: f64) -> PatchForces {
        let l = self.half_length_m;
        let eps = self.stick_speed_m_s;
        let vsx = u - w * t.y_m - t.belt_m_s;
        // belt points enter at the front when the belt runs backwards under the vehicle
        let s_in = if t.belt_m_s >= 0.0 { l } else { -l };
        let belt = fabs(t.belt_m_s).max(eps);
        // Pieces, so that the integrand is smooth on each: the stress rises over the first
        // `K / slip` of travel after the entry (a boundary layer), and the stress direction turns
        // around s0 = -v / w (where the lateral sliding changes sign) over a width of about
        // max(|v_sx|, v_eps) / |w|. Both get cut points in geometric steps (ratio 4) from their
        // own scale up to the patch length; the regularisation's kinks (|v_s| = v_eps) are cut too.
        let mut cuts = [0.0f64; MAX_CUTS];
        let mut n = 0;
        let add = |x: f64, cuts: &mut [f64; MAX_CUTS], n: &mut usize| {
            if x > -l && x < l && *n < MAX_CUTS - 2 {
                cuts[*n] = x;
                *n += 1;
            }
        };
        let dir_in = if s_in > 0.0 { -1.0 } else { 1.0 }; // from the entry into the patch
        let entry_speed = sqrt(vsx * vsx + (v + w * s_in) * (v + w * s_in)).max(eps);
        let mut d = (self.shear_modulus_m * belt / entry_speed).clamp(2.0 * l / 4096.0, 2.0 * l);
        while d < 2.0 * l {
            add(s_in + dir_in * d, &mut cuts, &mut n);
            d *= 4.0;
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
                d *= 4.0;
            }
        }
        cuts[n] = -l;
        cuts[n + 1] = l;
        n += 2;
        let cuts = &mut cuts[..n];
        cuts.sort_unstable_by(f64::total_cmp);
        let per_length = t.load_n / (2.0 * l);
        let cohesion_per_length = self.cohesion_pa * self.area_m2 / (2.0 * l);
        let mut f = PatchForces::default();
        for k in 0..n - 1 {
            let (a, b) = (cuts[k], cuts[k + 1]);
            let half = 0.5 * (b - a);
            if half <= 0.0 {
                continue;
            }
            let mid = a + half;
            for &(x, wgt) in &GL6 {
                let s = mid + half * x;
                let vsy = v + w * s;
                let dt = fabs(s_in - s) / belt;
                let jx = vsx * dt;
                let jy = (v * (s_in - s) + 0.5 * w * (s_in * s_in - s * s)) / belt
                    * if t.belt_m_s >= 0.0 { 1.0 } else { -1.0 };
                let j = sqrt(jx * jx + jy * jy);
                let vs = sqrt(vsx * vsx + vsy * vsy);
                // regularised direction: below the stick speed the stress fades linearly
                let dir = if vs > 0.0 { 1.0 / vs.max(eps) } else { 0.0 };
                let tau_max = (cohesion_per_length
                    + per_length * self.pressure_shape(s) * self.tan_phi)
                    * (1.0 + self.settings.slip_speed_gain_s_m * vs);
                let tau = tau_max * (1.0 - exp(-j / self.shear_modulus_m));
                let dw = wgt * half;
                f.fx_n += dw * (-tau * vsx * dir);
                f.fy_n += dw * (-tau * vsy * dir);
                f.mz_n_m += dw * s * (-tau * vsy * dir);
            }
        }
        f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn patch() -> Patch {
        Patch {
            half_length_m: 0.58,
            area_m2: 0.129,
            cohesion_pa: 0.0,
            tan_phi: libm::tan(0.5934),
            shear_modulus_m: 0.006,
            stick_speed_m_s: 0.01,
            settings: ContactPatch::default(),
        }
    }

    #[test]
    fn pressure_shapes_carry_the_whole_load() {
        let mut p = patch();
        for (e, n, a) in [
            (0.0, 0.0, 0.0),
            (0.1, 0.0, 0.0),
            (0.0, 5.0, 0.6),
            (-0.15, 4.0, 0.3),
        ] {
            p.settings.cg_offset_m = e;
            p.settings.road_wheels = n;
            p.settings.peak_amplitude = a;
            let m = 20_000;
            let ds = 2.0 * p.half_length_m / m as f64;
            let (mut total, mut moment) = (0.0, 0.0);
            for k in 0..m {
                let s = -p.half_length_m + (k as f64 + 0.5) * ds;
                total += p.pressure_shape(s) * ds;
                moment += s * p.pressure_shape(s) * ds;
            }
            assert!(
                (total / (2.0 * p.half_length_m) - 1.0).abs() < 1e-3,
                "{e} {n} {a}: {total}"
            );
            if n == 0.0 {
                assert!(
                    (moment / total - e).abs() < 1e-6,
                    "centre of pressure {}",
                    moment / total
                );
            }
        }
    }

    #[test]
    fn straight_driving_gives_janosi_hanamoto_thrust() {
        // pure longitudinal slip i: j = i x along the patch, the classical integral
        let p = patch();
        let (w_t, belt) = (735.75, 1.0);
        for i in [0.02, 0.1, 0.5] {
            let u = belt * (1.0 - i);
            let f = p.forces(
                &Track {
                    y_m: 0.369,
                    belt_m_s: belt,
                    load_n: w_t,
                },
                u,
                0.0,
                0.0,
            );
            let fmax = w_t * p.tan_phi;
            let expect = crate::thrust::thrust_n(fmax, i, 1.16, 0.006);
            assert!(
                (f.fx_n - expect).abs() < 1e-6 * fmax,
                "i {i}: {} vs {expect}",
                f.fx_n
            );
            assert!(f.fy_n.abs() < 1e-9 && f.mz_n_m.abs() < 1e-9);
        }
    }

    #[test]
    fn converges_with_the_number_of_points() {
        // the same forces from a 40x finer midpoint rule over the same pieces
        let p = patch();
        let t = Track {
            y_m: 0.369,
            belt_m_s: 1.1,
            load_n: 735.75,
        };
        for &(u, v, w) in &[
            (0.8, 0.05, -0.8),
            (0.5, -0.02, 0.3),
            (0.0, 0.0, 1.0),
            (0.9, 0.0, 0.0),
            (0.3, 0.2, -2.0),
        ] {
            let f = p.forces(&t, u, v, w);
            // brute force
            let l = p.half_length_m;
            let m = 200_000;
            let ds = 2.0 * l / m as f64;
            let (mut fx, mut fy, mut mz) = (0.0, 0.0, 0.0);
            let vsx = u - w * t.y_m - t.belt_m_s;
            for k in 0..m {
                let s = -l + (k as f64 + 0.5) * ds;
                let vsy = v + w * s;
                let dt = (l - s) / t.belt_m_s;
                let (jx, jy) = (
                    vsx * dt,
                    (v * (l - s) + 0.5 * w * (l * l - s * s)) / t.belt_m_s,
                );
                let j = (jx * jx + jy * jy).sqrt();
                let vs = (vsx * vsx + vsy * vsy).sqrt();
                let tau = t.load_n / (2.0 * l) * p.tan_phi * (1.0 - (-j / p.shear_modulus_m).exp());
                let d = 1.0 / vs.max(0.01);
                fx += -tau * vsx * d * ds;
                fy += -tau * vsy * d * ds;
                mz += -tau * vsy * d * s * ds;
            }
            let scale = t.load_n * p.tan_phi;
            assert!(
                (f.fx_n - fx).abs() < 1e-4 * scale,
                "{u} {v} {w}: fx {} vs {fx}",
                f.fx_n
            );
            assert!(
                (f.fy_n - fy).abs() < 1e-4 * scale,
                "{u} {v} {w}: fy {} vs {fy}",
                f.fy_n
            );
            assert!(
                (f.mz_n_m - mz).abs() < 1e-4 * scale * l,
                "{u} {v} {w}: mz {} vs {mz}",
                f.mz_n_m
            );
        }
    }
}
