//! The share link: the settings as JSON in the URL fragment (`#s=` + base64url), so opening the
//! link restores the exact run.

use crate::settings::Settings;

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";

/// Base64url without padding.
pub fn base64url_encode(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len() * 4 / 3 + 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..=chunk.len() {
            out.push(ALPHABET[((n >> (18 - 6 * k)) & 63) as usize] as char);
        }
    }
    out
}

/// Decode base64url without padding; `None` on a bad character or length.
pub fn base64url_decode(text: &str) -> Option<Vec<u8>> {
    let mut vals = Vec::with_capacity(text.len());
    for c in text.bytes() {
        vals.push(ALPHABET.iter().position(|&a| a == c)? as u32);
    }
    if vals.len() % 4 == 1 {
        return None;
    }
    let mut out = Vec::with_capacity(vals.len() * 3 / 4);
    for chunk in vals.chunks(4) {
        let mut n = 0u32;
        for (k, v) in chunk.iter().enumerate() {
            n |= v << (18 - 6 * k);
        }
        for k in 0..chunk.len() - 1 {
            out.push((n >> (16 - 8 * k)) as u8);
        }
    }
    Some(out)
}

/// The fragment (without `#`) for these settings.
pub fn fragment(settings: &Settings) -> String {
    let json = serde_json::to_string(settings).unwrap_or_default();
    format!("s={}", base64url_encode(json.as_bytes()))
}

/// Settings from a fragment (with or without `#`); an error says what is wrong.
pub fn parse_fragment(fragment: &str) -> Result<Settings, String> {
    let f = fragment.trim_start_matches('#');
    let data = f
        .split('&')
        .find_map(|kv| kv.strip_prefix("s="))
        .ok_or("the link has no `s=` settings")?;
    let bytes = base64url_decode(data).ok_or("the link's settings are not valid base64url")?;
    let text = String::from_utf8(bytes).map_err(|_| "the link's settings are not UTF-8 text")?;
    let s: Settings = serde_json::from_str(&text)
        .map_err(|e| format!("the link's settings do not parse: {e}"))?;
    s.validate()
        .map_err(|e| format!("the link's settings are invalid: {e}"))?;
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_round_trips() {
        for n in 0..40 {
            let bytes: Vec<u8> = (0..n).map(|k| (k * 37 + 11) as u8).collect();
            assert_eq!(base64url_decode(&base64url_encode(&bytes)).unwrap(), bytes);
        }
        assert_eq!(base64url_encode(b"Man"), "TWFu");
        assert!(base64url_decode("a").is_none() && base64url_decode("a*").is_none());
    }

    #[test]
    fn settings_round_trip_through_the_fragment() {
        let mut s = Settings::default();
        s.set("mu_y", 0.42).unwrap();
        let back = parse_fragment(&format!("#{}", fragment(&s))).unwrap();
        assert_eq!(back, s);
        assert!(parse_fragment("#x=1").is_err());
    }
}
