//! Streamed output of a run: rows are formatted and written on a second thread while the run goes
//! (and on the run's own when that thread is behind), into a
//! temporary file that is renamed to the requested name only when the run succeeds. Memory stays
//! flat (a few chunks of rows in flight) however long the run.

use std::{
    fs::File,
    io::Write,
    path::PathBuf,
    sync::{mpsc, Arc, Mutex},
    thread,
};

use tracksim_core::sample::{format_number, NUMBER_BYTES};

/// Rows per chunk handed to the writer thread (small enough that formatting starts early
/// and the pipeline stays full on a short run).
const CHUNK_ROWS: usize = 256;

/// How rows are written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RowStyle {
    /// `a,b,c\n`
    Csv,
    /// `[a,b,c]` separated by `,\n` (inside a JSON array).
    Json,
}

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
pub fn short(s: &str) -> String {
    if s.chars().count() <= 80 {
        s.to_string()
    } else {
        let head: String = s.chars().take(77).collect();
        format!("{head}...")
    }
}

/// One chunk for the writer thread, in order: rows it formats itself, or a text the producer
/// formatted while the writer was busy.
enum Job {
    Rows { rows: Vec<f64>, first: bool },
    Text(Vec<u8>),
}

/// Spare buffers shared by the producer and the writer (rows back to the producer, texts to
/// whoever formats next), so a long run allocates, and the kernel zeroes, a handful of chunks.
#[derive(Default)]
struct Spares {
    rows: Vec<Vec<f64>>,
    texts: Vec<Vec<u8>>,
}

/// Chunks queued for the writer at most (memory stays flat: a few chunks in flight). When the
/// queue is full the producer formats the next chunk itself instead of waiting.
const QUEUE: usize = 2;

/// The writer: rows (row-major, `columns` values per row) are collected in chunks, formatted and
/// written in order by one more thread. When that thread is still busy with earlier chunks, the
/// producer formats the next chunk itself and hands over its text, so the two cores share the
/// formatting (most of the work) whatever the run costs, with two threads and few wake-ups (with
/// more threads than cores the scheduler kept the producer and a formatter on one core).
/// `finish` returns the sink or the first write error.
pub struct RowWriter {
    tx: Option<mpsc::SyncSender<Job>>,
    spares: Arc<Mutex<Spares>>,
    handle: Option<thread::JoinHandle<Result<Box<dyn Write + Send>, String>>>,
    buf: Vec<f64>,
    columns: usize,
    style: RowStyle,
    sent: usize,
    /// Rows handed over so far.
    pub rows: u64,
}

fn format_chunk(chunk: &[f64], columns: usize, style: RowStyle, first: bool, text: &mut Vec<u8>) {
    let mut cache = ColumnCache::new(columns);
    for (r, row) in chunk.chunks_exact(columns).enumerate() {
        let (open, sep, close): (&[u8], u8, &[u8]) = match style {
            RowStyle::Csv => (b"", b',', b"\n"),
            RowStyle::Json if first && r == 0 => (b"\n    [", b',', b"]"),
            RowStyle::Json => (b",\n    [", b',', b"]"),
        };
        text.extend_from_slice(open);
        for (k, v) in row.iter().enumerate() {
            if k > 0 {
                text.push(sep);
            }
            cache.push(text, k, *v);
        }
        text.extend_from_slice(close);
    }
}

/// A spare text buffer, or a new one for a chunk of `values` numbers.
fn spare_text(spares: &Mutex<Spares>, values: usize) -> Vec<u8> {
    let spare = spares.lock().ok().and_then(|mut s| s.texts.pop());
    spare.unwrap_or_else(|| Vec::with_capacity(values * 20))
}

impl RowWriter {
    /// Start the writer thread on `sink`, which already holds whatever comes before the rows.
    pub fn start(sink: Box<dyn Write + Send>, columns: usize, style: RowStyle) -> Self {
        let (tx, rx) = mpsc::sync_channel::<Job>(QUEUE);
        let spares = Arc::new(Mutex::new(Spares::default()));
        let handle = {
            let spares = spares.clone();
            let elsewhere = other_cores();
            thread::spawn(move || {
                elsewhere.apply();
                // chunks are large already: write them straight through (a BufWriter would copy)
                let mut w = sink;
                for job in rx {
                    let mut text = match job {
                        Job::Text(t) => t,
                        Job::Rows { mut rows, first } => {
                            let mut t = spare_text(&spares, rows.len());
                            format_chunk(&rows, columns, style, first, &mut t);
                            rows.clear();
                            if let Ok(mut s) = spares.lock() {
                                s.rows.push(rows);
                            }
                            t
                        }
                    };
                    w.write_all(&text)
                        .map_err(|e| format!("cannot write: {e}"))?;
                    text.clear();
                    if let Ok(mut s) = spares.lock() {
                        s.texts.push(text);
                    }
                }
                w.flush().map_err(|e| format!("cannot write: {e}"))?;
                Ok(w)
            })
        };
        Self {
            tx: Some(tx),
            spares,
            handle: Some(handle),
            buf: Vec::with_capacity(CHUNK_ROWS * columns),
            columns,
            style,
            sent: 0,
            rows: 0,
        }
    }

