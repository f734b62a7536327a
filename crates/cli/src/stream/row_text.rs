//! The text of rows: CSV or JSON arrays, numbers in their shortest round-trip form, written in
//! place with fixed-size copies.

use tracksim_core::sample::{copy_number, with_number, NUMBER_BYTES};

/// How rows are written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RowStyle {
    /// `a,b,c\n`
    Csv,
    /// `[a,b,c]` separated by `,\n` (inside a JSON array).
    Json,
}

/// Append the rows of `chunk` (`columns` values each) to `text` in `style`, numbers as
/// [`tracksim_core::sample::push_number`] writes them (`first`: the chunk holds the run's first row).
pub(super) fn format_chunk(
    chunk: &[f64],
    columns: usize,
    style: RowStyle,
    first: bool,
    text: &mut Vec<u8>,
) {
    let mut cache = ColumnCache::new(columns);
    // room for the longest row, so numbers are written into the text in place: a number and its
    // separator take at most NUMBER_BYTES + 1 bytes, a row's opening and closing at most 8
    let row_most = columns * (NUMBER_BYTES + 1) + 8;
    let mut end = text.len();
    text.resize(end + chunk.len() / columns.max(1) * row_most, 0);
    for (r, row) in chunk.chunks_exact(columns).enumerate() {
        let (open, close): (&[u8], &[u8]) = match style {
            RowStyle::Csv => (b"", b"\n"),
            RowStyle::Json if first && r == 0 => (b"\n    [", b"]"),
            RowStyle::Json => (b",\n    [", b"]"),
        };
        // (short copies by hand: the general copy is a call, with a length only known here)
        for &c in open {
            text[end] = c;
            end += 1;
        }
        for (k, v) in row.iter().enumerate() {
            let slot: &mut [u8; NUMBER_BYTES + 1] = (&mut text[end..end + NUMBER_BYTES + 1])
                .try_into()
                .expect("room for a number was reserved");
            let n = cache.write(slot, k, *v);
            // a separator after each number; the row's last is replaced by its closing
            slot[n] = b',';
            end += n + 1;
        }
        if !row.is_empty() {
            end -= 1;
        }
        for &c in close {
            text[end] = c;
            end += 1;
        }
    }
    text.truncate(end);
}

/// The text of each column's last value: a value equal to the one above it (constant sprocket
/// speeds, resistances, a steady turn's forces) is copied instead of formatted again. Texts are
/// copied by [`copy_number`]'s fixed-size moves, from the formatter's stack straight to the output
/// and to the cache, never read back from either while the stores are in flight (which stalled
/// the processor for half the time formatting took).
struct ColumnCache {
    last: Vec<(u64, usize, [u8; NUMBER_BYTES])>,
}

impl ColumnCache {
    fn new(columns: usize) -> Self {
        Self {
            last: vec![(u64::MAX, 0, [0; NUMBER_BYTES]); columns],
        }
    }

    /// Write `v`, column `column`'s next value, at the start of `out`; its length.
    #[inline]
    fn write(&mut self, out: &mut [u8; NUMBER_BYTES + 1], column: usize, v: f64) -> usize {
        let out: &mut [u8; NUMBER_BYTES] =
            (&mut out[..NUMBER_BYTES]).try_into().expect("NUMBER_BYTES");
        let (bits, len, text) = &mut self.last[column];
        let v = v + 0.0;
        if *bits != v.to_bits() {
            *bits = v.to_bits();
            *len = with_number(v, |t| {
                copy_number(t, out);
                copy_number(t, text);
                t.len()
            });
        } else {
            copy_number(&text[..*len], out);
        }
        *len
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rows of seeded values of every kind: decimal magnitudes, raw bit patterns, repeats of the
    /// row above (the cache), integers, zeros of both signs, huge and tiny, non-finite.
    fn rows(columns: usize, count: usize, seed: u64) -> Vec<f64> {
        let mut rng = tracksim_core::rng::Rng::new(seed);
        let mut next = move || rng.next_u64();
        let mut out: Vec<f64> = Vec::new();
        for r in 0..count {
            for k in 0..columns {
                let bits = next();
                let u = (bits >> 11) as f64 / (1u64 << 53) as f64;
                let v = match bits % 9 {
                    0 if r > 0 => out[out.len() - columns],
                    1 => f64::from_bits(next()),
                    2 => (u * 2000.0).round() - 1000.0,
                    3 => [0.0, -0.0, 1e16, -1e22, 5e-324, 1e15, 0.1][k % 7],
                    4 => [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][k % 3],
                    _ => (u - 0.5) * 10f64.powf(40.0 * u - 20.0),
                };
                out.push(v);
            }
        }
        out
    }

    #[test]
    fn a_chunk_is_the_rows_as_the_core_writes_them() {
        for (columns, seed) in [(1, 1u64), (20, 2), (26, 3), (3, 4)] {
            let values = rows(columns, 300, 0x9e37_79b9_7f4a_7c15 ^ seed);
            let mut want = String::new();
            for row in values.chunks_exact(columns) {
                tracksim_core::sample::push_csv_row(&mut want, row);
            }
            let mut text = b"head\n".to_vec();
            format_chunk(&values, columns, RowStyle::Csv, true, &mut text);
            assert_eq!(String::from_utf8(text).unwrap(), format!("head\n{want}"));

            let mut json = Vec::new();
            format_chunk(&values, columns, RowStyle::Json, true, &mut json);
            format_chunk(
                &values[..columns],
                columns,
                RowStyle::Json,
                false,
                &mut json,
            );
            let mut want = String::new();
            for (r, row) in values
                .chunks_exact(columns)
                .chain([&values[..columns]])
                .enumerate()
            {
                let mut line = String::new();
                tracksim_core::sample::push_csv_row(&mut line, row);
                let sep = if r == 0 { "" } else { "," };
                want.push_str(&format!("{sep}\n    [{}]", line.trim_end()));
            }
            assert_eq!(String::from_utf8(json).unwrap(), want);
        }
    }
}
