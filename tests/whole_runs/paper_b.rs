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
    let p_el = e.extra[col(&r, "pe_l")];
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

/// One induction motor on a test bench: its drive states under a constant shaft load.
struct Bench {
    drive: tracksim_core::drive::InductionDrive,
    load_n_m: f64,
}

impl tracksim_core::integrate::OdeSystem for Bench {
    fn dim(&self) -> usize {
        tracksim_core::drive::induction::STATES_PER_MOTOR
    }
    fn quadrature_len(&self) -> usize {
        0
    }
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy.copy_from_slice(&self.drive.motor_point(0, y, self.load_n_m).rates);
    }
    fn quadrature_rates(&self, _t: f64, _y: &[f64], _dq: &mut [f64]) {}
    fn time_dependent(&self) -> bool {
        false
    }
    fn next_breakpoint(&self, _t: f64) -> Option<f64> {
        None
    }
}

fn bench_steady(load_n_m: f64, wheel_ref: f64) -> [f64; 8] {
    use tracksim_core::{drive::Drive, integrate::rosenbrock, scenario::Input};
    let Input::Induction(mut drive) = preset("paper-b-straight-v2").input else {
        panic!("an induction preset")
    };
    drive.sides[0].wheel_ref_rad_s = wheel_ref;
    let mut z = [0.0; 16];
    drive.initial_state(&mut z);
    let bench = Bench { drive, load_n_m };
    let opt = rosenbrock::Options {
        rtol: 1e-9,
        atol: 1e-9,
        h_init: 1e-4,
        h_max: 0.1,
        h_min: 1e-14,
        max_steps: 10_000_000,
    };
    let mut last = [0.0; 8];
    rosenbrock::integrate(&bench, 0.0, &z[..8], 20.0, &opt, |st| {
        last.copy_from_slice(&st.y1[..8]);
        Ok::<(), tracksim_core::SimError>(())
    })
    .unwrap();
    last
}

#[test]
fn motor_on_a_test_bench_no_load_rated_torque_and_slip() {
    let m = tracksim_core::drive::InductionMotor::default();
    let kt = m.torque_per_amp(m.rated_flux_wb);
    // no load: the speed loop holds the reference, the torque current only covers the viscous loss
    let z = bench_steady(0.0, 0.1);
    assert!((z[0] - 100.0).abs() < 1e-3, "no-load speed {}", z[0]);
    assert!(
        (z[1] - m.rated_flux_wb).abs() < 1e-6 && z[2].abs() < 1e-6,
        "field oriented: {:?}",
        &z[1..3]
    );
    assert!(
        (kt * z[4] - m.viscous_n_m_s * 100.0).abs() < 1e-3,
        "i_sq {}",
        z[4]
    );
    // paper B's rated torque (385 N m): the speed holds and i_sq is the rated current 385 / k_t
    let z = bench_steady(385.0, 0.1);
    assert!((z[0] - 100.0).abs() < 1e-3, "loaded speed {}", z[0]);
    let i_rated = (385.0 + m.viscous_n_m_s * 100.0) / kt;
    assert!(
        (z[4] - i_rated).abs() < 1e-3 * i_rated,
        "i_sq {} vs {i_rated}",
        z[4]
    );
    // the steady slip is L_m i_sq / (T_r psi_rd): what indirect field orientation imposes, and with
    // psi_rq = 0 it is the slip that the rotor-flux equations need
    let slip = m.slip_rad_s(z[4], z[1]);
    assert!((slip - m.l_m_h * i_rated / (m.t_r_s() * m.rated_flux_wb)).abs() < 1e-3 * slip);
    assert!(z[2].abs() < 1e-6, "psi_rq stays 0 under load: {}", z[2]);
}

#[test]
fn the_rolling_unpowered_tracks_force_between_steps_is_the_converged_one() {
    // The unpowered track of a single-side turn rolls with slip -0.0006, its force a stiff
    // function of belt and ground speeds that agree to 3e-5 m/s. The step ends were always
    // right; samples between steps by the Hermite cubic over the end rates put it between
    // -48 600 and -65 200 N around -60 500 N (a stiff state's rate bends that cubic by |lambda| h
    // times its distance from equilibrium, here 1e4 times). RODAS4's continuous extension:
    // within 0.2 % (docs/model.md section 7).
    for name in [
        "paper-b-single-side-turn-v1",
        "paper-b-single-side-turn-v2",
        "paper-b-single-side-turn-v3",
    ] {
        let mut sc = preset(name);
        sc.config.run.out_dt_s = 0.05;
        let default = run(&sc);
        sc.config.run.rtol = 1e-10;
        let converged = run(&sc);
        let mut worst: f64 = 0.0;
        for (a, b) in default.samples.iter().zip(&converged.samples) {
            worst = worst.max((a.f_r - b.f_r).abs() / 60_000.0);
        }
        // (seen: 1.6e-3 of the force's 60 kN scale; 0.08 with the Hermite samples)
        assert!(
            worst < 5e-3,
            "{name}: the unpowered track's force off by {worst:e} of 60 kN"
        );
    }
}
