//! Closed-loop path following: pure pursuit (Coulter, "Implementation of the Pure Pursuit Path
//! Tracking Algorithm", CMU-RI-TR-92-01, 1992) at a fixed control rate (50 Hz, as an Arduino loop
//! would run), with paper A's inverse database as the inner loop, so that paper A's open-loop
//! controller (desired speed and radius -> channel bytes) is closed around the pose.
//!
//! Each control period, from the pose `(X, Y, psi)`:
//!
//! 1. progress: the nearest point of the reference polyline, searched forward from the last one
//!    within a window (a figure of eight crosses itself; the follower keeps its place);
//! 2. the look-ahead point `L_d` further along the polyline (clamped to its end);
//! 3. in the body frame that point is at `(x_b, y_b)`; the arc through it tangent to the heading
//!    has curvature `kappa = 2 y_b / (x_b^2 + y_b^2)` (left positive), radius `rho = -1 / kappa`
//!    (tracksim's sign: positive turns right);
//! 4. speed profile: `V = min(V_set, sqrt(a_lat / |kappa|), sqrt(2 a_dec d_left))`, so the
//!    vehicle slows for tight curves and stops at the end;
//! 5. bytes: the inverse database's `(ch2, ch4)` for `(V, rho)`, rounded to whole bytes (an RC
//!    channel carries 8 bits), held until the next period. Within `stop_m` of the end (or past
//!    it) the bytes go neutral.
//!
//! The run is stepped from one control instant to the next on the fixed grid `k / rate`, so a
//! run is deterministic and independent of how it is driven (the CLI, the app, a test).

use crate::input_keys::NEUTRAL_BYTE;
use alloc::{string::String, vec::Vec};

use crate::{
    config::{Config, IntegratorKind},
    controller::{CharTable, InverseDatabase},
    drive::{ByteSchedule, ChannelDrive},
    dynamics::PSI,
    error::SimError,
    sample::Run,
    sim::{OwnedDrive, Simulation},
};

mod waypoints;

pub use waypoints::{Waypoints, MAX_WAYPOINTS};

/// Settings of the follower.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FollowerSettings {
    /// Look-ahead distance `L_d`, m.
    pub lookahead_m: f64,
    /// Set speed `V_set`, m/s.
    pub speed_m_s: f64,
    /// Control rate, Hz.
    pub rate_hz: f64,
    /// Largest lateral acceleration the speed profile allows, m/s^2.
    pub lateral_accel_m_s2: f64,
    /// Deceleration towards the end, m/s^2.
    pub decel_m_s2: f64,
    /// Distance from the end at which the bytes go neutral, m.
    pub stop_m: f64,
}

impl Default for FollowerSettings {
    /// 0.8 m look-ahead, 0.5 m/s, 50 Hz, 0.5 m/s^2 lateral, 0.3 m/s^2 braking, stop within 5 cm.
    fn default() -> Self {
        Self {
            lookahead_m: 0.8,
            speed_m_s: 0.5,
            rate_hz: 50.0,
            lateral_accel_m_s2: 0.5,
            decel_m_s2: 0.3,
            stop_m: 0.05,
        }
    }
}

impl FollowerSettings {
    /// The speed profile and the radius for curvature `kappa` (1/m, left positive) with `left_m`
    /// of the path to go: `V = min(V_set, sqrt(a_lat / |kappa|), sqrt(2 a_dec d_left))` (at least
    /// 5 % of `V_set`) and `rho = -1 / kappa` (infinite when straight).
    pub fn speed_and_radius(&self, kappa: f64, left_m: f64) -> (f64, f64) {
        let v = self
            .speed_m_s
            .min(crate::float::sqrt(
                self.lateral_accel_m_s2 / kappa.abs().max(1e-9),
            ))
            .min(crate::float::sqrt(2.0 * self.decel_m_s2 * left_m))
            .max(0.05 * self.speed_m_s);
        let rho = if kappa.abs() < 1e-6 {
            f64::INFINITY
        } else {
            -1.0 / kappa
        };
        (v, rho)
    }

