//! One rule for every value: the same table of values (inside, at and beyond every key's bounds)
//! through the CLI, the app's session (what the sliders and `window.tracksim.setParam` call),
//! the share link and the core's registry. Each surface accepts or refuses alike, and a refusal
//! says the registry's own words.

use std::process::Command;

use tracksim_core::{config, input_keys};
use tracksim_web::{share, Session, Settings};

/// Values at and beyond the bounds `[lo, hi]`, and one inside.
fn probes(lo: f64, hi: f64) -> Vec<f64> {
    let step = |x: f64| x.abs().max(1.0) * 0.5;
    vec![
        lo,
        hi,
        lo - step(lo),
        hi + step(hi),
        0.5 * (lo + hi),
        f64::NAN,
    ]
}

/// The registry's verdict: `None` accepted, or its message.
fn core_verdict(key: &str, value: f64) -> Option<String> {
    if let Some(spec) = input_keys::input_key(key) {
        return spec.check(value).err().map(|e| e.to_string());
    }
    let mut c = Settings::default().config;
    c.set(key, value).err().map(|e| e.to_string())
}

/// Every key with its bounds: the registry's parameters (switches aside) and the input keys.
fn keys() -> Vec<(&'static str, f64, f64)> {
    let mut v: Vec<(&'static str, f64, f64)> = config::PARAMS
        .iter()
        .filter(|s| !s.flag)
        .map(|s| (s.key, s.min, s.max))
        .collect();
    v.extend(input_keys::INPUT_KEYS.iter().map(|k| (k.key, k.min, k.max)));
    v
}

#[test]
fn the_app_the_link_and_the_registry_accept_and_refuse_alike() {
    for (key, lo, hi) in keys() {
        for value in probes(lo, hi) {
            let verdict = core_verdict(key, value);
            // the app (sliders and the hook call this)
            let mut s = Session::new(Settings::default());
            let app = s
                .set_param(key, value)
                .err()
                .map(|e| e.message().to_owned());
            assert_eq!(app, verdict, "app, {key} = {value}");
            // the share link: settings that hold the value, however they were made
            let mut settings = Settings::default();
            let stored = match key {
                "omega_l" => Some(&mut settings.omega_l),
                "omega_r" => Some(&mut settings.omega_r),
                "ch2" => Some(&mut settings.ch2),
                "ch4" => Some(&mut settings.ch4),
                "v" => Some(&mut settings.speed),
                "rho" => Some(&mut settings.radius),
                _ => None,
            };
            match stored {
                Some(x) => *x = value,
                None => {
                    // bypass the check: what a hand-edited link may carry
                    let mut c = settings.config;
                    if c.set(key, value).is_err() {
                        // the registry refuses to store it: write it through serde instead
                        let mut json = serde_json::to_value(&settings).unwrap();
                        let path = field_of(&json, key);
                        if let Some(p) = &path {
                            *pointer_mut(&mut json, p) = serde_json::json!(value);
                        }
                        let text = serde_json::to_string(&json).unwrap();
                        let fragment = format!("s={}", share::base64url_encode(text.as_bytes()));
                        let link = share::parse_fragment(&fragment);
                        if value.is_nan() {
                            // JSON has no NaN: it arrives as null and fails to parse
                            assert!(link.is_err(), "link, {key} = NaN");
                        } else if path.is_some() {
                            let e = link.expect_err(&format!("link, {key} = {value}"));
                            assert!(
                                e.contains(&format!("`{key}`")),
                                "link, {key} = {value}: {e}"
                            );
                        }
                        continue;
                    }
                    settings.config = c;
                }
            }
            let fragment = share::fragment(&settings);
            let link = share::parse_fragment(&fragment);
            match &verdict {
                None => assert!(link.is_ok(), "link, {key} = {value}: {:?}", link.err()),
                Some(m) if !value.is_nan() => {
                    let e = link.expect_err(&format!("link, {key} = {value}"));
                    assert!(
                        e.contains(m.as_str()),
                        "link, {key} = {value}: {e} (registry: {m})"
                    );
                }
                Some(_) => assert!(link.is_err(), "link, {key} = NaN"),
            }
        }
    }
}

/// The JSON pointer of the field holding `value` in `json` that changes with the key (found by
/// setting the key to another value and seeing which field moves).
fn field_of(json: &serde_json::Value, key: &str) -> Option<String> {
    let mut settings: Settings = serde_json::from_value(json.clone()).ok()?;
    let spec = config::spec(key)?;
    let other = if (spec.get)(&settings.config) == spec.min {
        spec.max
    } else {
        spec.min
    };
    settings.config.set(key, other).ok()?;
    let moved = serde_json::to_value(&settings).ok()?;
    diff(json, &moved, String::new())
}

fn diff(a: &serde_json::Value, b: &serde_json::Value, at: String) -> Option<String> {
    match (a, b) {
        (serde_json::Value::Object(x), serde_json::Value::Object(y)) => x
            .iter()
            .find_map(|(k, v)| diff(v, y.get(k)?, format!("{at}/{k}"))),
        (serde_json::Value::Array(x), serde_json::Value::Array(y)) => x
            .iter()
            .zip(y)
            .enumerate()
            .find_map(|(i, (v, w))| diff(v, w, format!("{at}/{i}"))),
        _ if a != b => Some(at),
        _ => None,
    }
}

fn pointer_mut<'a>(json: &'a mut serde_json::Value, p: &str) -> &'a mut serde_json::Value {
    json.pointer_mut(p).expect("the pointer found above")
}

#[test]
fn the_cli_refuses_what_the_registry_refuses_in_its_words() {
    let bin = env!("CARGO_BIN_EXE_tracksim");
    for (key, lo, hi) in keys() {
        for value in probes(lo, hi) {
            let Some(message) = core_verdict(key, value) else {
                continue;
            };
            let v = format!("{value}");
            let mut args: Vec<String> = vec![
                "simulate".into(),
                "--preset".into(),
                "paper-a-right-turn".into(),
            ];
            match key {
                "omega_l" => args.extend(["--omega".into(), format!("{v},1")]),
                "omega_r" => args.extend(["--omega".into(), format!("1,{v}")]),
                "ch2" => args.extend(["--ch2".into(), v.clone(), "--ch4".into(), "128".into()]),
                "ch4" => args.extend(["--ch2".into(), "200".into(), "--ch4".into(), v.clone()]),
                "v" => args.extend(["--v".into(), v.clone(), "--rho".into(), "2".into()]),
                "rho" => args.extend(["--v".into(), "0.5".into(), "--rho".into(), v.clone()]),
                _ => args.extend(["--set".into(), format!("{key}={v}")]),
            }
            let out = Command::new(bin).args(&args).output().unwrap();
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
            assert!(
                err.contains(&message),
                "{args:?}: the CLI says `{}`, the registry `{message}`",
                err.trim()
            );
        }
    }
}
