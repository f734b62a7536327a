//! ISO 8601 date-times and times of day in a log's time column (`2024-05-01T12:00:00.250Z`,
//! `2024-05-01 12:00:00.25+02:00`, `12:00:00.250`): what pandas, spreadsheets and many loggers
//! write for a time stamp.

/// Seconds since 1970-01-01T00:00:00Z of an ISO 8601 date-time: `YYYY-MM-DD`, `T` or a space,
/// `HH:MM[:SS[.fraction]]`, then `Z`, an offset `+HH[:MM]` / `-HH[MM]`, or nothing (read as
/// UTC: a log's times are made relative to its first row, so only a change of offset within
/// the log would matter). `None` for anything else, or a field out of range (month 13, 25 h).
///
/// Days from the civil date by Hinnant's `days_from_civil` (proleptic Gregorian calendar).
/// In `f64` the result keeps about 0.2 us at today's epoch seconds.
pub(crate) fn iso_seconds(cell: &str) -> Option<f64> {
    let s = cell.trim().as_bytes();
    let digits = |a: usize| two_digits(s, a);
    // YYYY-MM-DD
    let (year, month, day) = (digits(0)? * 100 + digits(2)?, digits(5)?, digits(8)?);
    if s.get(4) != Some(&b'-')
        || s.get(7) != Some(&b'-')
        || !matches!(s.get(10), Some(b'T' | b't' | b' '))
    {
        return None;
    }
    if !(1..=12).contains(&month) || day < 1 || day > days_in_month(year, month) {
        return None;
    }
    let (of_day, at) = time_of_day(s, 11)?;
    // Z, +HH[:MM], -HHMM or nothing
    let offset_s = match s.get(at) {
        None => 0,
        Some(b'Z' | b'z') if at + 1 == s.len() => 0,
        Some(&sign @ (b'+' | b'-')) => {
            let h = digits(at + 1)?;
            let rest = &s[at + 3..];
            let m = match rest {
                [] => 0,
                [b':', ..] if rest.len() == 3 => digits(at + 4)?,
                _ if rest.len() == 2 => digits(at + 3)?,
                _ => return None,
            };
            if h > 23 || m > 59 {
                return None;
            }
            let off = h * 3600 + m * 60;
            if sign == b'+' {
                off
            } else {
                -off
            }
        }
        _ => return None,
    };
    let days = days_from_civil(year, month, day);
    Some((days * 86_400 - offset_s) as f64 + of_day)
}

/// Seconds since midnight of a time of day alone, `HH:MM:SS[.fraction]` (`12:00:00.250`), as
/// loggers that write no date do; `None` for anything else.
pub(crate) fn clock_seconds(cell: &str) -> Option<f64> {
    let s = cell.trim().as_bytes();
    // the seconds are required here: `12:30` could be minutes and seconds
    match time_of_day(s, 0)? {
        (t, end) if end == s.len() && end >= 8 => Some(t),
        _ => None,
    }
}

/// The two digits at `a..a + 2` of `s`, if they are digits.
fn two_digits(s: &[u8], a: usize) -> Option<i64> {
    match s.get(a..a + 2)? {
        [h, l] if h.is_ascii_digit() && l.is_ascii_digit() => {
            Some(i64::from(h - b'0') * 10 + i64::from(l - b'0'))
        }
        _ => None,
    }
}

/// `HH:MM[:SS[.fraction]]` at `at` of `s`: the seconds since midnight and where it ends.
fn time_of_day(s: &[u8], at: usize) -> Option<(f64, usize)> {
    let (hour, minute) = (two_digits(s, at)?, two_digits(s, at + 3)?);
    if s.get(at + 2) != Some(&b':') || hour > 23 || minute > 59 {
        return None;
    }
    let mut end = at + 5;
    let mut second = 0.0;
    if s.get(end) == Some(&b':') {
        let whole = two_digits(s, end + 1)?;
        if whole > 60 {
            return None;
        }
        second = whole as f64;
        end += 3;
        if matches!(s.get(end), Some(b'.' | b',')) {
            let start = end + 1;
            end = start;
            while s.get(end).is_some_and(u8::is_ascii_digit) {
                end += 1;
            }
            if end == start {
                return None;
            }
            let mut scale = 0.1;
            for &d in &s[start..end] {
                second += f64::from(d - b'0') * scale;
                scale *= 0.1;
            }
        }
    }
    Some(((hour * 3600 + minute * 60) as f64 + second, end))
}

