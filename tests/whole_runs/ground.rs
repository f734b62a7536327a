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
        soil: soil::find("dry-sand").unwrap().soil,
        mu_x: None,
        mu_y: None,
    }
}

#[test]
fn a_split_soil_straight_run_yaws_toward_the_weaker_soil() {
    // heavy clay everywhere, dry sand under the left track (y > 0) or the right one (y < 0)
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
    assert!(
        (l.psi + r.psi).abs() < 1e-6 * l.psi.abs().max(1.0),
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
