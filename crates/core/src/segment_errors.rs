//! The error figures of one run against its log segment, and their summary over many segments:
//! what `compare --segment-by` prints and what a model's validation on windows is judged by.
//!
//! - `end_error_m`: the distance between the predicted and the measured centre position at the
//!   segment's last sample (the prediction interpolated linearly to that time);
//! - `end_yaw_error_rad`: the size of the heading difference there, wrapped into `[0, pi]`;
//! - `rms_m`: the time-aligned RMS position error over the segment's samples.

use alloc::{string::String, vec::Vec};

use crate::{measurement::Measurement, metrics::position_at, sample::Run};

/// One segment's figures.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SegmentErrors {
    /// The segment's id (its segment column's value).
    pub id: String,
    /// Position error at the segment's last sample, m.
    pub end_error_m: f64,
    /// Heading error at the segment's last sample, rad (`None`: the log has no heading).
    pub end_yaw_error_rad: Option<f64>,
    /// Time-aligned RMS position error over the segment, m.
    pub rms_m: f64,
    /// Samples compared.
    pub points: usize,
}

/// The median and mean of one figure over the segments.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Spread {
    /// Median (the mean of the middle two for an even count).
    pub median: f64,
    /// Mean.
    pub mean: f64,
}

impl Spread {
    /// The spread of `values`; `None` if there are none.
    pub fn of(values: &[f64]) -> Option<Self> {
        if values.is_empty() {
            return None;
        }
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let median = if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        };
        Some(Spread {
            median,
            mean: v.iter().sum::<f64>() / n as f64,
        })
    }
}

/// The figures over all segments.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SegmentSummary {
    /// Segments summarised.
    pub segments: usize,
    /// Segments left out of the summary because they were compared at a single sample (see
    /// [`summarise`]).
    pub single_sample: usize,
    /// Of `end_error_m`.
    pub end_error_m: Spread,
    /// Of `end_yaw_error_rad`, over the segments that have one.
    pub end_yaw_error_rad: Option<Spread>,
    /// Of `rms_m`.
    pub rms_m: Spread,
}

/// Wrap an angle into `(-pi, pi]`.
pub fn wrap_angle(a: f64) -> f64 {
    use core::f64::consts::{PI, TAU};
    let w = a - TAU * libm::floor((a + PI) / TAU);
    if w <= -PI {
        w + TAU
    } else {
        w
    }
}

/// The predicted heading at `t`, linear between samples; `None` outside the run.
fn heading_at(run: &Run, t: f64) -> Option<f64> {
    let s = &run.samples;
    let (first, last) = (s.first()?, s.last()?);
    if t < first.t || t > last.t {
        return None;
    }
    let k = s.partition_point(|p| p.t < t);
    if k == 0 {
        return Some(first.psi);
    }
    let (a, b) = (&s[k - 1], &s[k]);
    let f = if b.t > a.t {
        (t - a.t) / (b.t - a.t)
    } else {
        1.0
    };
    Some(a.psi + f * (b.psi - a.psi))
}

/// The figures of `run` against the log `m` (placed as the run was started); `None` if no
/// measured sample falls inside the run.
pub fn segment_errors(id: &str, run: &Run, m: &Measurement) -> Option<SegmentErrors> {
    let pred = run.path();
    let mut sum = 0.0;
    let mut n = 0usize;
    let mut end: Option<(f64, usize)> = None;
    for (i, p) in m.path.iter().enumerate() {
        if let Some(q) = position_at(&pred, p[0]) {
            let d = libm::hypot(q[0] - p[1], q[1] - p[2]);
            sum += d * d;
            n += 1;
            end = Some((d, i));
        }
    }
    let (end_error_m, last) = end?;
    let end_yaw_error_rad = match &m.psi {
        Some(psi) => heading_at(run, m.path[last][0]).map(|h| wrap_angle(h - psi[last]).abs()),
        None => None,
    };
    Some(SegmentErrors {
        id: id.into(),
        end_error_m,
        end_yaw_error_rad,
        rms_m: crate::float::sqrt(sum / n as f64),
        points: n,
    })
}

