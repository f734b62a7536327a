//! The numerics contract: at the default tolerances any run inside the parameter ranges
//! agrees with a converged run of the same code to 0.1 % of its path extent or 1 mm, whichever is
//! larger. Seeded random vehicles from 20 kg to 200 t and every kind of manoeuvre, and the hard
//! cases by name: a stiff vehicle RK4 cannot follow, fast turns, bytes stepping from rest, long
//! schedules.

use tracksim_core::{
    config::IntegratorKind,
    drive::{BytePoint, ByteSchedule, SchedulePoint, SprocketSchedule},
    scenario::Input,
    Run, Scenario,
};
use tracksim_tests::{preset, run, Rng};

/// Manoeuvre kinds of the random cases.
pub const KINDS: [&str; 9] = [
    "straight",
    "gentle",
    "tight",
    "pivot",
    "reversing",
    "creeping",
    "stopped",
    "one-stopped",
    "ramps",
];

/// A random vehicle (20 kg to 200 t, geometry scaled with the mass) and a manoeuvre of `kind`.
pub fn random_case(rng: &mut Rng, kind: &str) -> Scenario {
    let mut sc = preset("paper-a-straight");
    let m = rng.log_range(20.0, 2.0e5);
    let size = (m / 150.0).cbrt();
    let set = |sc: &mut Scenario, k: &str, v: f64| sc.config.set(k, v).unwrap();
    let b = 0.369 * size * rng.range(0.7, 1.3);
    let l = 0.58 * size * rng.range(0.7, 1.3);
    let r = 0.15 * size * rng.range(0.6, 1.4);
    set(&mut sc, "m", m);
    set(&mut sc, "b", b);
    set(&mut sc, "l", l);
    set(&mut sc, "r", r);
    set(&mut sc, "A", 2.0 * l * 0.111 * size * rng.range(0.6, 1.6));
    set(
        &mut sc,
        "I",
        m * ((2.0 * l).powi(2) + (2.0 * b).powi(2)) / 12.0 * rng.range(0.7, 1.3),
    );
    let c = if rng.unit() < 0.2 {
        0.0
    } else {
        rng.log_range(1.0, 7.0e4)
    };
    set(&mut sc, "c", c);
    set(&mut sc, "phi", rng.range(0.2, 0.7));
    set(&mut sc, "K", rng.log_range(5e-4, 0.05));
    set(&mut sc, "mu_x", rng.range(0.03, 0.3));
    set(&mut sc, "mu_y", rng.range(0.3, 0.9));
    let speed = rng.range(0.1, 2.0) * size.sqrt();
    let v0 = if rng.unit() < 0.5 {
        0.0
    } else {
        speed * rng.unit()
    };
    set(&mut sc, "V0", v0);
    set(&mut sc, "t_end", rng.range(3.0, 20.0));
    let w = speed / r;
    let (wl, wr) = match kind {
        "straight" => (w, w),
        "gentle" => (w, w * rng.range(0.8, 0.95)),
        "tight" => (w * rng.range(0.1, 0.5), w),
        "pivot" => (w * 0.5, -w * 0.5),
        "reversing" => (-w, -w * rng.range(0.6, 1.0)),
        "creeping" => {
            let c = rng.range(0.003, 0.02) / r;
            (c, c * rng.range(0.5, 1.0))
        }
        "stopped" => (0.0, 0.0),
        "one-stopped" => (w, 0.0),
        _ => (w, w),
    };
    sc.input = if kind == "ramps" {
        // a schedule that starts at rest, turns both ways, stops and reverses
        let pts = [
            (0.0, 0.0, 0.0),
            (1.0, w, w),
            (2.5, w, 0.3 * w),
            (4.0, -0.2 * w, w),
            (5.0, 0.0, 0.0),
            (6.0, -w, -w),
        ];
        Input::Sprockets(
            SprocketSchedule::new(
                pts.iter()
                    .map(|&(t, l, r)| SchedulePoint {
                        t_s: t,
                        omega_l_rad_s: l,
                        omega_r_rad_s: r,
                    })
                    .collect(),
            )
            .unwrap(),
        )
    } else {
        Input::Sprockets(SprocketSchedule::constant(wl, wr))
    };
    sc.config.run.out_dt_s = 0.05;
    sc
}

