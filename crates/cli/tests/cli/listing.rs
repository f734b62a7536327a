//! `presets`, `params`, `soils`, `digest`: the listings.

use super::*;

#[test]
fn presets_and_params_list_everything() {
    let o = tracksim(&["presets"]);
    assert!(o.status.success());
    for name in [
        "paper-a-right-turn",
        "paper-a-left-turn",
        "paper-a-straight",
        "pivot-turn",
        "slope-climb",
    ] {
        assert!(stdout(&o).lines().any(|l| l.starts_with(name)), "{name}");
    }
    let o = tracksim(&["params"]);
    assert!(o.status.success());
    for key in [
        "m", "I", "b", "l", "r", "A", "c", "phi", "K", "mu_x", "mu_y", "V0", "grade",
    ] {
        let line = stdout(&o)
            .lines()
            .find(|l| l.split_whitespace().next() == Some(key))
            .unwrap_or_else(|| panic!("key {key} listed"))
            .to_string();
        assert!(line.contains('['), "{key} shows its range: {line}");
    }
}

#[test]
fn digest_prints_the_golden_digests() {
    let o = tracksim(&["digest"]);
    assert!(o.status.success());
    assert_eq!(stdout(&o).lines().next(), Some("0x97af64b5b6c2757c"));
}

#[test]
fn every_command_has_help_of_its_own() {
    for c in [
        "presets",
        "params",
        "soils",
        "digest",
        "simulate",
        "characterise",
        "inverse",
        "validate",
        "fit",
        "compare",
        "sensitivity",
        "sizing",
        "steady",
    ] {
        for args in [vec![c, "--help"], vec![c, "-h"], vec!["help", c]] {
            let o = tracksim(&args);
            assert!(
                o.status.success(),
                "{args:?}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            let text = stdout(&o);
            assert!(
                text.starts_with("usage:\n") && text.contains(&format!("  tracksim {c}")),
                "{args:?}: {text}"
            );
            // only that command's lines
            let others = text
                .lines()
                .filter(|l| l.starts_with("  tracksim "))
                .count();
            let own = text
                .lines()
                .filter(|l| l.starts_with(&format!("  tracksim {c}")))
                .count();
            assert_eq!(others, own, "{args:?}: {text}");
        }
    }
    // `fit` has two forms, both shown
    assert_eq!(
        stdout(&tracksim(&["fit", "--help"]))
            .matches("  tracksim fit")
            .count(),
        2
    );
    let o = tracksim(&["help", "nope"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown command `nope`"));
}
