//! Placing a measured path against a run: a log rarely starts at the origin heading +X.
//!
//! Three choices ([`Placement`]):
//! - [`Placement::AsLogged`]: compare in the log's own frame;
//! - [`Placement::AlignStart`]: move the log rigidly (translate and rotate) so that its first pose
//!   is the run's start pose; the log's first heading comes from its heading column where it has
//!   one, else from the direction of its first [`HEADING_BASELINE_M`] of travel;
//! - [`Placement::RunFromLog`]: leave the log where it is and start the run at the log's first
//!   pose and velocity ([`start_state`] gives the `X0, Y0, psi0, V0, Vy0, w0` to set).
//!
//! The start velocity is estimated from the first [`STATE_WINDOW_S`] of the log: a least-squares
//! quadratic in time through each of `x`, `y` and the heading, whose slope at the first row is the
//! rate there (a local polynomial, or Savitzky-Golay, derivative: it averages the noise of every
//! sample in the window and, unlike a finite difference, is not biased by a steady acceleration).
//! The world velocity is turned into the body frame by the first heading:
//! `u = cos(psi) X' + sin(psi) Y'`, `v = -sin(psi) X' + cos(psi) Y'`, `w = psi'` (a yaw-rate
//! column's first value where the log has one). A log without a heading is taken to move along
//! its heading (`v = 0`, its travel direction) and to start without turning (`w = 0`).

use alloc::vec::Vec;

use super::Measurement;

/// Travel over which a log without a heading column is taken to show its first heading, in m
/// (or 2 % of the path's extent, whichever is larger).
pub const HEADING_BASELINE_M: f64 = 0.05;

/// How much of a log's start its start velocity is estimated from, in s (at least three rows are
/// used however far apart they are).
pub const STATE_WINDOW_S: f64 = 0.5;

/// A log's start: the pose of its first row and the body velocity there.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StartState {
    /// `[X0 (m), Y0 (m), psi0 (rad)]`.
    pub pose: [f64; 3],
    /// Forward speed `u`, m/s.
    pub u_m_s: f64,
    /// Lateral speed `v`, m/s (positive left).
    pub v_m_s: f64,
    /// Yaw rate `w`, rad/s.
    pub w_rad_s: f64,
}

impl StartState {
    /// The configuration keys and values that start a run here.
    pub fn keys(&self) -> [(&'static str, f64); 6] {
        [
            ("X0", self.pose[0]),
            ("Y0", self.pose[1]),
            ("psi0", self.pose[2]),
            ("V0", self.u_m_s),
            ("Vy0", self.v_m_s),
            ("w0", self.w_rad_s),
        ]
    }
}

/// The value and slope at `t[0]` of the least-squares quadratic through `(t, y)` (a straight line
/// through two points); `None` with fewer than two distinct times.
pub fn start_fit(t: &[f64], y: &[f64]) -> Option<(f64, f64)> {
    let n = t.len().min(y.len());
    if n < 2 {
        return None;
    }
    let span = t[n - 1] - t[0];
    if span.is_nan() || span <= 0.0 {
        return None;
    }
    // scaled time s in [0, 1] keeps the normal equations well conditioned
    let deg = if n >= 3 { 2 } else { 1 };
    let mut a = [[0.0; 3]; 3];
    let mut b = [0.0; 3];
    for i in 0..n {
        let s = (t[i] - t[0]) / span;
        let p = [1.0, s, s * s];
        for r in 0..=deg {
            for c in 0..=deg {
                a[r][c] += p[r] * p[c];
            }
            b[r] += p[r] * (y[i] - y[0]);
        }
    }
    let m: Vec<Vec<f64>> = (0..=deg).map(|r| a[r][..=deg].to_vec()).collect();
    let coef = crate::lu::solve_dense(&m, &b[..=deg])?;
    let (value, slope) = (y[0] + coef[0], coef[1] / span);
    (value.is_finite() && slope.is_finite()).then_some((value, slope))
}

/// The log's start pose and body velocity, estimated as the module docs say (the pose is the
/// fitted one at the first row's time, which averages out the noise of the first row); `None` if
/// its first heading cannot be told.
pub fn start_state(m: &Measurement) -> Option<StartState> {
    let p0 = *m.path.first()?;
    let psi_first = initial_heading(m)?;
    let mut n = m
        .path
        .iter()
        .take_while(|p| p[0] - p0[0] <= STATE_WINDOW_S + 1e-9)
        .count();
    n = n.max(3).min(m.path.len());
    let t: Vec<f64> = m.path[..n].iter().map(|p| p[0]).collect();
    let col = |j: usize| -> Vec<f64> { m.path[..n].iter().map(|p| p[j]).collect() };
    let (Some((x0, dx)), Some((y0, dy))) = (start_fit(&t, &col(1)), start_fit(&t, &col(2))) else {
        return Some(StartState {
            pose: [p0[1], p0[2], psi_first],
            u_m_s: 0.0,
            v_m_s: 0.0,
            w_rad_s: 0.0,
        });
    };
    let heading = m.psi.as_ref().and_then(|psi| start_fit(&t, &psi[..n]));
    let psi0 = heading.map_or(psi_first, |h| h.0);
    let (s, c) = libm::sincos(psi0);
    let (mut u, mut v) = (c * dx + s * dy, -s * dx + c * dy);
    let w = match (&m.yaw_rate, heading) {
        (Some(r), _) => r[0],
        (None, Some(h)) => h.1,
        (None, None) => {
            // no heading: the body moves along its travel direction
            u = libm::hypot(dx, dy);
            v = 0.0;
            0.0
        }
    };
    Some(StartState {
        pose: [x0, y0, psi0],
        u_m_s: u,
        v_m_s: v,
        w_rad_s: w,
    })
}

/// How a measured path is placed against a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum Placement {
    /// In the log's own frame.
    #[default]
    AsLogged,
    /// The log moved so that it starts at the run's start pose.
    AlignStart,
    /// The run started at the log's first pose and body velocity.
    RunFromLog,
}

