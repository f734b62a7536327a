//! Drive it live: the keyboard (arrows or WASD), the on-screen stick or a gamepad (the browser's
//! Gamepad API: left stick throttle, right stick steering) as a two-channel RC
//! transmitter (trim, expo, dual rate, dead band), the run advancing in real time (or a quarter of
//! it) through the mixer and the DC motors, the camera following the vehicle with its trail; what
//! was driven can be exported as `t,ch2,ch4` and replays to the bit.

use egui::{Color32, Key, RichText};
use egui_plot::{Line, Plot, PlotBounds, PlotPoints};

use super::decimate;
use crate::{
    plot_axes::{fixed, readable},
    session::Session,
};

/// The on-screen stick's position, `[steering, throttle]` in `[-1, 1]` (held while dragged).
#[derive(Clone, Copy, Debug, Default)]
pub struct DriveViewState {
    /// Stick position.
    pub stick: [f32; 2],
}

/// The sticks from the keyboard: arrows or WASD, full throw while held.
fn keyboard(ui: &egui::Ui) -> Option<(f64, f64)> {
    ui.input(|i| {
        let down = |a: Key, b: Key| i.key_down(a) || i.key_down(b);
        let throttle = f64::from(u8::from(down(Key::ArrowUp, Key::W)))
            - f64::from(u8::from(down(Key::ArrowDown, Key::S)));
        let steering = f64::from(u8::from(down(Key::ArrowRight, Key::D)))
            - f64::from(u8::from(down(Key::ArrowLeft, Key::A)));
        (throttle != 0.0 || steering != 0.0).then_some((throttle, steering))
    })
}

/// Draw the view and advance the live run by this frame's time.
pub fn show(ui: &mut egui::Ui, session: &mut Session, state: &mut DriveViewState) {
    ui.heading("Drive it: keyboard (arrows or WASD), the stick or a gamepad, as an RC transmitter");
    buttons(ui, session);
    let (throttle, steering) = sticks(ui, session, state);
    let dt = f64::from(ui.input(|i| i.stable_dt));
    session.drive_for(dt, throttle, steering);
    if session.drive_mut().running {
        ui.ctx().request_repaint();
    }
    driven(ui, session);
}

/// Start or Pause, Reset, slow motion, the export of the driven bytes, and the transmitter's
/// settings.
fn buttons(ui: &mut egui::Ui, session: &mut Session) {
    ui.horizontal_wrapped(|ui| {
        let label = if session.drive_mut().running {
            "Pause"
        } else {
            "Start"
        };
        if ui.button(label).clicked() {
            if session.drive_mut().running {
                session.drive_mut().running = false;
            } else {
                let _ = session.start_driving();
            }
        }
        let d = session.drive_mut();
        if ui.button("Reset").clicked() {
            d.reset();
        }
        ui.checkbox(&mut d.slow_motion, "slow motion (0.25x)");
        if ui.button("Export driven bytes (t,ch2,ch4)").clicked() {
            if let Some(csv) = d.recorded_csv() {
                if let Err(e) = crate::platform::save_file("driven.csv", &csv) {
                    session.report(crate::session::SessionError::File(e));
                }
            }
        }
    });
    {
        let t = &mut session.drive_mut().transmitter;
        // one slider a line: a phone has room for one
        egui::CollapsingHeader::new(format!(
            "transmitter (receiver {} Hz)",
            crate::studies::drive::RECEIVER_HZ
        ))
        .show(ui, |ui| {
            ui.add(egui::Slider::new(&mut t.trim[0], -20.0..=20.0).text("Ch2 trim"));
            ui.add(egui::Slider::new(&mut t.trim[1], -20.0..=20.0).text("Ch4 trim"));
            ui.add(egui::Slider::new(&mut t.expo, 0.0..=1.0).text("expo"));
            ui.add(egui::Slider::new(&mut t.dual_rate, 0.1..=1.0).text("dual rate"));
            ui.add(egui::Slider::new(&mut t.dead_band, 0.0..=0.3).text("dead band"));
        });
    }
}

