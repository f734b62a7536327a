//! One file per command (or family of commands); `main.rs` parses, dispatches and reports.

pub(crate) mod fit;
pub(crate) mod log_runs;
pub(crate) mod measured_input;
pub(crate) mod paper;
pub(crate) mod simulate;
pub(crate) mod steady;
pub(crate) mod study;

/// A study (fit) estimated to take longer than this is refused up front, in s.
pub(crate) const MAX_STUDY_S: f64 = 300.0;
