//! The studies beside the run on screen, each a struct that owns its state and its per-frame
//! work, with no UI (the views draw them) and no physics (the core computes them): following a
//! path ([`follow`]), driving live ([`drive`]), the fit to a measured run and the sensitivity
//! study ([`path_fit`]), a measured slip table ([`slip`]), a log of many runs ([`segments`]); the three fits run a slice per frame by [`fit_task`].
//! The session holds one of each and calls them.

pub mod drive;
pub mod fit_task;
pub mod follow;
pub mod path_fit;
pub mod segments;
pub mod slip;

/// The name a study's export is saved under: the loaded file's name with `suffix` in place of
/// its extension (`windows.csv` and `-segments.csv` give `windows-segments.csv`).
pub fn export_file_name(source: &str, suffix: &str) -> String {
    let stem = source.rsplit_once('.').map_or(source, |(s, _)| s);
    format!("{stem}{suffix}")
}

/// Where the item at index `k` of a list is once index `removed` is taken out: the same below
/// it, one lower above it, `None` for the item removed.
pub fn index_after_removal(k: usize, removed: usize) -> Option<usize> {
    match k.cmp(&removed) {
        core::cmp::Ordering::Less => Some(k),
        core::cmp::Ordering::Equal => None,
        core::cmp::Ordering::Greater => Some(k - 1),
    }
}
