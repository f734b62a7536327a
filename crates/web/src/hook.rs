//! `window.tracksim`: a small scripting hook for automation and tests. Every function calls the
//! same [`Session`] operations as the UI.
//!
//! - `presets()`: the preset names (array of strings);
//! - `setParam(key, value)`: set a parameter or input key; returns `true`, or the error text;
//! - `loadPreset(name)`: returns `true` or the error text;
//! - `loadCsv(text, name?)`: load a measured run; returns `true` or the error text (line and column);
//! - `state()`: JSON text with the parameters, the end point `{t, x, y, psi}`, the error figures of
//!   each loaded measurement and the last error message;
//! - `link()`: the share link for the current settings;
//! - `fit(keys, overlay?)`: fit the comma-separated keys (and a clock offset) to loaded measurement
//!   `overlay` (default 0) to the end, in one call (the UI spreads the same work over frames);
//!   returns JSON `{ms, result}` or the error text;
//! - `slipFit(keys)`: fit the comma-separated keys to the loaded slip table to the end, in one
//!   call; returns JSON `{ms, result}` or the error text;
//! - `drive()`: show the Drive view and start driving (the keys, the stick or a gamepad steer;
//!   `state().drive` says the time, the bytes, where the sticks came from and the pose); returns
//!   `true` or the error text;
//! - `tabs()`: the tab names (array of strings); `setTab(name)`: show one, `true` or the error;
//! - `lessons()`: the names of the bundled and loaded lessons; `startLesson(name)`: start one at
//!   its first step; `lessonStep(k)`: go to step `k` (0-based) of the lesson in progress; each
//!   returns `true` or the error text;
//! - `presenter(on)`: presenter mode on or off (`true`);
//! - `setTheme('light' | 'dark')`: `true` or the error text;
//! - `pin(name?)`: pin the run on screen (named, or numbered); `true` or the error text.
//!
//! `state()` also says the `tab`, the `lesson` (`{name, step, steps, control}` or null),
//! `presenter`, `theme`, `text_px` (the body text's size in CSS pixels), `colours` (`[r, g, b]`
//! by name: the prediction and teaching overlays, every pin and measured run, the plot's
//! `background`), and in `ui_rects` every tab's main plot (`<tab>-plot`), the controls panel
//! (`controls`) and every slider (`control:<key>`).

use std::{cell::RefCell, rc::Rc};

use wasm_bindgen::{prelude::Closure, JsValue};

use crate::{session::Session, share};

/// The keys of a comma-separated list.
fn key_list(keys: &str) -> Vec<&str> {
    keys.split(',')
        .map(str::trim)
        .filter(|k| !k.is_empty())
        .collect()
}

fn result(r: Result<(), crate::session::SessionError>) -> JsValue {
    match r {
        Ok(()) => JsValue::TRUE,
        Err(e) => JsValue::from_str(e.message()),
    }
}

