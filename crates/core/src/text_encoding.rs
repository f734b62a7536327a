//! The text of a file's bytes, as the CLI, the app and the Python package read every file: UTF-8
//! (its byte-order mark dropped), UTF-16 with a byte-order mark (what Excel's "Unicode Text"
//! writes), and Windows-1252 for bytes that are not UTF-8 (an older spreadsheet's `Länge [m]`
//! or `°`); a workbook or other binary file is refused, saying what it looks like, and a file
//! over the size a reader takes ([`MAX_FILE_BYTES`], [`check_size`]) before it is read.

use alloc::{format, string::String, vec::Vec};
use core::fmt;

/// How a file's bytes were read as text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    /// UTF-8 (with or without a byte-order mark).
    Utf8,
    /// UTF-16, little-endian, after its byte-order mark `FF FE`.
    Utf16Le,
    /// UTF-16, big-endian, after its byte-order mark `FE FF`.
    Utf16Be,
    /// Windows-1252 (Latin-1 with its printable 0x80-0x9F): bytes that are not UTF-8.
    Windows1252,
}

impl Encoding {
    /// What a reader says of text that was not UTF-8 (`None` for UTF-8).
    pub fn note(self) -> Option<&'static str> {
        match self {
            Self::Utf8 => None,
            Self::Utf16Le => Some("read as UTF-16 (little-endian) text"),
            Self::Utf16Be => Some("read as UTF-16 (big-endian) text"),
            Self::Windows1252 => Some("not UTF-8: read as Windows-1252 (Latin-1) text"),
        }
    }
}

/// Why a file's bytes are not text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NotText(String);

impl fmt::Display for NotText {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl core::error::Error for NotText {}

/// The largest file a reader takes (the CLI, the app, the Python package), in bytes: 1 GiB on a
/// 64-bit machine (a 10 M-row log is about 400 MB). Reading a log takes about 2.7 times its size
/// in memory (its bytes, its text, its columns), so where memory is 32-bit (the app in the
/// browser: wasm32, 4 GiB at most with the page's own, the browser holding its own copy of the
/// bytes) the limit is 256 MiB.
#[cfg(target_pointer_width = "64")]
pub const MAX_FILE_BYTES: u64 = 1 << 30;
/// The largest file a reader takes where memory is 32-bit, in bytes (see the 64-bit limit).
#[cfg(not(target_pointer_width = "64"))]
pub const MAX_FILE_BYTES: u64 = 256 << 20;

/// A file too large to read: its size and the limit it is over.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TooLarge {
    /// The file's size, bytes.
    pub bytes: u64,
    /// The most a file may have, bytes.
    pub limit_bytes: u64,
}

impl fmt::Display for TooLarge {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} bytes ({}), more than the {} a file may have here",
            self.bytes,
            size_words(self.bytes),
            size_words(self.limit_bytes)
        )
    }
}

impl core::error::Error for TooLarge {}

/// A size in the largest binary unit that keeps it at least 1 (`1.5 GiB`, `300 MiB`, `12 KiB`,
/// `800 bytes`), one decimal where it is not whole.
fn size_words(bytes: u64) -> String {
    let units = [(1u64 << 30, "GiB"), (1 << 20, "MiB"), (1 << 10, "KiB")];
    match units.iter().find(|(size, _)| bytes >= *size) {
        Some(&(size, unit)) if bytes % size == 0 => format!("{} {unit}", bytes / size),
        Some(&(size, unit)) => format!("{:.1} {unit}", bytes as f64 / size as f64),
        None => format!("{bytes} bytes"),
    }
}

/// Refuse a file of `bytes` before it is read where it is larger than `limit_bytes`
/// ([`MAX_FILE_BYTES`] for a reader's files).
pub fn check_size(bytes: u64, limit_bytes: u64) -> Result<(), TooLarge> {
    if bytes > limit_bytes {
        Err(TooLarge { bytes, limit_bytes })
    } else {
        Ok(())
    }
}