    /// Queue one row; an error if the writer has stopped (a write failed).
    pub fn push(&mut self, row: &[f64]) -> Result<(), String> {
        debug_assert_eq!(row.len(), self.columns);
        self.buf.extend_from_slice(row);
        self.rows += 1;
        if self.buf.len() >= CHUNK_ROWS * self.columns {
            self.flush_chunk()?;
        }
        Ok(())
    }

    fn flush_chunk(&mut self) -> Result<(), String> {
        if self.buf.is_empty() {
            return Ok(());
        }
        let first = self.sent == 0;
        self.sent += 1;
        let rows = std::mem::take(&mut self.buf);
        let Some(tx) = &self.tx else {
            return Err(self.stopped());
        };
        let sent = match tx.try_send(Job::Rows { rows, first }) {
            Ok(()) => {
                let spare = self.spares.lock().ok().and_then(|mut s| s.rows.pop());
                self.buf = spare.unwrap_or_else(|| Vec::with_capacity(CHUNK_ROWS * self.columns));
                Ok(())
            }
            // the writer is behind (its queue full): format the chunk here instead of waiting,
            // and keep its buffer for the next one
            Err(mpsc::TrySendError::Full(Job::Rows { mut rows, first })) => {
                let mut text = spare_text(&self.spares, CHUNK_ROWS * self.columns);
                format_chunk(&rows, self.columns, self.style, first, &mut text);
                rows.clear();
                self.buf = rows;
                tx.send(Job::Text(text)).map_err(|_| ())
            }
            Err(_) => Err(()),
        };
        sent.map_err(|()| self.stopped())
    }

    fn stopped(&mut self) -> String {
        self.tx = None;
        match self.handle.take().map(|h| h.join()) {
            Some(Ok(Err(e))) => e,
            _ => "the writer stopped".into(),
        }
    }

    /// Write what is queued, stop the thread and hand back the sink for what follows the rows.
    pub fn finish(mut self) -> Result<Box<dyn Write + Send>, String> {
        self.flush_chunk()?;
        self.tx = None;
        match self.handle.take().map(|h| h.join()) {
            Some(Ok(r)) => r,
            _ => Err("the writer thread failed".into()),
        }
    }
}

/// The cores other than the calling thread's (Linux, two or more cores allowed): the writer
/// thread runs there. Without it the scheduler woke the writer on the producer's core and left
/// it there for the whole run (both threads on one core, the other idle: measured with `perf
/// sched` on the 2-core VM), so formatting did not overlap the run.
struct OtherCores(#[cfg(target_os = "linux")] Option<rustix::thread::CpuSet>);

fn other_cores() -> OtherCores {
    #[cfg(target_os = "linux")]
    {
        use rustix::thread::{sched_getaffinity, sched_getcpu};
        let set = sched_getaffinity(None).ok().and_then(|mut set| {
            (set.count() >= 2).then(|| {
                set.unset(sched_getcpu());
                set
            })
        });
        OtherCores(set)
    }
    #[cfg(not(target_os = "linux"))]
    OtherCores()
}

impl OtherCores {
    /// Restrict the calling thread to those cores (nothing elsewhere, or if refused).
    fn apply(&self) {
        #[cfg(target_os = "linux")]
        if let Some(set) = &self.0 {
            let _ = rustix::thread::sched_setaffinity(None, set);
        }
    }
}

/// The text of each column's last value: a value equal to the one above it (constant sprocket
/// speeds, resistances, a steady turn's forces) is copied instead of formatted again. Texts are
/// copied as whole fixed-size arrays and the output cut back to length, which compiles to a few
/// register moves instead of a `memmove` call per number.
struct ColumnCache {
    last: Vec<(u64, usize, [u8; NUMBER_BYTES])>,
}

impl ColumnCache {
    fn new(columns: usize) -> Self {
        Self {
            last: vec![(u64::MAX, 0, [0; NUMBER_BYTES]); columns],
        }
    }

    fn push(&mut self, out: &mut Vec<u8>, column: usize, v: f64) {
        let (bits, len, text) = &mut self.last[column];
        let v = v + 0.0;
        if *bits != v.to_bits() {
            *bits = v.to_bits();
            *len = format_number(v, text);
        }
        let start = out.len();
        out.extend_from_slice(text);
        out.truncate(start + *len);
    }
}
