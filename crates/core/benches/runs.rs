//! Benchmarks of whole runs (see README "Speed").
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use tracksim_core::{config::IntegratorKind, presets};

fn bench(c: &mut Criterion) {
    for t_end in [10.0, 100.0] {
        let mut sc = presets::find("paper-a-right-turn").unwrap().scenario();
        sc.config.run.t_end_s = t_end;
        sc.config.run.integrator = IntegratorKind::Adaptive;
        // The benchmark's figure of merit is the end point, so sample sparsely.
        sc.config.run.out_dt_s = t_end;
        c.bench_function(&format!("right-turn {t_end} s adaptive"), |b| {
            b.iter(|| sc.simulate().unwrap())
        });
        let mut dense = sc.clone();
        dense.config.run.out_dt_s = 0.01;
        c.bench_function(
            &format!("right-turn {t_end} s adaptive, samples every 0.01 s"),
            |b| b.iter(|| dense.simulate().unwrap()),
        );
        c.bench_function(
            &format!("right-turn {t_end} s adaptive, samples every 0.01 s streamed"),
            |b| {
                b.iter(|| {
                    let mut sim = dense.start().unwrap();
                    let mut n = 0usize;
                    sim.advance_with(f64::INFINITY, &mut |_| {
                        n += 1;
                        Ok(())
                    })
                    .unwrap();
                    n
                })
            },
        );
        let mut rk = sc.clone();
        rk.config.run.integrator = IntegratorKind::Rk4;
        c.bench_function(&format!("right-turn {t_end} s rk4 dt 1 ms"), |b| {
            b.iter(|| rk.simulate().unwrap())
        });
    }
}

fn bench_contact_patch(c: &mut Criterion) {
    let mut sc = presets::find("paper-a-right-turn").unwrap().scenario();
    sc.config.set("track_model", 1.0).unwrap();
    c.bench_function(
        "right-turn 10 s, contact-patch model, adaptive, samples every 0.01 s",
        |b| b.iter(|| sc.simulate().unwrap()),
    );
    let table = tracksim_core::slip::SlipTable::from_csv(
        include_str!("../../../data/maxxii-indoor/slip-train.csv"),
        presets::MAXXII_GEAR_RATIO,
    )
    .unwrap();
    let robot = presets::find("maxxii-indoor-turn").unwrap().scenario();
    c.bench_function("steady states of the 135-row MAXXII slip table", |b| {
        b.iter(|| tracksim_core::slip::score(&robot.config, &table).unwrap())
    });
}

fn bench_schedule(c: &mut Criterion) {
    use tracksim_core::{
        drive::{SchedulePoint, SprocketSchedule},
        scenario::Input,
    };
    // a million rows at 1 kHz (1000 s): one step per row at least
    let pts: Vec<SchedulePoint> = (0..1_000_000)
        .map(|k| {
            let t = k as f64 * 1e-3;
            SchedulePoint {
                t_s: t,
                omega_l_rad_s: 5.0 + libm::sin(0.1 * t),
                omega_r_rad_s: 5.0 - libm::sin(0.1 * t),
            }
        })
        .collect();
    let mut sc = presets::find("paper-a-straight").unwrap().scenario();
    sc.input = Input::Sprockets(SprocketSchedule::new(pts).unwrap());
    sc.config.run.t_end_s = 1000.0;
    sc.config.run.out_dt_s = 100.0;
    c.bench_function("schedule of 1 M rows (1000 s), adaptive", |b| {
        b.iter(|| sc.simulate().unwrap())
    });
}