/// The text of `bytes` and how it was read. UTF-8 is kept as it is (no copy; a byte-order mark
/// is dropped), UTF-16 is decoded after its byte-order mark, and bytes that are not UTF-8 are
/// read as Windows-1252, which every byte is; a zip archive (an `.xlsx` workbook) or bytes with a
/// NUL (binary data, or UTF-16 without a byte-order mark) are refused in one line.
pub fn decode(bytes: Vec<u8>) -> Result<(String, Encoding), NotText> {
    match bytes.as_slice() {
        [0xFF, 0xFE, rest @ ..] => return utf16(rest, u16::from_le_bytes, Encoding::Utf16Le),
        [0xFE, 0xFF, rest @ ..] => return utf16(rest, u16::from_be_bytes, Encoding::Utf16Be),
        [b'P', b'K', 3, 4, ..] => {
            return Err(NotText(
                "a zip archive (an .xlsx or .ods workbook?), not text: save the sheet as CSV"
                    .into(),
            ))
        }
        _ => {}
    }
    if let Some(at) = bytes.iter().position(|&b| b == 0) {
        return Err(NotText(format!(
            "binary data (a NUL byte at byte {at}), not text: save it as CSV (UTF-8)"
        )));
    }
    match String::from_utf8(bytes) {
        Ok(mut s) => {
            if s.starts_with('\u{feff}') {
                s.drain(..'\u{feff}'.len_utf8());
            }
            Ok((s, Encoding::Utf8))
        }
        Err(e) => Ok((
            e.as_bytes().iter().map(|&b| windows_1252(b)).collect(),
            Encoding::Windows1252,
        )),
    }
}

/// UTF-16 code units of `bytes` (two a unit, `unit` putting them together), decoded.
fn utf16(
    bytes: &[u8],
    unit: fn([u8; 2]) -> u16,
    encoding: Encoding,
) -> Result<(String, Encoding), NotText> {
    if bytes.len() % 2 != 0 {
        return Err(NotText(format!(
            "UTF-16 text of an odd number of bytes ({}): the file is cut short",
            bytes.len() + 2
        )));
    }
    let units = bytes.chunks_exact(2).map(|p| unit([p[0], p[1]]));
    let mut s = String::with_capacity(bytes.len() / 2);
    for (k, c) in char::decode_utf16(units).enumerate() {
        match c {
            Ok('\0') => {
                return Err(NotText(format!(
                    "a NUL character at byte {} of the UTF-16 text: not a text file",
                    2 + 2 * k
                )))
            }
            Ok(c) => s.push(c),
            Err(_) => {
                return Err(NotText(format!(
                    "an unpaired UTF-16 surrogate near byte {}: the file is damaged",
                    2 + 2 * k
                )))
            }
        }
    }
    Ok((s, encoding))
}

