//! Whole-run tests of tracksim: physics invariants, snapshots, golden digests. One test binary.

mod csv_fuzz;
mod digest;
mod drive;
mod fit;
mod follower;
mod ground;
mod invariants;
mod log_runs;
mod numerics;
mod paper_b;
mod snapshots;
mod time_stamps;
