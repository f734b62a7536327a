//! Physics invariants of the vehicle model (docs/model.md section 2).

use tracksim_core::{config::IntegratorKind, drive::SprocketSchedule, scenario::Input, Scenario};
use tracksim_tests::{end, end_distance, path_length, preset, run};

fn with_sprockets(mut sc: Scenario, omega_l: f64, omega_r: f64) -> Scenario {
    sc.input = Input::Sprockets(SprocketSchedule::constant(omega_l, omega_r));
    sc
}

#[test]
fn straight_run_keeps_y_and_psi_zero() {
    for name in ["paper-a-straight", "slope-climb"] {
        let r = run(&preset(name));
        for s in &r.samples {
            assert!(
                s.y.abs() < 1e-12 && s.psi.abs() < 1e-12 && s.v.abs() < 1e-12,
                "{name} at t={}",
                s.t
            );
        }
        assert!(end(&r).x > 7.0, "{name} moves forward");
    }
}

#[test]
fn swapping_the_sprockets_mirrors_the_path() {
    for (name, integrator) in [
        ("paper-a-right-turn", IntegratorKind::Rk4),
        ("paper-a-left-turn", IntegratorKind::Adaptive),
        ("pivot-turn", IntegratorKind::Rk4),
    ] {
        let mut sc = preset(name);
        sc.config.run.integrator = integrator;
        let Input::Sprockets(s) = &sc.input else {
            panic!("{name} is a sprocket preset")
        };
        let mut mirror = sc.clone();
        mirror.input = Input::Sprockets(s.mirrored());
        let (a, b) = (run(&sc), run(&mirror));
        assert_eq!(a.samples.len(), b.samples.len());
        // RK4 computes the mirror to rounding; the adaptive scheme's one-sided difference
        // Jacobian picks slightly different steps, so the mirror holds to its tolerance.
        let tol = if integrator == IntegratorKind::Rk4 {
            1e-9
        } else {
            1e-5
        };
        for (p, q) in a.samples.iter().zip(&b.samples) {
            assert!((p.x - q.x).abs() < tol, "{name} x at t={}", p.t);
            assert!((p.y + q.y).abs() < tol, "{name} y at t={}", p.t);
            assert!((p.psi + q.psi).abs() < tol, "{name} psi at t={}", p.t);
            assert!((p.d_s - q.d_s).abs() < tol, "{name} d_s at t={}", p.t);
        }
    }
}

#[test]
fn paper_turns_turn_the_way_their_names_say() {
    let right = end(&run(&preset("paper-a-right-turn")));
    let left = end(&run(&preset("paper-a-left-turn")));
    assert!(right.w < 0.0 && right.psi < -1.0, "clockwise");
    assert!(left.w > 0.0 && left.psi > 1.0, "counter-clockwise");
    // slip makes the radius larger than the kinematic 0.80 m (model.md section 2)
    let radius = right.u.hypot(right.v) / right.w.abs();
    assert!(radius > 0.80 && radius < 1.2, "radius {radius}");
}

#[test]
fn strong_soil_and_low_lateral_friction_give_the_kinematic_radius() {
    // half paper A's right-turn speeds: same kinematic radius b (wL + wR) / (wL - wR) = 0.802 m
    let (wl, wr) = (3.825, 1.415);
    let kinematic = 0.369 * (wl + wr) / (wl - wr);
    let radius = |c: f64, k: f64, mu_y: f64| {
        let mut sc = with_sprockets(preset("paper-a-right-turn"), wl, wr);
        sc.config.run.integrator = IntegratorKind::Adaptive;
        sc.config.run.t_end_s = 20.0;
        sc.config.set("c", c).unwrap();
        sc.config.set("K", k).unwrap();
        sc.config.set("mu_y", mu_y).unwrap();
        sc.config.set("mu_x", 0.01).unwrap();
        let e = end(&run(&sc));
        // radius of the track-speed kinematics: distance of the instantaneous centre from the x axis
        e.u / e.w.abs()
    };
    let soft = radius(0.6895, 0.006, 0.55);
    let strong = radius(1.0e6, 1.0e-4, 0.05);
    let err_soft = (soft - kinematic).abs() / kinematic;
    let err_strong = (strong - kinematic).abs() / kinematic;
    assert!(
        err_strong < 2e-3,
        "strong soil: {strong} vs kinematic {kinematic}"
    );
    assert!(err_soft > 10.0 * err_strong, "soft soil slips more: {soft}");
}

#[test]
fn steady_turn_offset_matches_lateral_balance() {
    // v' = 0 in a steady turn: m u w = F_lat = 4 f_y d_s  =>  d_s = L a_y / (2 mu_y g)
    for name in ["paper-a-right-turn", "paper-a-left-turn"] {
        let sc = preset(name);
        let e = end(&run(&sc));
        let p = &sc.config.params;
        let a_y = e.u * e.w;
        let predicted =
            2.0 * p.vehicle.half_length_m * a_y.abs() / (2.0 * p.friction.mu_y * p.gravity_m_s2);
        assert!(
            (e.d_s - predicted).abs() < 0.01 * predicted,
            "{name}: d_s {} vs {predicted}",
            e.d_s
        );
        assert!(
            e.d_s > 0.0,
            "the turning centre moves forward of the centre of gravity"
        );
    }
}

