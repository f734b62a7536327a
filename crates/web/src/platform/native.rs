//! The desktop side of [`super`]: rfd's blocking dialogs, the file system, `Instant`.

use super::{check_size, text_of, FileKind, Inbox, Incoming};

/// The size of the file at `path` (none where it cannot be known: reading it says why).
fn size_of(path: &std::path::Path) -> Option<u64> {
    std::fs::metadata(path).ok().map(|m| m.len())
}

pub fn open_file(kind: FileKind, name: &str, exts: &[&str], inbox: &Inbox, ctx: &egui::Context) {
    if let Some(path) = rfd::FileDialog::new().add_filter(name, exts).pick_file() {
        let text = check_size(size_of(&path))
            .and_then(|()| {
                std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))
            })
            .and_then(text_of);
        inbox.borrow_mut().push(Incoming {
            kind,
            name: path
                .file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
            text,
        });
        ctx.request_repaint();
    }
}

pub fn save_file(file_name: &str, text: &str) -> Result<String, String> {
    match rfd::FileDialog::new().set_file_name(file_name).save_file() {
        Some(path) => std::fs::write(&path, text)
            .map(|()| format!("saved {}", path.display()))
            .map_err(|e| format!("cannot write {}: {e}", path.display())),
        None => Ok(String::new()),
    }
}

pub fn url_fragment() -> Option<String> {
    None
}

pub fn share_link(fragment: &str) -> String {
    format!("#{fragment}")
}

pub fn read_dropped(
    file: egui::DroppedFileHandle,
    kind: FileKind,
    name: String,
    inbox: &Inbox,
    ctx: &egui::Context,
) {
    let text = check_size(size_of(file.path()))
        .and_then(|()| file.bytes())
        .and_then(text_of);
    inbox.borrow_mut().push(Incoming { kind, name, text });
    ctx.request_repaint();
}

/// No gamepads natively (the desktop build has no gamepad library).
pub fn gamepad_axes() -> Option<Vec<f64>> {
    None
}

pub fn is_fullscreen(ctx: &egui::Context) -> bool {
    ctx.input(|i| i.viewport().fullscreen.unwrap_or(false))
}

pub fn set_fullscreen(ctx: &egui::Context, on: bool) -> Result<(), String> {
    ctx.send_viewport_cmd(egui::ViewportCommand::Fullscreen(on));
    Ok(())
}

pub fn now_ms() -> f64 {
    use std::sync::OnceLock;
    static START: OnceLock<std::time::Instant> = OnceLock::new();
    START
        .get_or_init(std::time::Instant::now)
        .elapsed()
        .as_secs_f64()
        * 1e3
}

/// A desktop window is never driven by browser automation.
pub fn automated() -> bool {
    false
}
