//! The vehicle's forces and body-frame equations of motion (paper A eqs 1-16 as corrected by
//! docs/model.md sections 2-5).

use libm::sincos;

use crate::{
    contact_patch::{Patch, PatchForces, Track},
    friction::{lateral_integrals, regularised_sign, turning_centre_offset_m},
    params::{Params, TrackModel},
    thrust::{max_thrust_n, slip, thrust_at_n},
};

/// Index of global X (m) in the state vector.
pub const X: usize = 0;
/// Index of global Y (m).
pub const Y: usize = 1;
/// Index of heading psi (rad).
pub const PSI: usize = 2;
/// Index of body-frame forward speed u (m/s).
pub const U: usize = 3;
/// Index of body-frame lateral speed v (m/s).
pub const V: usize = 4;
/// Index of yaw rate w (rad/s).
pub const W: usize = 5;
/// Number of vehicle states; drive states follow.
pub const VEHICLE_STATES: usize = 6;

/// Forces on one track.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TrackForces {
    /// Slip `i` (driving positive), in [-1, 1].
    pub slip: f64,
    /// Janosi-Hanamoto thrust `F`, in N (forward positive).
    pub thrust_n: f64,
    /// Motion resistance `R = mu_x W_t sign_eps(V)`, in N (positive opposes forward motion).
    pub resistance_n: f64,
    /// Track ground speed `V` (`u -/+ b w`), in m/s.
    pub ground_speed_m_s: f64,
    /// Sprocket surface speed `r w`, in m/s.
    pub sprocket_speed_m_s: f64,
}

/// All forces at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Forces {
    /// Left track (at `y = +b`).
    pub left: TrackForces,
    /// Right track (at `y = -b`).
    pub right: TrackForces,
    /// Total lateral friction force `F_lat`, in N (body y, left positive).
    pub lateral_n: f64,
    /// Lateral friction moment `M_lat` about the centre of gravity, in N m (counter-clockwise positive).
    pub lateral_moment_n_m: f64,
    /// Turning-centre offset `d_s = clamp(-v / w, -l, l)`, in m (0 when `w = 0`).
    pub turning_centre_offset_m: f64,
    /// Body-frame x component of the slope's gravity, in m/s^2.
    pub g_x: f64,
    /// Body-frame y component of the slope's gravity, in m/s^2.
    pub g_y: f64,
}

/// The ground's constants for one track: what changes when a track runs on another soil.
#[derive(Clone, Copy, Debug)]
pub struct Terrain {
    /// Maximum thrust of one track `F_max = A c + W_t tan(phi)`, in N.
    pub max_thrust_n: f64,
    /// The contact length over the soil's shear deformation modulus, `L / K` (the thrust's shear
    /// ratio per unit slip; `K` itself is in [`Terrain::patch`]).
    pub length_over_shear_modulus: f64,
    /// Lateral friction per unit length of the track `f_y = mu_y W_t / (2 l)`, in N/m.
    pub lateral_friction_n_per_m: f64,
    /// Motion resistance magnitude of the track `mu_x W_t`, in N.
    pub resistance_n: f64,
    /// The contact patch of the track on this soil (used by `track_model = 1`).
    pub patch: Patch,
}

/// A piece `s` in `[from_m, to_m]` (body x, m) of a track's contact patch on one soil.
#[derive(Clone, Copy, Debug)]
pub struct Piece<'a> {
    /// Rear end of the piece, in m.
    pub from_m: f64,
    /// Front end of the piece, in m.
    pub to_m: f64,
    /// The patch constants of the soil under it.
    pub patch: &'a Patch,
}

/// What the vehicle stands on at one instant (a ground map resolved at the pose): each track's
/// terrain at its centre (paper A's thrust, the motion resistance and the lateral friction), the
/// pieces of each contact patch on other soils (empty: the whole patch on the centre's soil), the
/// plane under the centre of gravity and the normal load on each track it gives.
#[derive(Clone, Copy, Debug)]
pub struct Footing<'a> {
    /// Terrain at the centre of `[left, right]`.
    pub tracks: [&'a Terrain; 2],
    /// Contact-patch pieces of `[left, right]` (used by `track_model = 1`).
    pub pieces: [&'a [Piece<'a>]; 2],
    /// The slope under the centre of gravity.
    pub slope: &'a crate::slope::Slope,
    /// Normal load on one track `W_t = m g cos(alpha) / 2` on that slope, in N.
    pub normal_load_n: f64,
}

/// A validated parameter set with its derived constants, ready to evaluate forces quickly.
#[derive(Clone, Copy, Debug)]
pub struct Model {
    /// The parameters it was built from.
    pub params: Params,
    /// Normal load on one track `W_t = m g cos(alpha) / 2`, in N.
    pub normal_load_n: f64,
    /// Both tracks' terrain on the configuration's soil.
    pub terrain: Terrain,
}