/// The same scenario integrated to convergence: tolerances 1e4 times tighter, steps of at most
/// 10 ms.
pub fn converged(sc: &Scenario) -> Scenario {
    let mut c = sc.clone();
    c.config.run.integrator = IntegratorKind::Adaptive;
    c.config.run.rtol = 1e-10;
    c.config.run.atol = 1e-12;
    c.config.run.h_max_s = 0.01;
    c.config.run.max_steps = 1e9;
    c
}

/// Bounding-box diagonal of a run's path, in m.
pub fn extent(r: &Run) -> f64 {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for s in &r.samples {
        x0 = x0.min(s.x);
        x1 = x1.max(s.x);
        y0 = y0.min(s.y);
        y1 = y1.max(s.y);
    }
    (x1 - x0).hypot(y1 - y0)
}

/// Largest distance between the two runs' positions at the same sample times, in m.
pub fn max_gap(a: &Run, b: &Run) -> f64 {
    assert_eq!(a.samples.len(), b.samples.len());
    a.samples
        .iter()
        .zip(&b.samples)
        .map(|(p, q)| {
            assert!((p.t - q.t).abs() < 1e-9);
            (p.x - q.x).hypot(p.y - q.y)
        })
        .fold(0.0, f64::max)
}

/// The contract: the default run within max(0.1 % of the extent, 1 mm) of the converged one.
fn check_contract(label: &str, sc: &Scenario) -> (f64, f64) {
    let a = sc
        .simulate()
        .unwrap_or_else(|e| panic!("{label}: the default run failed: {e}"));
    let f = run(&converged(sc));
    let (gap, ext) = (max_gap(&a, &f), extent(&f));
    let allowed = (1e-3 * ext).max(1e-3);
    assert!(
        gap <= allowed,
        "{label}: {gap:.3e} m from the converged run (extent {ext:.3} m, allowed {allowed:.3e} m)"
    );
    (gap, ext)
}

#[test]
fn random_vehicles_and_manoeuvres_meet_the_accuracy_contract() {
    let mut worst: f64 = 0.0;
    let first = tracksim_tests::first_seed();
    for seed in first..first + 270 {
        let mut rng = Rng::new(seed);
        let kind = KINDS[(seed as usize) % KINDS.len()];
        let sc = random_case(&mut rng, kind);
        let (gap, ext) = check_contract(&format!("seed {seed} ({kind})"), &sc);
        worst = worst.max(gap / (1e-3 * ext).max(1e-3));
    }
    // how much of the allowance the worst case uses (printed with --nocapture)
    println!(
        "worst case used {:.1} % of the allowed error",
        100.0 * worst
    );
}

#[test]
fn rk4_period_two_oscillation_is_refused() {
    // on this vehicle RK4 at its default step alternates w between -0.009176 and -0.012237
    // from step to step, a heading 10 % off: the run is refused, the adaptive one is right
    let mut sc = preset("paper-a-straight");
    for (k, v) in [
        ("m", 439.249),
        ("I", 249.997),
        ("b", 0.442758),
        ("l", 0.730685),
        ("r", 0.241391),
        ("A", 0.179099),
        ("c", 1825.06),
        ("phi", 0.603281),
        ("K", 0.00356077),
        ("mu_x", 0.198602),
        ("mu_y", 0.643171),
        ("V0", 0.0),
        ("t_end", 14.14),
    ] {
        sc.config.set(k, v).unwrap();
    }
    sc.input = Input::Sprockets(SprocketSchedule::constant(0.023353, -0.023353));
    let adaptive = run(&sc);
    let f = run(&converged(&sc));
    let (a, c) = (adaptive.samples.last().unwrap(), f.samples.last().unwrap());
    assert!((a.psi - c.psi).abs() < 1e-4, "{} vs {}", a.psi, c.psi);
    assert!((c.psi + 0.1787).abs() < 1e-3, "{}", c.psi);
    sc.config.run.integrator = IntegratorKind::Rk4;
    let e = sc.simulate().unwrap_err().to_string();
    assert!(e.contains("RK4 step too large"), "{e}");
}

#[test]
fn pose_error_is_controlled_on_fast_turns() {
    // 5 rad of heading per 1 s: a step that long would leave the chord 25 mm (1.15 % of the
    // extent) off the arc, so the pose error bounds the step
    let mut sc = preset("paper-a-straight");
    for (k, v) in [
        ("m", 22.5152),
        ("I", 1.81237),
        ("b", 0.202124),
        ("l", 0.251998),
        ("r", 0.0843385),
        ("A", 0.0352337),
        ("c", 19785.9),
        ("phi", 0.400182),
        ("K", 0.00813991),
        ("mu_x", 0.298216),
        ("mu_y", 0.690254),
        ("V0", 0.11487),
        ("t_end", 16.95),
    ] {
        sc.config.set(k, v).unwrap();
    }
    sc.input = Input::Sprockets(SprocketSchedule::constant(6.08284, 37.4843));
    let (gap, ext) = check_contract("fast turn", &sc);
    assert!(gap < 1e-4 * ext, "{gap} m of {ext} m");
    // a tighter tolerance brings it closer, never further
    let mut tight = sc.clone();
    tight.config.run.rtol = 1e-8;
    let f = run(&converged(&sc));
    assert!(max_gap(&run(&tight), &f) <= gap);
}

