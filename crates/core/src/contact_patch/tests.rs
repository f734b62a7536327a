//! The contact patch against the classical integral and a brute-force quadrature.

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
fn pieces_of_a_patch_add_up_to_the_whole() {
    // a patch cut anywhere (a soil boundary) on one soil integrates to the whole patch, to
    // the quadrature's tolerance, and the whole patch as one piece is the patch to the bit
    let p = patch();
    let l = p.half_length_m;
    let t = Track {
        y_m: 0.369,
        belt_m_s: 1.2,
        load_n: 735.75,
    };
    for (u, v, w) in [
        (1.0, 0.0, 0.0),
        (0.9, 0.05, 0.4),
        (0.2, -0.02, 1.5),
        (-0.3, 0.1, -0.8),
    ] {
        let whole = p.forces(&t, u, v, w);
        assert_eq!(whole, p.forces_between(&t, u, v, w, -l, l));
        for c in [-0.5, -0.1, 0.0, 0.2333, 0.57] {
            let (a, b) = (
                p.forces_between(&t, u, v, w, -l, c),
                p.forces_between(&t, u, v, w, c, l),
            );
            let scale = t.load_n * p.tan_phi;
            for (x, y) in [
                (a.fx_n + b.fx_n, whole.fx_n),
                (a.fy_n + b.fy_n, whole.fy_n),
                ((a.mz_n_m + b.mz_n_m) / l, whole.mz_n_m / l),
            ] {
                assert!(
                    (x - y).abs() < 1e-4 * scale,
                    "cut {c} at {u} {v} {w}: {x} vs {y}"
                );
            }
        }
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
            (f.fx_n - expect).abs() < 1e-4 * fmax,
            "i {i}: {} vs {expect}",
            f.fx_n
        );
        assert!(f.fy_n.abs() < 1e-9 && f.mz_n_m.abs() < 1e-9);
    }
}

/// The forces by a uniform midpoint rule of 100 000 points, written out independently.
fn brute_force(p: &Patch, t: &Track, u: f64, v: f64, w: f64) -> PatchForces {
    let l = p.half_length_m;
    let m = 100_000;
    let ds = 2.0 * l / m as f64;
    let (mut fx, mut fy, mut mz) = (0.0, 0.0, 0.0);
    let vsx = u - w * t.y_m - t.belt_m_s;
    let s_in = if t.belt_m_s >= 0.0 { l } else { -l };
    let belt = t.belt_m_s.abs().max(p.stick_speed_m_s);
    let sign = if t.belt_m_s >= 0.0 { 1.0 } else { -1.0 };
    for k in 0..m {
        let s = -l + (k as f64 + 0.5) * ds;
        let vsy = v + w * s;
        let time = (s_in - s).abs() / belt;
        let jx = vsx * time;
        let jy = (v * (s_in - s) + 0.5 * w * (s_in * s_in - s * s)) / belt * sign;
        let j = (jx * jx + jy * jy).sqrt();
        let vs = (vsx * vsx + vsy * vsy).sqrt();
        let tau = (p.cohesion_pa * p.area_m2 + t.load_n * p.pressure_shape(s) * p.tan_phi)
            / (2.0 * l)
            * (1.0 + p.settings.slip_speed_gain_s_m * vs)
            * (1.0 - (-j / p.shear_modulus_m).exp());
        let d = if vs > 0.0 {
            1.0 / vs.max(p.stick_speed_m_s)
        } else {
            0.0
        };
        fx += -tau * vsx * d * ds;
        fy += -tau * vsy * d * ds;
        mz += -tau * vsy * d * s * ds;
    }
    PatchForces {
        fx_n: fx,
        fy_n: fy,
        mz_n_m: mz,
    }
}

