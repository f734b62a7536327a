//! What the bundled lessons tell a class holds in the model: each step's "watch" and the
//! numbers its text quotes, checked on the runs a student gets by following the lesson and
//! putting every suggested value on its control in turn.

use tracksim_core::{Run, Sample};
use tracksim_web::Session;

/// The runs of the lesson whose name starts with `name`: its start, then one after each step's
/// suggested value is set (the values add up, as they do when a student sets each in turn).
fn lesson_runs(name: &str) -> Vec<Run> {
    let lesson = tracksim_web::lesson::bundled()
        .iter()
        .find(|l| l.name.starts_with(name))
        .unwrap_or_else(|| panic!("no bundled lesson `{name}`"));
    let mut s = Session::default();
    s.start_lesson(&lesson.name).unwrap();
    let mut runs = vec![settled(&mut s)];
    for (k, step) in lesson.steps.iter().enumerate() {
        s.lesson_step(k).unwrap();
        s.set_param(&step.control, step.try_value).unwrap();
        runs.push(settled(&mut s));
    }
    runs
}

/// The session's run once every slice of it is computed.
fn settled(s: &mut Session) -> Run {
    for _ in 0..10_000 {
        if !s.tick() {
            break;
        }
    }
    s.run().expect("a run").clone()
}

fn end(r: &Run) -> Sample {
    *r.samples.last().unwrap()
}

/// The turning radius `V / |w|` averaged over the run's second half (its steady turn), m.
fn radius(r: &Run) -> f64 {
    let half = &r.samples[r.samples.len() / 2..];
    half.iter()
        .map(|s| s.u.hypot(s.v) / s.w.abs().max(1e-12))
        .sum::<f64>()
        / half.len() as f64
}

/// How far the end point moved from one run to the next, m.
fn moved(a: &Run, b: &Run) -> f64 {
    let (p, q) = (end(a), end(b));
    (p.x - q.x).hypot(p.y - q.y)
}

/// The kinematic radius `b (w_L + w_R) / (w_L - w_R)` of paper A's vehicle (b = 0.369 m).
fn kinematic(r: &Run) -> f64 {
    let s = end(r);
    0.369 * (s.omega_l + s.omega_r) / (s.omega_l - s.omega_r)
}

#[test]
fn turning_wider_than_the_track_speeds_say() {
    let r = lesson_runs("Why a tracked vehicle turns wider");
    // the text's kinematic radii, and the watch's figures: wider than kinematic both times
    assert!(
        (kinematic(&r[0]) - 0.80).abs() < 0.005,
        "{}",
        kinematic(&r[0])
    );
    assert!(
        (kinematic(&r[1]) - 1.18).abs() < 0.005,
        "{}",
        kinematic(&r[1])
    );
    assert!((radius(&r[0]) - 0.87).abs() < 0.01, "{}", radius(&r[0]));
    assert!((radius(&r[1]) - 1.35).abs() < 0.01, "{}", radius(&r[1]));
    // less lateral friction: tighter, towards the kinematic turn; a larger K: wider
    assert!(radius(&r[2]) < radius(&r[1]) && radius(&r[2]) > kinematic(&r[2]));
    assert!(radius(&r[3]) > radius(&r[2]));
}

#[test]
fn lateral_friction_opens_the_turn_a_wider_vehicle_tightens_it_a_longer_one_opens_it() {
    let r = lesson_runs("Lateral friction");
    // the moment the text quotes: mu_y W L / 4 (L = 2 l), all of it in a pivot
    let mut s = Session::default();
    s.start_lesson("Lateral friction and the turning threshold")
        .unwrap();
    s.set_param("omega_l", 5.0).unwrap();
    s.set_param("omega_r", -5.0).unwrap();
    let p = &s.settings().config.params;
    let (w, l, mu) = (
        p.vehicle.mass_kg * p.gravity_m_s2,
        p.vehicle.half_length_m,
        p.friction.mu_y,
    );
    let m = end(&settled(&mut s)).m_lat;
    assert!((m / (mu * w * 2.0 * l / 4.0) - 1.0).abs() < 0.01, "{m} N m");
    assert!(radius(&r[1]) > 10.0 * radius(&r[0]), "barely turns");
    assert!(radius(&r[2]) < radius(&r[1]));
    assert!(radius(&r[3]) > radius(&r[2]));
}