    /// Check the settings: the look-ahead and the set speed inside their ranges
    /// ([`crate::input_keys::STUDY_KEYS`]), every other value finite and positive, the rate at
    /// most 1 kHz.
    pub fn check(&self) -> Result<(), SimError> {
        for (key, v) in [
            ("lookahead", self.lookahead_m),
            ("follow_speed", self.speed_m_s),
        ] {
            if let Some(spec) = crate::input_keys::study_key(key) {
                spec.check(v).map_err(SimError::Param)?;
            }
        }
        for (name, v, unit) in [
            ("control rate", self.rate_hz, "Hz"),
            ("lateral acceleration", self.lateral_accel_m_s2, "m/s^2"),
            ("deceleration", self.decel_m_s2, "m/s^2"),
            ("stop distance", self.stop_m, "m"),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(SimError::Input {
                    what: alloc::format!(
                        "follower {name} {} {unit} must be positive",
                        crate::config::num(v)
                    ),
                });
            }
        }
        if self.rate_hz > 1000.0 {
            return Err(SimError::Input {
                what: "follower control rate over 1 kHz".into(),
            });
        }
        Ok(())
    }
}

/// A followed run.
#[derive(Clone, Debug)]
pub struct Followed {
    /// The driven run.
    pub run: Run,
    /// What the follower sent, one knot per control period: replaying it as a byte schedule gives
    /// the same run.
    pub bytes: ByteSchedule,
    /// Cross-track error at each control instant `[t, e]` (distance to the reference, m).
    pub cross_track: Vec<[f64; 2]>,
    /// RMS of the cross-track error, m.
    pub rms_cross_track_m: f64,
    /// Largest cross-track error, m.
    pub max_cross_track_m: f64,
    /// Distance from the run's end to the path's last waypoint, m.
    pub end_gap_m: f64,
    /// Whether the follower reached the end of the path before the run ended.
    pub reached_end: bool,
    /// Notes (requests outside the characterisation table, ...).
    pub notes: Vec<String>,
}

/// Follow `path` with `config`'s vehicle and drive train for `config.run.t_end_s`, the inverse
/// database of `table` as the inner loop. The vehicle starts at `config`'s initial pose.
pub fn follow(
    config: &Config,
    table: &CharTable,
    path: &Waypoints,
    settings: &FollowerSettings,
) -> Result<Followed, SimError> {
    settings.check()?;
    let mut c = *config;
    c.run.integrator = IntegratorKind::Adaptive;
    c.validate()?;
    let db = InverseDatabase::new(table);
    let drive = OwnedDrive::Channel(ChannelDrive::for_config(&c, ByteSchedule::neutral()));
    let mut sim = Simulation::new(c, drive, Vec::new())?;
    let period = 1.0 / settings.rate_hz;
    let window = 2.0 * settings.lookahead_m + 1.0;
    let (mut seg, mut s_prog) = (0usize, 0.0f64);
    let mut cross_track = Vec::new();
    let (mut clamped, mut reached_end) = (0usize, false);
    let mut k = 0u64;
    loop {
        let t = k as f64 * period;
        if t >= c.run.t_end_s {
            break;
        }
        let (x, y, psi) = {
            let (_, st, _) = sim.raw_state();
            (st[0], st[1], st[PSI])
        };
        let (d, s_near, seg_near) = path.nearest_ahead([x, y], seg, s_prog, window);
        (seg, s_prog) = (seg_near, s_near);
        cross_track.push([t, d]);
        let left = path.length_m() - s_prog;
        let (ch2, ch4) = if reached_end || left <= settings.stop_m {
            reached_end = true;
            (NEUTRAL_BYTE, NEUTRAL_BYTE)
        } else {
            let target = path.at(s_prog + settings.lookahead_m);
            let (dx, dy) = (target[0] - x, target[1] - y);
            let (sn, cs) = libm::sincos(psi);
            let (xb, yb) = (cs * dx + sn * dy, -sn * dx + cs * dy);
            let l2 = (xb * xb + yb * yb).max(1e-12);
            let kappa = 2.0 * yb / l2;
            let (v, rho) = settings.speed_and_radius(kappa, left);
            let r = db.lookup(v, rho);
            if r.clamped {
                clamped += 1;
            }
            (libm::round(r.ch2), libm::round(r.ch4))
        };
        if let Some(b) = sim.bytes_mut() {
            let max = crate::input_keys::MAX_BYTE;
            b.hold_from(t, ch2.clamp(0.0, max), ch4.clamp(0.0, max))?;
        }
        sim.refresh_sample_now();
        k += 1;
        let t_next = (k as f64 * period).min(c.run.t_end_s);
        if sim.advance_to(t_next)? {
            break;
        }
    }
    let bytes = sim
        .bytes_mut()
        .map(|b| b.clone())
        .unwrap_or_else(ByteSchedule::neutral);
    let run = sim.finish();
    let (rms, max) = rms_and_max(&cross_track);
    let end = run.samples[run.samples.len() - 1];
    let last = path.points()[path.points().len() - 1];
    let mut notes = Vec::new();
    if clamped > 0 {
        notes.push(alloc::format!(
            "{clamped} of {} control periods asked for a speed and radius outside the characterisation table (the nearest reachable point was used)",
            cross_track.len()
        ));
    }
    if !reached_end {
        notes.push(
            "the run ended before the end of the path (a longer duration would finish it)".into(),
        );
    }
    Ok(Followed {
        bytes,
        rms_cross_track_m: rms,
        max_cross_track_m: max,
        end_gap_m: libm::hypot(end.x - last[0], end.y - last[1]),
        reached_end,
        cross_track,
        run,
        notes,
    })
}