impl Model {
    /// Derive the constants. `params` should have passed [`crate::Config::validate`].
    pub fn new(params: &Params) -> Self {
        let v = &params.vehicle;
        let normal_load_n = 0.5 * v.mass_kg * params.gravity_m_s2 * params.slope.normal_factor();
        let mut m = Self {
            params: *params,
            normal_load_n,
            terrain: Terrain {
                max_thrust_n: 0.0,
                length_over_shear_modulus: 0.0,
                lateral_friction_n_per_m: 0.0,
                resistance_n: 0.0,
                patch: Patch {
                    half_length_m: v.half_length_m,
                    area_m2: v.contact_area_m2,
                    cohesion_pa: 0.0,
                    tan_phi: 0.0,
                    shear_modulus_m: 1.0,
                    stick_speed_m_s: params.friction.stick_speed_m_s,
                    settings: params.contact,
                },
            },
        };
        m.terrain = m.terrain_of(
            &params.soil,
            params.friction.mu_x,
            params.friction.mu_y,
            normal_load_n,
        );
        m
    }

    /// Both patches of the contact-patch model at one state, for showing them: `n` points of each
    /// track (`[left, right]`, rear to front) with their sliding and stress
    /// ([`Patch::point`]), and each track's resultant ([`Patch::forces`]), on the configuration's
    /// own soil (a ground map's pieces are not resolved here).
    pub fn patch_points(
        &self,
        u: f64,
        v: f64,
        w: f64,
        omega_l_rad_s: f64,
        omega_r_rad_s: f64,
        n: usize,
    ) -> [(
        alloc::vec::Vec<crate::contact_patch::PointState>,
        crate::contact_patch::PatchForces,
    ); 2] {
        let p = &self.params;
        let (b, l, r) = (
            p.vehicle.half_track_m,
            p.vehicle.half_length_m,
            p.vehicle.sprocket_radius_m,
        );
        let patch = &self.terrain.patch;
        let side = |y_m: f64, omega: f64| {
            let t = Track {
                y_m,
                belt_m_s: r * omega,
                load_n: self.normal_load_n,
            };
            let pts = (0..n.max(1))
                .map(|k| {
                    let s = -l + (k as f64 + 0.5) * 2.0 * l / n.max(1) as f64;
                    patch.point(&t, u, v, w, s)
                })
                .collect();
            (pts, patch.forces(&t, u, v, w))
        };
        [side(b, omega_l_rad_s), side(-b, omega_r_rad_s)]
    }

    /// Normal load on one track on `slope`, `W_t = m g cos(alpha) / 2`, in N.
    pub fn normal_load_on(&self, slope: &crate::slope::Slope) -> f64 {
        let v = &self.params.vehicle;
        0.5 * v.mass_kg * self.params.gravity_m_s2 * slope.normal_factor()
    }

    /// The terrain constants of one track on `soil` with friction coefficients `mu_x`, `mu_y`
    /// under the normal load `w_t` (N).
    pub fn terrain_of(&self, soil: &crate::soil::Soil, mu_x: f64, mu_y: f64, w_t: f64) -> Terrain {
        let p = &self.params;
        let v = &p.vehicle;
        Terrain {
            max_thrust_n: max_thrust_n(
                v.contact_area_m2,
                soil.cohesion_pa,
                w_t,
                soil.friction_angle_rad,
            ),
            length_over_shear_modulus: v.contact_length_m() / soil.shear_modulus_m,
            lateral_friction_n_per_m: mu_y * w_t / (2.0 * v.half_length_m),
            resistance_n: mu_x * w_t,
            patch: Patch {
                half_length_m: v.half_length_m,
                area_m2: v.contact_area_m2,
                cohesion_pa: soil.cohesion_pa,
                tan_phi: libm::tan(soil.friction_angle_rad),
                shear_modulus_m: soil.shear_modulus_m,
                stick_speed_m_s: p.friction.stick_speed_m_s,
                settings: p.contact,
            },
        }
    }

    /// One track's slip, resistance and speeds, with paper A's thrust when `thrust` (the
    /// contact-patch model computes its own).
    #[inline(always)]
    fn track(
        &self,
        ground: &Terrain,
        ground_speed_m_s: f64,
        omega_rad_s: f64,
        thrust: bool,
    ) -> TrackForces {
        let p = &self.params;
        let eps = p.friction.stick_speed_m_s;
        let sprocket = p.vehicle.sprocket_radius_m * omega_rad_s;
        let i = slip(sprocket, ground_speed_m_s, eps);
        TrackForces {
            slip: i,
            thrust_n: if thrust {
                thrust_at_n(ground.max_thrust_n, i, ground.length_over_shear_modulus)
            } else {
                0.0
            },
            resistance_n: ground.resistance_n * regularised_sign(ground_speed_m_s, eps),
            ground_speed_m_s,
            sprocket_speed_m_s: sprocket,
        }
    }

