//! The files a command names: read with a size limit and a clear message, characterisation tables, measured logs.

use super::*;

/// Read a file, bounded in size ([`tracksim_core::text_encoding::MAX_FILE_BYTES`]), as text in
/// any encoding the core reads ([`tracksim_core::text_encoding::decode`]; one that is not UTF-8
/// is named on stderr).
pub fn read(path: &str) -> Result<String, UsageError> {
    let meta =
        std::fs::metadata(path).map_err(|e| bad(format!("cannot read {}: {e}", quote(path))))?;
    if meta.is_dir() {
        return Err(bad(format!(
            "cannot read {}: it is a directory",
            quote(path)
        )));
    }
    tracksim_core::text_encoding::check_size(
        meta.len(),
        tracksim_core::text_encoding::MAX_FILE_BYTES,
    )
    .map_err(|e| bad(format!("{}: {e}", quote(path))))?;
    let bytes =
        std::fs::read(path).map_err(|e| bad(format!("cannot read {}: {e}", quote(path))))?;
    let (text, encoding) = tracksim_core::text_encoding::decode(bytes)
        .map_err(|e| bad(format!("{}: {e}", quote(path))))?;
    if let Some(note) = encoding.note() {
        eprintln!("tracksim: note: {}: {note}", quote(path));
    }
    Ok(text)
}

/// Read and parse a characterisation table file.
pub fn read_table(path: &str) -> Result<tracksim_core::controller::CharTable, UsageError> {
    tracksim_core::controller::CharTable::from_csv(&read(path)?)
        .map_err(|e| bad(format!("{}: {e}", quote(path))))
}

/// Read a measured log with the core's reader (the app's reader too).
pub fn read_measured(
    path: &str,
    columns: &ColumnChoice,
) -> Result<tracksim_core::measurement::Measurement, UsageError> {
    tracksim_core::measurement::read(&read(path)?, columns).map_err(|e| {
        let hint = match e {
            tracksim_core::measurement::ReadError::MissingColumns { .. } => {
                " (use --columns t=NAME,x=NAME,y=NAME)"
            }
            _ => "",
        };
        bad(format!("{}: {e}{hint}", quote(path)))
    })
}
