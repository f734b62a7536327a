//! `window.tracksim`: a small scripting hook for automation and tests. Every function calls the
//! same [`Session`] operations as the UI.
//!
//! - `presets()`: the preset names (array of strings);
//! - `setParam(key, value)`: set a parameter or input key; returns `true`, or the error text;
//! - `loadPreset(name)`: returns `true` or the error text;
//! - `loadCsv(text, name?)`: load a measured run; returns `true` or the error text (line and column);
//! - `chooseColumns(spec)`: load the log waiting for its columns (`state().pending_columns`:
//!   its `name`, `header` and `segment_by`) with the columns of `spec` as `--columns` writes them
//!   (`t=zeit:ms,x=ost,y=nord`); `true` or the error text;
//! - `columnsAgain(i)`: put loaded measurement `i`'s log back in the column picker, to be read
//!   again in its place (`state().pending_columns.replaces` is `i`); `true` or the error text;
//! - `segmentColumnsAgain()`: the same for the segmented log (the segments view shown,
//!   `state().pending_columns.replaces_segments` true; its study replaced once read);
//! - `segmentStart(name)`: start the segmented log's runs at each segment's state
//!   (`run-from-log`), at the controls' start with the segment moved to it (`align-start`) or
//!   as logged (`as-logged`); `segmentDrive(name)`: drive them by the `measured` or `commanded`
//!   wheel speeds or the controls' input (`scenario`); each `true` or the error text;
//! - `state()`: JSON text with the parameters, the end point `{t, x, y, psi}`, the error figures of
//!   each loaded measurement and the last error message;
//! - `link()`: the share link for the current settings;
//! - `errorBudgetMs(intervalMs)`: the time a frame at that interval between frames spends on big
//!   logs' error figures, ms (the app's rule, [`crate::session::error_budget_ms`]);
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
//! `state()` also says the loaded slip table (`slip`: rows, the current settings' RMS errors, a
//! fit's progress) and segmented log (`segments`: its column, the number of segments, the drive,
//! the segment shown, how far its error figures are and their `summary`, a fit's progress and
//! fitted values), the `tab`, the `lesson` (`{name, step, steps, control}` or null),
//! `presenter`, `theme`, `text_px` (the body text's size in CSS pixels), `colours` (`[r, g, b]`
//! by name: the prediction and teaching overlays, every pin and measured run, the plot's
//! `background`), and in `ui_rects` every tab's main plot (`<tab>-plot`), the controls panel
//! (`controls`; on a small screen, while they are folded, their switch), that switch
//! (`controls-toggle`) and every slider (`control:<key>`).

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

/// The object being built, and what its functions call.
struct Hook {
    obj: js_sys::Object,
    session: Rc<RefCell<Session>>,
    ctx: egui::Context,
}

impl Hook {
    fn set(&self, name: &str, f: &JsValue) {
        let _ = js_sys::Reflect::set(&self.obj, &JsValue::from_str(name), f);
    }

    /// `name()`: a value of the session, changing nothing on screen.
    fn query(&self, name: &str, f: impl Fn(&mut Session) -> JsValue + 'static) {
        let s = self.session.clone();
        let c = Closure::<dyn Fn() -> JsValue>::new(move || f(&mut s.borrow_mut()));
        self.set(name, c.as_ref());
        c.forget();
    }

    /// `name(arg)`: an action on the session with one argument; repaints, returns `true` or the
    /// error text.
    fn action<A: wasm_bindgen::convert::FromWasmAbi + 'static>(
        &self,
        name: &str,
        f: impl Fn(&mut Session, A) -> Result<(), crate::session::SessionError> + 'static,
    ) {
        let (s, ctx) = (self.session.clone(), self.ctx.clone());
        let c = Closure::<dyn Fn(A) -> JsValue>::new(move |arg: A| {
            let r = f(&mut s.borrow_mut(), arg);
            ctx.request_repaint();
            result(r)
        });
        self.set(name, c.as_ref());
        c.forget();
    }

    /// `name(a, b)`: a call with two arguments returning its own value.
    fn call2<A, B>(&self, name: &str, f: impl Fn(&mut Session, A, B) -> JsValue + 'static)
    where
        A: wasm_bindgen::convert::FromWasmAbi + 'static,
        B: wasm_bindgen::convert::FromWasmAbi + 'static,
    {
        let (s, ctx) = (self.session.clone(), self.ctx.clone());
        let c = Closure::<dyn Fn(A, B) -> JsValue>::new(move |a: A, b: B| {
            let r = f(&mut s.borrow_mut(), a, b);
            ctx.request_repaint();
            r
        });
        self.set(name, c.as_ref());
        c.forget();
    }
}

