//! Soil patches: each track on the soil under it.

use tracksim_core::{
    drive::SprocketSchedule,
    ground::{Ground, Region, Shape},
    scenario::{Input, Scenario},
    soil,
};
use tracksim_tests::run;

fn straight_on(ground: Option<Ground>) -> Scenario {
    let mut config = tracksim_core::Config::default();
    config.params.soil = soil::find("heavy-clay").unwrap().soil;
    config.run.t_end_s = 15.0;
    config.run.out_dt_s = 0.05;
    Scenario {
        config,
        input: Input::Sprockets(SprocketSchedule::constant(5.27, 5.27)),
        ground,
    }
}

fn sand(shape: Shape) -> Region {
    Region {
        name: "sand".into(),
        shape,
        soil: Some(soil::find("dry-sand").unwrap().soil),
        mu_x: None,
        mu_y: None,
        slope: None,
    }
}

#[test]
fn a_split_soil_straight_run_yaws_toward_the_weaker_soil() {
    split_soil_yaws(tracksim_core::params::TrackModel::PaperA);
}

#[test]
fn a_split_soil_straight_run_yaws_toward_the_weaker_soil_with_the_contact_patch() {
    split_soil_yaws(tracksim_core::params::TrackModel::ContactPatch);
}

fn split_soil_yaws(model: tracksim_core::params::TrackModel) {
    // heavy clay everywhere, dry sand under the left track (y > 0) or the right one (y < 0)
    let straight_on = |g: Option<Ground>| {
        let mut s = straight_on(g);
        s.config.params.track_model = model;
        s
    };
    let uniform = run(&straight_on(None));
    let e0 = uniform.samples.last().unwrap();
    assert!(
        e0.psi.abs() < 1e-9,
        "a straight run on one soil: {}",
        e0.psi
    );
    let strip = |y0: f64, y1: f64| Ground {
        regions: vec![sand(Shape::Rect {
            x0: -100.0,
            y0,
            x1: 100.0,
            y1,
        })],
    };
    let left = run(&straight_on(Some(strip(0.0, 50.0))));
    let right = run(&straight_on(Some(strip(-50.0, 0.0))));
    let (l, r) = (left.samples.last().unwrap(), right.samples.last().unwrap());
    // the track in sand slips more, so the vehicle turns toward it: left yaws positive
    assert!(l.psi > 0.05, "left track in sand: psi {}", l.psi);
    assert!(r.psi < -0.05, "right track in sand: psi {}", r.psi);
    // Paper A's lumped tracks mirror to the integrator's rounding. The contact patch runs
    // with its lateral sliding inside the stick band (|v + w s| < v_eps) while the right track
    // crosses onto the sand, a stiff regime in which the finite-difference Jacobian (perturbed
    // one way in both runs, not mirrored) leaves the two runs 0.7 % apart in heading; the
    // forces themselves mirror to the bit.
    let tol = match model {
        tracksim_core::params::TrackModel::PaperA => 1e-6,
        tracksim_core::params::TrackModel::ContactPatch => 2e-2,
    };
    assert!(
        (l.psi + r.psi).abs() < tol * l.psi.abs().max(1.0),
        "mirror: {} {}",
        l.psi,
        r.psi
    );
    let s = left.samples[left.samples.len() / 2];
    assert!(
        s.slip_l > s.slip_r,
        "the sand track slips more: {} vs {}",
        s.slip_l,
        s.slip_r
    );
}

#[test]
fn a_patch_entered_mid_run_changes_the_slip_then() {
    // a sand patch across the path from X = 4 m to 6 m
    let patch = Ground {
        regions: vec![sand(Shape::Polygon {
            points: vec![[4.0, -5.0], [6.0, -5.0], [6.0, 5.0], [4.0, 5.0]],
        })],
    };
    let base = run(&straight_on(None));
    let on = run(&straight_on(Some(patch)));
    let mut before = 0;
    let mut inside = 0;
    for (a, b) in base.samples.iter().zip(&on.samples) {
        if b.x < 3.9 {
            // not there yet: the same run (to the integrator's tolerance)
            assert!(
                (a.slip_l - b.slip_l).abs() < 1e-6,
                "t {}: {} vs {}",
                a.t,
                a.slip_l,
                b.slip_l
            );
            before += 1;
        } else if b.x > 4.3 && b.x < 5.7 {
            assert!(
                b.slip_l > a.slip_l + 0.01,
                "t {}: on sand {} vs {}",
                b.t,
                b.slip_l,
                a.slip_l
            );
            inside += 1;
        }
    }
    assert!(
        before > 20 && inside > 20,
        "{before} samples before, {inside} inside"
    );
    // after the patch, back on clay, the slip returns
    let last = (base.samples.last().unwrap(), on.samples.last().unwrap());
    assert!((last.0.slip_l - last.1.slip_l).abs() < 1e-3);
}

