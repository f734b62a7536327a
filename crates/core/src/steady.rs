//! Steady states for constant sprocket speeds: the body velocities `(u, v, w)` at which the
//! accelerations vanish, with each track's slip and the side-slip angle; and slip tables of
//! measured steady states to compare with.
//!
//! The state is found by a damped Newton iteration on `[u', v', w'] = 0` (a finite-difference
//! Jacobian), started from the no-slip kinematics (`u = r (w_L + w_R) / 2`, `w = r (w_R - w_L) /
//! 2b`, `v = 0`) or a warm start; where it does not converge (the stick band's kinks, a turning
//! threshold), the run is integrated for [`SETTLE_S`] from that guess and Newton polishes the end.

use alloc::{string::String, vec::Vec};

use crate::{
    config::Config,
    drive::{ByteSchedule, SprocketSchedule},
    dynamics::{Model, U, VEHICLE_STATES, W},
    error::SimError,
    integrate::{OdeSystem, MAX_STATES},
    lu,
    {
        scenario::{Input, Scenario},
        sim::VehicleOde,
    },
};

/// Simulated time of the fallback run to a steady state, in s.
pub const SETTLE_S: f64 = 30.0;

/// A steady state.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SteadyState {
    /// Left and right sprocket speeds, rad/s.
    pub omega_rad_s: [f64; 2],
    /// Body forward speed `u`, m/s.
    pub u_m_s: f64,
    /// Body lateral speed `v` at the centre of gravity, m/s.
    pub v_m_s: f64,
    /// Yaw rate `w`, rad/s.
    pub w_rad_s: f64,
    /// Turning radius `V / -w` (positive turning right), m; `None` when not turning.
    pub radius_m: Option<f64>,
    /// Each track's slip `i` (driving positive, paper A's definition).
    pub slip: [f64; 2],
    /// Each track's slip velocity `beta = r w_sprocket - (u_p -/+ b w)`, m/s (positive when the
    /// track runs faster than the ground under it), with `u_p = u - w y_ref` the forward speed at
    /// the measurement reference point.
    pub beta_m_s: [f64; 2],
    /// Side-slip angle `atan2(v + w x_ref, u - w y_ref)` at the measurement reference point
    /// `(x_ref, y_ref)`, rad.
    pub alpha_rad: f64,
    /// Largest acceleration left, m/s^2 (or rad/s^2): how steady it is.
    pub residual: f64,
}

fn accel(model: &Model, x: [f64; 3], om: [f64; 2]) -> [f64; 3] {
    let f = model.forces(0.0, x[0], x[1], x[2], om[0], om[1]);
    model.accelerations(x[0], x[1], x[2], &f)
}

fn norm(a: [f64; 3]) -> f64 {
    a[0].abs().max(a[1].abs()).max(a[2].abs())
}

fn newton(model: &Model, om: [f64; 2], mut x: [f64; 3]) -> ([f64; 3], f64) {
    let mut f = accel(model, x, om);
    for _ in 0..60 {
        let r = norm(f);
        if r < 1e-10 {
            break;
        }
        let mut j = [[0.0; 3]; 3];
        for c in 0..3 {
            let h = 1e-7 * x[c].abs().max(1e-3);
            let mut xp = x;
            xp[c] += h;
            let fp = accel(model, xp, om);
            for r in 0..3 {
                j[r][c] = (fp[r] - f[r]) / h;
            }
        }
        let rows: Vec<Vec<f64>> = j.iter().map(|r| r.to_vec()).collect();
        let Some(dx) = lu::solve_dense(&rows, &[-f[0], -f[1], -f[2]]) else {
            break;
        };
        // backtrack until the residual falls
        let mut t = 1.0;
        let mut moved = false;
        for _ in 0..30 {
            let xt = [x[0] + t * dx[0], x[1] + t * dx[1], x[2] + t * dx[2]];
            let ft = accel(model, xt, om);
            if norm(ft) < r {
                x = xt;
                f = ft;
                moved = true;
                break;
            }
            t *= 0.5;
        }
        if !moved {
            break;
        }
    }
    (x, norm(f))
}

