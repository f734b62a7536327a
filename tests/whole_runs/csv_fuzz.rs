//! No input makes the CSV readers panic: pseudo-random texts through every parser of the core.

use tracksim_core::{
    controller::CharTable,
    csv::NumericCsv,
    drive::{ByteSchedule, SprocketSchedule},
};
use tracksim_tests::fuzz_texts;

#[test]
fn csv_readers_never_panic() {
    let (mut ok, mut err) = (0, 0);
    for text in fuzz_texts(20_000) {
        match NumericCsv::parse(&text) {
            Ok(c) => {
                ok += 1;
                assert!(c.rows.iter().all(|r| r.len() == c.names.len()));
            }
            Err(e) => {
                err += 1;
                assert!(!e.to_string().is_empty());
            }
        }
        let _ = CharTable::from_csv(&text);
        let _ = ByteSchedule::from_csv(&text);
        let _ = SprocketSchedule::from_csv(&text);
    }
    // the generator exercises both outcomes
    assert!(ok > 1000 && err > 1000, "ok {ok}, err {err}");
}
