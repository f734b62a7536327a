//! Output samples of a run.

use alloc::{string::String, vec::Vec};

use crate::{drive::MAX_OUTPUTS, integrate::Stats};

/// The state and the model's terms at one output time. SI units throughout.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Sample {
    /// Time, in s.
    pub t: f64,
    /// Global X, in m.
    pub x: f64,
    /// Global Y, in m.
    pub y: f64,
    /// Heading, in rad (counter-clockwise, unwrapped).
    pub psi: f64,
    /// Body forward speed, in m/s.
    pub u: f64,
    /// Body lateral speed (left positive), in m/s.
    pub v: f64,
    /// Yaw rate, in rad/s.
    pub w: f64,
    /// Left-track slip.
    pub slip_l: f64,
    /// Right-track slip.
    pub slip_r: f64,
    /// Left-track thrust, in N.
    pub f_l: f64,
    /// Right-track thrust, in N.
    pub f_r: f64,
    /// Turning-centre offset, in m.
    pub d_s: f64,
    /// Left sprocket speed, in rad/s.
    pub omega_l: f64,
    /// Right sprocket speed, in rad/s.
    pub omega_r: f64,
    /// Left-track motion resistance, in N.
    pub r_l: f64,
    /// Right-track motion resistance, in N.
    pub r_r: f64,
    /// Lateral friction force, in N.
    pub f_lat: f64,
    /// Lateral friction moment, in N m.
    pub m_lat: f64,
    /// Left sprocket power `F_L r w_L`, in W.
    pub p_l: f64,
    /// Right sprocket power `F_R r w_R`, in W.
    pub p_r: f64,
    /// The drive's extra columns ([`Run::extra_columns`] names them; the rest are 0).
    pub extra: [f64; MAX_OUTPUTS],
}

/// Column names of [`Sample::values`], in order (the CSV header).
pub const COLUMNS: [&str; 20] = [
    "t", "x", "y", "psi", "u", "v", "w", "slip_l", "slip_r", "f_l", "f_r", "d_s", "omega_l",
    "omega_r", "r_l", "r_r", "f_lat", "m_lat", "p_l", "p_r",
];

/// Units of [`COLUMNS`].
pub const UNITS: [&str; 20] = [
    "s", "m", "m", "rad", "m/s", "m/s", "rad/s", "-", "-", "N", "N", "m", "rad/s", "rad/s", "N",
    "N", "N", "N m", "W", "W",
];

impl Sample {
    /// The values in [`COLUMNS`] order.
    pub fn values(&self) -> [f64; 20] {
        [
            self.t,
            self.x,
            self.y,
            self.psi,
            self.u,
            self.v,
            self.w,
            self.slip_l,
            self.slip_r,
            self.f_l,
            self.f_r,
            self.d_s,
            self.omega_l,
            self.omega_r,
            self.r_l,
            self.r_r,
            self.f_lat,
            self.m_lat,
            self.p_l,
            self.p_r,
        ]
    }
}

/// A finished run.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Run {
    /// Samples at `k out_dt`, plus the end time if it is off that grid.
    pub samples: Vec<Sample>,
    /// Integrator work.
    pub stats: Stats,
    /// Names of the drive's extra columns (`ch2, ch4, w_l, w_r, i_l, i_r` for a byte run).
    pub extra_columns: Vec<String>,
    /// Units of the extra columns, one a name ([`crate::drive::Drive::output_units`]).
    #[cfg_attr(feature = "serde", serde(default))]
    pub extra_units: Vec<String>,
    /// Things the user should know about this run (for example an inverse-database clamp).
    pub notes: Vec<String>,
}

impl Run {
    /// The first sample at or after `t_s` (the first before the run, the last past its end);
    /// `None` for a run without samples. A playback time's sample.
    pub fn sample_at_or_after(&self, t_s: f64) -> Option<&Sample> {
        let k = self.samples.partition_point(|s| s.t < t_s);
        self.samples
            .get(k.min(self.samples.len().saturating_sub(1)))
    }

