//! Placing a measured path against a run: a log rarely starts at the origin heading +X.
//!
//! Three choices ([`Placement`]):
//! - [`Placement::AsLogged`]: compare in the log's own frame;
//! - [`Placement::AlignStart`]: move the log rigidly (translate and rotate) so that its first pose
//!   is the run's start pose; the log's first heading comes from its heading column where it has
//!   one, else from the direction of its first [`HEADING_BASELINE_M`] of travel;
//! - [`Placement::RunFromLog`]: leave the log where it is and start the run at the log's first
//!   pose and speed ([`start_from_log`] gives the `X0, Y0, psi0, V0` to set).

use super::Measurement;

/// Travel over which a log without a heading column is taken to show its first heading, in m
/// (or 2 % of the path's extent, whichever is larger).
pub const HEADING_BASELINE_M: f64 = 0.05;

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
    /// The run started at the log's first pose and speed.
    RunFromLog,
}

impl Placement {
    /// Parse `as-logged`, `align-start` or `run-from-log`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "as-logged" | "none" => Some(Self::AsLogged),
            "align-start" | "start" => Some(Self::AlignStart),
            "run-from-log" | "log-start" => Some(Self::RunFromLog),
            _ => None,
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
            Self::RunFromLog => "the run started at the log's first pose and speed",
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

/// The log's speed over its first [`HEADING_BASELINE_M`] of travel (or first 0.5 s), in m/s.
pub fn initial_speed(m: &Measurement) -> f64 {
    let Some(p0) = m.path.first() else {
        return 0.0;
    };
    for p in &m.path[1..] {
        let d = libm::hypot(p[1] - p0[1], p[2] - p0[2]);
        let dt = p[0] - p0[0];
        if (d >= HEADING_BASELINE_M || dt >= 0.5) && dt > 0.0 {
            return d / dt;
        }
    }
    0.0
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

/// The start pose and speed a run needs to begin where the log begins: `(x, y, psi, V0)`.
/// `None` if the log's first heading cannot be told.
pub fn start_from_log(m: &Measurement) -> Option<(f64, f64, f64, f64)> {
    let p0 = m.path.first()?;
    Some((p0[1], p0[2], initial_heading(m)?, initial_speed(m)))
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
