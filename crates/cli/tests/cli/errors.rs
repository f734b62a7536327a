//! Bad input and failing runs: exit statuses, one-line messages naming what and where, the output file never left half-written.

use super::*;

#[test]
fn bad_input_exits_2_with_one_line_naming_the_key() {
    for (args, must) in [
        (
            vec!["simulate", "--preset", "pivot-turn", "--set", "m=-5"],
            "`m`",
        ),
        (
            vec!["simulate", "--preset", "pivot-turn", "--set", "mu_y=NaN"],
            "`mu_y`",
        ),
        (
            vec!["simulate", "--preset", "pivot-turn", "--set", "bogus=1"],
            "`bogus`",
        ),
        (
            vec!["simulate", "--preset", "pivot-turn", "--dt", "fast"],
            "`dt`",
        ),
        (vec!["simulate", "--preset", "nope"], "nope"),
        (
            vec!["simulate", "--preset", "pivot-turn", "--frobnicate"],
            "--frobnicate",
        ),
        (vec!["simulate"], "--preset"),
        (
            vec!["simulate", "--preset", "pivot-turn", "--set", "grade=inf"],
            "`grade`",
        ),
    ] {
        let o = tracksim(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = stderr(&o);
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(must), "{args:?}: {err}");
        assert!(stdout(&o).is_empty(), "nothing on stdout");
        if must.starts_with('`') && must != "`bogus`" {
            assert!(err.contains("valid range"), "{err}");
        }
    }
}

#[test]
fn a_diverging_run_exits_1_and_names_time_and_state() {
    let o = tracksim(&[
        "simulate",
        "--preset",
        "paper-a-straight",
        "--integrator",
        "rk4",
        "--dt",
        "0.05",
        "--set",
        "K=0.0001",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("stopped at t =") && err.contains("u =") && err.contains("w ="),
        "{err}"
    );
    assert!(!err.contains("panicked"));
}

#[test]
fn output_is_written_under_a_temporary_name_and_bad_out_is_refused_first() {
    let dir = temp_dir("out");
    let good = dir.join("run.csv");
    let o = tracksim(&[
        "simulate",
        "--preset",
        "paper-a-straight",
        "--out",
        good.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    assert!(good.exists() && !dir.join("run.csv.partial").exists());
    // an unwritable --out: exit 2 before any work
    let o = tracksim(&[
        "simulate",
        "--preset",
        "paper-a-straight",
        "--out",
        "/nonexistent/dir/x.csv",
    ]);
    assert_eq!(o.status.code(), Some(2));
    // a run that fails leaves no complete-looking file, and says what was written
    let bad = dir.join("bad.csv");
    let o = tracksim(&[
        "simulate",
        "--preset",
        "paper-a-straight",
        "--integrator",
        "rk4",
        "--dt",
        "0.05",
        "--set",
        "K=0.0001",
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(!bad.exists());
    assert!(
        stderr(&o).contains("rows") || stderr(&o).contains("nothing was written"),
        "{}",
        stderr(&o)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn out_to_a_device_writes_it_and_leaves_it_a_device() {
    // a temporary file renamed over /dev/null would replace the device with a plain file
    let o = tracksim(&[
        "simulate",
        "--preset",
        "paper-a-straight",
        "--out",
        "/dev/null",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let meta = std::fs::metadata("/dev/null").unwrap();
    assert!(!meta.is_file(), "/dev/null is still a device");
    assert!(!std::path::Path::new("/dev/null.partial").exists());
}

#[test]
fn a_log_in_utf16_or_windows_1252_reads_as_its_utf8_twin_and_a_workbook_is_refused() {
    let text = "time [s];x [m];y [m];T (°C)\n0;0;0;20\n1;0,5;0;20\n2;1;0,1;21\n";
    let compare = |p: &std::path::Path| {
        tracksim(&[
            "compare",
            "--preset",
            "paper-a-right-turn",
            "--measured",
            p.to_str().unwrap(),
        ])
    };
    let want = compare(&temp("utf8.csv", text));
    assert!(want.status.success(), "{}", stderr(&want));
    let mut utf16 = vec![0xFF, 0xFE];
    utf16.extend(text.encode_utf16().flat_map(u16::to_le_bytes));
    // Windows-1252: the text is ASCII but for the degree sign, one byte there
    let latin: Vec<u8> = text
        .chars()
        .map(|c| if c == '°' { 0xB0 } else { c as u8 })
        .collect();
    for (name, bytes, says) in [
        ("utf16.csv", utf16, "UTF-16"),
        ("latin.csv", latin, "Windows-1252"),
    ] {
        let p = temp_dir(name).join(name);
        std::fs::write(&p, bytes).unwrap();
        let o = compare(&p);
        assert!(o.status.success(), "{}", stderr(&o));
        assert_eq!(stdout(&o), stdout(&want));
        assert!(
            stderr(&o).contains("note:") && stderr(&o).contains(says),
            "{}",
            stderr(&o)
        );
    }
    let p = temp_dir("book").join("log.xlsx");
    std::fs::write(&p, b"PK\x03\x04\x14\x00\x06\x00").unwrap();
    let o = compare(&p);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        e.contains("log.xlsx") && e.contains("zip archive") && e.trim().lines().count() == 1,
        "{e}"
    );
}

#[test]
fn a_file_over_the_size_limit_is_refused_before_it_is_read() {
    // a sparse file one byte over the limit: no disk is used, and reading it would take 1 GiB
    let p = temp_dir("huge").join("huge.csv");
    let f = std::fs::File::create(&p).unwrap();
    f.set_len(tracksim_core::text_encoding::MAX_FILE_BYTES + 1)
        .unwrap();
    drop(f);
    let o = tracksim(&[
        "compare",
        "--preset",
        "paper-a-right-turn",
        "--measured",
        p.to_str().unwrap(),
    ]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        e.contains("huge.csv")
            && e.contains("1073741825 bytes (1.0 GiB), more than the 1 GiB a file may have")
            && e.trim().lines().count() == 1,
        "{e}"
    );
}