/// The steady state of `config`'s vehicle at constant sprocket speeds (rad/s), from the
/// kinematic guess or `warm` (`[u, v, w]` of a nearby steady state).
pub fn steady_state(
    config: &Config,
    omega_l_rad_s: f64,
    omega_r_rad_s: f64,
    warm: Option<[f64; 3]>,
) -> Result<SteadyState, SimError> {
    config.validate()?;
    let om = [omega_l_rad_s, omega_r_rad_s];
    for w in om {
        if !w.is_finite() || w.abs() > crate::drive::schedule::MAX_SPROCKET_RAD_S {
            return Err(SimError::Input {
                what: alloc::format!(
                    "sprocket speed {} rad/s is out of range",
                    crate::config::num(w)
                ),
            });
        }
    }
    let p = &config.params;
    let model = Model::new(p);
    let (r, b) = (p.vehicle.sprocket_radius_m, p.vehicle.half_track_m);
    let kin = [
        r * (om[0] + om[1]) / 2.0,
        0.0,
        r * (om[1] - om[0]) / (2.0 * b),
    ];
    let scale = (p.gravity_m_s2 * 1e-9).max(1e-10);
    let mut best = newton(&model, om, warm.unwrap_or(kin));
    if best.1 > scale && warm.is_some() {
        let k = newton(&model, om, kin);
        if k.1 < best.1 {
            best = k;
        }
    }
    if best.1 > scale {
        // integrate to the steady state, then polish
        let mut c = *config;
        c.run.t_end_s = SETTLE_S;
        c.run.out_dt_s = SETTLE_S;
        c.params.initial_speed_m_s = kin[0];
        c.params.initial_pose = [0.0; 3];
        let run = Scenario {
            config: c,
            input: Input::Sprockets(SprocketSchedule::constant(om[0], om[1])),
            ground: None,
        }
        .simulate()?;
        let e = run.samples[run.samples.len() - 1];
        let k = newton(&model, om, [e.u, e.v, e.w]);
        if k.1 < best.1 {
            best = k;
        }
    }
    let ([u, v, w], residual) = best;
    Ok(describe(&model, om, [u, v, w], residual))
}

/// The steady state at body velocities `[u, v, w]` and sprocket speeds `om`.
fn describe(model: &Model, om: [f64; 2], x: [f64; 3], residual: f64) -> SteadyState {
    let p = &model.params;
    let (r, b) = (p.vehicle.sprocket_radius_m, p.vehicle.half_track_m);
    let [u, v, w] = x;
    let f = model.forces(0.0, u, v, w, om[0], om[1]);
    let speed = libm::hypot(u, v);
    // the forward speed at the measurement reference point
    let u_p = u - w * p.reference_lateral_m;
    SteadyState {
        omega_rad_s: om,
        u_m_s: u,
        v_m_s: v,
        w_rad_s: w,
        radius_m: (w.abs() > 1e-9).then(|| -speed / w),
        slip: [f.left.slip, f.right.slip],
        beta_m_s: [r * om[0] - (u_p - b * w), r * om[1] - (u_p + b * w)],
        alpha_rad: libm::atan2(v + w * p.reference_point_m, u_p),
        residual,
    }
}

/// The header of [`states_csv`].
pub const STATES_CSV_HEADER: &str =
    "w_l,w_r,u,v,w,radius,slip_l,slip_r,beta_l,beta_r,alpha,residual";

/// Steady states as CSV, one row each in order ([`STATES_CSV_HEADER`]; shortest round-trip
/// numbers, a straight run's radius `straight`): what `tracksim steady` prints and the app's slip
/// view exports.
pub fn states_csv(rows: &[SteadyState]) -> String {
    use crate::sample::push_number;
    let mut s = String::from(STATES_CSV_HEADER);
    s.push('\n');
    for r in rows {
        for (k, v) in [
            r.omega_rad_s[0],
            r.omega_rad_s[1],
            r.u_m_s,
            r.v_m_s,
            r.w_rad_s,
        ]
        .into_iter()
        .enumerate()
        {
            if k > 0 {
                s.push(',');
            }
            push_number(&mut s, v);
        }
        match r.radius_m {
            Some(x) => {
                s.push(',');
                push_number(&mut s, x);
            }
            None => s.push_str(",straight"),
        }
        for v in [
            r.slip[0],
            r.slip[1],
            r.beta_m_s[0],
            r.beta_m_s[1],
            r.alpha_rad,
        ] {
            s.push(',');
            push_number(&mut s, v);
        }
        s.push_str(&alloc::format!(",{:e}\n", r.residual));
    }
    s
}