    /// All column names: [`COLUMNS`] then the extra columns.
    pub fn columns(&self) -> Vec<String> {
        COLUMNS
            .iter()
            .map(|c| String::from(*c))
            .chain(self.extra_columns.iter().cloned())
            .collect()
    }

    /// All columns' units, one a name of [`Run::columns`]: [`UNITS`] then the extra columns'.
    pub fn units(&self) -> Vec<&str> {
        UNITS
            .iter()
            .copied()
            .chain(self.extra_units.iter().map(String::as_str))
            .collect()
    }

    /// The run as CSV text: the header [`Run::columns`], then one row per sample, SI units,
    /// numbers in their shortest round-trip form ([`push_number`]).
    pub fn to_csv(&self) -> String {
        let mut s = String::with_capacity(self.samples.len() * 200 + 200);
        s.push_str(&self.columns().join(","));
        s.push('\n');
        let mut row = Vec::new();
        for smp in &self.samples {
            row.clear();
            self.row_into(smp, &mut row);
            push_csv_row(&mut s, &row);
        }
        s
    }

    /// The run's path `[t, x, y]`, one point per sample (what the error figures and the fitter
    /// compare with a measured path).
    pub fn path(&self) -> Vec<crate::metrics::PathPoint> {
        self.samples.iter().map(|s| [s.t, s.x, s.y]).collect()
    }

    /// The values of sample `s` in [`Run::columns`] order, appended to `out`.
    pub fn row_into(&self, s: &Sample, out: &mut Vec<f64>) {
        out.extend_from_slice(&s.values());
        out.extend_from_slice(&s.extra[..self.extra_columns.len()]);
    }
}

/// Append `v` in its shortest round-trip form: `1` not `1.0`, `-0` as `0`, exponent form for
/// very small or large magnitudes (`4.3e-15`, `1e22`); non-finite values (which a run never
/// produces) as `NaN`, `inf`, `-inf`.
pub fn push_number(out: &mut String, v: f64) {
    let mut text = [0u8; NUMBER_BYTES];
    let n = format_number(v, &mut text);
    out.push_str(core::str::from_utf8(&text[..n]).unwrap_or("NaN"));
}

/// The most bytes [`format_number`] writes.
pub const NUMBER_BYTES: usize = 24;

/// Write `v` as [`push_number`] does into `text`, returning its length (ASCII).
pub fn format_number(v: f64, text: &mut [u8; NUMBER_BYTES]) -> usize {
    with_number(v, |t| {
        copy_number(t, text);
        t.len()
    })
}

/// Call `f` with the text of `v` as [`push_number`] writes it (at most [`NUMBER_BYTES`] bytes),
/// formatted on the stack: a caller that copies it to several places reads it once each, with no
/// copy in between. The digits are Żmij's (`zmij`, Schubfach's shortest round-trip digits, twice
/// as fast as Ryū here); a positive exponent is written without its `+` (`1e16`), as Rust's
/// `{:e}` writes it.
#[inline]
pub fn with_number<R>(v: f64, f: impl FnOnce(&[u8]) -> R) -> R {
    let v = v + 0.0; // -0 -> 0
    let mut b = zmij::Buffer::new();
    let t = b.format(v);
    let t = t.strip_suffix(".0").unwrap_or(t).as_bytes();
    if v.abs() >= 1e15 {
        // exponent form from 1e16 on: drop the exponent's '+'
        let mut text = [0u8; NUMBER_BYTES];
        let mut n = 0;
        for &c in t.iter().filter(|&&c| c != b'+').take(NUMBER_BYTES) {
            text[n] = c;
            n += 1;
        }
        return f(&text[..n]);
    }
    f(&t[..t.len().min(NUMBER_BYTES)])
}

