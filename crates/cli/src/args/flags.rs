//! Flags and numbers: which flags a command takes, the flag-value pairs (each at most once), checked numbers, `KEY=VALUE`.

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

/// The flags a command takes: name and whether it has a value.
pub(super) fn allowed(cmd: &str) -> &'static [(&'static str, bool)] {
    const SCENARIO: &[(&str, bool)] = &[
        ("--preset", true),
        ("--set", true),
        ("--soil", true),
        ("--t-end", true),
        ("--dt", true),
        ("--out-dt", true),
        ("--integrator", true),
        ("--as-printed", false),
        ("--ground", true),
    ];
    const INPUT: &[(&str, bool)] = &[
        ("--ch2", true),
        ("--ch4", true),
        ("--bytes", true),
        ("--v", true),
        ("--rho", true),
        ("--table", true),
        ("--omega", true),
        ("--schedule", true),
    ];
    const MEASURED: &[(&str, bool)] = &[
        ("--measured", true),
        ("--columns", true),
        ("--align", true),
        ("--segment-by", true),
        ("--drive-from-log", true),
    ];
    const FIT: &[(&str, bool)] = &[
        ("--slip", true),
        ("--weights", true),
        ("--free", true),
        ("--bounds", true),
        ("--time-offset", true),
        ("--path-aligned", false),
    ];
    const OUT: &[(&str, bool)] = &[("--out", true), ("--format", true)];
    // built once per command: a leaked, small, static table
    fn join(parts: &[&[(&'static str, bool)]]) -> &'static [(&'static str, bool)] {
        Box::leak(parts.concat().into_boxed_slice())
    }
    // characterisation, inverse and validation set their own durations, sampling and integrator:
    // those flags would do nothing there
    const PHYSICS: &[(&str, bool)] = &[
        ("--preset", true),
        ("--set", true),
        ("--soil", true),
        ("--as-printed", false),
    ];
    match cmd {
        "simulate" => join(&[
            SCENARIO,
            INPUT,
            &[("--follow", true), ("--lookahead", true), ("--speed", true)],
            OUT,
        ]),
        "characterise" | "characterize" => join(&[PHYSICS, &[("--out", true)]]),
        "inverse" => join(&[
            PHYSICS,
            &[("--v", true), ("--rho", true), ("--table", true)],
        ]),
        "validate" => join(&[PHYSICS, OUT]),
        "fit" => join(&[SCENARIO, INPUT, MEASURED, FIT, OUT]),
        "compare" => join(&[SCENARIO, INPUT, MEASURED, OUT]),
        "sensitivity" => join(&[SCENARIO, INPUT, &[("--percent", true), ("--out", true)]]),
        "steady" => join(&[
            SCENARIO,
            INPUT,
            &[("--omega-grid", true), ("--slip", true)],
            OUT,
        ]),
        "sizing" => &[("--set", true)],
        _ => &[],
    }
}

/// Split `rest` into (flag, value) pairs, refusing unknown and repeated flags.
pub(super) fn pairs(
    cmd: &str,
    rest: &[String],
) -> Result<Vec<(String, Option<String>)>, UsageError> {
    let ok = allowed(cmd);
    let mut out: Vec<(String, Option<String>)> = Vec::new();
    let mut it = rest.iter();
    while let Some(arg) = it.next() {
        let (name, inline) = match arg.split_once('=') {
            Some((n, v)) if n.starts_with("--") => (n.to_string(), Some(v.to_string())),
            _ => (arg.clone(), None),
        };
        let Some(&(_, takes)) = ok.iter().find(|f| f.0 == name) else {
            return Err(usage(if name.starts_with("--") {
                format!("`{cmd}` has no option `{}`", quote(&name))
            } else {
                format!("`{cmd}`: unexpected argument `{}`", quote(&name))
            }));
        };
        let value = if takes {
            match inline {
                Some(v) => Some(v),
                None => Some(
                    it.next()
                        .cloned()
                        .ok_or_else(|| usage(format!("{name} needs a value")))?,
                ),
            }
        } else if inline.is_some() {
            return Err(usage(format!("{name} takes no value")));
        } else {
            None
        };
        if name != "--set" && out.iter().any(|(n, _)| *n == name) {
            return Err(usage(format!("{name} is given twice")));
        }
        out.push((name, value));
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