/// The steady state that `scenario`'s input settles to, held at its final value, from any input
/// mode, with notes on how the input was read:
///
/// - sprocket speeds: the last row's speeds, [`steady_state`];
/// - channel bytes, a desired speed and radius (through the inverse database) or paper B's
///   induction drive: the vehicle with its drive train is run from rest for [`SETTLE_S`] (a byte
///   schedule held at its last row), then a damped Newton iteration
///   on every state but the pose (body velocities, motor currents and speeds, controller
///   integrators: `y' = 0`) polishes the end. The residual reported is the largest body
///   acceleration left.
pub fn steady_state_of(scenario: &Scenario) -> Result<(SteadyState, Vec<String>), SimError> {
    let mut notes = Vec::new();
    let mut sc = scenario.clone();
    match &scenario.input {
        Input::Sprockets(s) => {
            let pts = s.points();
            let last = pts[pts.len() - 1];
            if pts.len() > 1 {
                notes.push(alloc::format!(
                    "the schedule held at its last row (t = {} s): w_L = {} rad/s, w_R = {} rad/s",
                    last.t_s,
                    last.omega_l_rad_s,
                    last.omega_r_rad_s
                ));
            }
            let st = steady_state(
                &scenario.config,
                last.omega_l_rad_s,
                last.omega_r_rad_s,
                None,
            )?;
            return Ok((st, notes));
        }
        Input::Bytes(b) => {
            let pts = b.points();
            let last = pts[pts.len() - 1];
            if pts.len() > 1 {
                notes.push(alloc::format!(
                    "the byte schedule held at its last row (t = {} s): ch2 = {}, ch4 = {}",
                    last.t_s,
                    last.ch2,
                    last.ch4
                ));
            }
            sc.input = Input::Bytes(ByteSchedule::constant(last.ch2, last.ch4));
        }
        Input::Commanded(c) => {
            // a settled loop turns the wheels at the saturated last command
            let pts = c.commands.points();
            let last = pts[pts.len() - 1];
            let [l, r] = scenario
                .config
                .params
                .speed_loop
                .targets([last.omega_l_rad_s, last.omega_r_rad_s]);
            notes.push(alloc::format!(
                "the commanded speeds held at their last row (t = {} s) through the speed loop: w_L = {l} rad/s, w_R = {r} rad/s",
                last.t_s
            ));
            let st = steady_state(&scenario.config, l, r, None)?;
            return Ok((st, notes));
        }
        Input::Induction(_) | Input::Target(_) => {}
    }
    sc.config.params.initial_speed_m_s = 0.0;
    sc.config.run.t_end_s = SETTLE_S;
    sc.config.run.out_dt_s = sc.config.run.t_end_s;
    let mut sim = sc.start()?;
    notes.extend(sim.notes().iter().cloned());
    sim.advance_with(f64::INFINITY, &mut |_| Ok(()))?;
    let (t, y, drive) = sim.raw_state();
    let sys = VehicleOde {
        model: Model::new(&sc.config.params),
        drive,
        ground: None,
    };
    let (y, residual) = polish(&sys, t, y);
    let n = y.len();
    let om = crate::drive::Drive::sprocket_speeds(drive, t, &y[VEHICLE_STATES..n]);
    Ok((
        describe(&sys.model, om, [y[U], y[U + 1], y[W]], residual),
        notes,
    ))
}

/// Largest body acceleration of `dy`.
fn body_residual(dy: &[f64]) -> f64 {
    dy[U].abs().max(dy[U + 1].abs()).max(dy[W].abs())
}

