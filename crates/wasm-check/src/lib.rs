//! A wasm32 module exporting `golden_digest(i)`: the digest of golden case `i` of
//! `tracksim_core::digest::GOLDEN_CASES` computed by the no_std core compiled to wasm, or 0 past
//! the end. `scripts/wasm-digest.sh` runs it under node and compares with the native digests.

/// Number of golden cases.
#[no_mangle]
pub extern "C" fn golden_count() -> u32 {
    tracksim_core::digest::GOLDEN_CASES.len() as u32
}

/// Digest of golden case `i` (0 if there is none or the run fails).
#[no_mangle]
pub extern "C" fn golden_digest(i: u32) -> u64 {
    tracksim_core::digest::golden_case_digest(i as usize).unwrap_or(0)
}