fn bench_reader(c: &mut Criterion) {
    use tracksim_core::measurement::{columns::ColumnChoice, read};
    // a million rows of a plain t,x,y,psi log at 1 kHz (40 MB of text)
    let mut text = String::from("t,x,y,psi\n");
    for k in 0..1_000_000u32 {
        let t = f64::from(k) * 0.001;
        text += &format!(
            "{t},{},{},{}\n",
            libm::cos(0.05 * t) * 20.0,
            libm::sin(0.05 * t) * 20.0,
            0.05 * t
        );
    }
    let none = ColumnChoice::default();
    c.bench_function("read a measured log of 1 M rows (t,x,y,psi)", |b| {
        b.iter(|| read(&text, &none).unwrap().path.len())
    });
    let pred: Vec<[f64; 3]> = (0..1001)
        .map(|k| {
            let t = k as f64 * 0.01;
            [t, libm::cos(0.05 * t) * 20.0, libm::sin(0.05 * t) * 20.0]
        })
        .collect();
    let meas = read(&text, &none).unwrap().path;
    c.bench_function(
        "error figures of a 1 M-row log against a 1001-sample run",
        |b| b.iter(|| tracksim_core::metrics::trajectory_error(&pred, &meas)),
    );
}

fn bench_heavy(c: &mut Criterion) {
    for name in [
        "paper-b-straight-v1",
        "paper-b-single-side-turn-v1",
        "paper-b-pivot-turn-v1",
    ] {
        let mut sc = presets::find(name).unwrap().scenario();
        sc.config.run.out_dt_s = 10.0;
        c.bench_function(&format!("{name} 10 s, two induction motors"), |b| {
            b.iter(|| sc.simulate().unwrap())
        });
    }
}

fn bench_fit(c: &mut Criterion) {
    use tracksim_core::fit::{fit, FitOptions, FreeParam};
    let mut truth = presets::find("paper-a-right-turn").unwrap().scenario();
    truth.config.run.integrator = IntegratorKind::Adaptive;
    let mut base = truth.clone();
    truth.config.set("mu_y", 0.45).unwrap();
    truth.config.set("K", 0.008).unwrap();
    truth.config.run.out_dt_s = 0.1;
    let meas: Vec<[f64; 3]> = truth
        .simulate()
        .unwrap()
        .samples
        .iter()
        .map(|s| [s.t - 0.25, s.x, s.y])
        .filter(|p| p[0] >= 0.0)
        .collect();
    base.config.run.out_dt_s = 0.05;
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
    c.bench_function(
        "fit mu_y, K and the clock offset to a 10 s paper-a-right-turn",
        |b| b.iter(|| fit(&base, &free, &meas, &opt).unwrap()),
    );
}

fn bench_slip_fit(c: &mut Criterion) {
    use tracksim_core::{
        fit::{FitJob, FitOptions, FreeParam},
        slip::{SlipTable, SlipWeights},
    };
    let table = SlipTable::from_csv(
        include_str!("../../../data/maxxii-indoor/slip-train.csv"),
        presets::MAXXII_GEAR_RATIO,
    )
    .unwrap();
    // from generic values: the preset's are this fit's optimum
    let robot = presets::maxxii_generic_start();
    // six contact-patch keys with docs/validation-real.md's bounds
    let free: Vec<FreeParam> = [
        ("phi", 0.05, 1.4),
        ("K", 0.0001, 0.1),
        ("mu_x", 0.0, 0.5),
        ("k_v", 0.0, 50.0),
        ("e_cp", -0.11, 0.11),
        ("x_ref", -0.3, 0.3),
    ]
    .iter()
    .map(|&(k, lo, hi)| FreeParam {
        key: k.into(),
        lo,
        hi,
    })
    .collect();
    let mut g = c.benchmark_group("slip fit");
    g.sample_size(10);
    g.bench_function(
        "fit 6 contact-patch keys to the 135-row MAXXII slip table",
        |b| {
            b.iter(|| {
                let mut job = FitJob::new_slip(
                    &robot,
                    &free,
                    &table,
                    &SlipWeights::default(),
                    &FitOptions::default(),
                )
                .unwrap();
                while !job.step() {}
                job.result().rms_after_m
            })
        },
    );
    g.finish();
}

criterion_group!(
    benches,
    bench_slip_fit,
    bench,
    bench_schedule,
    bench_contact_patch,
    bench_reader,
    bench_heavy,
    bench_fit
);
criterion_main!(benches);
