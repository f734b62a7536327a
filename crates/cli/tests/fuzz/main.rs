//! Seeded fuzzing of every command and reader of the `tracksim` binary: random flags,
//! values (extreme, non-finite, garbage, huge) and input files (broken CSV of every shape, real
//! formats with one thing wrong). Each case runs under a 3 GB address-space limit and a
//! wall-clock limit. It must end with exit 0 and finite output, or exit 1 or 2 with a short
//! message; never an abort, a panic or a hang.

mod found;
mod inputs;

use std::{
    io::Read,
    path::PathBuf,
    process::{Command, ExitStatus, Stdio},
    time::{Duration, Instant},
};

use inputs::{case_args, Rng};

/// Cases run (about 20 ms each).
const CASES: usize = 400;
/// Wall-clock limit of one case.
const CASE_LIMIT: Duration = Duration::from_secs(40);

#[test]
fn every_command_and_reader_fails_cleanly_or_succeeds_finitely() {
    let dir: PathBuf = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("tracksim-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let seed = std::env::var("TRACKSIM_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x5eed_1234_abcd_ef01u64);
    let mut rng = Rng::new(seed);
    let (mut ok, mut refused) = (0, 0);
    for k in 0..CASES {
        let args = case_args(&mut rng, &dir, k);
        let shown: Vec<String> = args
            .iter()
            .map(|a| {
                if a.len() > 60 {
                    format!("{}...", &a[..20])
                } else {
                    a.clone()
                }
            })
            .collect();
        let (status, stdout, stderr) = run_case(&args)
            .unwrap_or_else(|| panic!("case {k} {shown:?}: no answer in {CASE_LIMIT:?}"));
        let code = status.code();
        assert!(
            !stderr.contains("panicked") && code.is_some(),
            "case {k} {shown:?}: abort or panic ({status}): {stderr}"
        );
        match code {
            Some(0) => {
                ok += 1;
                for bad in ["NaN", "nan"] {
                    assert!(
                        !stdout.contains(bad),
                        "case {k} {shown:?}: `{bad}` in the output"
                    );
                }
                // `inf` is a straight line's radius in a characterisation table only
                if args[0] != "characterise" {
                    assert!(
                        !stdout
                            .split(|c: char| !c.is_ascii_alphanumeric())
                            .any(|w| w == "inf"),
                        "case {k} {shown:?}: `inf` in the output"
                    );
                }
            }
            Some(1) | Some(2) => {
                refused += 1;
                let last = stderr.lines().last().unwrap_or("");
                assert!(
                    last.starts_with("tracksim: ") && last.len() < 600,
                    "case {k} {shown:?}: exit {code:?} with message {stderr:?}"
                );
                assert!(
                    stderr.lines().all(|l| l.starts_with("tracksim: ")),
                    "case {k} {shown:?}: {stderr:?}"
                );
            }
            other => panic!("case {k} {shown:?}: exit {other:?}: {stderr}"),
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    println!("fuzz: {ok} succeeded, {refused} refused cleanly");
    assert!(
        ok > 20 && refused > 100,
        "{ok} / {refused}: the cases reach both outcomes"
    );
}

/// Run the binary with `args` under a 3 GB address-space limit (memory must stay bounded whatever
/// the input): its status, stdout and stderr, or `None` (the process killed) past [`CASE_LIMIT`].
fn run_case(args: &[String]) -> Option<(ExitStatus, String, String)> {
    let mut child = Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 3000000; exec \"$@\"")
        .arg("sh")
        .arg(env!("CARGO_BIN_EXE_tracksim"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let drain = |mut pipe: Box<dyn Read + Send>| {
        std::thread::spawn(move || {
            let mut s = Vec::new();
            let _ = pipe.read_to_end(&mut s);
            String::from_utf8_lossy(&s).into_owned()
        })
    };
    let out = drain(Box::new(child.stdout.take().unwrap()));
    let err = drain(Box::new(child.stderr.take().unwrap()));
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > CASE_LIMIT {
            let _ = child.kill();
            return None;
        }
        std::thread::sleep(Duration::from_millis(2));
    };
    Some((status, out.join().unwrap(), err.join().unwrap()))
}
