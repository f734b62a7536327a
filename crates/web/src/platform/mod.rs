//! The few things that differ between the desktop and the browser: opening and saving files, the
//! page's URL fragment and the clock. Everything else in the app is platform-free; each function
//! here is implemented by `native.rs` or `web.rs`.

use std::{cell::RefCell, rc::Rc};

#[cfg(not(target_arch = "wasm32"))]
mod native;
#[cfg(not(target_arch = "wasm32"))]
use native as imp;
#[cfg(target_arch = "wasm32")]
mod web;
#[cfg(target_arch = "wasm32")]
use web as imp;

/// What a file dialog is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    /// A measured run, slip table or input schedule (CSV).
    Measured,
    /// A parameters file (JSON).
    Params,
}

/// A file that arrived (dialog, drop) and waits for the next frame.
#[derive(Clone, Debug)]
pub struct Incoming {
    /// What it is for.
    pub kind: FileKind,
    /// Its name.
    pub name: String,
    /// Its text and how it was read (the note for text that was not UTF-8,
    /// [`tracksim_core::text_encoding::Encoding::note`]), or why it could not be read.
    pub text: Result<(String, Option<&'static str>), String>,
}

/// Files waiting for the app (filled by async dialogs on the web).
pub type Inbox = Rc<RefCell<Vec<Incoming>>>;

fn filter(kind: FileKind) -> (&'static str, &'static [&'static str]) {
    match kind {
        // the text tables loggers write: spreadsheets (.csv, .txt, .tsv) and plain loggers (.dat, .log)
        FileKind::Measured => ("Measured run (CSV)", &["csv", "txt", "tsv", "dat", "log"]),
        FileKind::Params => ("tracksim parameters (JSON)", &["json"]),
    }
}

/// Open a file dialog; the file arrives in `inbox` and a repaint of `ctx` is requested.
pub fn open_file(kind: FileKind, inbox: &Inbox, ctx: &egui::Context) {
    let (name, exts) = filter(kind);
    imp::open_file(kind, name, exts, inbox, ctx);
}

/// Save `text` under a suggested file name (a save dialog natively, a download on the web).
/// Returns a message for the status line.
pub fn save_file(file_name: &str, text: &str) -> Result<String, String> {
    imp::save_file(file_name, text)
}

/// The page's URL fragment (web), if any.
pub fn url_fragment() -> Option<String> {
    imp::url_fragment()
}

/// The share link for a fragment: the page's address with it (web), or the fragment alone.
pub fn share_link(fragment: &str) -> String {
    imp::share_link(fragment)
}

fn kind_of(name: &str) -> FileKind {
    if name.ends_with(".json") {
        FileKind::Params
    } else {
        FileKind::Measured
    }
}

/// Read a file dropped on the window or page into `inbox` (a `.json` file is a parameters file,
/// anything else a CSV for the session to sort out), then request a repaint of `ctx`.
pub fn read_dropped(file: egui::DroppedFileHandle, inbox: &Inbox, ctx: &egui::Context) {
    let name = file.path().file_name().map_or_else(
        || "dropped file".into(),
        |n| n.to_string_lossy().into_owned(),
    );
    let kind = kind_of(&name);
    imp::read_dropped(file, kind, name, inbox, ctx);
}

/// The sticks of the first connected gamepad (the browser's Gamepad API; none natively), as
/// `(throttle, steering)` in `[-1, 1]`: the left stick's vertical axis (up positive) and the right
/// stick's horizontal axis (an RC transmitter's mode 2), or the left stick's horizontal axis on a
/// pad with two axes only.
pub fn gamepad() -> Option<(f64, f64)> {
    imp::gamepad_axes().map(|axes| sticks_of(&axes))
}

/// `(throttle, steering)` from a gamepad's axes in the standard mapping.
fn sticks_of(axes: &[f64]) -> (f64, f64) {
    let at = |k: usize| {
        axes.get(k)
            .copied()
            .filter(|v| v.is_finite())
            .unwrap_or(0.0)
    };
    let steering = if axes.len() >= 4 { at(2) } else { at(0) };
    ((-at(1)).clamp(-1.0, 1.0), steering.clamp(-1.0, 1.0))
}

/// The page is driven by browser automation (a test), which does not need the first visit's tour.
pub fn automated() -> bool {
    imp::automated()
}

/// Whether the page (web) or the window (desktop) fills the screen.
pub fn is_fullscreen(ctx: &egui::Context) -> bool {
    imp::is_fullscreen(ctx)
}

/// Fill the screen or leave it (for a projector: the browser's own bars go too). On the web
/// the browser allows it only from a click or a key, and says so where it refuses.
pub fn set_fullscreen(ctx: &egui::Context, on: bool) -> Result<(), String> {
    imp::set_fullscreen(ctx, on)
}

/// A monotonic clock in milliseconds (for the recompute and frame timings shown to the user).
pub fn now_ms() -> f64 {
    imp::now_ms()
}

/// The one line the page shows when the app cannot start, from eframe's error: where the browser
/// gave no WebGL2 (or WebGPU) canvas, what to do about it, with the browser's own reason; else the
/// error itself (at most 300 characters).
pub fn start_failure(error: &str) -> String {
    // eframe's error is a debug string; the browser's reason sits in its `message: "..."`
    let reason = error
        .split_once("message: \\\"")
        .or_else(|| error.split_once("message: \""))
        .map_or(error, |(_, rest)| {
            rest.split(['\\', '"']).next().unwrap_or(rest)
        });
    let reason: String = reason.chars().take(300).collect();
    let lower = error.to_ascii_lowercase();
    if ["webgl", "getcontext", "surface", "adapter"]
        .iter()
        .any(|w| lower.contains(w))
    {
        format!(
            "tracksim could not start: this browser gave it no WebGL2 canvas to draw on \
             ({reason}). Turn on WebGL or hardware acceleration in the browser's settings, or \
             open the page in another browser."
        )
    } else {
        format!("tracksim could not start: {reason}. The developer console has the details.")
    }
}

/// Refuse a file of `size_bytes` over the size a reader takes before it is read
/// ([`tracksim_core::text_encoding::MAX_FILE_BYTES`]: 256 MiB in the browser, whose memory is
/// 32-bit, 1 GiB natively; a size not known lets it be read).
fn check_size(size_bytes: Option<u64>) -> Result<(), String> {
    size_bytes.map_or(Ok(()), |size| {
        use tracksim_core::text_encoding as text;
        text::check_size(size, text::MAX_FILE_BYTES).map_err(|e| e.to_string())
    })
}

/// The text of dropped or chosen bytes in any encoding the core reads
/// ([`tracksim_core::text_encoding::decode`]) with the note for one that is not UTF-8, or why
/// there is none.
fn text_of(bytes: Vec<u8>) -> Result<(String, Option<&'static str>), String> {
    tracksim_core::text_encoding::decode(bytes)
        .map(|(text, encoding)| (text, encoding.note()))
        .map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_failed_start_says_why_in_one_line() {
        // eframe's error when the browser gives no WebGL2 context (headless Firefox, WebGL off)
        let e = r#"JsValue("failed to create wgpu surface: Failed to create surface for any enabled backend: {Gl: InstanceError { message: \"canvas.getContext() returned null; webgl2 not available or canvas already in use\", source: None }}")"#;
        let m = super::start_failure(e);
        assert!(
            m.contains("no WebGL2 canvas")
                && m.contains("(canvas.getContext() returned null; webgl2 not available")
                && m.contains("another browser")
                && !m.contains('\n'),
            "{m}"
        );
        let m = super::start_failure("out of memory");
        assert_eq!(
            m,
            "tracksim could not start: out of memory. The developer console has the details."
        );
        assert!(super::start_failure(&"x".repeat(5000)).len() < 400);
    }

    #[test]
    fn gamepad_axes_map_to_throttle_and_steering() {
        // standard mapping: left stick up is axis 1 = -1, right stick right is axis 2 = +1
        assert_eq!(super::sticks_of(&[0.0, -1.0, 0.5, 0.0]), (1.0, 0.5));
        // two axes only: steering on the same stick
        assert_eq!(super::sticks_of(&[-0.3, 0.2]), (-0.2, -0.3));
        assert_eq!(super::sticks_of(&[f64::NAN]), (0.0, 0.0));
        assert_eq!(super::sticks_of(&[]), (0.0, 0.0));
    }
}