/// The character of one Windows-1252 byte: Latin-1, with 0x80-0x9F its printable characters
/// (the five it leaves undefined map to the control characters of their code, as browsers do).
fn windows_1252(b: u8) -> char {
    const HIGH: [u16; 32] = [
        0x20AC, 0x0081, 0x201A, 0x0192, 0x201E, 0x2026, 0x2020, 0x2021, 0x02C6, 0x2030, 0x0160,
        0x2039, 0x0152, 0x008D, 0x017D, 0x008F, 0x0090, 0x2018, 0x2019, 0x201C, 0x201D, 0x2022,
        0x2013, 0x2014, 0x02DC, 0x2122, 0x0161, 0x203A, 0x0153, 0x009D, 0x017E, 0x0178,
    ];
    match b {
        0x80..=0x9F => char::from_u32(u32::from(HIGH[usize::from(b - 0x80)])).unwrap_or('\u{fffd}'),
        _ => char::from(b),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::{string::ToString, vec};

    #[test]
    #[cfg(target_pointer_width = "64")]
    fn a_file_over_the_limit_is_refused_in_words() {
        assert_eq!(check_size(MAX_FILE_BYTES, MAX_FILE_BYTES), Ok(()));
        assert_eq!(check_size(0, MAX_FILE_BYTES), Ok(()));
        let e = check_size(MAX_FILE_BYTES + 1, MAX_FILE_BYTES).unwrap_err();
        assert_eq!(
            e.to_string(),
            "1073741825 bytes (1.0 GiB), more than the 1 GiB a file may have here"
        );
        let e = check_size(300 << 20, 256 << 20).unwrap_err();
        assert_eq!(
            e.to_string(),
            "314572800 bytes (300 MiB), more than the 256 MiB a file may have here"
        );
        assert_eq!(size_words(1536), "1.5 KiB");
        assert_eq!(size_words(800), "800 bytes");
    }

    fn utf16_bytes(s: &str, bom: [u8; 2], le: bool) -> Vec<u8> {
        let mut out = bom.to_vec();
        for u in s.encode_utf16() {
            out.extend(if le { u.to_le_bytes() } else { u.to_be_bytes() });
        }
        out
    }

    #[test]
    fn utf8_is_kept_its_mark_dropped() {
        let (s, e) = decode(b"t,x,y\n0,0,0\n".to_vec()).unwrap();
        assert_eq!((s.as_str(), e), ("t,x,y\n0,0,0\n", Encoding::Utf8));
        let (s, _) = decode("\u{feff}Länge [m]\n1\n".as_bytes().to_vec()).unwrap();
        assert_eq!(s, "Länge [m]\n1\n");
        assert_eq!(decode(Vec::new()).unwrap().0, "");
    }

    #[test]
    fn utf16_with_its_mark_is_decoded_either_way_round() {
        let text = "t\tx\ty\n0\t0\t0\n1\t1,5\t0 °\n";
        for (bom, le, enc) in [
            ([0xFF, 0xFE], true, Encoding::Utf16Le),
            ([0xFE, 0xFF], false, Encoding::Utf16Be),
        ] {
            let (s, e) = decode(utf16_bytes(text, bom, le)).unwrap();
            assert_eq!((s.as_str(), e), (text, enc));
            assert!(e.note().unwrap().contains("UTF-16"));
        }
        // cut short, or an unpaired surrogate: refused, saying where
        let mut odd = utf16_bytes(text, [0xFF, 0xFE], true);
        odd.pop();
        assert!(decode(odd).unwrap_err().to_string().contains("cut short"));
        let e = decode(vec![0xFF, 0xFE, b'a', 0, 0x00, 0xD8, b'b', 0]).unwrap_err();
        assert!(e.to_string().contains("near byte 4"), "{e}");
    }

    #[test]
    fn bytes_that_are_not_utf8_read_as_windows_1252() {
        // `Länge [m];Temp (°C)` as an older spreadsheet writes it, and the euro sign
        let bytes = b"L\xe4nge [m];Temp (\xb0C);\x80\n1;2;3\n".to_vec();
        let (s, e) = decode(bytes).unwrap();
        assert_eq!(s, "Länge [m];Temp (°C);€\n1;2;3\n");
        assert_eq!(e, Encoding::Windows1252);
        assert!(e.note().unwrap().contains("Windows-1252"));
        // every byte but NUL is a character
        let all: Vec<u8> = (1..=255).collect();
        assert_eq!(decode(all).unwrap().0.chars().count(), 255);
    }

    #[test]
    fn any_bytes_give_text_or_a_reason_and_text_survives_each_encoding() {
        let mut rng = crate::rng::Rng::new(4);
        let mut next = move || rng.next_u64();
        for _ in 0..2000 {
            let n = (next() % 40) as usize;
            // some start with a byte-order mark
            let bom: &[u8] = match next() % 4 {
                0 => &[0xFF, 0xFE],
                1 => &[0xFE, 0xFF],
                _ => &[],
            };
            let mut bytes = bom.to_vec();
            bytes.extend((0..n).map(|_| next() as u8));
            match decode(bytes.clone()) {
                Ok((s, Encoding::Utf8)) => {
                    assert!(bytes.ends_with(s.as_bytes()) && bytes.len() - s.len() <= 3)
                }
                Ok((s, _)) => assert!(!s.contains('\0')),
                Err(e) => assert!(!e.to_string().is_empty() && !e.to_string().contains('\n')),
            }
            // text of any characters but NUL comes back from UTF-16 either way round
            let text: String = (0..n)
                .filter_map(|_| char::from_u32(1 + (next() % 0x10FFFF) as u32))
                .collect();
            assert_eq!(
                decode(utf16_bytes(&text, [0xFF, 0xFE], true)).unwrap().0,
                text
            );
            assert_eq!(
                decode(utf16_bytes(&text, [0xFE, 0xFF], false)).unwrap().0,
                text
            );
        }
    }

    #[test]
    fn workbooks_and_binary_data_are_refused_saying_what_they_look_like() {
        let e = decode(b"PK\x03\x04\x14\x00rest".to_vec()).unwrap_err();
        assert!(
            e.to_string().contains(".xlsx") && e.to_string().contains("CSV"),
            "{e}"
        );
        let e = decode(b"t,x\n0,\x00".to_vec()).unwrap_err();
        assert!(e.to_string().contains("NUL byte at byte 6"), "{e}");
        // UTF-16 without its mark has NULs between the letters
        let e = decode(utf16_bytes("t,x,y\n", [b't', 0], true)).unwrap_err();
        assert!(e.to_string().contains("NUL"), "{e}");
    }
}
