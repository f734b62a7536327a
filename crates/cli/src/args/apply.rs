//! How each flag applies its value: one function per kind of flag, named in the table
//! (`table.rs`). Every number goes through the core's own check where the core has one.

use super::flags::{input_number, key_value, number};
use super::table::Cmd;
use super::*;

pub(super) fn preset(p: &mut Parsed, _: &str, v: &str) -> Result<(), UsageError> {
    p.a.preset = v.to_string();
    Ok(())
}

pub(super) fn set(p: &mut Parsed, _: &str, v: &str) -> Result<(), UsageError> {
    let (k, x) = key_value(v)?;
    if p.cmd == Cmd::Sizing {
        // paper B's sizing keys are checked by the sizing itself
        if p.sizing.iter().any(|s| s.0 == k) {
            return Err(usage(format!("--set {k} is given twice")));
        }
        p.sizing.push((k, x));
        return Ok(());
    }
    let spec = config::spec(&k).ok_or_else(|| {
        bad(format!(
            "{} (`tracksim params` lists the keys)",
            ParamError::UnknownKey { key: k.clone() }
        ))
    })?;
    if p.a.sets.iter().any(|s| s.0 == spec.key) {
        return Err(usage(format!("--set {k} is given twice")));
    }
    p.a.sets.push((spec.key.to_string(), x));
    Ok(())
}

pub(super) fn soil(p: &mut Parsed, _: &str, v: &str) -> Result<(), UsageError> {
    p.a.soil = Some(v.to_string());
    Ok(())
}

pub(super) fn as_printed(p: &mut Parsed, _: &str, _: &str) -> Result<(), UsageError> {
    if p.a.sets.iter().any(|s| s.0 == "as_printed") {
        return Err(usage("--as-printed and --set as_printed say the same"));
    }
    p.a.sets.push(("as_printed".into(), 1.0));
    Ok(())
}

pub(super) fn ground(p: &mut Parsed, _: &str, v: &str) -> Result<(), UsageError> {
    p.a.ground = Some(v.to_string());
    Ok(())
}

/// `--t-end`, `--dt`, `--out-dt`: shorthands of their keys.
pub(super) fn shorthand(p: &mut Parsed, name: &str, v: &str) -> Result<(), UsageError> {
    let key = match name {
        "--t-end" => "t_end",
        "--dt" => "dt",
        _ => "out_dt",
    };
    if p.a.sets.iter().any(|s| s.0 == key) {
        return Err(usage(format!("{name} and --set {key} say the same")));
    }
    let x: f64 = v.trim().parse().map_err(|_| {
        bad(format!(
            "{name}: `{}` is not a number (valid range for `{key}`: {})",
            quote(v),
            config::spec(key)
                .map(|s| s.range_text())
                .unwrap_or_default()
        ))
    })?;
    p.a.sets.push((key.into(), x));
    Ok(())
}

pub(super) fn integrator(p: &mut Parsed, _: &str, v: &str) -> Result<(), UsageError> {
    p.a.integrator =
        Some(IntegratorKind::parse(v).map_err(|e| usage(format!("--integrator: {e}")))?);
    Ok(())
}

/// `--ch2`, `--ch4`: the bytes input mode, either channel alone.
pub(super) fn channel(p: &mut Parsed, name: &str, v: &str) -> Result<(), UsageError> {
    let x = input_number(name, &name[2..], v)?;
    let (mut c2, mut c4) = match p.a.input.take() {
        Some(InputOverride::Bytes(c2, c4)) => (c2, c4),
        None => (None, None),
        Some(_) => return Err(one_mode(name)),
    };
    if name == "--ch2" {
        c2 = Some(x)
    } else {
        c4 = Some(x)
    }
    p.a.input = Some(InputOverride::Bytes(c2, c4));
    Ok(())
}

/// `--v`, `--rho`: the target input mode.
pub(super) fn target(p: &mut Parsed, name: &str, v: &str) -> Result<(), UsageError> {
    // `--rho inf` is straight too (as 0), beyond the input key's range
    let x = if name == "--rho" && v.trim().trim_start_matches(['+', '-']) == "inf" {
        v.trim().parse().unwrap_or(f64::INFINITY)
    } else {
        input_number(name, &name[2..], v)?
    };
    let (mut sp, mut rho) = match p.a.input.take() {
        Some(InputOverride::Target(sp, rho)) => (sp, rho),
        None => (None, None),
        Some(_) => return Err(one_mode(name)),
    };
    if name == "--v" {
        sp = Some(x)
    } else {
        rho = Some(x)
    }
    p.a.input = Some(InputOverride::Target(sp, rho));
    Ok(())
}

