//! Paper A's drive train: channel bytes, DC motors, characterisation, inverse database.

use tracksim_core::{
    config::{Config, IntegratorKind},
    controller::{characterise, CharTable, InverseDatabase, Sweep},
    drive::ByteSchedule,
    scenario::Input,
    validation::manoeuvre_bytes,
    Scenario,
};
use tracksim_tests::{end, end_distance, preset, run};

fn bytes_run(ch2: f64, ch4: f64) -> Scenario {
    let mut sc = preset("paper-a-bytes-right-turn");
    sc.input = Input::Bytes(ByteSchedule::constant(ch2, ch4));
    sc
}

fn default_table() -> CharTable {
    characterise(&Config::default(), &Sweep::default()).unwrap()
}

#[test]
fn ch4_above_neutral_turns_right_below_left_neutral_straight() {
    let right = end(&run(&bytes_run(200.0, 180.0)));
    let left = end(&run(&bytes_run(200.0, 76.0)));
    let straight = run(&bytes_run(200.0, 128.0));
    assert!(right.w < -0.05 && right.y < 0.0, "right: w = {}", right.w);
    assert!(left.w > 0.05 && left.y > 0.0, "left: w = {}", left.w);
    assert!(straight
        .samples
        .iter()
        .all(|s| s.y.abs() < 1e-6 && s.psi.abs() < 1e-6));
    assert!(end(&straight).x > 4.0);
}

#[test]
fn steady_straight_run_sits_on_the_motor_torque_speed_line() {
    // at steady speed each track's thrust equals its resistance; the motor must then turn at the
    // closed-form speed for that load: w_m = (V_a k_t - R T) / (k_e k_t + R B)
    let sc = bytes_run(220.0, 128.0);
    let r = run(&sc);
    let e = end(&r);
    let m = sc.config.params.drive_train.motor;
    let duty = sc.config.params.drive_train.mixer.duties(220.0, 128.0)[0];
    let load = m.load_torque_n_m(
        e.f_l,
        sc.config.params.vehicle.sprocket_radius_m,
        e.omega_l * m.gear_ratio,
    );
    let expected = m.steady_speed_rad_s(duty, load) / m.gear_ratio;
    assert!(
        (e.omega_l - expected).abs() < 1e-6 * expected,
        "{} vs {expected}",
        e.omega_l
    );
    // and the current is the torque's
    let i_l = e.extra[r.extra_columns.iter().position(|c| c == "i_l").unwrap()];
    assert!((m.k_t * i_l - m.viscous_n_m_s * e.omega_l * m.gear_ratio - load).abs() < 1e-6);
    // thrust balances resistance
    assert!((e.f_l - e.r_l).abs() < 1e-6);
}

#[test]
fn byte_runs_add_their_columns() {
    let r = run(&preset("paper-a-bytes-left-turn"));
    assert_eq!(r.extra_columns, ["ch2", "ch4", "w_l", "w_r", "i_l", "i_r"]);
    let e = end(&r);
    assert_eq!(&e.extra[..2], &[225.0, 64.0]);
    assert_eq!(e.extra[2], e.omega_l);
}

#[test]
fn coupled_motor_at_the_default_step_matches_a_tiny_step_run() {
    for name in ["paper-a-bytes-right-turn", "paper-a-bytes-left-turn"] {
        let adaptive = preset(name);
        let mut fine = adaptive.clone();
        fine.config.run.integrator = IntegratorKind::Rk4;
        fine.config.run.dt_s = 2e-5;
        fine.config.run.out_dt_s = 1.0;
        let d = end_distance(&run(&adaptive), &run(&fine));
        assert!(d < 1e-4, "{name}: {d} m");
        // RK4 at 1 ms cannot hold the motor's stiffness and says so
        let mut coarse = adaptive.clone();
        coarse.config.run.integrator = IntegratorKind::Rk4;
        assert!(coarse
            .simulate()
            .unwrap_err()
            .to_string()
            .contains("RK4 step too large"));
    }
}

