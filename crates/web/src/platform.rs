//! The few things that differ between the desktop and the browser: opening and saving files, and
//! the page's URL fragment. Everything else in the app is platform-free.

use std::{cell::RefCell, rc::Rc};

/// What a file dialog is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    /// A measured run (CSV).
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
    /// Its text, or why it could not be read.
    pub text: Result<String, String>,
}

/// Files waiting for the app (filled by async dialogs on the web).
pub type Inbox = Rc<RefCell<Vec<Incoming>>>;

fn filter(kind: FileKind) -> (&'static str, &'static [&'static str]) {
    match kind {
        FileKind::Measured => ("Measured run (CSV)", &["csv", "txt", "tsv"]),
        FileKind::Params => ("tracksim parameters (JSON)", &["json"]),
    }
}

/// Open a file dialog; the file arrives in `inbox` and a repaint of `ctx` is requested.
pub fn open_file(kind: FileKind, inbox: &Inbox, ctx: &egui::Context) {
    let (name, exts) = filter(kind);
    #[cfg(not(target_arch = "wasm32"))]
    {
        if let Some(path) = rfd::FileDialog::new().add_filter(name, exts).pick_file() {
            let text = std::fs::read_to_string(&path)
                .map_err(|e| format!("cannot read {}: {e}", path.display()));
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
    #[cfg(target_arch = "wasm32")]
    {
        let (inbox, ctx) = (inbox.clone(), ctx.clone());
        wasm_bindgen_futures::spawn_local(async move {
            if let Some(file) = rfd::AsyncFileDialog::new()
                .add_filter(name, exts)
                .pick_file()
                .await
            {
                let bytes = file.read().await;
                let text =
                    String::from_utf8(bytes).map_err(|_| "the file is not UTF-8 text".to_string());
                inbox.borrow_mut().push(Incoming {
                    kind,
                    name: file.file_name(),
                    text,
                });
                ctx.request_repaint();
            }
        });
    }
}

/// Save `text` under a suggested file name (a save dialog natively, a download on the web).
/// Returns a message for the status line.
pub fn save_file(file_name: &str, text: &str) -> Result<String, String> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        match rfd::FileDialog::new().set_file_name(file_name).save_file() {
            Some(path) => std::fs::write(&path, text)
                .map(|()| format!("saved {}", path.display()))
                .map_err(|e| format!("cannot write {}: {e}", path.display())),
            None => Ok(String::new()),
        }
    }
    #[cfg(target_arch = "wasm32")]
    {
        crate::hook::download(file_name, text).map(|()| format!("downloaded {file_name}"))
    }
}

/// The page's URL fragment (web), if any.
pub fn url_fragment() -> Option<String> {
    #[cfg(target_arch = "wasm32")]
    {
        let hash = web_sys::window()?.location().hash().ok()?;
        (!hash.is_empty()).then_some(hash)
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        None
    }
}

/// The share link for a fragment: the page's address with it (web), or the fragment alone.
pub fn share_link(fragment: &str) -> String {
    #[cfg(target_arch = "wasm32")]
    {
        if let Some(loc) = web_sys::window().map(|w| w.location()) {
            let base = format!(
                "{}{}",
                loc.origin().unwrap_or_default(),
                loc.pathname().unwrap_or_default()
            );
            let _ = loc.set_hash(fragment);
            return format!("{base}#{fragment}");
        }
    }
    format!("#{fragment}")
}

fn kind_of(name: &str) -> FileKind {
    if name.ends_with(".json") {
        FileKind::Params
    } else {
        FileKind::Measured
    }
}

/// Read a file dropped on the window or page into `inbox` (a `.json` file is a parameters file,
/// anything else a measured run), then request a repaint of `ctx`.
pub fn read_dropped(file: egui::DroppedFileHandle, inbox: &Inbox, ctx: &egui::Context) {
    let name = file.path().file_name().map_or_else(
        || "dropped file".into(),
        |n| n.to_string_lossy().into_owned(),
    );
    let kind = kind_of(&name);
    #[cfg(not(target_arch = "wasm32"))]
    {
        let text = file.bytes().and_then(|b| {
            String::from_utf8(b).map_err(|_| "the file is not UTF-8 text".to_string())
        });
        inbox.borrow_mut().push(Incoming { kind, name, text });
        ctx.request_repaint();
    }
    #[cfg(target_arch = "wasm32")]
    {
        let (inbox, ctx) = (inbox.clone(), ctx.clone());
        wasm_bindgen_futures::spawn_local(async move {
            let text = file.bytes_async().await.and_then(|b| {
                String::from_utf8(b).map_err(|_| "the file is not UTF-8 text".to_string())
            });
            inbox.borrow_mut().push(Incoming { kind, name, text });
            ctx.request_repaint();
        });
    }
}

/// A monotonic clock in milliseconds (for the recompute and frame timings shown to the user).
pub fn now_ms() -> f64 {
    #[cfg(target_arch = "wasm32")]
    {
        web_sys::window()
            .and_then(|w| w.performance())
            .map_or(0.0, |p| p.now())
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        use std::sync::OnceLock;
        static START: OnceLock<std::time::Instant> = OnceLock::new();
        START
            .get_or_init(std::time::Instant::now)
            .elapsed()
            .as_secs_f64()
            * 1e3
    }
}
