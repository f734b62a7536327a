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
        let mut rk = sc.clone();
        rk.config.run.integrator = IntegratorKind::Rk4;
        c.bench_function(&format!("right-turn {t_end} s rk4 dt 1 ms"), |b| {
            b.iter(|| rk.simulate().unwrap())
        });
    }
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

criterion_group!(benches, bench, bench_heavy);
criterion_main!(benches);