/// `text[..src.len()] = src` for a number's at most [`NUMBER_BYTES`] bytes, by two overlapping
/// fixed-size copies: a few register moves, where the general copy's call and dispatch cost as
/// much as the digits. Copying a text this wrote back out with the same call reads it in the
/// pieces it was written in (the processor forwards each store to its load instead of stalling).
#[inline(always)]
pub fn copy_number(src: &[u8], text: &mut [u8; NUMBER_BYTES]) {
    // through integers: copies of slices the compiler merged into one general copy of a length
    // chosen at run time, the call this avoids
    macro_rules! pair {
        ($t:ty, $w:literal, $n:expr) => {{
            let n = $n;
            let head = <$t>::from_ne_bytes(src[..$w].try_into().expect("width"));
            let tail = <$t>::from_ne_bytes(src[n - $w..n].try_into().expect("width"));
            text[..$w].copy_from_slice(&head.to_ne_bytes());
            text[n - $w..n].copy_from_slice(&tail.to_ne_bytes());
        }};
    }
    let n = src.len().min(NUMBER_BYTES);
    if n >= 16 {
        pair!(u128, 16, n);
    } else if n >= 8 {
        pair!(u64, 8, n);
    } else if n >= 4 {
        pair!(u32, 4, n);
    } else {
        for (d, s) in text.iter_mut().zip(&src[..n]) {
            *d = *s;
        }
    }
}

/// Append one CSV row (comma separated, newline terminated) of `values`.
pub fn push_csv_row(out: &mut String, values: &[f64]) {
    for (k, v) in values.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        push_number(out, *v);
    }
    out.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sample_at_or_after_a_time_is_clamped_to_the_run() {
        let at = |t: f64| Sample {
            t,
            ..Sample::default()
        };
        let run = Run {
            samples: alloc::vec![at(0.0), at(0.5), at(1.0)],
            ..Run::default()
        };
        let t = |q: f64| run.sample_at_or_after(q).map(|s| s.t);
        assert_eq!(t(-1.0), Some(0.0));
        assert_eq!(t(0.5), Some(0.5));
        assert_eq!(t(0.6), Some(1.0));
        assert_eq!(t(5.0), Some(1.0));
        assert_eq!(t(f64::NAN), Some(0.0));
        assert_eq!(Run::default().sample_at_or_after(0.0), None);
    }

    fn text(v: f64) -> alloc::string::String {
        let mut s = alloc::string::String::new();
        push_number(&mut s, v);
        s
    }

    #[test]
    fn numbers_are_shortest_round_trip_text() {
        for (v, want) in [
            (0.0, "0"),
            (-0.0, "0"),
            (1.0, "1"),
            (-2.5, "-2.5"),
            (7.65, "7.65"),
            (3.2046424451178063e-7, "3.2046424451178063e-7"),
            (1e16, "1e16"),
            (-1.7976931348623157e308, "-1.7976931348623157e308"),
            (5e-324, "5e-324"),
            (123456.0, "123456"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
        ] {
            assert_eq!(text(v), want, "{v:e}");
        }
        // a seeded walk over all bit patterns and over decimal magnitudes: parsed back to the
        // same bits, never a '+', never more than NUMBER_BYTES
        let mut rng = crate::rng::Rng::new(1);
        for _ in 0..200_000 {
            let (bits, u) = (rng.next_u64(), rng.unit());
            for v in [
                f64::from_bits(bits),
                (u - 0.5) * libm::pow(10.0, 60.0 * u - 30.0),
            ] {
                if !v.is_finite() {
                    continue;
                }
                let t = text(v);
                assert!(t.len() <= NUMBER_BYTES && !t.contains('+'), "{t}");
                let back: f64 = t.parse().unwrap();
                assert_eq!(back.to_bits(), (v + 0.0).to_bits(), "{v:e} -> {t}");
            }
        }
    }

    #[test]
    fn a_number_is_copied_whole_whatever_its_length() {
        let src: [u8; NUMBER_BYTES] = core::array::from_fn(|i| b'a' + i as u8);
        for n in 0..=NUMBER_BYTES {
            let mut text = [b'.'; NUMBER_BYTES];
            copy_number(&src[..n], &mut text);
            assert_eq!(&text[..n], &src[..n], "length {n}");
            assert!(
                text[n..].iter().all(|&c| c == b'.'),
                "length {n} wrote past its end"
            );
        }
    }
}