impl Placement {
    /// Parse `as-logged`, `align-start` or `run-from-log`; the error names the choices.
    pub fn parse(s: &str) -> Result<Self, alloc::string::String> {
        match s {
            "as-logged" | "none" => Ok(Self::AsLogged),
            "align-start" | "start" => Ok(Self::AlignStart),
            "run-from-log" | "log-start" => Ok(Self::RunFromLog),
            _ => Err(crate::text_table::not_one_of(
                s,
                &["as-logged", "align-start", "run-from-log"],
            )),
        }
    }

    /// The name [`Placement::parse`] takes.
    pub fn name(self) -> &'static str {
        match self {
            Self::AsLogged => "as-logged",
            Self::AlignStart => "align-start",
            Self::RunFromLog => "run-from-log",
        }
    }

    /// How the placement reads in error figures.
    pub fn describe(self) -> &'static str {
        match self {
            Self::AsLogged => "the log in its own frame",
            Self::AlignStart => "the log moved to start at the run's start pose",
            Self::RunFromLog => "the run started at the log's first pose and velocity",
        }
    }
}

/// The log's first heading, in rad: its heading column's first value, else the direction of its
/// first stretch of travel; `None` if it never moves that far.
pub fn initial_heading(m: &Measurement) -> Option<f64> {
    if let Some(psi) = &m.psi {
        return psi.first().copied();
    }
    let p0 = m.path.first()?;
    let extent = crate::metrics::extent_m(&m.path);
    let base = HEADING_BASELINE_M.max(0.02 * extent);
    m.path.iter().find_map(|p| {
        let (dx, dy) = (p[1] - p0[1], p[2] - p0[2]);
        (libm::hypot(dx, dy) >= base).then(|| libm::atan2(dy, dx))
    })
}

/// The log moved rigidly so that its first pose is `start = [x, y, psi]`; `None` if its first
/// heading cannot be told.
pub fn align_start(m: &Measurement, start: [f64; 3]) -> Option<Measurement> {
    let h0 = initial_heading(m)?;
    let p0 = m.path.first()?;
    let rot = start[2] - h0;
    let (s, c) = libm::sincos(rot);
    let mut out = m.clone();
    for p in out.path.iter_mut() {
        let (dx, dy) = (p[1] - p0[1], p[2] - p0[2]);
        p[1] = start[0] + c * dx - s * dy;
        p[2] = start[1] + s * dx + c * dy;
    }
    if let Some(psi) = out.psi.as_mut() {
        for a in psi.iter_mut() {
            *a += rot;
        }
    }
    Some(out)
}

