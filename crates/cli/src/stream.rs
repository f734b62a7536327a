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

use tracksim_core::sample::{copy_number, with_number, NUMBER_BYTES};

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

/// Append the rows of `chunk` (`columns` values each) to `text` in `style`, numbers as
/// [`tracksim_core::sample::push_number`] writes them (`first`: the chunk holds the run's first row).
fn format_chunk(chunk: &[f64], columns: usize, style: RowStyle, first: bool, text: &mut Vec<u8>) {
    let mut cache = ColumnCache::new(columns);
    // room for the longest row, so numbers are written into the text in place: a number and its
    // separator take at most NUMBER_BYTES + 1 bytes, a row's opening and closing at most 8
    let row_most = columns * (NUMBER_BYTES + 1) + 8;
    let mut end = text.len();
    text.resize(end + chunk.len() / columns.max(1) * row_most, 0);
    for (r, row) in chunk.chunks_exact(columns).enumerate() {
        let (open, sep, close): (&[u8], u8, &[u8]) = match style {
            RowStyle::Csv => (b"", b',', b"\n"),
            RowStyle::Json if first && r == 0 => (b"\n    [", b',', b"]"),
            RowStyle::Json => (b",\n    [", b',', b"]"),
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
            slot[n] = sep;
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

/// A spare text buffer, or a new one for a chunk of `values` numbers.
fn spare_text(spares: &Mutex<Spares>, values: usize) -> Vec<u8> {
    let spare = spares.lock().ok().and_then(|mut s| s.texts.pop());
    // (what `format_chunk` reserves: a number, its separator and a row's ends)
    spare.unwrap_or_else(|| Vec::with_capacity(values * (NUMBER_BYTES + 2)))
}

impl RowWriter {
    /// Start the writer thread on `sink`, which already holds whatever comes before the rows.
    pub fn start(sink: Box<dyn Write + Send>, columns: usize, style: RowStyle) -> Self {
        let (tx, rx) = mpsc::sync_channel::<Job>(QUEUE);
        let spares = Arc::new(Mutex::new(Spares::default()));
        let handle = {
            let spares = spares.clone();
            spawn_elsewhere(move || {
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
        self.push_parts(row, &[])
    }

    /// Queue one row given as its leading values and the rest (a sample's columns and its drive's
    /// extra columns: copied once, into the chunk).
    pub fn push_parts(&mut self, head: &[f64], tail: &[f64]) -> Result<(), String> {
        debug_assert_eq!(head.len() + tail.len(), self.columns);
        self.buf.extend_from_slice(head);
        self.buf.extend_from_slice(tail);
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

/// Start `f` on a thread that runs on the cores other than the calling thread's (Linux, two or
/// more cores allowed; a plain thread elsewhere, or if the affinity calls are refused). A new
/// thread is queued on its parent's core and waits there until the parent blocks (0.65 ms,
/// measured with `perf sched` on the 2-core VM: the producer formatted alone until then); a
/// thread that sets its own affinity only does so once it runs, and left alone it ran beside the
/// producer on one core for the whole run. So the thread inherits the other cores' mask at its
/// creation: the caller takes that mask for the moment of the spawn, then its own core back.
fn spawn_elsewhere<T: Send + 'static>(
    f: impl FnOnce() -> T + Send + 'static,
) -> thread::JoinHandle<T> {
    #[cfg(target_os = "linux")]
    {
        use rustix::thread::{sched_getaffinity, sched_getcpu, sched_setaffinity, CpuSet};
        if let Ok(own) = sched_getaffinity(None) {
            let here = sched_getcpu();
            let mut others = own;
            others.unset(here);
            if own.count() >= 2 && sched_setaffinity(None, &others).is_ok() {
                let handle = thread::spawn(f);
                // back to this core first (with the whole mask at once the caller would stay
                // beside the new thread), then the whole mask again
                let mut this_core = CpuSet::new();
                this_core.set(here);
                let _ = sched_setaffinity(None, &this_core);
                let _ = sched_setaffinity(None, &own);
                return handle;
            }
        }
    }
    thread::spawn(f)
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
        let mut state = seed;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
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
