//! Streamed output of a run: rows are formatted and written on a second thread while the run goes
//! (and on the run's own when that thread is behind), into a temporary file that is renamed to
//! the requested name only when the run succeeds. Memory stays flat (a few chunks of rows in
//! flight) however long the run.

mod destination;
mod other_core;
mod row_text;
mod row_writer;

pub use destination::Destination;
pub use row_text::RowStyle;
pub use row_writer::RowWriter;
