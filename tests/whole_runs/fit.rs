//! Calibration on synthetic measurements: simulate with known parameters, add noise and a clock
//! offset, fit, and check the parameters come back.

use tracksim_core::{
    config::IntegratorKind,
    fit::{fit, sensitivity, FitOptions, FreeParam},
    metrics::PathPoint,
    Scenario,
};
use tracksim_tests::{preset, run};

const NOISE_M: f64 = 0.005;
const CLOCK_LAG_S: f64 = 0.25;

fn base() -> Scenario {
    let mut sc = preset("paper-a-right-turn");
    sc.config.run.integrator = IntegratorKind::Adaptive;
    sc
}

/// The truth (mu_y 0.45, K 0.008) logged every 0.1 s by a clock 0.25 s behind, with 5 mm of noise.
fn synthetic() -> Vec<PathPoint> {
    let mut truth = base();
    truth.config.set("mu_y", 0.45).unwrap();
    truth.config.set("K", 0.008).unwrap();
    truth.config.run.out_dt_s = 0.05;
    let r = run(&truth);
    let mut rng = tracksim_tests::Rng::new(tracksim_tests::seeded_state(0x2545_f491_4f6c_dd1d));
    let mut uniform = move || rng.unit();
    let mut gauss = move || {
        let (u1, u2) = (uniform().max(1e-300), uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * core::f64::consts::PI * u2).cos()
    };
    r.samples
        .iter()
        .step_by(2)
        .filter(|s| s.t >= CLOCK_LAG_S)
        .map(|s| {
            [
                s.t - CLOCK_LAG_S,
                s.x + NOISE_M * gauss(),
                s.y + NOISE_M * gauss(),
            ]
        })
        .collect()
}

#[test]
fn fit_recovers_the_parameters_and_the_clock_offset() {
    let meas = synthetic();
    let free = [
        FreeParam {
            key: "mu_y".into(),
            lo: 0.2,
            hi: 1.0,
        },
        FreeParam {
            key: "K".into(),
            lo: 0.002,
            hi: 0.03,
        },
    ];
    let opt = FitOptions {
        max_time_offset_s: Some(1.0),
        ..FitOptions::default()
    };
    let r = fit(&base(), &free, &meas, &opt).unwrap();
    let get = |k: &str| r.params.iter().find(|p| p.key == k).unwrap();
    assert!(
        (get("mu_y").value / 0.45 - 1.0).abs() < 0.05,
        "{:?}",
        get("mu_y")
    );
    assert!(
        (get("K").value / 0.008 - 1.0).abs() < 0.05,
        "{:?}",
        get("K")
    );
    assert!(
        (get("t_offset").value - CLOCK_LAG_S).abs() < 0.02,
        "{:?}",
        get("t_offset")
    );
    assert!(r.params.iter().all(|p| p.identifiable), "{:?}", r.notes);
    // down to the noise: isotropic noise of 5 mm per axis is 7.1 mm of distance
    let noise = NOISE_M * 2f64.sqrt();
    assert!(r.rms_after_m < 1.3 * noise, "after {} m", r.rms_after_m);
    assert!(r.rms_before_m > 5.0 * noise, "before {} m", r.rms_before_m);
}

#[test]
fn an_unidentifiable_parameter_is_reported_not_trusted() {
    // paper A's printed cohesion (0.69 Pa over 0.129 m^2) adds 0.09 N to a 496 N thrust: the path
    // cannot tell 0.1 Pa from 10 Pa
    let meas = synthetic();
    let mut sc = base();
    sc.config.set("mu_y", 0.45).unwrap();
    sc.config.set("K", 0.008).unwrap();
    let free = [FreeParam {
        key: "c".into(),
        lo: 0.1,
        hi: 10.0,
    }];
    let opt = FitOptions {
        max_time_offset_s: Some(1.0),
        starts: 1,
        iterations: 10,
        ..FitOptions::default()
    };
    let r = fit(&sc, &free, &meas, &opt).unwrap();
    let c = r.params.iter().find(|p| p.key == "c").unwrap();
    assert!(!c.identifiable, "{c:?}");
    assert!(
        r.notes
            .iter()
            .any(|n| n.contains("`c` is not identifiable")),
        "{:?}",
        r.notes
    );
}

#[test]
fn bad_fit_requests_are_errors() {
    let meas = synthetic();
    let free = [FreeParam {
        key: "nope".into(),
        lo: 0.0,
        hi: 1.0,
    }];
    assert!(fit(&base(), &free, &meas, &FitOptions::default()).is_err());
    let free = [FreeParam {
        key: "mu_y".into(),
        lo: 0.8,
        hi: 0.2,
    }];
    assert!(fit(&base(), &free, &meas, &FitOptions::default()).is_err());
    assert!(fit(&base(), &[], &meas, &FitOptions::default()).is_err());
}

#[test]
fn sensitivity_orders_parameters_by_their_effect() {
    let s = sensitivity(&base(), &["mu_y", "c", "K"], 10.0).unwrap();
    assert_eq!(s.len(), 3);
    assert_eq!(s[2].key, "c", "cohesion matters least: {s:?}");
    assert!(s[0].minus_m.max(s[0].plus_m) > 0.01);
    assert!(s[2].minus_m.max(s[2].plus_m) < 1e-3);
    assert!(!s[0].paths[0].is_empty());
}

#[test]
fn path_aligned_fit_ignores_the_clock() {
    // the same log, fitted by shape alone: mu_y sets the radius of the steady circle
    let meas = synthetic();
    let free = [FreeParam {
        key: "mu_y".into(),
        lo: 0.2,
        hi: 1.0,
    }];
    let opt = FitOptions {
        path_aligned: true,
        ..FitOptions::default()
    };
    let r = fit(&base(), &free, &meas, &opt).unwrap();
    let mu = r.params[0].value;
    assert!((mu / 0.45 - 1.0).abs() < 0.05, "{:?}", r.params);
    assert!(r.rms_after_m < r.rms_before_m);
    // and it refuses a clock offset, which it could not see
    let both = FitOptions {
        path_aligned: true,
        max_time_offset_s: Some(1.0),
        ..FitOptions::default()
    };
    assert!(fit(&base(), &free, &meas, &both).is_err());
}