#[test]
fn halving_the_step_moves_the_paper_turns_less_than_a_millimetre() {
    for name in ["paper-a-right-turn", "paper-a-left-turn"] {
        let a = preset(name);
        let mut b = a.clone();
        b.config.run.dt_s = a.config.run.dt_s / 2.0;
        let d = end_distance(&run(&a), &run(&b));
        assert!(d < 1e-3, "{name}: {d} m");
    }
}

#[test]
fn adaptive_integrator_agrees_with_a_converged_run() {
    for (name, t_end) in [
        ("paper-a-right-turn", 10.0),
        ("paper-a-right-turn", 100.0),
        ("pivot-turn", 10.0),
    ] {
        let mut fine = preset(name);
        fine.config.run.integrator = IntegratorKind::Rk4;
        fine.config.run.t_end_s = t_end;
        fine.config.run.dt_s = 2.5e-4;
        fine.config.run.out_dt_s = 1.0;
        let mut adaptive = fine.clone();
        adaptive.config.run.integrator = IntegratorKind::Adaptive;
        let (a, f) = (run(&adaptive), run(&fine));
        let d = end_distance(&a, &f);
        assert!(d < 1e-3, "{name} {t_end} s: {d} m");
        assert!((end(&a).psi - end(&f).psi).abs() < 1e-3);
        // the whole point of the adaptive scheme: far fewer steps
        assert!(a.stats.steps * 20 < f.stats.steps, "{:?}", a.stats);
    }
}

#[test]
fn stick_band_speed_barely_matters() {
    // Measured: 1 cm/s -> 1 mm/s moves the 10 s end point by about 2.4 cm on a 7.4 m path
    // (0.33 %), all of it from the start-up transient; the steady turn changes by < 0.02 %.
    for name in ["paper-a-right-turn", "paper-a-left-turn"] {
        let at = |eps: f64| {
            let mut sc = preset(name);
            sc.config.run.integrator = IntegratorKind::Adaptive;
            sc.config.run.rtol = 1e-8;
            sc.config.set("v_eps", eps).unwrap();
            run(&sc)
        };
        let (coarse, mid, fine) = (at(0.01), at(0.003), at(0.001));
        let len = path_length(&fine);
        let d = end_distance(&coarse, &fine);
        assert!(d < 0.005 * len, "{name}: {d} m over {len} m");
        // converging as the band shrinks
        assert!(end_distance(&mid, &fine) < end_distance(&coarse, &mid));
        let (c, f) = (end(&coarse), end(&fine));
        assert!(
            (c.w - f.w).abs() < 5e-4 * f.w.abs(),
            "steady yaw rate {} vs {}",
            c.w,
            f.w
        );
        assert!((c.u - f.u).abs() < 5e-4 * f.u.abs());
    }
}

#[test]
fn finite_with_stopped_sprockets_and_zero_yaw_rate() {
    // Both sprockets stopped from 0.79 m/s: the tracks skid, the vehicle brakes to rest. At rest
    // a locked track is the stiffest state of the model (the Janosi shear slope over the stick
    // band, a time constant of ~15 us), so RK4 at 1 ms reports itself unstable and the adaptive
    // scheme runs it.
    let mut sc = with_sprockets(preset("paper-a-straight"), 0.0, 0.0);
    sc.config.run.integrator = IntegratorKind::Rk4;
    assert!(sc
        .simulate()
        .unwrap_err()
        .to_string()
        .contains("RK4 step too large"));
    sc.config.run.integrator = IntegratorKind::Adaptive;
    let r = run(&sc);
    for s in &r.samples {
        assert!(s.values().iter().all(|v| v.is_finite()), "t={}", s.t);
    }
    let e = end(&r);
    assert!(e.u.abs() < 1e-3, "stopped: u = {}", e.u);
    // braking decelerates at about (tan(phi) + mu_x) g: distance ~ V0^2 / (2 a)
    let a = (0.5934f64.tan() * 0.995 + 0.2) * 9.81;
    assert!(
        (e.x - 0.79f64.powi(2) / (2.0 * a)).abs() < 0.01,
        "braking distance {}",
        e.x
    );
    // one sprocket stopped from rest: a pivot about the stopped track
    let mut sc = with_sprockets(preset("pivot-turn"), 0.0, 5.0);
    sc.config.params.initial_speed_m_s = 0.0;
    sc.config.run.integrator = IntegratorKind::Adaptive;
    let r = run(&sc);
    assert!(r
        .samples
        .iter()
        .all(|s| s.values().iter().all(|v| v.is_finite())));
    assert!(end(&r).psi > 1.0, "turns left about the stopped left track");
}

