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

/// Replace the text between `<!-- begin: NAME -->` and `<!-- end: NAME -->` in `doc`.
fn with_region(doc: &str, name: &str, body: &str) -> String {
    let (begin, end) = (
        format!("<!-- begin: {name} -->\n"),
        format!("<!-- end: {name} -->"),
    );
    let a = doc.find(&begin).expect("the region's start") + begin.len();
    let b = doc[a..].find(&end).expect("the region's end") + a;
    format!("{}{body}{}", &doc[..a], &doc[b..])
}

/// docs/cli.md shows the usage exactly as the binary renders it from its table of flags.
#[test]
fn the_cli_reference_is_the_binary_help() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/cli.md");
    let doc = std::fs::read_to_string(path).expect("docs/cli.md");
    let block = |text: String| format!("```\n{}```\n", text);
    let whole = block(stdout(&tracksim(&["help"])));
    let mut each = String::new();
    for line in stdout(&tracksim(&["help"])).lines() {
        let Some(rest) = line.strip_prefix("  tracksim ") else {
            continue;
        };
        let name = rest.split_whitespace().next().unwrap_or("");
        if name == "help" || each.contains(&format!("### tracksim {name}\n")) {
            continue;
        }
        each += &format!(
            "### tracksim {name}\n\n{}\n",
            block(stdout(&tracksim(&["help", name])))
        );
    }
    let expected = with_region(
        &with_region(&doc, "tracksim help", &whole),
        "tracksim help COMMAND",
        &each,
    );
    if std::env::var_os("UPDATE_DOCS").is_some() {
        std::fs::write(path, &expected).expect("docs/cli.md written");
    } else {
        assert!(
            doc == expected,
            "docs/cli.md differs from `tracksim help`: run UPDATE_DOCS=1 cargo test -p tracksim-cli --test cli"
        );
    }
}
