//! Flags and numbers: the flag-value pairs of a command line (each at most once), checked numbers, `KEY=VALUE`.

use super::table::{self, CommandDef, Flag};
use super::*;

pub(super) fn number(flag: &str, text: &str) -> Result<f64, UsageError> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| bad(format!("{flag}: `{}` is not a number", quote(text))))?;
    if !v.is_finite() {
        return Err(bad(format!(
            "{flag}: `{}` is not a finite number",
            quote(text)
        )));
    }
    Ok(v)
}

/// The value of a flag that sets an input key (`--ch2`, `--omega`, ...): any number, then the
/// key's own check in the core's registry, so that the CLI refuses what the app refuses, in the
/// same words.
pub(super) fn input_number(flag: &str, key: &str, text: &str) -> Result<f64, UsageError> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| bad(format!("{flag}: `{}` is not a number", quote(text))))?;
    if let Some(spec) = tracksim_core::input_keys::input_key(key) {
        spec.check(v).map_err(|e| bad(format!("{flag}: {e}")))?;
    }
    Ok(v)
}

/// Split `rest` into the flags of the table and their values (a switch's is empty), refusing
/// unknown and repeated flags (only `--set` repeats, once per key).
pub(super) fn pairs(
    cmd: &CommandDef,
    rest: &[String],
) -> Result<Vec<(&'static Flag, String)>, UsageError> {
    let name_of = cmd.name;
    let mut out: Vec<(&'static Flag, String)> = Vec::new();
    let mut it = rest.iter();
    while let Some(arg) = it.next() {
        let (name, inline) = match arg.split_once('=') {
            Some((n, v)) if n.starts_with("--") => (n.to_string(), Some(v.to_string())),
            _ => (arg.clone(), None),
        };
        let Some(flag) = table::flags_of(cmd.cmd).find(|f| f.name == name) else {
            return Err(usage(if name.starts_with("--") {
                format!("`{name_of}` has no option `{}`", quote(&name))
            } else {
                format!("`{name_of}`: unexpected argument `{}`", quote(&name))
            }));
        };
        let value = if flag.value.is_some() {
            match inline {
                Some(v) => v,
                None => it
                    .next()
                    .cloned()
                    .ok_or_else(|| usage(format!("{name} needs a value")))?,
            }
        } else if inline.is_some() {
            return Err(usage(format!("{name} takes no value")));
        } else {
            String::new()
        };
        if flag.name != "--set" && out.iter().any(|(f, _)| f.name == flag.name) {
            return Err(usage(format!("{name} is given twice")));
        }
        out.push((flag, value));
    }
    Ok(out)
}

pub(super) fn key_value(kv: &str) -> Result<(String, f64), UsageError> {
    let (k, v) = kv
        .split_once('=')
        .ok_or_else(|| usage(format!("--set `{}`: expected KEY=VALUE", quote(kv))))?;
    let k = k.trim();
    let v: f64 = v.trim().parse().map_err(|_| {
        bad(match config::spec(k) {
            Some(s) => format!(
                "--set {k}: `{}` is not a number (valid range {})",
                quote(v),
                s.range_text()
            ),
            None => format!("--set {}: `{}` is not a number", quote(k), quote(v)),
        })
    })?;
    Ok((k.to_string(), v))
}
