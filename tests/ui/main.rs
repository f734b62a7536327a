//! UI tests of the app library with egui_kittest: AccessKit queries and actions without a GPU,
//! and image snapshots rendered on the CPU (wgpu on mesa's software Vulkan). Regenerate snapshots
//! with `UPDATE_SNAPSHOTS=1 cargo test -p tracksim-tests --test ui` and review them before
//! checking them in. One file per part of the app: the controls, the views, the demos.

mod controls;
mod demos;
mod lesson_claims;
mod lessons;
mod measured;
mod tabs;
mod views;

use egui::accesskit::Role;
use egui_kittest::{kittest::Queryable, Harness};
use tracksim_web::{
    app::Tab,
    platform::{FileKind, Incoming},
    Session, Settings, TracksimApp,
};

/// The app on a preset.
pub fn app(preset: &str) -> TracksimApp {
    TracksimApp::with_session(Session::new(Settings::from_preset(preset).expect("preset")))
}

/// A harness of `size` without a GPU.
pub fn harness(app: TracksimApp, size: (f32, f32)) -> Harness<'static, TracksimApp> {
    Harness::builder()
        .with_size(egui::vec2(size.0, size.1))
        .build_ui_state(|ui, app: &mut TracksimApp| app.show(ui), app)
}

/// A harness of `size` rendering through wgpu (for snapshots).
pub fn gpu_harness(app: TracksimApp, size: (f32, f32)) -> Harness<'static, TracksimApp> {
    Harness::builder()
        .with_size(egui::vec2(size.0, size.1))
        .wgpu()
        .build_ui_state(|ui, app: &mut TracksimApp| app.show(ui), app)
}

/// A harness of `size` on a preset for image snapshots, its first frame run: rendered through
/// wgpu, without the wall-clock timing figure (it would differ from run to run).
pub fn snapshot_harness(preset: &str, size: (f32, f32)) -> Harness<'static, TracksimApp> {
    let mut a = app(preset);
    a.show_timing = false;
    let mut h = gpu_harness(a, size);
    h.run();
    h
}

/// A file of `kind` handed to the app as a drop on the page or the file chooser hands it.
pub fn drop_file(
    h: &mut Harness<'_, TracksimApp>,
    kind: FileKind,
    name: &str,
    text: impl Into<String>,
) {
    h.state().inbox.borrow_mut().push(Incoming {
        kind,
        name: name.into(),
        text: Ok((text.into(), None)),
    });
}

/// The end point's Y of the run on screen.
pub fn end_y(h: &Harness<'_, TracksimApp>) -> f64 {
    h.state().session.borrow().end_point().expect("a run").y
}

/// Click at the fractions `(fx, fy)` of the screen rectangle `r` (`[x, y, w, h]`): the pointer
/// first moves there, then the button goes down and up on later frames, as egui sees a click.
pub fn click_at(h: &mut Harness<'_, TracksimApp>, r: [f32; 4], (fx, fy): (f32, f32)) {
    let pos = egui::pos2(r[0] + fx * r[2], r[1] + fy * r[3]);
    h.event(egui::Event::PointerMoved(pos));
    h.run();
    for pressed in [true, false] {
        h.event(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        });
        h.run();
    }
}
