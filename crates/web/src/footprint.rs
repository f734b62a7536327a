//! The vehicle drawn on the X-Y path: body, tracks, heading, and the teaching overlay (thrust and
//! resistance arrows, the lateral friction distribution, the instantaneous centre of rotation).
//! Pure geometry in global metres; the plot draws it.

use glam::DVec2;
use tracksim_core::{params::Params, Sample};

/// A pose: global position (m) and heading (rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Global X, m.
    pub x: f64,
    /// Global Y, m.
    pub y: f64,
    /// Heading, rad.
    pub psi: f64,
}

impl Pose {
    /// The pose of a sample.
    pub fn of(s: &Sample) -> Self {
        Self {
            x: s.x,
            y: s.y,
            psi: s.psi,
        }
    }

    /// A body-frame point (x forward, y left) in global coordinates.
    pub fn to_global(&self, bx: f64, by: f64) -> [f64; 2] {
        (DVec2::new(self.x, self.y) + DVec2::from_angle(self.psi).rotate(DVec2::new(bx, by)))
            .to_array()
    }
}

/// An arrow from `from` to `to`, global m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arrow {
    /// Tail.
    pub from: [f64; 2],
    /// Tip.
    pub to: [f64; 2],
}

/// Everything to draw for one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct Footprint {
    /// Body outline (closed polygon).
    pub body: Vec<[f64; 2]>,
    /// Left and right track outlines.
    pub tracks: [Vec<[f64; 2]>; 2],
    /// Heading arrow.
    pub heading: Arrow,
    /// Thrust of the left and right track (forward arrows at each track's centre).
    pub thrust: [Arrow; 2],
    /// Motion resistance of each track (drawn opposite to the ground speed).
    pub resistance: [Arrow; 2],
    /// Lateral friction per unit length at points along both tracks.
    pub lateral: Vec<Arrow>,
    /// The turning-centre offset `d_s` on the centre line (global point).
    pub offset_point: [f64; 2],
    /// The body's instantaneous centre of rotation `(-v / w, u / w)` in body coordinates
    /// ([`tracksim_core::kinematics::instant_centres`]) as a global point, when it is within 20 m.
    pub icr: Option<[f64; 2]>,
}

/// Metres of arrow per newton of thrust or resistance, scaled to the vehicle: a force equal to
/// one track's share of the weight, `W / 2`, draws as the half length `l`. Light robots and
/// 60 t crawlers then show arrows of the same size against their outline.
pub fn force_scale_m_per_n(params: &Params) -> f64 {
    let v = &params.vehicle;
    let half_weight = 0.5 * v.mass_kg * params.gravity_m_s2 * params.slope.normal_factor();
    if half_weight > 0.0 {
        v.half_length_m / half_weight
    } else {
        0.0
    }
}

fn rect(p: &Pose, cx: f64, cy: f64, half_l: f64, half_w: f64) -> Vec<[f64; 2]> {
    [
        (-1.0, -1.0),
        (1.0, -1.0),
        (1.0, 1.0),
        (-1.0, 1.0),
        (-1.0, -1.0),
    ]
    .iter()
    .map(|(a, b)| p.to_global(cx + a * half_l, cy + b * half_w))
    .collect()
}

/// Half the width of one track's belt, m: from its contact area, `A = width * 2 l`, at most `b`.
pub fn track_half_width_m(params: &Params) -> f64 {
    let v = &params.vehicle;
    0.5 * (v.contact_area_m2 / (2.0 * v.half_length_m)).min(v.half_track_m)
}

/// Build the footprint of sample `s` for a vehicle with parameters `params`.
pub fn footprint(params: &Params, s: &Sample) -> Footprint {
    let v = &params.vehicle;
    let (b, l) = (v.half_track_m, v.half_length_m);
    let half_w = track_half_width_m(params);
    let p = Pose::of(s);
    let scale = force_scale_m_per_n(params);
    let arrow_x = |by: f64, force: f64| Arrow {
        from: p.to_global(0.0, by),
        to: p.to_global(force * scale, by),
    };
    // lateral friction per unit length on each track: -f_y sign_eps(v + w s)
    let w_t = 0.5 * v.mass_kg * params.gravity_m_s2 * params.slope.normal_factor();
    let f_y = params.friction.mu_y * w_t / (2.0 * l);
    let eps = params.friction.stick_speed_m_s;
    // scale so that the Coulomb value draws as a quarter of the half track
    let lat_scale = if f_y > 0.0 { 0.25 * b / f_y } else { 0.0 };
    let mut lateral = Vec::new();
    let n = 9;
    for side in [b, -b] {
        for k in 0..n {
            let sx = -l + (k as f64 + 0.5) * 2.0 * l / n as f64;
            let g = ((s.v + s.w * sx) / eps).clamp(-1.0, 1.0);
            let f = -f_y * g * lat_scale;
            lateral.push(Arrow {
                from: p.to_global(sx, side),
                to: p.to_global(sx, side + f),
            });
        }
    }
    // the body's instantaneous centre, as the centres' overlay draws it (`-v / w` along the body,
    // which `d_s` is only within the track's length)
    let icr = tracksim_core::kinematics::instant_centres(s, params.vehicle.sprocket_radius_m)
        .filter(|c| c.body_m[1].abs() < 20.0)
        .map(|c| p.to_global(c.body_m[0], c.body_m[1]));
    Footprint {
        body: rect(&p, 0.0, 0.0, l, b),
        tracks: [rect(&p, 0.0, b, l, half_w), rect(&p, 0.0, -b, l, half_w)],
        heading: Arrow {
            from: p.to_global(0.0, 0.0),
            to: p.to_global(1.2 * l, 0.0),
        },
        thrust: [arrow_x(b, s.f_l), arrow_x(-b, s.f_r)],
        resistance: [arrow_x(b, -s.r_l), arrow_x(-b, -s.r_r)],
        lateral,
        offset_point: p.to_global(s.d_s, 0.0),
        icr,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heading_and_sides() {
        let params = Params::default();
        // a thrust of W / 2 draws as the half length
        let half_weight = 0.5 * params.vehicle.mass_kg * params.gravity_m_s2;
        let s = Sample {
            psi: core::f64::consts::FRAC_PI_2,
            f_l: half_weight,
            u: 0.5,
            v: 0.025,
            w: -0.5,
            d_s: 0.05,
            ..Sample::default()
        };
        let f = footprint(&params, &s);
        // heading +Y: the arrow points up, the left track is at -X
        assert!(f.heading.to[1] > 0.5 && f.heading.to[0].abs() < 1e-12);
        assert!(f.tracks[0][0][0] < 0.0 && f.tracks[1][0][0] > 0.0);
        let l = params.vehicle.half_length_m;
        assert!((f.thrust[0].to[1] - l).abs() < 1e-12);
        // turning right: the centre of rotation is on the right (+X here), 1 m away
        let icr = f.icr.unwrap();
        assert!((icr[0] - 1.0).abs() < 1e-12 && (icr[1] - 0.05).abs() < 1e-12);
    }
}
