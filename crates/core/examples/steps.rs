#![allow(missing_docs)]
use tracksim_core::{config::IntegratorKind, presets};
fn main() {
    let name = std::env::args().nth(1).unwrap_or("paper-a-right-turn".into());
    let t_end: f64 = std::env::args().nth(2).map(|s| s.parse().unwrap()).unwrap_or(10.0);
    let rtol: f64 = std::env::args().nth(3).map(|s| s.parse().unwrap()).unwrap_or(1e-6);
    let mut sc = presets::find(&name).unwrap().scenario();
    sc.config.run.integrator = IntegratorKind::Adaptive;
    sc.config.run.t_end_s = t_end;
    sc.config.run.out_dt_s = t_end;
    sc.config.run.rtol = rtol;
    let n = 200;
    let t = std::time::Instant::now();
    let mut run = None;
    for _ in 0..n { run = Some(sc.simulate().unwrap()); }
    let el = t.elapsed() / n;
    let run = run.unwrap();
    let e = run.samples.last().unwrap();
    let mut r2 = sc.clone(); r2.config.run.integrator = IntegratorKind::Rk4; r2.config.run.dt_s = 2e-5;
    let c = r2.simulate().unwrap(); let ce = c.samples.last().unwrap();
    println!("{name} {t_end}s rtol {rtol}: {:?} per run, {:?}, end ({:.6},{:.6}) err vs rk4 2e-5: {:.3e} m", el, run.stats, e.x, e.y, ((e.x-ce.x).powi(2)+(e.y-ce.y).powi(2)).sqrt());
}