/// Curvature of `path` at arc length `s` (left positive), from the circle through the points
/// `h` before and after (Menger's formula), 1/m.
pub fn curvature_at(path: &Waypoints, s: f64, h: f64) -> f64 {
    let (a, b, c) = (path.at(s - h), path.at(s), path.at(s + h));
    let (ab, bc, ca) = (
        libm::hypot(b[0] - a[0], b[1] - a[1]),
        libm::hypot(c[0] - b[0], c[1] - b[1]),
        libm::hypot(a[0] - c[0], a[1] - c[1]),
    );
    let cross = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]);
    let den = ab * bc * ca;
    if den < 1e-12 {
        0.0
    } else {
        2.0 * cross / den
    }
}

/// The open-loop bytes for `path`: paper A's controller alone. The reference is traversed at the
/// follower's speed profile (the same set speed, curve and end limits) and each period's bytes
/// are the inverse database's for the reference's own speed and curvature there; nothing looks
/// at the pose. Run it as a byte schedule to see what feedback adds.
pub fn open_loop_bytes(
    config: &Config,
    table: &CharTable,
    path: &Waypoints,
    settings: &FollowerSettings,
) -> Result<ByteSchedule, SimError> {
    settings.check()?;
    let db = InverseDatabase::new(table);
    let period = 1.0 / settings.rate_hz;
    let mut s = 0.0;
    let mut points = Vec::new();
    let mut k = 0u64;
    while (k as f64) * period < config.run.t_end_s {
        let t = k as f64 * period;
        let left = path.length_m() - s;
        let (ch2, ch4) = if left <= settings.stop_m {
            (NEUTRAL_BYTE, NEUTRAL_BYTE)
        } else {
            let kappa = curvature_at(path, s, 0.25);
            let (v, rho) = settings.speed_and_radius(kappa, left);
            s += v * period;
            let r = db.lookup(v, rho);
            (libm::round(r.ch2), libm::round(r.ch4))
        };
        points.push(crate::drive::BytePoint { t_s: t, ch2, ch4 });
        k += 1;
    }
    ByteSchedule::new(points)
}

/// Cross-track errors of a run against `path`: each sample's distance to the nearest point of
/// the whole path `[t, e]`, with their RMS and largest value, m.
pub fn cross_track_of(run: &Run, path: &Waypoints) -> (Vec<[f64; 2]>, f64, f64) {
    let reference: Vec<crate::metrics::PathPoint> =
        path.points().iter().map(|p| [0.0, p[0], p[1]]).collect();
    let e: Vec<[f64; 2]> = run
        .samples
        .iter()
        .map(|s| {
            [
                s.t,
                crate::metrics::distance_to_path([s.x, s.y], &reference),
            ]
        })
        .collect();
    let (rms, max) = rms_and_max(&e);
    (e, rms, max)
}

/// RMS and largest value of the errors of `[t, e]` pairs.
fn rms_and_max(e: &[[f64; 2]]) -> (f64, f64) {
    let n = e.len().max(1) as f64;
    let rms = crate::float::sqrt(e.iter().map(|v| v[1] * v[1]).sum::<f64>() / n);
    let max = e.iter().map(|v| v[1]).fold(0.0, f64::max);
    (rms, max)
}

/// Reference paths for tests and demos, sampled every 5 cm: a circle of radius `r` (counter-
/// clockwise, starting at the origin heading +X), a figure of eight of two such loops, and a lane
/// change of `offset` over `length` (a cosine ramp) between two straights.
pub mod shapes {
    use alloc::vec::Vec;