fn one_mode(name: &str) -> UsageError {
    usage(format!("{name}: only one input mode at a time"))
}

pub(super) fn table(p: &mut Parsed, _: &str, v: &str) -> Result<(), UsageError> {
    p.a.table = Some(v.to_string());
    Ok(())
}

pub(super) fn omega(p: &mut Parsed, name: &str, v: &str) -> Result<(), UsageError> {
    if p.a.input.is_some() {
        return Err(one_mode(name));
    }
    let (l, r) = v
        .split_once(',')
        .ok_or_else(|| usage(format!("--omega `{}`: expected WL,WR in rad/s", quote(v))))?;
    let l = input_number("--omega", "omega_l", l)?;
    let r = input_number("--omega", "omega_r", r)?;
    p.a.input = Some(InputOverride::Omega(l, r));
    Ok(())
}

/// `--bytes`, `--schedule`, `--follow`: an input mode read from a file.
pub(super) fn input_file(p: &mut Parsed, name: &str, v: &str) -> Result<(), UsageError> {
    if p.a.input.is_some() {
        return Err(one_mode(name));
    }
    let v = v.to_string();
    p.a.input = Some(match name {
        "--bytes" => InputOverride::BytesFile(v),
        "--follow" => InputOverride::Follow(v),
        _ => InputOverride::ScheduleFile(v),
    });
    Ok(())
}

/// A study's setting, checked by the core's [`tracksim_core::input_keys::STUDY_KEYS`].
fn study_number(flag: &str, key: &str, v: &str) -> Result<f64, UsageError> {
    let x = number(flag, v)?;
    let spec = tracksim_core::input_keys::study_key(key).expect("the flag's key is a study key");
    spec.check(x).map_err(|e| bad(format!("{flag}: {e}")))?;
    Ok(x)
}

/// `--lookahead`, `--speed`: the follower's settings.
pub(super) fn follower(p: &mut Parsed, name: &str, v: &str) -> Result<(), UsageError> {
    let key = if name == "--lookahead" {
        "lookahead"
    } else {
        "follow_speed"
    };
    let x = study_number(name, key, v)?;
    if name == "--lookahead" {
        p.a.lookahead = Some(x);
    } else {
        p.a.speed = Some(x);
    }
    Ok(())
}

pub(super) fn measured(p: &mut Parsed, _: &str, v: &str) -> Result<(), UsageError> {
    p.m.measured = v.to_string();
    Ok(())
}

pub(super) fn columns(p: &mut Parsed, _: &str, v: &str) -> Result<(), UsageError> {
    p.m.columns = ColumnChoice::parse(v).map_err(|e| bad(format!("--columns: {e}")))?;
    Ok(())
}

pub(super) fn align(p: &mut Parsed, _: &str, v: &str) -> Result<(), UsageError> {
    p.m.placement = Some(Placement::parse(v).map_err(|e| usage(format!("--align: {e}")))?);
    Ok(())
}

pub(super) fn segment_by(p: &mut Parsed, _: &str, v: &str) -> Result<(), UsageError> {
    if v.trim().is_empty() {
        return Err(usage("--segment-by needs a column name"));
    }
    p.m.segment_by = Some(v.trim().into());
    Ok(())
}

pub(super) fn drive_from_log(p: &mut Parsed, _: &str, v: &str) -> Result<(), UsageError> {
    p.m.drive_from_log =
        Some(DriveFromLog::parse(v).map_err(|e| usage(format!("--drive-from-log: {e}")))?);
    Ok(())
}

pub(super) fn slip(p: &mut Parsed, _: &str, v: &str) -> Result<(), UsageError> {
    p.m.slip = Some(v.to_string());
    Ok(())
}

pub(super) fn weights(p: &mut Parsed, _: &str, v: &str) -> Result<(), UsageError> {
    for part in v.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let (k, x) = part.split_once('=').ok_or_else(|| {
            usage(format!(
                "--weights `{}`: expected beta=W,alpha=W,common=W",
                quote(part)
            ))
        })?;
        let x = number("--weights", x)?;
        if x < 0.0 {
            return Err(bad(format!(
                "--weights {k}: {} is negative",
                config::num(x)
            )));
        }
        p.m.weights
            .set(k, x)
            .map_err(|e| bad(format!("--weights: {e}")))?;
    }
    Ok(())
}