#[test]
fn locked_tracks_on_a_slope_hold_or_slide_as_friction_says() {
    let locked = |grade: f64, phi: f64, mu_x: f64| {
        let mut sc = with_sprockets(preset("slope-climb"), 0.0, 0.0);
        sc.config.params.initial_speed_m_s = 0.0;
        sc.config.run.t_end_s = 2.0;
        sc.config.run.integrator = IntegratorKind::Adaptive;
        sc.config.set("grade", grade).unwrap();
        sc.config.set("phi", phi).unwrap();
        sc.config.set("c", 0.0).unwrap();
        sc.config.set("mu_x", mu_x).unwrap();
        run(&sc)
    };
    // 1:10 grade on paper A's soil: tan(alpha) = 0.1 < tan(phi) + mu_x = 0.87 -> holds (creeps < 1 mm)
    let hold = locked(0.1, 0.5934, 0.2);
    assert!(end(&hold).x.abs() < 1e-3, "creep {} m", end(&hold).x);
    // 1:2 grade on a slippery soil: 0.5 > tan(0.05) + 0.05 -> slides with a = g (sin a - (tan phi b(1) + mu_x) cos a)
    let slide = locked(0.5, 0.05, 0.05);
    let alpha = 0.5f64.atan();
    let bracket1 = 1.0 - 0.006 / 1.16 * (1.0 - (-1.16f64 / 0.006).exp());
    let a = 9.81 * (alpha.sin() - (0.05f64.tan() * bracket1 + 0.05) * alpha.cos());
    let e = end(&slide);
    assert!(
        (e.u - (-a * 2.0)).abs() < 0.01 * a * 2.0,
        "sliding speed {} vs {}",
        e.u,
        -a * 2.0
    );
}

#[test]
fn as_printed_switch_drops_the_turning_centre_shift() {
    let mut sc = preset("paper-a-right-turn");
    sc.config.set("as_printed", 1.0).unwrap();
    let r = run(&sc);
    // without the u w term nothing drives v: it stays zero and so does d_s
    assert!(r
        .samples
        .iter()
        .all(|s| s.v.abs() < 1e-12 && s.d_s.abs() < 1e-12));
    let coupled = run(&preset("paper-a-right-turn"));
    let apart = r
        .samples
        .iter()
        .zip(&coupled.samples)
        .map(|(a, b)| (a.x - b.x).hypot(a.y - b.y))
        .fold(0.0, f64::max);
    assert!(
        apart > 0.05,
        "the switch matters: paths at most {apart} m apart"
    );
}

#[test]
fn unstable_fixed_step_is_reported_not_returned() {
    let mut sc = preset("paper-a-straight");
    sc.config.run.integrator = IntegratorKind::Rk4;
    sc.config.set("dt", 0.05).unwrap();
    sc.config.set("K", 1e-4).unwrap();
    let e = sc.simulate().unwrap_err().to_string();
    assert!(e.contains("stopped at t =") && e.contains("u ="), "{e}");
}

#[test]
fn bad_parameters_are_errors_naming_the_key() {
    for (key, value) in [
        ("m", -1.0),
        ("mu_y", f64::NAN),
        ("l", 0.0),
        ("dt", f64::INFINITY),
    ] {
        let mut sc = preset("paper-a-straight");
        let err = sc.config.set(key, value).unwrap_err().to_string();
        assert!(err.contains(&format!("`{key}`")), "{err}");
        // writing the field directly is caught by validation before the run
        let spec = tracksim_core::config::spec(key).unwrap();
        (spec.put)(&mut sc.config, value);
        let err = sc.simulate().unwrap_err().to_string();
        assert!(err.contains(&format!("`{key}`")), "{err}");
    }
}

#[test]
fn a_run_advanced_in_pieces_matches_one_call() {
    for integrator in [IntegratorKind::Rk4, IntegratorKind::Adaptive] {
        let mut sc = preset("paper-a-right-turn");
        sc.config.run.integrator = integrator;
        let whole = run(&sc);
        let mut sim = sc.start().unwrap();
        let mut pieces = 0;
        while !sim.advance(0.7).unwrap() {
            pieces += 1;
            assert!(sim.progress() < 1.0);
        }
        assert_eq!(pieces, 14);
        let parts = sim.finish();
        assert_eq!(parts.samples.len(), whole.samples.len());
        let tol = if integrator == IntegratorKind::Rk4 {
            1e-9
        } else {
            1e-5
        };
        assert!(
            end_distance(&parts, &whole) < tol,
            "{integrator:?}: {}",
            end_distance(&parts, &whole)
        );
    }
}

#[test]
fn every_presets_run_names_a_unit_for_each_column() {
    for p in tracksim_core::presets::PRESETS {
        let mut sc = p.scenario();
        sc.config.run.t_end_s = sc.config.run.t_end_s.min(0.5);
        let run = tracksim_tests::run(&sc);
        let (columns, units) = (run.columns(), run.units());
        assert_eq!(
            columns.len(),
            units.len(),
            "{}: {columns:?} {units:?}",
            p.name
        );
        for (c, u) in columns.iter().zip(&units) {
            assert!(!u.is_empty(), "{}: column {c} has no unit", p.name);
        }
        // the streaming writer's header says the same
        let sim = sc.start().unwrap();
        assert_eq!((sim.columns(), sim.units()), (columns, units), "{}", p.name);
    }
}
