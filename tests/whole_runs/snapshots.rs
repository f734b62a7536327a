//! Snapshot of every preset's whole run, downsampled to 0.5 s and rounded (see
//! `tracksim_tests::snapshot_text`). Reviewed by hand before being checked in; regenerate with
//! `INSTA_UPDATE=always cargo test -p tracksim-tests` and read the diff.

use tracksim_core::presets::PRESETS;
use tracksim_tests::{run, snapshot_text};

#[test]
fn every_preset_run() {
    for p in PRESETS {
        let r = run(&p.scenario());
        insta::assert_snapshot!(p.name, snapshot_text(&r, 0.5));
    }
}
