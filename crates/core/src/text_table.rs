//! Delimited text as real tools write it, split into cells: a header row, then data rows.
//!
//! Accepts a UTF-8 byte-order mark (spreadsheets write one), CRLF or LF line ends, blank lines and
//! `#` comments, comma, semicolon, tab or whitespace delimiters (detected from the header), and
//! double-quoted cells (`"a,b"`, `""` for a quote). Every error names the file line (1-based) and
//! quotes at most [`QUOTE_CHARS`] characters of the input.

use alloc::{format, string::String, vec::Vec};

/// A number as short text: plain between 1e-3 and 1e5, otherwise in exponent form (so a
/// message never spells out 1e308 digit by digit).
pub fn num(x: f64) -> String {
    if x == 0.0 || (x.abs() >= 1e-3 && x.abs() < 1e5) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// The most characters of the input an error message quotes.
pub const QUOTE_CHARS: usize = 80;

/// `s` quoted for a message: at most [`QUOTE_CHARS`] characters, `...` where cut.
pub fn quote(s: &str) -> String {
    let mut out = String::new();
    for (k, c) in s.chars().enumerate() {
        if k == QUOTE_CHARS {
            out.push_str("...");
            return out;
        }
        out.push(if c.is_control() { ' ' } else { c });
    }
    out
}

/// How the cells of a row are separated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Delimiter {
    /// `,`
    Comma,
    /// `;` (spreadsheets in locales with a decimal comma)
    Semicolon,
    /// a tab
    Tab,
    /// runs of spaces or tabs
    Whitespace,
}

impl Delimiter {
    fn byte(self) -> Option<u8> {
        match self {
            Delimiter::Comma => Some(b','),
            Delimiter::Semicolon => Some(b';'),
            Delimiter::Tab => Some(b'\t'),
            Delimiter::Whitespace => None,
        }
    }
}

/// One line of the text, with its 1-based number.
#[derive(Clone, Copy, Debug)]
pub struct Line<'a> {
    /// Line number in the file (1-based, counting comments and blank lines).
    pub number: usize,
    /// The text, without its line end.
    pub text: &'a str,
}

/// `n` and a noun for a message, the noun in the plural unless `n` is 1 ("1 row", "3 rows").
pub fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

/// The message for a word that is none of `choices`: "`x` is not one of a, b, c" (the word
/// quoted as [`quote`] does).
pub fn not_one_of(word: &str, choices: &[&str]) -> String {
    alloc::format!("`{}` is not one of {}", quote(word), choices.join(", "))
}

/// The longest header line a reader takes, in bytes (a thousand columns of long names).
pub const MAX_HEADER_BYTES: usize = 65_536;

/// Refuse an over-long header line at once, with its length (a file that is one line of
/// megabytes is not a table).
pub fn check_header(line: &Line<'_>) -> Result<(), String> {
    if line.text.len() > MAX_HEADER_BYTES {
        return Err(alloc::format!(
            "the header line is {} bytes long, more than the {MAX_HEADER_BYTES} a header may have",
            line.text.len()
        ));
    }
    Ok(())
}

/// The lines that carry data: blank lines and `#` comments skipped, BOM and `\r` removed, and
/// a first line `sep=;` (the delimiter hint Excel writes and reads; the header's own delimiter is
/// found from the header).
pub fn data_lines(text: &str) -> impl Iterator<Item = Line<'_>> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut first = true;
    text.split('\n').enumerate().filter_map(move |(k, l)| {
        let l = l.strip_suffix('\r').unwrap_or(l);
        let t = l.trim_start();
        let hint = !t.is_empty()
            && !t.starts_with('#')
            && core::mem::take(&mut first)
            && is_separator_hint(t);
        if t.is_empty() || t.starts_with('#') || hint {
            None
        } else {
            Some(Line {
                number: k + 1,
                text: l,
            })
        }
    })
}

/// Whether a line is Excel's delimiter hint, `sep=` and one character.
fn is_separator_hint(line: &str) -> bool {
    // spaces only: the hint's character may be a tab
    let l = line.trim_end_matches(' ');
    l.len() == 5 && l.is_char_boundary(4) && l[..4].eq_ignore_ascii_case("sep=")
}

/// The delimiter of a header row: the most frequent of `,` `;` tab outside quotes, else
/// whitespace.
pub fn detect_delimiter(header: &str) -> Delimiter {
    let (mut c, mut s, mut t, mut quoted) = (0, 0, 0, false);
    for b in header.bytes() {
        match b {
            b'"' => quoted = !quoted,
            b',' if !quoted => c += 1,
            b';' if !quoted => s += 1,
            b'\t' if !quoted => t += 1,
            _ => {}
        }
    }
    if c == 0 && s == 0 && t == 0 {
        Delimiter::Whitespace
    } else if s >= c && s >= t {
        Delimiter::Semicolon
    } else if t > c {
        Delimiter::Tab
    } else {
        Delimiter::Comma
    }
}

/// The header's column names, lower-cased (empty for a text without a header): what the app and
/// the CLI look at to tell a slip table, an input schedule and a measured path apart.
pub fn header_names(text: &str) -> Vec<String> {
    let Some(line) = data_lines(text).next() else {
        return Vec::new();
    };
    let mut cells = Vec::new();
    if split(line.text, detect_delimiter(line.text), &mut cells).is_err() {
        return Vec::new();
    }
    cells.iter().map(|c| c.to_ascii_lowercase()).collect()
}

