//! Paper B's heavy crawler: induction motors under speed control on the 3-DOF model.

use tracksim_core::{config::IntegratorKind, presets::PAPER_B_WHEEL_SPEEDS};
use tracksim_tests::{end, end_distance, preset, run};

fn col(r: &tracksim_core::Run, name: &str) -> usize {
    r.extra_columns
        .iter()
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("column {name}"))
}

#[test]
fn speeds_settle_at_the_set_values() {
    for (k, &w) in PAPER_B_WHEEL_SPEEDS.iter().enumerate() {
        for cond in ["straight", "slope", "pivot-turn"] {
            let name = format!("paper-b-{cond}-v{}", k + 1);
            let r = run(&preset(&name));
            let (wl, wr) = (col(&r, "w_l"), col(&r, "w_r"));
            let sign_r = if cond == "pivot-turn" { -1.0 } else { 1.0 };
            for s in r.samples.iter().filter(|s| s.t >= 5.0) {
                assert!(
                    (s.extra[wl] - w).abs() < 0.03 * w,
                    "{name} left {} at t={}",
                    s.extra[wl],
                    s.t
                );
                assert!(
                    (s.extra[wr] - sign_r * w).abs() < 0.03 * w,
                    "{name} right {} at t={}",
                    s.extra[wr],
                    s.t
                );
            }
        }
    }
}

#[test]
fn straight_steady_torque_is_the_rolling_resistance() {
    let sc = preset("paper-b-straight-v2");
    let r = run(&sc);
    let e = end(&r);
    // steady: thrust = f W_t, so the driving-wheel torque is r f m g / 2 (plus the motor's
    // viscous loss seen through the gearbox)
    let p = &sc.config.params;
    let expected =
        p.vehicle.sprocket_radius_m * p.friction.mu_x * 0.5 * p.vehicle.mass_kg * p.gravity_m_s2;
    let got = e.extra[col(&r, "torque_l")];
    assert!(
        (got - expected).abs() < 0.01 * expected,
        "{got} vs {expected}"
    );
    // the electrical power covers the mechanical power at the wheel
    let p_el = e.extra[col(&r, "p_l")];
    assert!(
        p_el > got * e.omega_l,
        "electrical {p_el} W, mechanical {} W",
        got * e.omega_l
    );
}

#[test]
fn pivot_keeps_the_centre_and_slope_is_slower() {
    for v in 1..=3 {
        let r = run(&preset(&format!("paper-b-pivot-turn-v{v}")));
        assert!(
            r.samples.iter().all(|s| s.x.hypot(s.y) < 0.05),
            "v{v} centre moved"
        );
        assert!(end(&r).psi < -0.05, "v{v} turns (clockwise: left forward)");
        let flat = end(&run(&preset(&format!("paper-b-straight-v{v}"))));
        let slope = end(&run(&preset(&format!("paper-b-slope-v{v}"))));
        assert!(
            slope.x < flat.x,
            "v{v}: slope {} vs flat {}",
            slope.x,
            flat.x
        );
    }
}

#[test]
fn single_sided_turn_drags_the_unpowered_side() {
    let r = run(&preset("paper-b-single-side-turn-v1"));
    let e = end(&r);
    let (wl, wr) = (e.extra[col(&r, "w_l")], e.extra[col(&r, "w_r")]);
    assert!((wl - 0.159).abs() < 0.01 * 0.159);
    assert!(
        wr > 0.0 && wr < wl,
        "the unpowered side is dragged along, slower: {wr}"
    );
    assert!(e.psi < 0.0, "turns towards the unpowered side");
    assert!(
        e.extra[col(&r, "torque_r")].abs() < 1.0,
        "no torque on the unpowered side"
    );
}

#[test]
fn induction_drive_at_default_tolerance_matches_a_tiny_step_run() {
    let mut adaptive = preset("paper-b-straight-v1");
    adaptive.config.run.t_end_s = 2.0;
    let mut fine = adaptive.clone();
    fine.config.run.integrator = IntegratorKind::Rk4;
    fine.config.run.dt_s = 1e-5;
    fine.config.run.out_dt_s = 0.5;
    let d = end_distance(&run(&adaptive), &run(&fine));
    assert!(d < 1e-4, "{d} m");
}
