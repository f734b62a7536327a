//! The rules between flags, applied once every flag is read: a flag that would do nothing in the
//! mode given is refused, each command's required flags, and the fit's keys and bounds.

use super::table::Cmd;
use super::*;

/// The command the parsed flags make, or the rule they break.
pub(super) fn finish(p: Parsed) -> Result<Command, UsageError> {
    let Parsed {
        cmd,
        a,
        m,
        percent,
        sizing,
    } = p;
    if (a.lookahead.is_some() || a.speed.is_some())
        && !matches!(a.input, Some(InputOverride::Follow(..)))
    {
        return Err(usage(
            "--lookahead and --speed set the path follower: they need --follow FILE",
        ));
    }
    if a.table.is_some()
        && !matches!(
            a.input,
            Some(InputOverride::Target(..)) | Some(InputOverride::Follow(..))
        )
        && cmd != Cmd::Inverse
    {
        return Err(usage(
            "--table is the characterisation of a target or follower run: it needs --v and --rho, or --follow",
        ));
    }
    let needs_preset = |what: &str| -> Result<(), UsageError> {
        if a.preset.is_empty() {
            Err(usage(format!(
                "{what} needs --preset NAME (`tracksim presets` lists them)"
            )))
        } else {
            Ok(())
        }
    };
    Ok(match cmd {
        Cmd::Simulate => {
            needs_preset("simulate")?;
            Command::Simulate(a)
        }
        Cmd::Characterise => Command::Characterise(a),
        Cmd::Validate => Command::Validate(a),
        Cmd::Sizing => Command::Sizing(sizing),
        Cmd::Inverse => match a.input {
            Some(InputOverride::Target(Some(_), Some(_))) => Command::Inverse(a),
            _ => return Err(usage("inverse needs --v M_PER_S and --rho M")),
        },
        Cmd::Sensitivity => {
            needs_preset("sensitivity")?;
            Command::Sensitivity(a, percent)
        }
        Cmd::Steady => {
            needs_preset("steady")?;
            let modes = [a.input.is_some(), m.grid.is_some(), m.slip.is_some()];
            if modes.iter().filter(|&&x| x).count() > 1 {
                return Err(usage(
                    "steady takes one of: an input (--omega WL,WR, --ch2 N --ch4 N, --v --rho, --bytes FILE, --schedule FILE; none: the preset's own), --omega-grid LO:HI:N or --slip FILE",
                ));
            }
            Command::Steady(a, m)
        }
        Cmd::Fit | Cmd::Compare => {
            let name = if cmd == Cmd::Fit { "fit" } else { "compare" };
            needs_preset(name)?;
            log_rules(cmd, &a, &m)?;
            if cmd == Cmd::Fit {
                fit_rules(&a, &m)?;
                Command::Fit(a, m)
            } else {
                Command::Compare(a, m)
            }
        }
        Cmd::Help | Cmd::Presets | Cmd::Params | Cmd::Soils | Cmd::Digest => {
            unreachable!("commands without flags are parsed before their flags")
        }
    })
}

/// A fit or comparison: its log, and what a segmented or log-driven run refuses.
fn log_rules(cmd: Cmd, a: &SimulateArgs, m: &MeasuredArgs) -> Result<(), UsageError> {
    if cmd == Cmd::Fit && m.slip.is_some() {
        if !m.measured.is_empty() {
            return Err(usage("fit takes --measured or --slip, not both"));
        }
        if m.max_offset_s.is_some() || m.path_aligned || a.input.is_some() {
            return Err(usage(
                "a --slip fit has no clocks, path or input of its own: no --time-offset, --path-aligned or input flags",
            ));
        }
    } else if m.measured.is_empty() {
        let name = if cmd == Cmd::Fit { "fit" } else { "compare" };
        return Err(usage(format!("{name} needs --measured FILE.csv")));
    }
    if m.runs_from_log() && (m.slip.is_some() || m.max_offset_s.is_some() || m.path_aligned) {
        return Err(usage(
            "--segment-by and --drive-from-log compare each run at its own times: no --slip, --time-offset or --path-aligned",
        ));
    }
    if m.driven_from_log() && a.input.is_some() {
        return Err(usage(
            "--drive-from-log is the run's input: no other input flag with it",
        ));
    }
    Ok(())
}

/// A fit's keys (given, or the preset's calibration) and their bounds, inside each key's range.
fn fit_rules(a: &SimulateArgs, m: &MeasuredArgs) -> Result<(), UsageError> {
    let calibrated: Vec<&str> = presets::find(&a.preset)
        .map(|p| p.calibrate.iter().map(|c| c.0).collect())
        .unwrap_or_default();
    if m.free.is_empty() && (m.max_offset_s.is_none() || m.slip.is_some()) && calibrated.is_empty()
    {
        return Err(usage(
            "fit needs --free KEY[,KEY...] (or --time-offset S; presets of real vehicles name their own)",
        ));
    }
    if m.path_aligned && m.max_offset_s.is_some() {
        return Err(usage(
            "--path-aligned ignores the clocks: it cannot fit a --time-offset",
        ));
    }
    for (k, lo, hi) in &m.bounds {
        let known = if m.free.is_empty() {
            calibrated.contains(&k.as_str())
        } else {
            m.free.iter().any(|f| f == k)
        };
        if !known {
            return Err(bad(format!(
                "--bounds: `{}` is not among the --free keys",
                quote(k)
            )));
        }
        let spec = config::spec(k).expect("free keys are known");
        for x in [*lo, *hi] {
            spec.check(x)
                .map_err(|e| bad(format!("--bounds {k}: {e}")))?;
        }
        if lo >= hi {
            return Err(bad(format!(
                "--bounds {k}: {} is not below {}",
                config::num(*lo),
                config::num(*hi)
            )));
        }
    }
    Ok(())
}