/// Install `window.tracksim`.
pub fn install(session: Rc<RefCell<Session>>, ctx: egui::Context) {
    let Some(window) = web_sys::window() else {
        return;
    };
    let obj = js_sys::Object::new();
    let set = |name: &str, f: &JsValue| {
        let _ = js_sys::Reflect::set(&obj, &JsValue::from_str(name), f);
    };

    let presets = Closure::<dyn Fn() -> JsValue>::new(|| {
        let arr = js_sys::Array::new();
        for p in tracksim_core::presets::PRESETS {
            arr.push(&JsValue::from_str(p.name));
        }
        arr.into()
    });
    set("presets", presets.as_ref());
    presets.forget();

    let (s, c) = (session.clone(), ctx.clone());
    let set_param =
        Closure::<dyn Fn(String, f64) -> JsValue>::new(move |key: String, value: f64| {
            let r = s.borrow_mut().set_param(&key, value);
            c.request_repaint();
            result(r)
        });
    set("setParam", set_param.as_ref());
    set_param.forget();

    let (s, c) = (session.clone(), ctx.clone());
    let load_preset = Closure::<dyn Fn(String) -> JsValue>::new(move |name: String| {
        let r = s.borrow_mut().load_preset(&name);
        c.request_repaint();
        result(r)
    });
    set("loadPreset", load_preset.as_ref());
    load_preset.forget();

    let (s, c) = (session.clone(), ctx.clone());
    let load_csv =
        Closure::<dyn Fn(String, JsValue) -> JsValue>::new(move |text: String, name: JsValue| {
            let name = name.as_string().unwrap_or_else(|| "script.csv".into());
            let r = s.borrow_mut().load_csv(&name, &text);
            c.request_repaint();
            result(r)
        });
    set("loadCsv", load_csv.as_ref());
    load_csv.forget();

    let s = session.clone();
    let state = Closure::<dyn Fn() -> JsValue>::new(move || {
        JsValue::from_str(&s.borrow_mut().state_json())
    });
    set("state", state.as_ref());
    state.forget();

    let s = session.clone();
    let fit = Closure::<dyn Fn(String, JsValue) -> JsValue>::new(
        move |keys: String, overlay: JsValue| {
            let overlay = overlay.as_f64().map_or(0, |v| v as usize);
            let keys = key_list(&keys);
            let t0 = crate::platform::now_ms();
            let mut sess = s.borrow_mut();
            if let Err(e) = sess.start_fit(overlay, &keys, true, false) {
                return JsValue::from_str(e.message());
            }
            while sess.update_fit() {}
            let ms = crate::platform::now_ms() - t0;
            let result = sess.fit_result().map(|f| f.result.clone());
            JsValue::from_str(&serde_json::json!({ "ms": ms, "result": result }).to_string())
        },
    );
    set("fit", fit.as_ref());
    fit.forget();

    let s = session.clone();
    let slip_fit = Closure::<dyn Fn(String) -> JsValue>::new(move |keys: String| {
        let keys = key_list(&keys);
        let t0 = crate::platform::now_ms();
        let mut sess = s.borrow_mut();
        if let Err(e) = sess.start_slip_fit(&keys) {
            return JsValue::from_str(e.message());
        }
        while sess.update_slip_fit() {}
        let ms = crate::platform::now_ms() - t0;
        let result = sess
            .slip()
            .and_then(|st| st.result.as_ref().map(|(r, _)| r.clone()));
        JsValue::from_str(&serde_json::json!({ "ms": ms, "result": result }).to_string())
    });
    set("slipFit", slip_fit.as_ref());
    slip_fit.forget();

    let (s, c) = (session.clone(), ctx.clone());
    let drive = Closure::<dyn Fn() -> JsValue>::new(move || {
        let mut sess = s.borrow_mut();
        sess.drive_mut().show_requested = true;
        let r = sess.start_driving();
        c.request_repaint();
        result(r)
    });
    set("drive", drive.as_ref());
    drive.forget();

    let tabs = Closure::<dyn Fn() -> JsValue>::new(|| {
        let arr = js_sys::Array::new();
        for t in crate::ui_state::Tab::ALL {
            arr.push(&JsValue::from_str(t.name()));
        }
        arr.into()
    });
    set("tabs", tabs.as_ref());
    tabs.forget();

    let (s, c) = (session.clone(), ctx.clone());
    let set_tab = Closure::<dyn Fn(String) -> JsValue>::new(move |name: String| {
        let r = s.borrow_mut().set_tab(&name);
        c.request_repaint();
        result(r)
    });
    set("setTab", set_tab.as_ref());
    set_tab.forget();

    let s = session.clone();
    let lessons = Closure::<dyn Fn() -> JsValue>::new(move || {
        let arr = js_sys::Array::new();
        for n in s.borrow().lesson_names() {
            arr.push(&JsValue::from_str(&n));
        }
        arr.into()
    });
    set("lessons", lessons.as_ref());
    lessons.forget();

    let (s, c) = (session.clone(), ctx.clone());
    let start_lesson = Closure::<dyn Fn(String) -> JsValue>::new(move |name: String| {
        let r = s.borrow_mut().start_lesson(&name);
        c.request_repaint();
        result(r)
    });
    set("startLesson", start_lesson.as_ref());
    start_lesson.forget();

    let (s, c) = (session.clone(), ctx.clone());
    let lesson_step = Closure::<dyn Fn(f64) -> JsValue>::new(move |k: f64| {
        if !(k.is_finite() && k >= 0.0 && k.fract() == 0.0) {
            return JsValue::from_str(&format!("lessonStep: a step number 0, 1, 2, ... (got {k})"));
        }
        let r = s.borrow_mut().lesson_step(k as usize);
        c.request_repaint();
        result(r)
    });
    set("lessonStep", lesson_step.as_ref());
    lesson_step.forget();

    let (s, c) = (session.clone(), ctx.clone());
    let presenter = Closure::<dyn Fn(JsValue) -> JsValue>::new(move |on: JsValue| {
        s.borrow_mut().set_presenter(on.is_truthy());
        c.request_repaint();
        JsValue::TRUE
    });
    set("presenter", presenter.as_ref());
    presenter.forget();

    let (s, c) = (session.clone(), ctx.clone());
    let set_theme = Closure::<dyn Fn(String) -> JsValue>::new(move |name: String| {
        let r = s.borrow_mut().set_theme(&name);
        c.request_repaint();
        result(r)
    });
    set("setTheme", set_theme.as_ref());
    set_theme.forget();

    let (s, c) = (session.clone(), ctx.clone());
    let pin = Closure::<dyn Fn(JsValue) -> JsValue>::new(move |name: JsValue| {
        let name = name.as_string();
        let r = s.borrow_mut().pin_run(name.as_deref());
        c.request_repaint();
        result(r)
    });
    set("pin", pin.as_ref());
    pin.forget();

    let s = session;
    let link = Closure::<dyn Fn() -> JsValue>::new(move || {
        JsValue::from_str(&crate::platform::share_link(&share::fragment(
            s.borrow().settings(),
        )))
    });
    set("link", link.as_ref());
    link.forget();

    let _ = js_sys::Reflect::set(&window, &JsValue::from_str("tracksim"), &obj);
}
