//! The measured runs: each overlay with its placement and error figures, and the column picker
//! for logs whose columns are not recognised by name.

use egui::RichText;
use tracksim_core::measurement::columns::Role;

use crate::{palette, session::Session};

/// Draw the panel.
pub fn show(ui: &mut egui::Ui, session: &mut Session) {
    use tracksim_core::measurement::placement::Placement;
    ui.heading("Measured runs");
    ui.label(
        RichText::new(format!(
            "Open CSV… or drop a file on the page: t,x,y[,psi] logs (units in the header: {}, {}, {}), \
             ROS odometry exports, GPS lat/lon (projected to metres), IMU yaw rate, w_l/w_r.",
            Role::Time.units().join("/"),
            Role::X.units().join("/"),
            Role::Psi.units().join("/"),
        ))
        .small(),
    );
    column_picker(ui, session);
    let mut remove = None;
    let mut place: Option<(usize, Placement)> = None;
    let mut start_at = None;
    {
        let s = &*session;
        for (i, o) in s.overlays().iter().enumerate() {
            ui.horizontal(|ui| {
                ui.colored_label(palette::measured(i), "——");
                ui.label(&o.measured.name);
                if ui.small_button("Remove").clicked() {
                    remove = Some(i);
                }
            });
            // the reader's notes in body text: what was read, and how
            if let Some(n) = o.measured.notes.first() {
                ui.label(n);
            }
            for n in o.measured.notes.iter().skip(1) {
                ui.label(RichText::new(n).weak());
            }
            ui.horizontal(|ui| {
                ui.label("placed:");
                let mut how = o.measured.placement;
                for (p, label) in [
                    (Placement::AsLogged, "as logged"),
                    (Placement::AlignStart, "moved to the run's start"),
                ] {
                    if ui.selectable_value(&mut how, p, label).changed() {
                        place = Some((i, how));
                    }
                }
                if ui
                    .small_button("start the run at the log's first pose")
                    .on_hover_text("sets X0, Y0, psi0 and V0 from the log's first rows")
                    .clicked()
                {
                    start_at = Some(i);
                }
            });
            ui.label(figures(o));
            if let Some((l, r)) = o.error.omega_percent {
                ui.label(format!(
                    "sprocket speed RMS % error: left {l:.2} %, right {r:.2} %"
                ));
            }
        }
        if !s.overlays().is_empty() {
            ui.label(
                RichText::new(
                    "Time-aligned: the prediction at each measured time; path-aligned: each measured point to the nearest \
                     predicted point. Extent: the measured path's bounding-box diagonal.",
                )
                .small(),
            );
        }
    }
    let s = &mut *session;
    if let Some(i) = remove {
        s.remove_overlay(i);
    }
    if let Some((i, how)) = place {
        if let Err(e) = s.set_placement(i, how) {
            s.report(e);
        }
    }
    if let Some(i) = start_at {
        if let Err(e) = s.start_run_at_log(i) {
            s.report(e);
        }
    }
}

/// A measured run's error figures against the run on screen, one line.
pub fn figures(o: &crate::session::Overlay) -> String {
    match o.error.trajectory {
        Some(t) => {
            let pct = |p: Option<f64>| {
                p.map(|p| format!("{p:.2} % of extent"))
                    .unwrap_or_else(|| "no extent for a %".into())
            };
            format!(
                "time-aligned RMS {:.3} m = {}; path-aligned RMS {:.3} m = {} ({})",
                t.rms_m,
                pct(t.rms_percent),
                t.path_rms_m,
                pct(t.path_rms_percent),
                o.measured.placement.describe()
            )
        }
        None => "no overlap in time with the run".into(),
    }
}

/// Ask which columns of a log are time, x and y (and their units) when their names are not
/// recognised; the choice is remembered for logs with the same header.
fn column_picker(ui: &mut egui::Ui, session: &mut Session) {
    let Some(mut p) = session.pending_columns().cloned() else {
        return;
    };
    let mut load = false;
    let mut cancel = false;
    egui::Frame::group(ui.style()).show(ui, |ui| {
        ui.label(
            RichText::new(format!(
                "Which columns of {} are time and position?",
                p.name
            ))
            .strong(),
        );
        for r in [Role::Time, Role::X, Role::Y] {
            let (role, units) = (r.key(), r.units());
            let (mut col, mut unit) = p
                .choice
                .picks
                .iter()
                .find(|q| q.0 == role)
                .map(|q| (q.1.clone(), q.2.clone()))
                .unwrap_or_default();
            ui.horizontal(|ui| {
                ui.label(format!("{role}:"));
                egui::ComboBox::from_id_salt(format!("pick-{role}"))
                    .selected_text(if col.is_empty() {
                        "(choose)"
                    } else {
                        col.as_str()
                    })
                    .show_ui(ui, |ui| {
                        for h in &p.header {
                            ui.selectable_value(&mut col, h.clone(), h.as_str());
                        }
                    });
                egui::ComboBox::from_id_salt(format!("unit-{role}"))
                    .selected_text(if unit.is_empty() {
                        units[0]
                    } else {
                        unit.as_str()
                    })
                    .show_ui(ui, |ui| {
                        for u in units {
                            ui.selectable_value(&mut unit, u.to_string(), *u);
                        }
                    });
            });
            p.choice.picks.retain(|q| q.0 != role);
            if !col.is_empty() {
                p.choice.picks.push((role.into(), col, unit));
            }
        }
        ui.horizontal(|ui| {
            load = ui.button("Load with these columns").clicked();
            cancel = ui.button("Cancel").clicked();
        });
    });
    let s = &mut *session;
    if cancel {
        s.cancel_columns();
    } else if load {
        let _ = s.load_csv_with(&p.name.clone(), &p.text.clone(), &p.choice);
    } else {
        s.choose_columns(p.choice);
    }
}