/// The summary of `rows`; `None` if there are none with two samples or more.
///
/// A segment compared at one sample alone is listed but left out of the summary: its run is
/// only placed there, nothing is predicted, and its zero (or placement-only) error would
/// flatter the median.
pub fn summarise(rows: &[SegmentErrors]) -> Option<SegmentSummary> {
    let scored: Vec<&SegmentErrors> = rows.iter().filter(|r| r.points >= 2).collect();
    let end: Vec<f64> = scored.iter().map(|r| r.end_error_m).collect();
    let yaw: Vec<f64> = scored.iter().filter_map(|r| r.end_yaw_error_rad).collect();
    let rms: Vec<f64> = scored.iter().map(|r| r.rms_m).collect();
    Some(SegmentSummary {
        segments: scored.len(),
        single_sample: rows.len() - scored.len(),
        end_error_m: Spread::of(&end)?,
        end_yaw_error_rad: Spread::of(&yaw),
        rms_m: Spread::of(&rms)?,
    })
}

/// The header of [`figures_csv`].
pub const FIGURES_CSV_HEADER: &str = "id,end_error_m,end_yaw_error_rad,rms_m,points,error";

/// Every segment's figures as CSV, one row a segment in the log's order ([`FIGURES_CSV_HEADER`]:
/// shortest round-trip numbers, an empty cell where a figure is missing; a segment whose run
/// failed has its message in `error`, quoted): what a spreadsheet or a notebook reads.
pub fn figures_csv<'a>(
    rows: impl IntoIterator<Item = (&'a str, Result<&'a SegmentErrors, &'a str>)>,
) -> String {
    let mut out = String::from(FIGURES_CSV_HEADER);
    out.push('\n');
    for (id, row) in rows {
        push_cell(&mut out, id);
        match row {
            Ok(r) => {
                for v in [Some(r.end_error_m), r.end_yaw_error_rad, Some(r.rms_m)] {
                    out.push(',');
                    if let Some(v) = v {
                        crate::sample::push_number(&mut out, v);
                    }
                }
                out.push_str(&alloc::format!(",{},\n", r.points));
            }
            Err(e) => {
                out.push_str(",,,,,");
                push_cell(&mut out, e);
                out.push('\n');
            }
        }
    }
    out
}

/// A text cell of a CSV row: as it is, or quoted (its quotes doubled) where it holds a comma, a
/// quote or a line break.
fn push_cell(out: &mut String, text: &str) {
    if text.contains([',', '"', '\n', '\r']) {
        out.push('"');
        out.push_str(&text.replace('"', "\"\""));
        out.push('"');
    } else {
        out.push_str(text);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_and_wrap() {
        let s = Spread::of(&[3.0, 1.0, 2.0, 10.0]).unwrap();
        assert_eq!((s.median, s.mean), (2.5, 4.0));
        assert!(Spread::of(&[]).is_none());
        assert!((wrap_angle(3.0 * core::f64::consts::PI) - core::f64::consts::PI).abs() < 1e-12);
        assert!((wrap_angle(-0.1 - core::f64::consts::TAU) + 0.1).abs() < 1e-12);
    }

    fn row(id: &str, end: f64, points: usize) -> SegmentErrors {
        SegmentErrors {
            id: id.into(),
            end_error_m: end,
            end_yaw_error_rad: Some(end),
            rms_m: end / 2.0,
            points,
        }
    }

    #[test]
    fn figures_as_csv_one_row_a_segment_with_failures_said() {
        let (a, mut b) = (row("a", 0.25, 10), row("b,2", 0.5, 3));
        b.end_yaw_error_rad = None;
        let csv = figures_csv([
            ("a", Ok(&a)),
            ("b,2", Ok(&b)),
            ("c", Err("the run \"diverged\", at 1 s")),
        ]);
        assert_eq!(
            csv,
            "id,end_error_m,end_yaw_error_rad,rms_m,points,error\n\
             a,0.25,0.25,0.125,10,\n\
             \"b,2\",0.5,,0.25,3,\n\
             c,,,,,\"the run \"\"diverged\"\", at 1 s\"\n"
        );
    }

    #[test]
    fn a_segment_of_one_sample_is_left_out_of_the_summary() {
        let rows = [row("a", 0.4, 10), row("b", 0.0, 1), row("c", 0.2, 12)];
        let s = summarise(&rows).unwrap();
        assert_eq!((s.segments, s.single_sample), (2, 1));
        assert!((s.end_error_m.median - 0.3).abs() < 1e-12, "{s:?}");
        assert!((s.rms_m.mean - 0.15).abs() < 1e-12, "{s:?}");
        assert!(summarise(&[row("b", 0.0, 1)]).is_none());
        assert!(summarise(&[]).is_none());
    }
}
