//! All the runs of a log: one [`LogRun`] per segment (or one for a whole log), their figures
//! computed on every core, the segments of a fit over all of them, and the free keys such a fit
//! takes. The one home of what `tracksim fit` / `compare` with `--segment-by` or
//! `--drive-from-log`, the app's segments view and the Python package do.

use alloc::{format, string::String, vec::Vec};

use super::{DriveFromLog, LogRun};
use crate::{
    fit::{FreeParam, SegmentRun},
    measurement::{placement::Placement, segments::Segment, Measurement},
    scenario::Scenario,
    segment_errors::SegmentErrors,
    text_table::quote,
};

/// The runs of a log, each with its segment's id, and how they were made.
#[derive(Clone, Debug, PartialEq)]
pub struct LogRuns {
    /// `(id, run)` per segment, in the log's order.
    pub runs: Vec<(String, LogRun)>,
    /// How the log was read and the first run made, for the user.
    pub notes: Vec<String>,
    /// What drives every run (as given, or [`run_defaults`]' choice).
    pub drive: DriveFromLog,
}

/// How runs are made from a log where the user did not say (`None`), and the note saying what
/// was taken:
/// - the drive: a log of many runs (`segmented`) is driven by its own measured wheel or track
///   speeds where `first` (its first segment) has them, else by its commanded ones, else by the
///   scenario's input ([`DriveFromLog::for_log_of_runs`]); a whole log by the scenario's input;
/// - the start: a run driven from its log, or any segment of a log of many runs, starts at the
///   log's first pose and velocity ([`Placement::RunFromLog`]: a segment starts moving, and its
///   own speeds mean nothing from a standing start); a whole log compared with the scenario's
///   input stays as logged.
pub fn run_defaults(
    placement: Option<Placement>,
    drive: Option<DriveFromLog>,
    first: &Measurement,
    segmented: bool,
) -> (Placement, DriveFromLog, Option<String>) {
    let drive_taken = drive.is_none() && segmented;
    let drive = drive.unwrap_or(if segmented {
        DriveFromLog::for_log_of_runs(first)
    } else {
        DriveFromLog::Scenario
    });
    let from_log = segmented || drive != DriveFromLog::Scenario;
    let start_taken = placement.is_none() && from_log;
    let placement = placement.unwrap_or(if from_log {
        Placement::RunFromLog
    } else {
        Placement::AsLogged
    });
    let mut said = Vec::new();
    if start_taken {
        said.push(String::from(
            "each run started at its log's first pose and velocity (align run-from-log)",
        ));
    }
    if drive_taken {
        said.push(String::from(match drive {
            DriveFromLog::Measured => {
                "driven by the log's measured wheel or track speeds (drive-from-log measured)"
            }
            DriveFromLog::Commanded => {
                "driven by the log's commanded speeds through the wheel-speed loop (drive-from-log commanded)"
            }
            DriveFromLog::Scenario => {
                "driven by the scenario's input (the log has no wheel or track speeds)"
            }
        }));
    }
    let note = (!said.is_empty()).then(|| {
        format!(
            "{}: the defaults for {}; name another to change them",
            said.join(", "),
            if segmented {
                "a log of many runs"
            } else {
                "a run driven from its log"
            }
        )
    });
    (placement, drive, note)
}

impl LogRuns {
    /// The runs of `segments` (a whole log is one segment, `segmented` `None`): each started as
    /// `placement` says, driven as `drive` says (where `None`, as [`run_defaults`] chooses, its
    /// note first among the notes) and lasting to its last row. An error names the segment and
    /// what it lacks.
    pub fn new(
        base: &Scenario,
        segments: Vec<Segment>,
        segmented: Option<&str>,
        placement: Option<Placement>,
        drive: Option<DriveFromLog>,
    ) -> Result<Self, String> {
        let Some(first) = segments.first() else {
            return Err("the log has no runs".into());
        };
        let (placement, drive, default_note) =
            run_defaults(placement, drive, &first.measurement, segmented.is_some());
        let mut runs = Vec::with_capacity(segments.len());
        let mut notes = Vec::new();
        // the rows left out for a missing value, over all segments: one note for the log
        let left_out =
            crate::measurement::segments::left_out_over(segments.iter().map(|s| &s.measurement));
        for Segment { id, measurement } in segments {
            let lr = LogRun::new(base, &measurement, placement, drive, true).map_err(|e| {
                if segmented.is_some() {
                    format!("segment `{}`: {e}", quote(&id))
                } else {
                    e
                }
            })?;
            if notes.is_empty() {
                let own = crate::measurement::left_out_note(&measurement.left_out_lines);
                notes.extend(
                    measurement
                        .notes
                        .iter()
                        .filter(|n| segmented.is_none() || Some(*n) != own.as_ref())
                        .cloned(),
                );
                if segmented.is_some() {
                    notes.push(format!(
                        "segment `{}` (the first of the log's segments):",
                        quote(&id)
                    ));
                }
                notes.extend(lr.notes.iter().cloned());
            }
            runs.push((id, lr));
        }
        if let Some(column) = segmented {
            let mut head = alloc::vec![format!("{} segments by `{}`", runs.len(), quote(column))];
            head.extend(left_out);
            notes.splice(0..0, head);
        }
        notes.splice(0..0, default_note);
        Ok(Self { runs, notes, drive })
    }