#[test]
fn inverse_is_exact_at_nodes_and_inverts_the_forward_model() {
    let table = default_table();
    let db = InverseDatabase::new(&table);
    // nodes where the response is one-to-one (above the lowest throttle row)
    for p in table.points().iter().filter(|p| p.ch2 >= 184.0) {
        let r = db.lookup(p.speed_m_s, p.radius_m);
        assert!(!r.clamped);
        let (v, rho) = table.forward(r.ch2, r.ch4).unwrap();
        assert!((v - p.speed_m_s).abs() < 1e-9, "{p:?}");
        assert!((1.0 / rho - 1.0 / p.radius_m).abs() < 1e-9, "{p:?}");
    }
    // between nodes: inverse then forward returns the request
    for &(v, rho) in &[
        (0.45, 3.0),
        (0.6, -5.0),
        (0.8, 40.0),
        (0.5, f64::INFINITY),
        (0.3, -1.2),
    ] {
        let r = db.lookup(v, rho);
        assert!(!r.clamped, "({v}, {rho}) inside");
        let (v2, rho2) = table.forward(r.ch2, r.ch4).unwrap();
        assert!(
            (v2 - v).abs() < 1e-9 && (1.0 / rho2 - 1.0 / rho).abs() < 1e-9,
            "({v}, {rho}) -> ({v2}, {rho2})"
        );
    }
    // outside: clamps, keeping the radius where it can
    let r = db.lookup(0.786, 0.802);
    assert!(r.clamped && (r.radius_m - 0.802).abs() < 1e-6 && r.speed_m_s < 0.786);
    // the fastest straight run is below the motors' no-load speed, r 24 / (k_e N) = 1.38 m/s
    let r = db.lookup(5.0, f64::INFINITY);
    assert!(r.clamped && r.speed_m_s < 1.38, "{r:?}");
}

#[test]
fn characterisation_is_mirror_symmetric_and_round_trips_as_csv() {
    let table = default_table();
    let n4 = table.ch4_values().len();
    for i in 0..table.ch2_values().len() {
        for j in 0..n4 {
            let (a, b) = (table.at(i, j), table.at(i, n4 - 1 - j));
            assert!((a.speed_m_s - b.speed_m_s).abs() < 1e-6 * a.speed_m_s.max(1e-3));
            if a.radius_m.is_finite() {
                assert!(
                    (a.radius_m + b.radius_m).abs() < 1e-6 * a.radius_m.abs(),
                    "{a:?} {b:?}"
                );
            }
        }
    }
    let back = CharTable::from_csv(&table.to_csv()).unwrap();
    assert_eq!(back, table);
}

#[test]
fn byte_presets_hold_the_inverse_database_bytes() {
    let config = Config::default();
    let db = InverseDatabase::new(&default_table());
    for (k, name) in ["paper-a-bytes-right-turn", "paper-a-bytes-left-turn"]
        .iter()
        .enumerate()
    {
        let (ch2, ch4, clamped) = manoeuvre_bytes(&config, &db, k);
        let Input::Bytes(b) = preset(name).input else {
            panic!("{name} is a byte preset")
        };
        assert_eq!(b.at(0.0), [ch2, ch4], "{name}");
        assert!(
            clamped,
            "paper A's manoeuvres are at the edge of the table (Ch4 208 / 48)"
        );
    }
}

#[test]
fn target_mode_reaches_the_requested_turn() {
    let mut sc = preset("paper-a-straight");
    sc.config.run.integrator = IntegratorKind::Adaptive;
    sc.config.run.t_end_s = 15.0;
    sc.input = Input::Target(tracksim_core::scenario::Target {
        speed_m_s: 0.5,
        radius_m: -1.5,
        table: Some(default_table()),
    });
    let r = run(&sc);
    let e = end(&r);
    let v = e.u.hypot(e.v);
    assert!((v - 0.5).abs() < 0.02 * 0.5, "speed {v}");
    // the table interpolates the radius across the model's turning threshold: 5 % off here
    assert!((-v / e.w + 1.5).abs() < 0.07 * 1.5, "radius {}", -v / e.w);
    assert!(r.notes.iter().any(|n| n.contains("inverse database")));
}