pub(super) fn free(p: &mut Parsed, _: &str, v: &str) -> Result<(), UsageError> {
    for k in v.split(',').map(str::trim).filter(|k| !k.is_empty()) {
        let spec = config::spec(k).ok_or_else(|| {
            bad(format!(
                "--free: unknown parameter `{}` (`tracksim params` lists the keys)",
                quote(k)
            ))
        })?;
        if p.m.free.iter().any(|f| f == spec.key) {
            return Err(bad(format!("--free: `{k}` is given twice")));
        }
        p.m.free.push(spec.key.into());
    }
    Ok(())
}

pub(super) fn bounds(p: &mut Parsed, _: &str, v: &str) -> Result<(), UsageError> {
    for b in v.split(',').map(str::trim).filter(|b| !b.is_empty()) {
        let expected = || usage(format!("--bounds `{}`: expected KEY=LO:HI", quote(b)));
        let (k, range) = b.split_once('=').ok_or_else(expected)?;
        let (lo, hi) = range.split_once(':').ok_or_else(expected)?;
        let k = k.trim();
        if p.m.bounds.iter().any(|x| x.0 == k) {
            return Err(bad(format!("--bounds: `{}` is given twice", quote(k))));
        }
        p.m.bounds
            .push((k.into(), number("--bounds", lo)?, number("--bounds", hi)?));
    }
    Ok(())
}

pub(super) fn time_offset(p: &mut Parsed, name: &str, v: &str) -> Result<(), UsageError> {
    let o = number(name, v)?;
    let max = tracksim_core::fit::MAX_TIME_OFFSET_S;
    if !(o > 0.0 && o <= max) {
        return Err(bad(format!(
            "--time-offset = {} is out of range; valid range (0, {max}] s",
            config::num(o)
        )));
    }
    p.m.max_offset_s = Some(o);
    Ok(())
}

pub(super) fn path_aligned(p: &mut Parsed, _: &str, _: &str) -> Result<(), UsageError> {
    p.m.path_aligned = true;
    Ok(())
}

pub(super) fn percent(p: &mut Parsed, name: &str, v: &str) -> Result<(), UsageError> {
    p.percent = study_number(name, "percent", v)?;
    Ok(())
}

pub(super) fn omega_grid(p: &mut Parsed, name: &str, v: &str) -> Result<(), UsageError> {
    let parts: Vec<&str> = v.split(':').collect();
    if parts.len() != 3 {
        return Err(usage(format!(
            "--omega-grid `{}`: expected LO:HI:N (rad/s, N points per track)",
            quote(v)
        )));
    }
    let (lo, hi) = (number(name, parts[0])?, number(name, parts[1])?);
    let n: usize = parts[2].trim().parse().map_err(|_| {
        bad(format!(
            "--omega-grid: `{}` is not a count",
            quote(parts[2])
        ))
    })?;
    let max = tracksim_core::drive::schedule::MAX_SPROCKET_RAD_S;
    if !(2..=101).contains(&n) || lo >= hi || lo.abs() > max || hi.abs() > max {
        return Err(bad(format!(
            "--omega-grid {lo}:{hi}:{n}: needs LO < HI within [-{max:e}, {max:e}] rad/s and 2 to 101 points"
        )));
    }
    p.m.grid = Some((lo, hi, n));
    Ok(())
}

/// `--out`: refused before any work if it cannot be written (every command writes only at the end).
pub(super) fn out(p: &mut Parsed, _: &str, v: &str) -> Result<(), UsageError> {
    if v.trim().is_empty() {
        return Err(usage("--out needs a file name"));
    }
    let path = std::path::Path::new(v);
    if path.is_dir() {
        return Err(bad(format!("--out {}: is a directory", quote(v))));
    }
    let parent = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    if !parent.is_dir() {
        return Err(bad(format!(
            "--out {}: cannot write there: no directory `{}`",
            quote(v),
            quote(&parent.to_string_lossy())
        )));
    }
    p.a.out = Some(v.to_string());
    Ok(())
}

pub(super) fn format(p: &mut Parsed, _: &str, v: &str) -> Result<(), UsageError> {
    p.a.format = Some(match v {
        "csv" => Format::Csv,
        "json" => Format::Json,
        other => {
            return Err(usage(format!(
                "--format: {}",
                tracksim_core::text_table::not_one_of(other, &["csv", "json"])
            )))
        }
    });
    Ok(())
}
