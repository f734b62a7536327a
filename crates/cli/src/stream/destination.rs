//! Where a run's output goes: standard output, a device written as it is, or a file written
//! under a temporary name and renamed when the run succeeds.

use std::{fs::File, io::Write, path::PathBuf};

/// Where the output goes: standard output, or a file written under a temporary name.
pub struct Destination {
    /// The requested path (None: standard output).
    target: Option<PathBuf>,
    /// The temporary path being written.
    partial: Option<PathBuf>,
}

impl Destination {
    /// Open the destination before any work: an unwritable `--out` is refused here.
    pub fn open(out: &Option<String>) -> Result<(Self, Box<dyn Write + Send>), String> {
        match out {
            None => Ok((
                Self {
                    target: None,
                    partial: None,
                },
                Box::new(std::io::stdout()),
            )),
            Some(p) => {
                let target = PathBuf::from(p);
                if target.is_dir() {
                    return Err(format!("--out {}: is a directory", short(p)));
                }
                // a device, pipe or socket (`/dev/null`, `/dev/stdout`, a FIFO) is written as it
                // is: renaming a temporary file over it would replace it with a plain file
                if let Ok(meta) = std::fs::metadata(&target) {
                    if !meta.is_file() {
                        let f = std::fs::OpenOptions::new()
                            .write(true)
                            .open(&target)
                            .map_err(|e| format!("--out {}: cannot write there: {e}", short(p)))?;
                        return Ok((
                            Self {
                                target: None,
                                partial: None,
                            },
                            Box::new(f),
                        ));
                    }
                }
                let mut name = target.file_name().unwrap_or_default().to_os_string();
                name.push(".partial");
                let partial = target.with_file_name(name);
                let f = File::create(&partial)
                    .map_err(|e| format!("--out {}: cannot write there: {e}", short(p)))?;
                Ok((
                    Self {
                        target: Some(target),
                        partial: Some(partial),
                    },
                    Box::new(f),
                ))
            }
        }
    }

    /// The run succeeded: give the file its name.
    pub fn commit(&self) -> Result<(), String> {
        if let (Some(t), Some(p)) = (&self.target, &self.partial) {
            std::fs::rename(p, t)
                .map_err(|e| format!("cannot rename {} to {}: {e}", p.display(), t.display()))?;
        }
        Ok(())
    }

    /// The run failed after `rows` rows: say what was written, and where.
    pub fn abandon(&self, rows: u64) -> String {
        match &self.partial {
            Some(p) if rows > 0 => format!(
                "the {rows} rows computed before it stopped are in {} (incomplete); no {} was written",
                p.display(),
                self.target.as_ref().map(|t| t.display().to_string()).unwrap_or_default()
            ),
            Some(p) => {
                let _ = std::fs::remove_file(p);
                "nothing was written".into()
            }
            None => format!("{rows} rows were written to standard output before it stopped"),
        }
    }
}

/// A quoted input of at most 80 characters.
fn short(s: &str) -> String {
    if s.chars().count() <= 80 {
        s.to_string()
    } else {
        let head: String = s.chars().take(77).collect();
        format!("{head}...")
    }
}