/// A list of names as a JavaScript array.
fn names<'a>(names: impl IntoIterator<Item = &'a str>) -> JsValue {
    let arr = js_sys::Array::new();
    for n in names {
        arr.push(&JsValue::from_str(n));
    }
    arr.into()
}

/// A study run to its end in one call: `{ms, result}` as JSON text, or the error text.
fn timed<T: serde::Serialize>(
    sess: &mut Session,
    run: impl FnOnce(&mut Session) -> Result<Option<T>, crate::session::SessionError>,
) -> JsValue {
    let t0 = crate::platform::now_ms();
    match run(sess) {
        Ok(result) => {
            let ms = crate::platform::now_ms() - t0;
            JsValue::from_str(&serde_json::json!({ "ms": ms, "result": result }).to_string())
        }
        Err(e) => JsValue::from_str(e.message()),
    }
}

/// Install `window.tracksim`.
pub fn install(session: Rc<RefCell<Session>>, ctx: egui::Context) {
    let Some(window) = web_sys::window() else {
        return;
    };
    let h = Hook {
        obj: js_sys::Object::new(),
        session,
        ctx,
    };
    h.query("presets", |_| {
        names(tracksim_core::presets::PRESETS.iter().map(|p| p.name))
    });
    h.query("tabs", |_| {
        names(crate::ui_state::Tab::ALL.iter().map(|t| t.name()))
    });
    h.query("lessons", |s| {
        let all = s.lesson_names();
        names(all.iter().map(String::as_str))
    });
    h.query("state", |s| JsValue::from_str(&s.state_json()));
    h.query("link", |s| {
        JsValue::from_str(&crate::platform::share_link(&share::fragment(s.settings())))
    });
    h.call2("errorBudgetMs", |_, interval_ms: f64, _: JsValue| {
        JsValue::from_f64(crate::session::error_budget_ms(interval_ms))
    });
    h.call2("setParam", |s, key: String, value: f64| {
        result(s.set_param(&key, value))
    });
    h.call2("loadCsv", |s, text: String, name: JsValue| {
        let name = name.as_string().unwrap_or_else(|| "script.csv".into());
        result(s.load_csv(&name, &text))
    });
    h.action("chooseColumns", |s, spec: String| {
        s.load_pending_columns(&spec)
    });
    h.action("columnsAgain", |s, i: f64| {
        s.choose_columns_again(i.max(0.0) as usize)
    });
    h.action("segmentColumnsAgain", |s, _: JsValue| {
        s.choose_segment_columns_again()
    });
    h.action("segmentStart", |s, name: String| s.set_segment_start(&name));
    h.action("segmentDrive", |s, name: String| {
        s.set_segment_drive_named(&name)
    });
    h.call2("fit", |s, keys: String, overlay: JsValue| {
        let overlay = overlay.as_f64().map_or(0, |v| v as usize);
        timed(s, |sess| {
            sess.start_fit(overlay, &key_list(&keys), true, false)?;
            while sess.update_fit() {}
            Ok(sess.fit_result().map(|f| f.result.clone()))
        })
    });
    h.call2("slipFit", |s, keys: String, _: JsValue| {
        timed(s, |sess| {
            sess.start_slip_fit(&key_list(&keys))?;
            while sess.update_slip_fit() {}
            Ok(sess
                .slip()
                .and_then(|st| st.result.as_ref().map(|(r, _)| r.clone())))
        })
    });
    h.action("loadPreset", |s, name: String| s.load_preset(&name));
    h.action("drive", |s, _: JsValue| {
        s.drive_mut().show_requested = true;
        s.start_driving()
    });
    h.action("setTab", |s, name: String| s.set_tab(&name));
    h.action("startLesson", |s, name: String| s.start_lesson(&name));
    h.call2("lessonStep", |s, k: f64, _: JsValue| {
        if !(k.is_finite() && k >= 0.0 && k.fract() == 0.0) {
            return JsValue::from_str(&format!("lessonStep: a step number 0, 1, 2, ... (got {k})"));
        }
        result(s.lesson_step(k as usize))
    });
    h.action("presenter", |s, on: JsValue| {
        s.set_presenter(on.is_truthy());
        Ok(())
    });
    h.action("setTheme", |s, name: String| s.set_theme(&name));
    h.action("pin", |s, name: JsValue| {
        s.pin_run(name.as_string().as_deref())
    });
    let _ = js_sys::Reflect::set(&window, &JsValue::from_str("tracksim"), &h.obj);
}
