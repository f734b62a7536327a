//! What went wrong, by kind, in the model's and the user's terms (the views render it; the page's
//! hook passes its text on).

/// An error of a session operation. Its text names what and where (the key and its valid
/// range, the file and the line); it never names a CLI flag.
#[derive(Clone, Debug, PartialEq)]
pub enum SessionError {
    /// A parameter or input value refused.
    Param(String),
    /// A file that could not be read or used.
    File(String),
    /// A run, table or study that failed in the core.
    Run(String),
    /// Something asked of what is not there (no run yet, no such region).
    Missing(&'static str),
}

impl SessionError {
    /// What kind of error it is, for the view's label: `parameter`, `file`, `run` or `missing`.
    pub fn kind(&self) -> &'static str {
        match self {
            SessionError::Param(_) => "parameter",
            SessionError::File(_) => "file",
            SessionError::Run(_) => "run",
            SessionError::Missing(_) => "missing",
        }
    }

    /// The message.
    pub fn message(&self) -> &str {
        match self {
            SessionError::Param(m) | SessionError::File(m) | SessionError::Run(m) => m,
            SessionError::Missing(m) => m,
        }
    }

    /// The same error with its message led by the file `name` it came from (unless it already
    /// names it); what concerned the file's content becomes a file error.
    pub fn in_file(self, name: &str) -> SessionError {
        if self.message().starts_with(name) {
            return self;
        }
        let m = format!("{name}: {}", self.message());
        match self {
            SessionError::Param(_) => SessionError::Param(m),
            SessionError::Run(_) => SessionError::Run(m),
            SessionError::File(_) | SessionError::Missing(_) => SessionError::File(m),
        }
    }

    /// Whether the message contains `s` (for tests and the hook's callers).
    pub fn contains(&self, s: &str) -> bool {
        self.message().contains(s)
    }
}

impl core::fmt::Display for SessionError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.message())
    }
}

impl std::error::Error for SessionError {}

impl super::Session {
    /// Keep `e` as the error on screen and return it: the one place a failed operation records
    /// what went wrong.
    pub(crate) fn fail<T>(&mut self, e: SessionError) -> Result<T, SessionError> {
        self.report(e.clone());
        Err(e)
    }

    /// `r`, with its error (if any) kept as the error on screen.
    pub(crate) fn recorded<T>(&mut self, r: Result<T, SessionError>) -> Result<T, SessionError> {
        match r {
            Ok(v) => Ok(v),
            Err(e) => self.fail(e),
        }
    }
}