/// The on-screen stick, and where the sticks are: the keys first, then the on-screen stick while
/// it is held, then a gamepad; the pad shows them whatever moves them. Returns (throttle,
/// steering) in [-1, 1].
fn sticks(ui: &mut egui::Ui, session: &mut Session, state: &mut DriveViewState) -> (f64, f64) {
    let (rect, resp) = ui.allocate_exact_size(egui::vec2(120.0, 120.0), egui::Sense::drag());
    if let Some(p) = resp.interact_pointer_pos() {
        let c = rect.center();
        state.stick = [
            ((p.x - c.x) / (rect.width() / 2.0)).clamp(-1.0, 1.0),
            ((c.y - p.y) / (rect.height() / 2.0)).clamp(-1.0, 1.0),
        ];
    } else {
        state.stick = [0.0, 0.0];
    }
    let held = resp.is_pointer_button_down_on();
    let (source, (throttle, steering)) = if let Some(k) = keyboard(ui) {
        ("keyboard", k)
    } else if held {
        (
            "stick",
            (f64::from(state.stick[1]), f64::from(state.stick[0])),
        )
    } else if let Some(g) = crate::platform::gamepad() {
        ("gamepad", g)
    } else {
        ("", (0.0, 0.0))
    };
    session.drive_mut().source = source;
    let painter = ui.painter_at(rect);
    painter.rect_stroke(rect, 6.0, (1.0, Color32::GRAY), egui::StrokeKind::Inside);
    let knob = rect.center()
        + egui::vec2(
            steering as f32 * rect.width() / 2.0,
            -throttle as f32 * rect.height() / 2.0,
        );
    painter.circle_filled(knob, 10.0, crate::palette::PREDICTION);
    (throttle, steering)
}

/// The driven state and the camera that follows the vehicle on its trail.
fn driven(ui: &mut egui::Ui, session: &Session) {
    let config = session.settings().config;
    let ground = session.settings().ground.clone();
    let d = session.drive();
    let [ch2, ch4] = d.bytes;
    if d.running && d.realtime < 0.95 {
        ui.label(
            RichText::new(format!(
                "this machine draws too few frames: the run advances at {:.0} % of real time",
                100.0 * d.realtime
            ))
            .color(crate::palette::NOTE),
        );
    }
    let Some(live) = &d.live else {
        ui.label("Press Start, then drive.");
        return;
    };
    let samples = live.samples();
    let Some(now) = samples.last().copied() else {
        return;
    };
    ui.label(
        RichText::new(format!(
            "t {:.2} s   Ch2 {ch2:.0}  Ch4 {ch4:.0}   u {} m/s  w {} rad/s   slips {} / {}",
            live.time_s(),
            fixed(now.u, 2),
            fixed(now.w, 2),
            fixed(now.slip_l, 3),
            fixed(now.slip_r, 3)
        ))
        .monospace(),
    );
    let trail = decimate(samples, 3000, |s| [s.x, s.y]);
    let params = config.params;
    readable(Plot::new("drive-xy"), "X (m)", "Y (m)")
        .data_aspect(1.0)
        .legend(crate::plot_axes::legend())
        .allow_drag(false)
        .allow_zoom(false)
        .show(ui, |p| {
            // the camera follows the vehicle
            p.set_plot_bounds(PlotBounds::from_min_max(
                [now.x - 5.0, now.y - 5.0],
                [now.x + 5.0, now.y + 5.0],
            ));
            if let Some(g) = &ground {
                super::path::draw_ground(p, g);
            }
            p.line(
                Line::new("trail", PlotPoints::from(trail))
                    .color(crate::palette::PREDICTION)
                    .width(2.0),
            );
            super::path::draw_vehicle(p, &params, &now, true, true);
        });
}
