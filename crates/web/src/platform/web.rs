//! The browser side of [`super`]: rfd's async dialogs, downloads through an anchor element, the
//! page's location, the Fullscreen API, `performance.now()`.

use wasm_bindgen::{JsCast, JsValue};

use super::{check_size, text_of, FileKind, Inbox, Incoming};

/// A browser file's size in bytes.
fn size_of(file: &web_sys::File) -> Option<u64> {
    let size = file.size();
    (size.is_finite() && size >= 0.0).then_some(size as u64)
}

pub fn open_file(
    kind: FileKind,
    name: &'static str,
    exts: &'static [&'static str],
    inbox: &Inbox,
    ctx: &egui::Context,
) {
    let (inbox, ctx) = (inbox.clone(), ctx.clone());
    wasm_bindgen_futures::spawn_local(async move {
        if let Some(file) = rfd::AsyncFileDialog::new()
            .add_filter(name, exts)
            .pick_file()
            .await
        {
            let text = match check_size(size_of(file.inner())) {
                Ok(()) => text_of(file.read().await),
                Err(e) => Err(e),
            };
            inbox.borrow_mut().push(Incoming {
                kind,
                name: file.file_name(),
                text,
            });
            ctx.request_repaint();
        }
    });
}

pub fn save_file(file_name: &str, text: &str) -> Result<String, String> {
    download(file_name, text).map(|()| format!("downloaded {file_name}"))
}

/// Offer `text` as a download named `file_name`.
fn download(file_name: &str, text: &str) -> Result<(), String> {
    let err = |e: JsValue| format!("download failed: {e:?}");
    let window = web_sys::window().ok_or("no window")?;
    let document = window.document().ok_or("no document")?;
    let parts = js_sys::Array::of1(&JsValue::from_str(text));
    let blob = web_sys::Blob::new_with_str_sequence(&parts).map_err(err)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(err)?;
    let a = document
        .create_element("a")
        .map_err(err)?
        .dyn_into::<web_sys::HtmlAnchorElement>()
        .map_err(|_| "no anchor element".to_string())?;
    a.set_href(&url);
    a.set_download(file_name);
    a.click();
    let _ = web_sys::Url::revoke_object_url(&url);
    Ok(())
}

pub fn url_fragment() -> Option<String> {
    let hash = web_sys::window()?.location().hash().ok()?;
    (!hash.is_empty()).then_some(hash)
}

pub fn share_link(fragment: &str) -> String {
    if let Some(loc) = web_sys::window().map(|w| w.location()) {
        let base = format!(
            "{}{}",
            loc.origin().unwrap_or_default(),
            loc.pathname().unwrap_or_default()
        );
        let _ = loc.set_hash(fragment);
        return format!("{base}#{fragment}");
    }
    format!("#{fragment}")
}

pub fn read_dropped(
    file: egui::DroppedFileHandle,
    kind: FileKind,
    name: String,
    inbox: &Inbox,
    ctx: &egui::Context,
) {
    let (inbox, ctx) = (inbox.clone(), ctx.clone());
    wasm_bindgen_futures::spawn_local(async move {
        let size = file.web_file().and_then(size_of);
        let text = match check_size(size) {
            Ok(()) => file.bytes_async().await.and_then(text_of),
            Err(e) => Err(e),
        };
        inbox.borrow_mut().push(Incoming { kind, name, text });
        ctx.request_repaint();
    });
}

/// The axes of the first connected gamepad: `navigator.getGamepads()` read by reflection (so a
/// test page may stand in a plain object for a gamepad).
pub fn gamepad_axes() -> Option<Vec<f64>> {
    use js_sys::{Array, Function, Reflect};
    use wasm_bindgen::{JsCast, JsValue};
    let nav = web_sys::window()?.navigator();
    let get = Reflect::get(&nav, &JsValue::from_str("getGamepads")).ok()?;
    let pads = get.dyn_ref::<Function>()?.call0(&nav).ok()?;
    let pads = Array::from(&pads);
    pads.iter().find_map(|pad| {
        if pad.is_null() || pad.is_undefined() {
            return None;
        }
        let connected = Reflect::get(&pad, &JsValue::from_str("connected")).ok()?;
        if connected.as_bool() == Some(false) {
            return None;
        }
        let axes = Reflect::get(&pad, &JsValue::from_str("axes")).ok()?;
        Some(
            Array::from(&axes)
                .iter()
                .map(|a| a.as_f64().unwrap_or(0.0))
                .collect(),
        )
    })
}

pub fn is_fullscreen(_ctx: &egui::Context) -> bool {
    web_sys::window()
        .and_then(|w| w.document())
        .is_some_and(|d| d.fullscreen_element().is_some())
}

pub fn set_fullscreen(_ctx: &egui::Context, on: bool) -> Result<(), String> {
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("full screen: the page has no document")?;
    if !on {
        if document.fullscreen_element().is_some() {
            document.exit_fullscreen();
        }
        return Ok(());
    }
    if !document.fullscreen_enabled() {
        return Err("full screen: this browser or page does not allow it (press F11)".into());
    }
    let root = document
        .document_element()
        .ok_or("full screen: the page has no root element")?;
    root.request_fullscreen()
        .map_err(|e| format!("full screen: the browser refused ({e:?}); press F11"))
}

pub fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

/// The page is driven by automation (`navigator.webdriver`, as Playwright and Selenium set it).
pub fn automated() -> bool {
    use js_sys::Reflect;
    use wasm_bindgen::JsValue;
    web_sys::window()
        .and_then(|w| Reflect::get(&w.navigator(), &JsValue::from_str("webdriver")).ok())
        .and_then(|v| v.as_bool())
        .unwrap_or(false)
}
