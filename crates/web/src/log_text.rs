//! A log's text as the app gets it: borrowed from the caller (a file just opened) or already
//! shared (the column picker's, an overlay's or a segmented log's copy). What keeps the text
//! shares a shared one and copies a borrowed one once, so choosing columns again or splitting a
//! log by another column never copies its text.

use std::sync::Arc;

/// A log's text, borrowed or shared.
#[derive(Clone, Copy, Debug)]
pub enum LogText<'a> {
    /// Text the caller owns (copied once where it is kept).
    Borrowed(&'a str),
    /// Text already shared (kept by sharing, never copied).
    Shared(&'a Arc<str>),
}

impl<'a> LogText<'a> {
    /// The text.
    pub fn as_str(self) -> &'a str {
        match self {
            Self::Borrowed(s) => s,
            Self::Shared(s) => s,
        }
    }

    /// The text to keep: the shared one itself, or a copy of a borrowed one.
    pub fn share(self) -> Arc<str> {
        match self {
            Self::Borrowed(s) => s.into(),
            Self::Shared(s) => Arc::clone(s),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shared_text_is_kept_by_sharing_and_a_borrowed_one_by_a_copy() {
        let shared: Arc<str> = "t,x,y\n0,0,0\n".into();
        let kept = LogText::Shared(&shared).share();
        assert!(Arc::ptr_eq(&kept, &shared));
        let text = String::from("t,x,y\n0,0,0\n");
        let copied = LogText::Borrowed(text.as_str()).share();
        assert_eq!(&*copied, text.as_str());
        assert_eq!(LogText::Shared(&shared).as_str(), text.as_str());
    }
}