#[test]
fn converges_with_the_number_of_points() {
    // Seeded random patches, pressure shapes and motions (driving, braking, reversing,
    // turning, pivoting, skidding): the graded 3-point rule agrees with the brute force to
    // 1e-4 of the largest stress force (over 16 000 cases of four other seeds the worst is 7.5e-5;
    // the cases that need the grading are the s1 dip just beyond the patch's end, the
    // road-wheel arches and the stress dip where the lateral displacement returns to zero)
    let mut rng = crate::rng::Rng::new(0x9e37_79b9_7f4a_7c15);
    let mut next = || rng.unit();
    let mut worst = 0.0f64;
    for case in 0..1600 {
        let l = 0.1 + 2.0 * next();
        let p = Patch {
            half_length_m: l,
            area_m2: 0.2 * l,
            cohesion_pa: if next() < 0.3 { 2000.0 * next() } else { 0.0 },
            tan_phi: 0.3 + 0.8 * next(),
            shear_modulus_m: 0.001 + 0.03 * next(),
            stick_speed_m_s: 0.01,
            settings: ContactPatch {
                cg_offset_m: (next() - 0.5) * 0.6 * l,
                road_wheels: if next() < 0.5 {
                    0.0
                } else {
                    libm::floor(2.0 + 6.0 * next())
                },
                peak_amplitude: next(),
                slip_speed_gain_s_m: next(),
            },
        };
        let b = 0.2 + next();
        let belt = (next() - 0.3) * 3.0;
        let t = Track {
            y_m: if next() < 0.5 { b } else { -b },
            belt_m_s: belt,
            load_n: 1000.0,
        };
        let u = belt * (1.2 * next() - 0.1);
        let v = (next() - 0.5) * 0.4;
        let w = if case % 10 == 0 {
            0.0
        } else {
            (next() - 0.5) * 3.0
        };
        let f = p.forces(&t, u, v, w);
        let r = brute_force(&p, &t, u, v, w);
        let scale = (t.load_n * p.tan_phi + p.cohesion_pa * p.area_m2)
            * (1.0 + p.settings.slip_speed_gain_s_m * 3.0);
        let e = (f.fx_n - r.fx_n)
            .abs()
            .max((f.fy_n - r.fy_n).abs())
            .max((f.mz_n_m - r.mz_n_m).abs() / l)
            / scale;
        assert!(e < 1e-4, "case {case}: {e:e}, {f:?} vs {r:?}");
        worst = worst.max(e);
    }
    assert!(worst > 0.0);
}

#[test]
fn the_points_integrate_to_the_patch_forces() {
    // a fine midpoint rule over the points' stresses (times the belt width) gives the forces the
    // quadrature does, for driving, braking, pivoting and reversing tracks
    let patch = Patch {
        half_length_m: 0.58,
        area_m2: 0.129,
        cohesion_pa: 800.0,
        tan_phi: 0.6,
        shear_modulus_m: 0.02,
        stick_speed_m_s: 0.01,
        settings: ContactPatch {
            cg_offset_m: 0.05,
            slip_speed_gain_s_m: 0.3,
            ..ContactPatch::default()
        },
    };
    let l = patch.half_length_m;
    let width = patch.area_m2 / (2.0 * l);
    for (belt, u, v, w) in [
        (1.1, 0.8, 0.02, -0.6),
        (0.3, 0.5, -0.05, 0.4),
        (-0.7, 0.0, 0.0, 1.2),
        (-0.9, -0.8, 0.03, -0.2),
    ] {
        let t = Track {
            y_m: 0.369,
            belt_m_s: belt,
            load_n: 735.0,
        };
        let f = patch.forces(&t, u, v, w);
        let n = 200_000;
        let (mut fx, mut fy, mut mz) = (0.0, 0.0, 0.0);
        for k in 0..n {
            let s = -l + (k as f64 + 0.5) * 2.0 * l / n as f64;
            let p = patch.point(&t, u, v, w, s);
            let ds = 2.0 * l / n as f64;
            fx += p.stress_pa[0] * width * ds;
            fy += p.stress_pa[1] * width * ds;
            mz += s * p.stress_pa[1] * width * ds;
        }
        let scale = f.fx_n.abs().max(f.fy_n.abs()).max(1.0);
        assert!(
            (fx - f.fx_n).abs() < 1e-3 * scale,
            "{belt} {u} {v} {w}: fx {fx} against {}",
            f.fx_n
        );
        assert!(
            (fy - f.fy_n).abs() < 1e-3 * scale,
            "fy {fy} against {}",
            f.fy_n
        );
        assert!(
            (mz - f.mz_n_m).abs() < 1e-3 * scale * l,
            "mz {mz} against {}",
            f.mz_n_m
        );
    }
}