    fn sample(n: usize, f: impl Fn(f64) -> [f64; 2]) -> Vec<[f64; 2]> {
        (0..=n).map(|k| f(k as f64 / n as f64)).collect()
    }

    /// A full circle of radius `r` m, left turn from the origin heading +X.
    pub fn circle(r: f64) -> Vec<[f64; 2]> {
        let n = (2.0 * core::f64::consts::PI * r / 0.05) as usize;
        sample(n, |u| {
            let a = 2.0 * core::f64::consts::PI * u;
            [r * libm::sin(a), r * (1.0 - libm::cos(a))]
        })
    }

    /// A figure of eight: a left loop then a right loop of radius `r`, through the origin.
    pub fn figure_eight(r: f64) -> Vec<[f64; 2]> {
        let mut pts = circle(r);
        let right: Vec<[f64; 2]> = circle(r).into_iter().map(|p| [p[0], -p[1]]).collect();
        pts.extend(right.into_iter().skip(1));
        pts
    }

    /// A lane change: `lead` m straight, `offset` m sideways over `length` m, `lead` m straight.
    pub fn lane_change(lead: f64, length: f64, offset: f64) -> Vec<[f64; 2]> {
        let total = 2.0 * lead + length;
        let n = (total / 0.05) as usize;
        sample(n, |u| {
            let x = u * total;
            let y = if x < lead {
                0.0
            } else if x > lead + length {
                offset
            } else {
                offset * 0.5 * (1.0 - libm::cos(core::f64::consts::PI * (x - lead) / length))
            };
            [x, y]
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arc_length_points_and_curvature() {
        let p = Waypoints::new(shapes::circle(2.0)).unwrap();
        assert!((p.length_m() - 4.0 * core::f64::consts::PI).abs() < 0.01);
        let q = p.at(2.0 * core::f64::consts::PI); // half way round: the top of the circle
        assert!(q[0].abs() < 0.01 && (q[1] - 4.0).abs() < 0.01, "{q:?}");
        let k = curvature_at(&p, 3.0, 0.25);
        assert!((k - 0.5).abs() < 0.01, "{k}");
        let right = Waypoints::new(
            shapes::circle(2.0)
                .into_iter()
                .map(|v| [v[0], -v[1]])
                .collect(),
        )
        .unwrap();
        assert!((curvature_at(&right, 3.0, 0.25) + 0.5).abs() < 0.01);
    }

    #[test]
    fn progress_keeps_its_branch_where_a_figure_of_eight_crosses_itself() {
        let p = Waypoints::new(shapes::figure_eight(2.0)).unwrap();
        // at the crossing (the origin) half way, the search from the first loop's end finds the
        // start of the second loop, not the start of the path
        let half = p.length_m() / 2.0;
        let (d, s, _) = p.nearest_ahead([0.0, 0.0], 0, half - 0.3, 1.0);
        assert!(d < 1e-9 && (s - half).abs() < 0.06, "{d} {s} {half}");
    }

    #[test]
    fn waypoint_files_are_told_from_logs() {
        assert!(Waypoints::looks_like("x,y\n0,0\n1,1\n"));
        assert!(Waypoints::looks_like("# drawn\nX_m;Y_m\n0;0\n"));
        assert!(!Waypoints::looks_like("t,x,y\n0,0,0\n"));
        assert!(!Waypoints::looks_like("sec,x,y\n0,0,0\n"));
    }

    #[test]
    fn bad_settings_and_paths_are_refused() {
        assert!(Waypoints::new(alloc::vec![[0.0, 0.0], [0.0, 0.0]]).is_err());
        assert!(Waypoints::new(alloc::vec![[0.0, 0.0], [f64::NAN, 1.0]]).is_err());
        let s = FollowerSettings {
            lookahead_m: -1.0,
            ..FollowerSettings::default()
        };
        let e = alloc::format!("{}", s.check().unwrap_err());
        assert!(
            e.contains("`lookahead`") && e.contains("[0.05, 20] m"),
            "{e}"
        );
        let s = FollowerSettings {
            speed_m_s: 6.0,
            ..FollowerSettings::default()
        };
        assert!(alloc::format!("{}", s.check().unwrap_err()).contains("`follow_speed`"));
        let e = Waypoints::from_csv("x,y\n0,0\n1,oops\n").unwrap_err();
        assert!(alloc::format!("{e}").contains("line 3"), "{e}");
    }
}
