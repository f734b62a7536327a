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

/// The slip table reader over pseudo-random tables of five cells a row under both speed layouts'
/// headers: never a panic, an error always says something, and every table it gives has finite
/// sprocket speeds within range (motor speeds divided by the gear ratio), one row a data line.
#[test]
fn slip_table_reader_never_panics() {
    use tracksim_core::{drive::schedule::MAX_SPROCKET_RAD_S, slip::SlipTable};
    const CELLS: &[&str] = &[
        "0", "1", "-1", "0.5", "3.1416", "160", "-160", "5000", "-5000", "1e308", "nan", "inf",
        "abc", "", " ", "1,5", "\"2\"",
    ];
    let headers = [
        "omega_l,omega_r,beta_l,beta_r,alpha",
        "wheel_l,wheel_r,beta_l,beta_r,alpha",
        "wheel_l,beta_l,beta_r,alpha",
    ];
    let mut rng = tracksim_tests::Rng::new(tracksim_tests::seeded_state(0x2545_f491_4f6c_dd1d));
    let mut next = move |n: usize| rng.below(n);
    let (mut ok, mut err, mut divided) = (0, 0, 0);
    for _ in 0..3_000 {
        let mut text = String::from(headers[next(headers.len())]);
        for _ in 0..next(6) {
            let cells: Vec<&str> = (0..5).map(|_| CELLS[next(CELLS.len())]).collect();
            text += &format!("\n{}", cells.join(","));
        }
        match SlipTable::from_csv(&text, 34.45) {
            Ok(t) => {
                ok += 1;
                divided += usize::from(t.motor_gear_ratio == Some(34.45));
                assert_eq!(t.rows.len(), text.lines().count() - 1, "{text}");
                assert!(t.rows.iter().all(|r| r
                    .omega_rad_s
                    .iter()
                    .all(|w| w.is_finite() && w.abs() <= MAX_SPROCKET_RAD_S)));
            }
            Err(e) => {
                err += 1;
                assert!(
                    !e.to_string().is_empty() && !e.to_string().contains('\n'),
                    "{e}"
                );
            }
        }
    }
    assert!(
        ok > 20 && divided > 10 && err > 1000,
        "ok {ok}, divided {divided}, err {err}"
    );
}