#[test]
fn a_byte_schedule_from_rest_runs() {
    // rows 0,128,128 and 3,200,128: the step that ends at the jump evaluates its end with the
    // bytes before it; with the new bytes there it would shrink below its minimum at t = 3 s
    let mut sc = preset("paper-a-bytes-right-turn");
    sc.input = Input::Bytes(
        ByteSchedule::new(vec![
            BytePoint {
                t_s: 0.0,
                ch2: 128.0,
                ch4: 128.0,
            },
            BytePoint {
                t_s: 3.0,
                ch2: 200.0,
                ch4: 128.0,
            },
            BytePoint {
                t_s: 6.0,
                ch2: 60.0,
                ch4: 128.0,
            },
            BytePoint {
                t_s: 8.0,
                ch2: 128.0,
                ch4: 200.0,
            },
        ])
        .unwrap(),
    );
    sc.config.set("V0", 0.0).unwrap();
    let r = run(&sc);
    let at = |t: f64| r.samples.iter().find(|s| (s.t - t).abs() < 1e-9).unwrap();
    assert_eq!(at(2.99).x, 0.0, "at rest before the throttle opens");
    assert!(at(6.0).u > 0.3, "moving forward: {}", at(6.0).u);
    assert!(at(8.0).u < 0.0, "reversing: {}", at(8.0).u);
    assert!(r.stats.steps < 5000, "{:?}", r.stats);
    check_contract("bytes from rest", &sc);
}

#[test]
fn long_schedules_cost_log_time_per_step() {
    // 200 000 rows: a linear scan per step would take minutes
    let n = 200_000;
    let pts: Vec<SchedulePoint> = (0..n)
        .map(|k| {
            let t = k as f64 * 0.01;
            SchedulePoint {
                t_s: t,
                omega_l_rad_s: 5.0 + (0.1 * t).sin(),
                omega_r_rad_s: 5.0 - (0.1 * t).sin(),
            }
        })
        .collect();
    let mut sc = preset("paper-a-straight");
    sc.input = Input::Sprockets(SprocketSchedule::new(pts).unwrap());
    sc.config.set("t_end", 2000.0).unwrap();
    sc.config.set("out_dt", 10.0).unwrap();
    let r = run(&sc);
    assert!(
        r.stats.steps >= n as u64 - 1,
        "lands on every row: {:?}",
        r.stats
    );
}

#[test]
fn the_robot_preset_predicts_the_slip_table_better_than_no_slip() {
    // the preset as it stands carries its calibration's fit to the training table: beta errors
    // well below the kinematic (zero-slip) baseline's 0.033 / 0.024 m/s and the one-parameter yaw
    // efficiency's 0.012 / 0.014; from the generic starting values the same model does far worse
    let table = tracksim_core::slip::SlipTable::from_csv(
        include_str!("../../data/maxxii-indoor/slip-train.csv"),
        tracksim_core::presets::MAXXII_GEAR_RATIO,
    )
    .unwrap();
    assert_eq!(table.rows.len(), 135);
    let s = tracksim_core::slip::score(&preset("maxxii-indoor-turn").config, &table).unwrap();
    assert!(s.beta_l_m_s < 0.0105 && s.beta_r_m_s < 0.0135, "{s:?}");
    assert!(s.alpha_rad.unwrap() < 0.035, "{s:?}");
    let generic = tracksim_core::presets::maxxii_generic_start();
    for &(k, v) in tracksim_core::presets::MAXXII_GENERIC_START {
        assert_eq!(generic.config.get(k), Some(v), "{k}");
    }
    let g = tracksim_core::slip::score(&generic.config, &table).unwrap();
    assert!(
        g.beta_r_m_s > 1.5 * s.beta_r_m_s && g.alpha_rad.unwrap() > 3.0 * s.alpha_rad.unwrap(),
        "generic {g:?} against the preset's {s:?}"
    );
}
