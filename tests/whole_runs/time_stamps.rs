//! A log's time column as loggers and spreadsheets write it: times of day and ISO 8601
//! date-times read as the time since the first row, whatever the start, the step and how many
//! midnights the log passes.

use tracksim_core::measurement::{columns::ColumnChoice, read};

/// `HH:MM:SS.ffffff` of `s` seconds since a midnight (any number of days on).
fn time_of_day(s: f64) -> String {
    let of_day = s.rem_euclid(86_400.0);
    let (h, m) = ((of_day / 3600.0) as u32, ((of_day % 3600.0) / 60.0) as u32);
    format!("{h:02}:{m:02}:{:09.6}", of_day % 60.0)
}

#[test]
fn times_of_day_read_as_elapsed_time_across_any_number_of_midnights() {
    let mut rng = tracksim_tests::Rng::new(tracksim_tests::seeded_state(0x5851_f42d_4c95_7f2d));
    let mut unit = move || rng.unit();
    let mut passed = 0;
    for _ in 0..200 {
        // a start anywhere in the day, steps from a millisecond to five hours, 2 to 40 rows
        let start = 86_400.0 * unit();
        let step = 10f64.powf(-3.0 + 7.25 * unit());
        let rows = 2 + (39.0 * unit()) as usize;
        let mut text = String::from("time,x,y\n");
        for k in 0..rows {
            text += &format!("{},{k},0\n", time_of_day(start + k as f64 * step));
        }
        let m = read(&text, &ColumnChoice::default()).unwrap_or_else(|e| panic!("{e}\n{text}"));
        for (k, p) in m.path.iter().enumerate() {
            // a microsecond from the text's six decimals, each stamp rounded on its own
            let want = k as f64 * step;
            assert!(
                (p[0] - want).abs() < 2e-6,
                "row {k}: {} s, want {want} s\n{text}",
                p[0]
            );
        }
        let days = ((start + (rows - 1) as f64 * step) / 86_400.0) as usize;
        passed += days;
        let said = m.notes.iter().any(|n| n.contains("midnight"));
        assert_eq!(said, days > 0, "{days} midnights, notes {:?}", m.notes);
    }
    // the generator passes midnight often enough to test it
    assert!(passed > 20, "{passed} midnights passed");
}