/// The log placed for comparison with a run that starts at `start` (`[x, y, psi]`); an error
/// text when the placement needs a heading the log does not show.
pub fn place(
    m: &Measurement,
    how: Placement,
    start: [f64; 3],
) -> Result<Measurement, &'static str> {
    match how {
        Placement::AsLogged | Placement::RunFromLog => Ok(m.clone()),
        Placement::AlignStart => align_start(m, start).ok_or(
            "the log's first heading cannot be told (no heading column and it barely moves): align it by hand or compare as logged",
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A log of constant body velocity `(u, v, w)` from heading `psi0` at 20 Hz, with Gaussian
    /// noise of `sd_m` on the position and `sd_rad` on the heading (seeded).
    fn noisy_arc(
        u: f64,
        v: f64,
        w: f64,
        psi0: f64,
        sd_m: f64,
        sd_rad: f64,
        seed: u64,
    ) -> Measurement {
        let mut state = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
        let mut uniform = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let mut gauss = || {
            let (a, b) = (uniform(), uniform());
            crate::float::sqrt(-2.0 * libm::log(a)) * libm::cos(core::f64::consts::TAU * b)
        };
        let (mut path, mut psi) = (Vec::new(), Vec::new());
        for i in 0..40 {
            let t = i as f64 * 0.05;
            let h = psi0 + w * t;
            let x =
                (u * (libm::sin(h) - libm::sin(psi0)) + v * (libm::cos(h) - libm::cos(psi0))) / w;
            let y =
                (-u * (libm::cos(h) - libm::cos(psi0)) + v * (libm::sin(h) - libm::sin(psi0))) / w;
            path.push([t, x + sd_m * gauss(), y + sd_m * gauss()]);
            psi.push(h + sd_rad * gauss());
        }
        Measurement {
            lines: (2..42).collect(),
            left_out_lines: Vec::new(),
            path,
            psi: Some(psi),
            yaw_rate: None,
            omega: None,
            commanded: None,
            omega_kind: Default::default(),
            commanded_kind: Default::default(),
            layout: super::super::Layout::Plain,
            notes: Vec::new(),
        }
    }

    #[test]
    fn the_start_velocity_of_an_exact_arc_is_its_own() {
        let m = noisy_arc(1.2, 0.15, -0.8, 0.3, 0.0, 0.0, 1);
        let s = start_state(&m).unwrap();
        // a quadratic through an arc of 0.4 rad: its slope is within 2 % of the rate
        assert!((s.u_m_s - 1.2).abs() < 0.025, "{s:?}");
        assert!((s.v_m_s - 0.15).abs() < 0.025, "{s:?}");
        assert!((s.w_rad_s + 0.8).abs() < 1e-9, "{s:?}");
        assert!(s.pose[0].abs() < 1e-3 && s.pose[1].abs() < 1e-3 && (s.pose[2] - 0.3).abs() < 1e-9);
    }

    /// The estimate's error with ICP-like noise (5 mm, 5 mrad at 20 Hz) over 500 seeded logs of
    /// speeds up to 2 m/s and turns up to 1.5 rad/s: the figures docs/validation-real.md quotes.
    #[test]
    fn the_start_velocity_of_a_noisy_log_is_within_its_noise() {
        let (mut su, mut sv, mut sw) = (0.0, 0.0, 0.0);
        let n = 500;
        for k in 0..n {
            let f = k as f64 / n as f64;
            let (u, v, w) = (
                2.0 * f - 0.5,
                0.2 * (0.5 - f),
                1.5 - 3.0 * libm::fmod(f * 7.0, 1.0) + 1e-3,
            );
            let m = noisy_arc(u, v, w, 0.1 * k as f64, 0.005, 0.005, k as u64);
            let s = start_state(&m).unwrap();
            su += (s.u_m_s - u) * (s.u_m_s - u);
            sv += (s.v_m_s - v) * (s.v_m_s - v);
            sw += (s.w_rad_s - w) * (s.w_rad_s - w);
        }
        let rms = |x: f64| crate::float::sqrt(x / n as f64);
        let (eu, ev, ew) = (rms(su), rms(sv), rms(sw));
        #[cfg(feature = "std")]
        std::eprintln!("start-state RMS error: u {eu:.4} m/s, v {ev:.4} m/s, w {ew:.4} rad/s");
        assert!(eu < 0.06 && ev < 0.06 && ew < 0.06, "{eu} {ev} {ew}");
    }
}