    /// Forces for heading `psi`, body velocities `(u, v, w)` and sprocket speeds `omega_l`, `omega_r`
    /// (rad/s). Track ground speeds `V_L = u - b w`, `V_R = u + b w` (eqs 7-8); lateral friction
    /// `F_lat = -2 f_y I0`, `M_lat = -2 f_y I1` from [`lateral_integrals`] (eqs 2, 3, 11-13).
    pub fn forces(
        &self,
        psi: f64,
        u: f64,
        v: f64,
        w: f64,
        omega_l_rad_s: f64,
        omega_r_rad_s: f64,
    ) -> Forces {
        self.forces_on(
            &Footing {
                tracks: [&self.terrain, &self.terrain],
                pieces: [&[], &[]],
                slope: &self.params.slope,
                normal_load_n: self.normal_load_n,
            },
            psi,
            u,
            v,
            w,
            omega_l_rad_s,
            omega_r_rad_s,
        )
    }

    /// [`Model::forces`] on a resolved ground map: each track's thrust and resistance from the
    /// terrain at its centre, the lateral friction `F_lat = -(f_yL + f_yR) I0`,
    /// `M_lat = -(f_yL + f_yR) I1`, or each piece of each patch on its own soil; the slope's
    /// gravity from the plane under the centre of gravity.
    #[allow(clippy::too_many_arguments)]
    pub fn forces_on(
        &self,
        footing: &Footing<'_>,
        psi: f64,
        u: f64,
        v: f64,
        w: f64,
        omega_l_rad_s: f64,
        omega_r_rad_s: f64,
    ) -> Forces {
        let p = &self.params;
        let b = p.vehicle.half_track_m;
        let l = p.vehicle.half_length_m;
        let under = footing.tracks;
        let g = footing.slope.gravity_body(p.gravity_m_s2, psi);
        let paper_a = p.track_model == TrackModel::PaperA;
        let mut left = self.track(under[0], u - b * w, omega_l_rad_s, paper_a);
        let mut right = self.track(under[1], u + b * w, omega_r_rad_s, paper_a);
        let (lateral_n, lateral_moment_n_m) = match p.track_model {
            TrackModel::PaperA => {
                let (i0, i1) = lateral_integrals(v, w, l, p.friction.stick_speed_m_s);
                // f + f is 2 f exactly: on one soil this is paper A's -2 f_y I0 to the bit
                let f_y = under[0].lateral_friction_n_per_m + under[1].lateral_friction_n_per_m;
                (-f_y * i0, -f_y * i1)
            }
            TrackModel::ContactPatch => {
                let patch = |k: usize, y_m: f64, belt_m_s: f64| {
                    let t = Track {
                        y_m,
                        belt_m_s,
                        load_n: footing.normal_load_n,
                    };
                    if footing.pieces[k].is_empty() {
                        under[k].patch.forces(&t, u, v, w)
                    } else {
                        footing.pieces[k]
                            .iter()
                            .fold(PatchForces::default(), |acc, q| {
                                let f = q.patch.forces_between(&t, u, v, w, q.from_m, q.to_m);
                                PatchForces {
                                    fx_n: acc.fx_n + f.fx_n,
                                    fy_n: acc.fy_n + f.fy_n,
                                    mz_n_m: acc.mz_n_m + f.mz_n_m,
                                }
                            })
                    }
                };
                let fl = patch(0, b, left.sprocket_speed_m_s);
                let fr = patch(1, -b, right.sprocket_speed_m_s);
                left.thrust_n = fl.fx_n;
                right.thrust_n = fr.fx_n;
                (fl.fy_n + fr.fy_n, fl.mz_n_m + fr.mz_n_m)
            }
        };
        Forces {
            left,
            right,
            lateral_n,
            lateral_moment_n_m,
            turning_centre_offset_m: turning_centre_offset_m(u, v, w, l),
            g_x: g.g_x,
            g_y: g.g_y,
        }
    }

    /// Body-frame accelerations `[u', v', w']`:
    /// `m (u' - v w) = F_L + F_R - R_L - R_R + m g_x`, `m (v' + u w) = F_lat + m g_y`,
    /// `I w' = b (F_R - R_R) - b (F_L - R_L) + M_lat`. Without velocity coupling (paper A as
    /// printed) the `v w` and `u w` terms are dropped.
    pub fn accelerations(&self, u: f64, v: f64, w: f64, f: &Forces) -> [f64; 3] {
        let p = &self.params;
        let m = p.vehicle.mass_kg;
        let b = p.vehicle.half_track_m;
        let net_l = f.left.thrust_n - f.left.resistance_n;
        let net_r = f.right.thrust_n - f.right.resistance_n;
        let (cu, cv) = if p.velocity_coupling {
            (v * w, -u * w)
        } else {
            (0.0, 0.0)
        };
        [
            (net_l + net_r) / m + f.g_x + cu,
            f.lateral_n / m + f.g_y + cv,
            (b * net_r - b * net_l + f.lateral_moment_n_m) / p.vehicle.yaw_inertia_kg_m2,
        ]
    }
}

/// Global pose rates `X' = u cos psi - v sin psi`, `Y' = u sin psi + v cos psi` (eqs 14-15).
pub fn pose_rates(psi: f64, u: f64, v: f64) -> [f64; 2] {
    let (s, c) = sincos(psi);
    [u * c - v * s, u * s + v * c]
}