#[test]
fn clay_and_sand_in_the_order_the_lesson_says() {
    let r = lesson_runs("Clay against sand");
    // the cohesion: wider, about half a metre; the friction angle on sand: more, about 0.6 m;
    // the shear modulus most, about 1.5 m
    assert!(radius(&r[1]) > radius(&r[0]));
    let (c, phi, k) = (
        moved(&r[0], &r[1]),
        moved(&r[1], &r[2]),
        moved(&r[2], &r[3]),
    );
    assert!((c - 0.5).abs() < 0.1, "{c}");
    assert!((phi - 0.6).abs() < 0.1 && phi > c, "{phi}");
    assert!((k - 1.5).abs() < 0.2 && k > phi, "{k}");
    assert!(end(&r[3]).slip_l > end(&r[2]).slip_l);
    // on the clay the friction angle alone moves nothing
    let mut s = Session::default();
    s.start_lesson("Clay against sand").unwrap();
    let clay = settled(&mut s);
    s.set_param("phi", 0.4887).unwrap();
    assert!(moved(&clay, &settled(&mut s)) < 0.01);
}

#[test]
fn the_crawler_s_drive_force_follows_its_resistances() {
    let r = lesson_runs("Why paper B's crawler");
    let f = |k: usize| end(&r[k]).f_l;
    // f 0.2 -> 0.3: in proportion, the speed regulated
    assert!((f(1) / f(0) - 1.5).abs() < 0.01, "{}", f(1) / f(0));
    assert!((end(&r[1]).u / end(&r[0]).u - 1.0).abs() < 0.01);
    // a 1:10 grade at f = 0.3: a third more (half as much again at f = 0.2)
    assert!((f(2) / f(1) - 4.0 / 3.0).abs() < 0.01, "{}", f(2) / f(1));
    // a heavier machine: every resistance with the weight
    let m0 = 219_000.0;
    assert!(
        (f(3) / f(2) - 300_000.0 / m0).abs() < 0.01,
        "{}",
        f(3) / f(2)
    );
}

#[test]
fn the_byte_chain_does_what_the_lesson_says() {
    let r = lesson_runs("The RC byte chain");
    let (a, b) = (end(&r[0]), end(&r[1]));
    // less throttle: both fall, the right one far more, to reversing
    assert!(b.omega_l < a.omega_l && b.omega_r < a.omega_r);
    assert!(a.omega_l - b.omega_l < 0.2 * (a.omega_r - b.omega_r));
    assert!(b.omega_r < 0.0);
    // Channel 4 at 128: straight, equal speeds
    let c = end(&r[2]);
    assert!((c.omega_l - c.omega_r).abs() < 1e-9 && c.y.abs() < 1e-6);
    // half the battery: the speeds fall by more than half, still straight
    let d = end(&r[3]);
    assert!(d.omega_l < 0.5 * c.omega_l && d.y.abs() < 1e-6);
    // a higher gear ratio: slower sprockets
    assert!(end(&r[4]).omega_l < d.omega_l);
}

#[test]
fn a_side_slope_is_held_by_the_lateral_friction_up_to_mu_y() {
    let r = lesson_runs("Climbing a slope");
    // steeper: slower over the ground, more slip
    assert!(end(&r[1]).u < end(&r[0]).u && end(&r[1]).slip_l > end(&r[0]).slip_l);
    // across the slope: the path hardly moves and the heading stays
    let side = end(&r[2]);
    assert!(side.y.abs() < 0.1 && side.psi.abs() < 1e-6, "{side:?}");
    // more resistance loads the tracks
    assert!(end(&r[3]).f_l > end(&r[2]).f_l);
    // past a grade of mu_y (0.55) the vehicle slides
    let mut s = Session::default();
    s.start_lesson("Climbing a slope").unwrap();
    s.set_param("grade_dir", core::f64::consts::FRAC_PI_2)
        .unwrap();
    s.set_param("grade", 0.6).unwrap();
    assert!(end(&settled(&mut s)).y.abs() > 1.0);
}

#[test]
fn the_thrust_slip_curve_ends_in_a_stall_where_the_lesson_says() {
    let r = lesson_runs("The Janosi-Hanamoto thrust-slip curve");
    let (a, b) = (end(&r[0]), end(&r[1]));
    assert!(b.slip_l > a.slip_l && (b.f_l - a.f_l).abs() < 1e-6);
    let c = end(&r[2]);
    assert!(c.f_l > b.f_l && c.slip_l > b.slip_l);
    // the watch's figures: 294 N needed, 269 N available, a stall
    assert!((c.f_l - 294.0).abs() < 1.0, "{}", c.f_l);
    assert!(end(&r[3]).slip_l > 0.9);
}

#[test]
fn an_open_loop_path_moves_with_the_ground_and_the_load() {
    let r = lesson_runs("Open against closed loop");
    assert!(moved(&r[0], &r[1]) > 0.1);
    assert!(moved(&r[2], &r[3]) > 0.1);
    // the bytes were chosen for a 0.8 m turn
    assert!((radius(&r[0]) - 0.8).abs() < 0.01, "{}", radius(&r[0]));
}
