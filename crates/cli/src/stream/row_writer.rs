//! The writer: rows collected in chunks, formatted and written in order by a second thread, the
//! producer formatting a chunk itself whenever that thread is behind.

use std::{
    io::Write,
    sync::{mpsc, Arc, Mutex},
    thread,
};

use tracksim_core::sample::NUMBER_BYTES;

use super::{
    other_core::spawn_elsewhere,
    row_text::{format_chunk, RowStyle},
};

/// Rows per chunk handed to the writer thread (small enough that formatting starts early
/// and the pipeline stays full on a short run).
const CHUNK_ROWS: usize = 256;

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
