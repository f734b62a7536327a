//! A measured log on screen: read by the core's reader ([`tracksim_core::measurement`], the same
//! one the command-line tool uses), placed against the run, decimated for drawing, and its error
//! figures.

use tracksim_core::{
    measurement::{
        self,
        columns::ColumnChoice,
        placement::{self, Placement},
        Measurement, ReadError,
    },
    metrics::{rms_percentage_error, trajectory_error, PathPoint, TrajectoryError},
    Run,
};

/// A loaded measurement.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// Shown name (the file name).
    pub name: String,
    /// The log as read, in its own frame.
    pub raw: Measurement,
    /// How it is placed against the run.
    pub placement: Placement,
    /// `[t, x, y]` as placed, sorted by time.
    pub path: Vec<PathPoint>,
    /// Heading, rad, where the file has it (as placed).
    pub psi: Option<Vec<f64>>,
    /// Left and right sprocket speeds, rad/s, where the file has them as angular speeds (surface
    /// speeds in m/s are compared with no run's sprocket speeds: the run's radius is not the
    /// log's to know).
    pub omega: Option<(Vec<f64>, Vec<f64>)>,
    /// The placed path decimated for drawing: within [`DRAW_TOLERANCE`] of the extent of every
    /// point (a pixel on a 4000-pixel-wide plot), a few thousand points for a million-row log.
    pub display: Vec<egui_plot::PlotPoint>,
    /// How it was read and placed, for the user.
    pub notes: Vec<String>,
}

/// Drawing tolerance of [`Measured::display`], as a fraction of the path's extent.
pub const DRAW_TOLERANCE: f64 = 2.5e-4;

/// Error figures of a prediction against a measurement.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct MeasuredError {
    /// Trajectory errors (time- and path-aligned).
    pub trajectory: Option<TrajectoryError>,
    /// RMS percentage error of the left and right sprocket speeds, where measured and comparable.
    pub omega_percent: Option<(f64, f64)>,
}

impl Measured {
    /// Read CSV text with the core's reader. Errors name the line and column and what was
    /// expected; a log whose time or position columns are not recognised by name gives
    /// [`ReadError::MissingColumns`], and the app asks which they are.
    pub fn read(name: &str, text: &str, columns: &ColumnChoice) -> Result<Self, ReadError> {
        let raw = measurement::read(text, columns)?;
        Ok(Self::from_measurement(name, raw))
    }

    /// Parse CSV text whose columns are named as the reader knows them; the error as text.
    pub fn parse(name: &str, text: &str) -> Result<Self, String> {
        Self::read(name, text, &ColumnChoice::default()).map_err(|e| e.to_string())
    }

    /// A measurement as read, placed as logged.
    pub fn from_measurement(name: &str, raw: Measurement) -> Self {
        let mut m = Self {
            name: name.into(),
            path: raw.path.clone(),
            psi: raw.psi.clone(),
            omega: match raw.omega_kind {
                tracksim_core::measurement::SpeedKind::Angular => raw.omega.clone(),
                tracksim_core::measurement::SpeedKind::Surface => None,
            },
            display: Vec::new(),
            notes: raw.notes.clone(),
            placement: Placement::AsLogged,
            raw,
        };
        m.display = display_points(&m.path);
        m
    }

    /// Place the log against a run that starts at `start` (`[x, y, psi]`); on error nothing
    /// changes.
    pub fn set_placement(&mut self, how: Placement, start: [f64; 3]) -> Result<(), String> {
        let placed = placement::place(&self.raw, how, start).map_err(String::from)?;
        self.path = placed.path;
        self.psi = placed.psi;
        self.placement = how;
        self.display = display_points(&self.path);
        Ok(())
    }

    /// Error figures of `run` against this measurement.
    pub fn error_against(&self, run: &Run) -> MeasuredError {
        let mut e = self.error_against_without_path(run);
        e.trajectory = trajectory_error(&run.path(), &self.path);
        e
    }

    /// The sprocket-speed figures only (the trajectory figures of a big log are summed across
    /// frames by the session).
    pub fn error_against_without_path(&self, run: &Run) -> MeasuredError {
        let omega_percent = self.omega.as_ref().and_then(|(ml, mr)| {
            let (mut pl, mut pr, mut al, mut ar) = (vec![], vec![], vec![], vec![]);
            for (k, p) in self.path.iter().enumerate() {
                if let Some(s) = nearest_sample(run, p[0]) {
                    pl.push(s.omega_l);
                    pr.push(s.omega_r);
                    al.push(ml[k]);
                    ar.push(mr[k]);
                }
            }
            Some((
                rms_percentage_error(&pl, &al, 1e-6)?,
                rms_percentage_error(&pr, &ar, 1e-6)?,
            ))
        });
        MeasuredError {
            trajectory: None,
            omega_percent,
        }
    }
}