#[test]
fn bad_ground_maps_are_refused_with_the_region_named() {
    let bad = Ground {
        regions: vec![sand(Shape::Polygon {
            points: vec![[0.0, 0.0], [1.0, 0.0]],
        })],
    };
    let e = straight_on(Some(bad)).simulate().unwrap_err().to_string();
    assert!(
        e.contains("region 1 `sand`") && e.contains("3 to 10000 vertices"),
        "{e}"
    );
}

#[test]
fn a_contact_patch_entering_a_patch_feels_it_point_by_point() {
    // contact-patch model: the soil is taken per contact point, so the sand acts from the moment
    // the front of the left track is on it, not when the track's centre crosses; before the
    // front reaches it the run is the run without the patch
    let on = run(&on_contact_patch(Some(sand_ahead()), 0.01));
    let off = run(&on_contact_patch(None, 0.01));
    let l = on_half_length();
    let (mut before, mut front_on, mut last_deficit) = (0, 0, 0.0);
    for (a, b) in off.samples.iter().zip(&on.samples) {
        if a.x + l < 3.99 {
            assert!(
                (a.f_l - b.f_l).abs() < 1e-2,
                "t {}: {} vs {}",
                a.t,
                a.f_l,
                b.f_l
            );
            before += 1;
        } else if a.x + l > 4.2 && a.x < 3.95 {
            // the front 0.2 m or more on the sand, the centre still on clay: the weaker sand
            // lowers the thrust, by ten times the tolerance above or more (half a newton at
            // 0.2 m: the front carries the least stress, its shear displacement the smallest),
            // and the more the longer the piece on sand
            let deficit = a.f_l - b.f_l;
            assert!(
                deficit > 0.1 && deficit > last_deficit - 1e-2,
                "t {}: the front on sand lowers the thrust: {} vs {} (deficit before {last_deficit})",
                a.t,
                a.f_l,
                b.f_l
            );
            last_deficit = deficit;
            front_on += 1;
        }
    }
    assert!(before > 100 && front_on > 20, "{before} {front_on}");
}

/// Sand ahead of the left track (the region `y >= 0` from `X = 4 m`).
fn sand_ahead() -> Ground {
    Ground {
        regions: vec![sand(Shape::Rect {
            x0: 4.0,
            y0: 0.0,
            x1: 100.0,
            y1: 50.0,
        })],
    }
}

/// The straight run on the contact-patch model, sampled every `out_dt_s`.
fn on_contact_patch(ground: Option<Ground>, out_dt_s: f64) -> Scenario {
    let mut sc = straight_on(ground);
    sc.config.params.track_model = tracksim_core::params::TrackModel::ContactPatch;
    sc.config.run.out_dt_s = out_dt_s;
    sc
}

fn on_half_length() -> f64 {
    straight_on(None).config.params.vehicle.half_length_m
}

fn ramp(shape: Shape, soil: Option<&str>) -> Region {
    Region {
        name: "ramp".into(),
        shape,
        soil: soil.map(|s| soil::find(s).unwrap().soil),
        mu_x: None,
        mu_y: None,
        slope: Some(tracksim_core::slope::Slope {
            grade: 0.1,
            uphill_dir_rad: 0.0,
        }),
    }
}

#[test]
fn a_ramp_region_is_the_global_slope_where_the_vehicle_is_on_it() {
    // a 1:10 ramp rising along +X covering the whole run: the same run as the slope key
    let all = Shape::Rect {
        x0: -100.0,
        y0: -100.0,
        x1: 100.0,
        y1: 100.0,
    };
    for model in [
        tracksim_core::params::TrackModel::PaperA,
        tracksim_core::params::TrackModel::ContactPatch,
    ] {
        let mut on_map = straight_on(Some(Ground {
            regions: vec![ramp(all.clone(), None)],
        }));
        on_map.config.params.track_model = model;
        let mut global = straight_on(None);
        global.config.params.track_model = model;
        global.config.params.slope.grade = 0.1;
        global.config.run.h_max_s = tracksim_core::ground::GROUND_H_MAX_S;
        let (a, b) = (run(&on_map), run(&global));
        let (ea, eb) = (a.samples.last().unwrap(), b.samples.last().unwrap());
        assert!(
            (ea.x - eb.x).abs() < 1e-6 * eb.x.abs() && (ea.u - eb.u).abs() < 1e-6,
            "{model:?}: ramp region {} m {} m/s, global slope {} m {} m/s",
            ea.x,
            ea.u,
            eb.x,
            eb.u
        );
        let mut flat = straight_on(None);
        flat.config.params.track_model = model;
        let flat = run(&flat);
        let ef = flat.samples.last().unwrap();
        // the same sprocket speeds climbing: more slip, less distance
        assert!(
            eb.slip_l > 1.2 * ef.slip_l && eb.x < ef.x,
            "{model:?}: climbing slip {} at {} m, flat {} at {} m",
            eb.slip_l,
            eb.x,
            ef.slip_l,
            ef.x
        );
    }
}