    /// A whole log as one run with the id `log`.
    pub fn whole(
        base: &Scenario,
        m: Measurement,
        placement: Option<Placement>,
        drive: Option<DriveFromLog>,
    ) -> Result<Self, String> {
        let seg = Segment {
            id: "log".into(),
            measurement: m,
        };
        Self::new(base, alloc::vec![seg], None, placement, drive)
    }

    /// Every run's figures, in the log's order, the runs spread over all cores; a run that fails
    /// is an error naming its segment.
    pub fn figures(&self) -> Result<Vec<SegmentErrors>, String> {
        crate::parallel::map(&self.runs, |(id, lr)| lr.figures(id))
            .into_iter()
            .collect()
    }

    /// The segments of a fit over all runs.
    pub fn segment_runs(&self) -> Vec<SegmentRun> {
        self.runs.iter().map(|(_, lr)| lr.segment_run()).collect()
    }

    /// The same runs with `values` set (a fit's result); a value a key refuses is an error.
    pub fn with_values(&self, values: &[(String, f64)]) -> Result<Self, String> {
        let mut out = self.clone();
        for (_, lr) in out.runs.iter_mut() {
            for (k, v) in values {
                lr.scenario.config.set(k, *v).map_err(|e| format!("{e}"))?;
            }
        }
        Ok(out)
    }
}

/// The free keys of a fit: `keys` with the default bounds around their values in `config`
/// ([`FreeParam::around`]) or the preset's calibration for `drive` where `keys` is empty
/// (`preset`, [`crate::presets::Preset::calibration_for`]); `bounds` replace either's. The note
/// says where the keys came from (`None` for named keys). Errors name the key.
pub fn free_keys(
    keys: &[String],
    bounds: &[(String, f64, f64)],
    config: &crate::Config,
    preset: Option<&crate::presets::Preset>,
    drive: DriveFromLog,
) -> Result<(Vec<FreeParam>, Option<String>), String> {
    let (mut free, note) = if keys.is_empty() {
        let p = preset
            .filter(|p| !p.calibrate.is_empty())
            .ok_or("fit needs --free KEY[,KEY...]: this preset names no calibration")?;
        let f = p.calibration_for(drive);
        (f, Some(p.name))
    } else {
        let f = keys
            .iter()
            .map(|k| {
                FreeParam::around(k, config)
                    .ok_or_else(|| format!("unknown parameter `{}`", quote(k)))
            })
            .collect::<Result<Vec<_>, _>>()?;
        (f, None)
    };
    for (k, lo, hi) in bounds {
        match free.iter_mut().find(|f| f.key == *k) {
            Some(f) => (f.lo, f.hi) = (*lo, *hi),
            None => {
                return Err(format!(
                    "--bounds: `{}` is not among the keys fitted",
                    quote(k)
                ))
            }
        }
    }
    let note = note.map(|name| {
        format!(
            "free keys from the preset `{name}`: {}",
            free.iter()
                .map(|f| format!("{} in [{}, {}]", f.key, f.lo, f.hi))
                .collect::<Vec<_>>()
                .join(", ")
        )
    });
    Ok((free, note))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measurement::{columns::ColumnChoice, read};

    /// A log of `header` with two rows, `rest` after each row's time.
    fn log(header: &str, rest: &str) -> Measurement {
        read(
            &format!("{header}\n0,{rest}\n1,{rest}\n"),
            &ColumnChoice::default(),
        )
        .unwrap()
    }

    #[test]
    fn what_is_not_said_is_the_logs_own_state_and_speeds_for_a_log_of_runs() {
        use DriveFromLog::*;
        use Placement::*;
        let both = log("t,x,y,w_l,w_r,cmd_l,cmd_r", "0,0,1,1,2,2");
        let commanded = log("t,x,y,cmd_l,cmd_r", "0,0,2,2");
        let poses = log("t,x,y", "0,0");
        // a log of many runs: its measured speeds, else its commanded ones, from its state
        for (m, drive) in [
            (&both, Measured),
            (&commanded, Commanded),
            (&poses, Scenario),
        ] {
            let (p, d, note) = run_defaults(None, None, m, true);
            assert_eq!((p, d), (RunFromLog, drive));
            let note = note.unwrap();
            assert!(
                note.contains("run-from-log") && note.contains("many runs"),
                "{note}"
            );
        }
        // what is said stands, and only what was taken is in the note
        let (p, d, note) = run_defaults(Some(AlignStart), None, &both, true);
        assert_eq!((p, d), (AlignStart, Measured));
        assert!(!note.unwrap().contains("align"));
        let (p, d, note) = run_defaults(None, Some(Commanded), &both, true);
        assert_eq!((p, d), (RunFromLog, Commanded));
        assert!(!note.unwrap().contains("drive-from-log"));
        assert_eq!(
            run_defaults(Some(AsLogged), Some(Scenario), &both, true),
            (AsLogged, Scenario, None)
        );
        // a whole log: the scenario's input as logged, unless driven from the log
        assert_eq!(
            run_defaults(None, None, &both, false),
            (AsLogged, Scenario, None)
        );
        let (p, d, note) = run_defaults(None, Some(Measured), &both, false);
        assert_eq!((p, d), (RunFromLog, Measured));
        assert!(note.unwrap().contains("a run driven from its log"));
    }
}