fn nearest_sample(run: &Run, t: f64) -> Option<&tracksim_core::Sample> {
    let s = &run.samples;
    if s.is_empty() || t < s[0].t || t > s[s.len() - 1].t {
        return None;
    }
    run.sample_at_or_after(t)
}

fn display_points(path: &[PathPoint]) -> Vec<egui_plot::PlotPoint> {
    simplify(
        path,
        DRAW_TOLERANCE * tracksim_core::metrics::extent_m(path),
    )
    .into_iter()
    .map(|p| egui_plot::PlotPoint::new(p[0], p[1]))
    .collect()
}

/// Douglas-Peucker simplification of the path's `(x, y)`: every dropped point lies within
/// `tol_m` of the drawn polyline (iterative, so a million points need no deep recursion).
pub fn simplify(path: &[PathPoint], tol_m: f64) -> Vec<[f64; 2]> {
    let n = path.len();
    if n <= 2 || tol_m <= 0.0 {
        return path.iter().map(|p| [p[1], p[2]]).collect();
    }
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[n - 1] = true;
    let mut stack = vec![(0usize, n - 1)];
    while let Some((a, b)) = stack.pop() {
        if b <= a + 1 {
            continue;
        }
        let (pa, pb) = ([path[a][1], path[a][2]], [path[b][1], path[b][2]]);
        let (dx, dy) = (pb[0] - pa[0], pb[1] - pa[1]);
        let len2 = dx * dx + dy * dy;
        let (mut worst, mut at) = (0.0, a);
        for (k, p) in path.iter().enumerate().take(b).skip(a + 1) {
            let (px, py) = (p[1] - pa[0], p[2] - pa[1]);
            let d = if len2 > 0.0 {
                let s = ((px * dx + py * dy) / len2).clamp(0.0, 1.0);
                (px - s * dx).hypot(py - s * dy)
            } else {
                px.hypot(py)
            };
            if d > worst {
                worst = d;
                at = k;
            }
        }
        if worst > tol_m {
            keep[at] = true;
            stack.push((a, at));
            stack.push((at, b));
        }
    }
    path.iter()
        .zip(&keep)
        .filter(|(_, &k)| k)
        .map(|(p, _)| [p[1], p[2]])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_aliases_units_and_reports_lines() {
        let m = Measured::parse(
            "a.csv",
            "time_s;X [m];y (m);psi_deg\n0;0;0;0\n0.5;0.4;0;90\n",
        )
        .unwrap();
        assert_eq!(m.path[1], [0.5, 0.4, 0.0]);
        assert!((m.psi.unwrap()[1] - core::f64::consts::FRAC_PI_2).abs() < 1e-12);
        let e = Measured::parse("b.csv", "t,x\n0,1\n").unwrap_err();
        assert!(e.contains("y"), "{e}");
        let e = Measured::parse("b.csv", "t,x,y\n0,0,0\n0,1,1\n").unwrap_err();
        assert!(e.contains("line 3") && e.contains("not after"), "{e}");
        let e = Measured::parse("b.csv", "t,x,y\n").unwrap_err();
        assert!(e.contains("no data rows"), "{e}");
    }

    #[test]
    fn decimation_is_exact_to_its_tolerance() {
        let path: Vec<PathPoint> = (0..200_000)
            .map(|k| {
                let t = k as f64 * 1e-3;
                [t, 10.0 * t.cos(), 10.0 * t.sin()]
            })
            .collect();
        let tol = DRAW_TOLERANCE * tracksim_core::metrics::extent_m(&path);
        let d = simplify(&path, tol);
        assert!(d.len() < 5000, "{} points", d.len());
        let as_path: Vec<PathPoint> = d.iter().map(|p| [0.0, p[0], p[1]]).collect();
        let idx = tracksim_core::metrics::PathIndex::new(&as_path);
        for p in path.iter().step_by(97) {
            assert!(idx.distance([p[1], p[2]]) <= tol * 1.000_001);
        }
    }
}