/// Damped Newton on every dynamic state but the heading (`y'[U..] = 0`); returns the polished
/// state if it lowered the residual, else the start, with the body residual.
fn polish<S: OdeSystem>(sys: &S, t: f64, y0: &[f64]) -> (Vec<f64>, f64) {
    let n = y0.len();
    let m = n - U;
    let rates = |y: &[f64]| {
        let mut dy = [0.0; MAX_STATES];
        sys.rhs(t, y, &mut dy[..n]);
        dy
    };
    // a norm over all states, each scaled by its size, so that Newton's step is judged fairly
    let scale: Vec<f64> = y0.iter().map(|v| v.abs().max(1e-3)).collect();
    let norm = |dy: &[f64; MAX_STATES]| {
        (U..n)
            .map(|i| (dy[i] / scale[i]).abs())
            .fold(0.0f64, f64::max)
    };
    let mut y: Vec<f64> = y0.to_vec();
    let mut f = rates(&y);
    let start_body = body_residual(&f);
    for _ in 0..40 {
        let r = norm(&f);
        if r <= 1e-12 || r.is_nan() {
            break;
        }
        let mut jac: lu::Matrix = [[0.0; MAX_STATES]; MAX_STATES];
        for c in 0..m {
            let h = 1e-7 * y[U + c].abs().max(1e-3);
            let mut yp = y.clone();
            yp[U + c] += h;
            let fp = rates(&yp);
            for (row, jr) in jac.iter_mut().enumerate().take(m) {
                jr[c] = (fp[U + row] - f[U + row]) / h;
            }
        }
        let mut piv = [0usize; MAX_STATES];
        if !lu::factor(&mut jac, m, &mut piv) {
            break;
        }
        let mut dx = [0.0; MAX_STATES];
        for i in 0..m {
            dx[i] = -f[U + i];
        }
        lu::solve(&jac, m, &piv, &mut dx[..m]);
        let mut step = 1.0;
        let mut moved = false;
        for _ in 0..30 {
            let mut yt = y.clone();
            for i in 0..m {
                yt[U + i] += step * dx[i];
            }
            let ft = rates(&yt);
            if norm(&ft) < r {
                y = yt;
                f = ft;
                moved = true;
                break;
            }
            step *= 0.5;
        }
        if !moved {
            break;
        }
    }
    let body = body_residual(&f);
    if body <= start_body || !start_body.is_finite() {
        (y, body)
    } else {
        (y0.to_vec(), start_body)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reference_point_moves_only_what_is_measured_there() {
        // the point (x_ref, y_ref) changes the reported slip velocities and side slip by the
        // rigid-body velocity there, never the motion itself
        let c = Config::default();
        let at = |x: f64, y: f64| {
            let mut cc = c;
            cc.set("x_ref", x).unwrap();
            cc.set("y_ref", y).unwrap();
            steady_state(&cc, 7.65, 2.83, None).unwrap()
        };
        let (o, p) = (at(0.0, 0.0), at(0.2, -0.05));
        assert_eq!([o.u_m_s, o.v_m_s, o.w_rad_s], [p.u_m_s, p.v_m_s, p.w_rad_s]);
        let w = o.w_rad_s;
        for k in 0..2 {
            // u_p = u - w y_ref, so every slip velocity grows by w y_ref
            assert!((p.beta_m_s[k] - o.beta_m_s[k] - w * -0.05).abs() < 1e-12);
        }
        let expect = libm::atan2(o.v_m_s + w * 0.2, o.u_m_s - w * -0.05);
        assert!((p.alpha_rad - expect).abs() < 1e-12);
    }

    #[test]
    fn agrees_with_a_long_run() {
        let c = Config::default();
        for &(wl, wr) in &[
            (5.27, 5.27),
            (7.65, 2.83),
            (3.0, -3.0),
            (-4.0, -2.0),
            (0.0, 0.0),
        ] {
            let s = steady_state(&c, wl, wr, None).unwrap();
            let mut cc = c;
            cc.run.t_end_s = 60.0;
            cc.run.out_dt_s = 60.0;
            let run = Scenario {
                config: cc,
                input: Input::Sprockets(SprocketSchedule::constant(wl, wr)),
                ground: None,
            }
            .simulate()
            .unwrap();
            let e = run.samples[run.samples.len() - 1];
            assert!(
                (s.u_m_s - e.u).abs() < 1e-5
                    && (s.v_m_s - e.v).abs() < 1e-5
                    && (s.w_rad_s - e.w).abs() < 1e-5,
                "{wl},{wr}: {s:?} vs {} {} {}",
                e.u,
                e.v,
                e.w
            );
            assert!(s.residual < 1e-6, "{s:?}");
        }
    }

    #[test]
    fn any_input_settles_to_what_a_long_run_reaches() {
        use crate::presets;
        for (name, input) in [
            (
                "paper-a-right-turn",
                Some(Input::Bytes(ByteSchedule::constant(200.0, 100.0))),
            ),
            (
                "paper-a-right-turn",
                Some(Input::Bytes(ByteSchedule::constant(40.0, 128.0))),
            ),
            ("paper-b-single-side-turn-v1", None),
        ] {
            let mut sc = presets::find(name).unwrap().scenario();
            if let Some(i) = input {
                sc.input = i;
            }
            let (s, _) = steady_state_of(&sc).unwrap();
            assert!(s.residual < 1e-8, "{name}: {s:?}");
            let mut long = sc.clone();
            long.config.params.initial_speed_m_s = 0.0;
            long.config.run.t_end_s = 90.0;
            long.config.run.out_dt_s = 90.0;
            let run = long.simulate().unwrap();
            let e = run.samples[run.samples.len() - 1];
            let tol = 1e-5 * (1.0 + e.u.abs());
            assert!(
                (s.u_m_s - e.u).abs() < tol
                    && (s.v_m_s - e.v).abs() < tol
                    && (s.w_rad_s - e.w).abs() < tol
                    && (s.omega_rad_s[0] - e.omega_l).abs() < 1e-4 * (1.0 + e.omega_l.abs()),
                "{name}: {s:?} vs {} {} {} {}",
                e.u,
                e.v,
                e.w,
                e.omega_l
            );
        }
    }
}