/// Split one row into cells (trimmed, quotes removed) into `out`, borrowing where no quote needs
/// undoing. Returns an error text for an unterminated quote.
pub fn split<'a>(
    line: &'a str,
    delim: Delimiter,
    out: &mut Vec<alloc::borrow::Cow<'a, str>>,
) -> Result<(), String> {
    use alloc::borrow::Cow;
    out.clear();
    let Some(d) = delim.byte() else {
        out.extend(
            line.split_whitespace()
                .map(|c| Cow::Borrowed(c.trim_matches('"'))),
        );
        return Ok(());
    };
    if !line.contains('"') {
        out.extend(
            line.split(d as char)
                .map(|c| Cow::Borrowed(c.trim_matches(|ch: char| ch == ' ' || ch == '\t'))),
        );
        return Ok(());
    }
    let mut cell = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(ch) = chars.next() {
        if quoted {
            if ch == '"' {
                if chars.peek() == Some(&'"') {
                    chars.next();
                    cell.push('"');
                } else {
                    quoted = false;
                }
            } else {
                cell.push(ch);
            }
        } else if ch == '"' {
            quoted = true;
        } else if ch as u32 == d as u32 {
            out.push(Cow::Owned(String::from(cell.trim())));
            cell.clear();
        } else {
            cell.push(ch);
        }
    }
    if quoted {
        return Err(String::from("a quoted cell is not closed"));
    }
    out.push(Cow::Owned(String::from(cell.trim())));
    Ok(())
}

/// Parse one numeric cell. With a delimiter other than the comma, a decimal comma (`0,5`, as
/// spreadsheets in many locales write) is read as a decimal point. NaN is refused; infinities
/// are returned (callers refuse them with their own message).
pub fn number(cell: &str, delim: Delimiter) -> Option<f64> {
    let c = cell.trim();
    if let Ok(v) = c.parse::<f64>() {
        return (!v.is_nan()).then_some(v);
    }
    if delim != Delimiter::Comma
        && c.bytes().filter(|&b| b == b',').count() == 1
        && !c.contains('.')
    {
        let fixed: String = c
            .chars()
            .map(|ch| if ch == ',' { '.' } else { ch })
            .collect();
        if let Ok(v) = fixed.parse::<f64>() {
            return (!v.is_nan()).then_some(v);
        }
    }
    None
}

#[cfg(test)]
mod tests {

    #[test]
    fn counts_say_one_or_many() {
        assert_eq!(super::count(1, "row"), "1 row");
        assert_eq!(super::count(0, "row"), "0 rows");
        assert_eq!(super::count(3, "segment"), "3 segments");
    }

    use super::*;
    use alloc::borrow::Cow;

    #[test]
    fn excels_delimiter_hint_is_skipped_only_as_the_first_line() {
        let texts = |t: &str| -> Vec<String> { data_lines(t).map(|l| l.text.into()).collect() };
        assert_eq!(texts("sep=;\r\nt;x\n0;1\n"), ["t;x", "0;1"]);
        assert_eq!(texts("\u{feff}SEP=\t\nt\tx\n"), ["t\tx"]);
        assert_eq!(texts("# c\nsep=,\nt,x\n"), ["t,x"]);
        // not first, or not one character: data
        assert_eq!(texts("t,x\nsep=,\n"), ["t,x", "sep=,"]);
        assert_eq!(texts("sep=;;\nt\n"), ["sep=;;", "t"]);
        assert_eq!(data_lines("sep=;\nt;x\n").next().unwrap().number, 2);
    }

    #[test]
    fn bom_crlf_comments_quotes_and_delimiters() {
        let text = "\u{feff}# log\r\ntime [s];x [m]\r\n\r\n0;\"1,5\"\r\n";
        let lines: Vec<Line> = data_lines(text).collect();
        assert_eq!(lines.len(), 2);
        assert_eq!(lines[0].number, 2);
        assert_eq!(lines[0].text, "time [s];x [m]");
        assert_eq!(lines[1].number, 4);
        let d = detect_delimiter(lines[0].text);
        assert_eq!(d, Delimiter::Semicolon);
        let mut cells = Vec::new();
        split(lines[1].text, d, &mut cells).unwrap();
        assert_eq!(cells, [Cow::Borrowed("0"), Cow::Borrowed("1,5")]);
        assert_eq!(number(&cells[1], d), Some(1.5));
        assert_eq!(number("1,5", Delimiter::Comma), None);
        assert_eq!(detect_delimiter("t x  y"), Delimiter::Whitespace);
        split("  0  1.5\t2 ", Delimiter::Whitespace, &mut cells).unwrap();
        assert_eq!(cells.len(), 3);
        assert_eq!(detect_delimiter("a\tb\tc"), Delimiter::Tab);
        assert!(split("\"open,1", Delimiter::Comma, &mut cells).is_err());
        split("\"a \"\"b\"\"\",2", Delimiter::Comma, &mut cells).unwrap();
        assert_eq!(cells[0], "a \"b\"");
        assert_eq!(number("nan", Delimiter::Comma), None);
        assert_eq!(quote(&"x".repeat(200)).len(), 83);
    }
}
