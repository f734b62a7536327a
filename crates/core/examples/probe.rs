use tracksim_core::{config::IntegratorKind, presets};
fn main() {
    for p in presets::PRESETS {
        for (kind, dt) in [(IntegratorKind::Rk4, 1e-3), (IntegratorKind::Rk4, 5e-4), (IntegratorKind::Rk4, 1e-5), (IntegratorKind::Adaptive, 1e-3)] {
            let mut sc = p.scenario();
            sc.config.run.integrator = kind;
            sc.config.run.dt_s = dt;
            let t = std::time::Instant::now();
            match sc.simulate() {
                Ok(run) => {
                    let e = run.samples.last().unwrap();
                    println!("{:20} {:?} dt={dt:e} end x={:.6} y={:.6} psi={:.5} u={:.4} v={:.4} w={:.4} ds={:.4} sl={:.4} sr={:.4} stats={:?} {:?}", p.name, kind, e.x, e.y, e.psi, e.u, e.v, e.w, e.d_s, e.slip_l, e.slip_r, run.stats, t.elapsed());
                }
                Err(e) => println!("{} {:?}: {e}", p.name, kind),
            }
        }
    }
}
