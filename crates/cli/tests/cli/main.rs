//! The `tracksim` binary: output format, exit statuses and error messages, one file per family of
//! commands; the helpers here run the binary and make temporary files.

mod errors;
mod listing;
mod segments;
mod simulate;
mod studies;

use std::process::{Command, Output};

/// Run the binary with `args`.
pub fn tracksim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tracksim"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// Its standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Its standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A directory `name` of this test process under Cargo's temporary directory for tests.
pub fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("tracksim-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A file `name` with `text` in a directory of this test process.
pub fn temp(name: &str, text: &str) -> std::path::PathBuf {
    let p = temp_dir(name).join(name);
    std::fs::write(&p, text).unwrap();
    p
}