/// Days in `month` (1-12) of `year`, leap years by the Gregorian rule.
fn days_in_month(year: i64, month: i64) -> i64 {
    match month {
        2 if (year % 4 == 0 && year % 100 != 0) || year % 400 == 0 => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    }
}

/// Days from 1970-01-01 to `year-month-day` (Hinnant, "chrono-Compatible Low-Level Date
/// Algorithms").
fn days_from_civil(year: i64, month: i64, day: i64) -> i64 {
    let y = if month <= 2 { year - 1 } else { year };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (month + 9) % 12;
    let doy = (153 * mp + 2) / 5 + day - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_instants() {
        assert_eq!(iso_seconds("1970-01-01T00:00:00Z"), Some(0.0));
        // 2024-05-01T12:00:00Z is 1714564800 s (2024 is a leap year: 29 February counted)
        assert_eq!(iso_seconds("2024-05-01T12:00:00Z"), Some(1_714_564_800.0));
        assert_eq!(iso_seconds("2024-05-01 12:00:00"), Some(1_714_564_800.0));
        assert_eq!(
            iso_seconds("2024-05-01T14:00:00+02:00"),
            Some(1_714_564_800.0)
        );
        assert_eq!(iso_seconds("2024-05-01T07:30-0430"), Some(1_714_564_800.0));
        assert_eq!(iso_seconds("2024-05-01T12:00+00"), Some(1_714_564_800.0));
        assert_eq!(iso_seconds("2000-03-01T00:00:00Z"), Some(951_868_800.0));
        assert_eq!(iso_seconds("1969-12-31T23:59:59Z"), Some(-1.0));
        let t = iso_seconds(" 2024-05-01T12:00:00.250Z ").unwrap();
        assert!((t - 1_714_564_800.25).abs() < 1e-6, "{t}");
        let t = iso_seconds("2024-05-01 12:00:00,125").unwrap();
        assert!((t - 1_714_564_800.125).abs() < 1e-6, "{t}");
    }

    #[test]
    fn consecutive_days_are_a_day_apart() {
        // every day from 1899 to 2101, over leap years and the century rules
        let mut last = iso_seconds("1899-01-01T00:00:00Z").unwrap();
        for year in 1899..=2101 {
            for month in 1..=12 {
                for day in 1..=days_in_month(year, month) {
                    if (year, month, day) == (1899, 1, 1) {
                        continue;
                    }
                    let s = alloc::format!("{year:04}-{month:02}-{day:02}T00:00:00Z");
                    let t = iso_seconds(&s).unwrap();
                    assert_eq!(t - last, 86_400.0, "{s}");
                    last = t;
                }
            }
        }
    }

    #[test]
    fn times_of_day_are_seconds_since_midnight() {
        assert_eq!(clock_seconds("00:00:00"), Some(0.0));
        assert_eq!(clock_seconds("12:30:05"), Some(45_005.0));
        let t = clock_seconds(" 23:59:59.875 ").unwrap();
        assert!((t - 86_399.875).abs() < 1e-9, "{t}");
        for s in [
            "12:30",
            "24:00:00",
            "12:60:00",
            "12:00:61",
            "12:00:00.",
            "12:00:00Z",
            "1:00:00",
            "12.5",
        ] {
            assert_eq!(clock_seconds(s), None, "{s}");
        }
    }

    #[test]
    fn anything_else_is_not_a_date_time() {
        for s in [
            "",
            "12.5",
            "2024-05-01",
            "2024-13-01T00:00:00",
            "2024-02-30T00:00:00",
            "2023-02-29T00:00:00",
            "2024-05-01T24:00:00",
            "2024-05-01T12:60",
            "2024-05-01T12:00:00.",
            "2024-05-01T12:00:00Zx",
            "2024-05-01T12:00:00+2",
            "2024-05-01T12:00:00+02:0",
            "2024/05/01 12:00:00",
            "24-05-01T12:00:00",
            "2024-05-01T12:00:00 PM",
        ] {
            assert_eq!(iso_seconds(s), None, "{s}");
        }
    }
}