#[test]
fn a_ramp_entered_mid_run_slows_the_vehicle_then() {
    // flat until X = 5 m, then a 1:10 ramp up (on the soil below); a sand patch on top of the
    // ramp from X = 10.5 m keeps the ramp's slope
    let g = Ground {
        regions: vec![
            ramp(
                Shape::Rect {
                    x0: 5.0,
                    y0: -50.0,
                    x1: 100.0,
                    y1: 50.0,
                },
                None,
            ),
            sand(Shape::Rect {
                x0: 10.5,
                y0: -50.0,
                x1: 100.0,
                y1: 50.0,
            }),
        ],
    };
    let base = run(&straight_on(None));
    let on = run(&straight_on(Some(g)));
    let mut climbing = 0;
    for (a, b) in base.samples.iter().zip(&on.samples) {
        if b.x < 4.9 {
            assert!((a.u - b.u).abs() < 1e-6, "t {}: flat so far", a.t);
        } else if b.x > 6.0 && b.x < 9.5 {
            // gravity along the ramp: g sin(atan 0.1) = 0.976 m/s^2 backwards
            climbing += 1;
            assert!(b.u < a.u, "t {}: slower on the ramp", a.t);
        }
    }
    assert!(climbing > 5, "{climbing}");
    let end = on.samples.last().unwrap();
    assert!(end.x > 11.0, "reaches the sand on the ramp: {}", end.x);
}

#[test]
fn a_region_with_neither_soil_nor_slope_is_refused() {
    let mut r = sand(Shape::Rect {
        x0: 0.0,
        y0: 0.0,
        x1: 1.0,
        y1: 1.0,
    });
    r.soil = None;
    let e = straight_on(Some(Ground { regions: vec![r] }))
        .simulate()
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("region 1 `sand`") && e.contains("a soil or a slope"),
        "{e}"
    );
}

#[test]
fn samples_on_a_ground_map_follow_the_ground_between_steps() {
    // The adaptive integrator evaluates its stages with the pose predicted to the stage's time
    // (`OdeSystem::rates_read_quadratures`). With the pose of the step's start, the end rates
    // saw the ground 16 mm behind the vehicle (a 20 ms step at 0.79 m/s), and the samples
    // between steps (Hermite over those rates) swung w by 6e-5 rad/s and the left thrust
    // between -13 and 510 N at 50 Hz, one period a step, while the track crossed into the
    // sand; the steps' own ends were right. A fine RK4 run (all states in its stages) is the
    // reference.
    let mut sc = on_contact_patch(Some(sand_ahead()), 0.002);
    sc.config.run.t_end_s = 6.5;
    let adaptive = run(&sc);
    sc.config.run.integrator = tracksim_core::config::IntegratorKind::Rk4;
    sc.config.run.dt_s = 1e-4;
    let reference = run(&sc);
    assert_eq!(adaptive.samples.len(), reference.samples.len());
    let (mut worst_w, mut worst_f): (f64, f64) = (0.0, 0.0);
    for (a, b) in adaptive.samples.iter().zip(&reference.samples) {
        assert!((a.x - b.x).abs() < 1e-6, "t {}: x {} vs {}", a.t, a.x, b.x);
        worst_w = worst_w.max((a.w - b.w).abs());
        worst_f = worst_f
            .max((a.f_l - b.f_l).abs())
            .max((a.f_r - b.f_r).abs());
    }
    // (seen: 2e-7 rad/s and 0.05 N; the thrusts range 34-260 N. Before: x off by 1e-6 m, the
    // thrust by 100 N)
    assert!(
        worst_w < 1e-6 && worst_f < 0.5,
        "w {worst_w:e} rad/s, thrust {worst_f:e} N"
    );
}
