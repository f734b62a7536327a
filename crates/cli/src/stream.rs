//! Streamed output of a run: rows are formatted on a second thread while the run goes, into a
//! temporary file that is renamed to the requested name only when the run succeeds. Memory stays
//! flat (a few chunks of rows in flight) however long the run.

use std::{fs::File, io::Write, path::PathBuf, sync::mpsc, thread};

use tracksim_core::sample::{format_number, NUMBER_BYTES};

/// Rows per chunk handed to the formatter threads (small enough that formatting starts early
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

/// Formatter threads: chunks go to them in turn, and the writer takes their texts in the same
/// turn, so rows stay in order while two cores format.
const FORMATTERS: usize = 2;

/// The writer: chunks of rows (row-major, `columns` values per row) are formatted on
/// [`FORMATTERS`] threads and written in order by one more. `finish` returns the sink or the first
/// write error. Buffers go round (rows back to the producer, texts back to their formatter), so
/// a long run allocates (and the kernel zeroes) a handful of chunks, not one per chunk.
pub struct RowWriter {
    txs: Vec<mpsc::SyncSender<Vec<f64>>>,
    spare_rows: mpsc::Receiver<Vec<f64>>,
    handle: Option<thread::JoinHandle<Result<Box<dyn Write + Send>, String>>>,
    buf: Vec<f64>,
    columns: usize,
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

impl RowWriter {
    /// Start the threads on `sink`, which already holds whatever comes before the rows.
    pub fn start(sink: Box<dyn Write + Send>, columns: usize, style: RowStyle) -> Self {
        let mut txs = Vec::new();
        let mut texts = Vec::new();
        let mut recycles = Vec::new();
        let (spare_tx, spare_rows) = mpsc::sync_channel::<Vec<f64>>(2 * FORMATTERS + 2);
        for k in 0..FORMATTERS {
            let (tx, rx) = mpsc::sync_channel::<Vec<f64>>(2);
            let (ttx, trx) = mpsc::sync_channel::<Vec<u8>>(2);
            let (recycle_tx, recycle_rx) = mpsc::sync_channel::<Vec<u8>>(4);
            txs.push(tx);
            texts.push(trx);
            recycles.push(recycle_tx);
            let spare_tx = spare_tx.clone();
            thread::spawn(move || {
                let mut first = k == 0;
                for mut chunk in rx {
                    let mut text = recycle_rx
                        .try_recv()
                        .unwrap_or_else(|_| Vec::with_capacity(chunk.len() * 20));
                    text.clear();
                    format_chunk(&chunk, columns, style, first, &mut text);
                    first = false;
                    chunk.clear();
                    let _ = spare_tx.try_send(chunk);
                    if ttx.send(text).is_err() {
                        break;
                    }
                }
            });
        }
        let handle = thread::spawn(move || {
            // chunks are large already: write them straight through (a BufWriter would copy)
            let mut w = sink;
            'rows: loop {
                for (rx, recycle) in texts.iter().zip(&recycles) {
                    let Ok(text) = rx.recv() else {
                        break 'rows;
                    };
                    w.write_all(&text)
                        .map_err(|e| format!("cannot write: {e}"))?;
                    let _ = recycle.try_send(text);
                }
            }
            w.flush().map_err(|e| format!("cannot write: {e}"))?;
            Ok(w)
        });
        Self {
            txs,
            spare_rows,
            handle: Some(handle),
            buf: Vec::with_capacity(CHUNK_ROWS * columns),
            columns,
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
        let fresh = self
            .spare_rows
            .try_recv()
            .unwrap_or_else(|_| Vec::with_capacity(CHUNK_ROWS * self.columns));
        let chunk = std::mem::replace(&mut self.buf, fresh);
        let k = self.sent % FORMATTERS;
        self.sent += 1;
        if self.txs.is_empty() || self.txs[k].send(chunk).is_err() {
            return Err(self.stopped());
        }
        Ok(())
    }

    fn stopped(&mut self) -> String {
        self.txs.clear();
        match self.handle.take().map(|h| h.join()) {
            Some(Ok(Err(e))) => e,
            _ => "the writer stopped".into(),
        }
    }

    /// Write what is queued, stop the threads and hand back the sink for what follows the rows.
    pub fn finish(mut self) -> Result<Box<dyn Write + Send>, String> {
        self.flush_chunk()?;
        self.txs.clear();
        match self.handle.take().map(|h| h.join()) {
            Some(Ok(r)) => r,
            _ => Err("the writer thread failed".into()),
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
