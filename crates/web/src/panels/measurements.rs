//! The measured runs: each overlay with its placement and error figures, and the column picker
//! for logs whose columns are not recognised by name.

use egui::RichText;
use tracksim_core::measurement::columns::{name_and_unit, ColumnChoice, Role};

use crate::{
    palette,
    session::{no_text_kept, Session, COLUMNS_AGAIN_HINT},
};

/// Draw the panel.
pub fn show(ui: &mut egui::Ui, session: &mut Session) {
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
    if !session.picker_on_segments_view() {
        column_picker(ui, session);
    }
    let mut asked = None;
    for (i, o) in session.overlays().iter().enumerate() {
        if let Some(a) = overlay(ui, i, o) {
            asked = Some((i, a));
        }
    }
    if !session.overlays().is_empty() {
        ui.label(
            RichText::new(
                "Time-aligned: the prediction at each measured time; path-aligned: each measured point to the nearest \
                 predicted point. Extent: the measured path's bounding-box diagonal.",
            )
            .small(),
        );
    }
    let Some((i, a)) = asked else {
        return;
    };
    let r = match a {
        Ask::Remove => {
            session.remove_overlay(i);
            Ok(())
        }
        // its error is on screen already (`fail`)
        Ask::ColumnsAgain => {
            let _ = session.choose_columns_again(i);
            Ok(())
        }
        Ask::Place(how) => session.set_placement(i, how),
        Ask::StartRunAtLog => session.start_run_at_log(i),
    };
    if let Err(e) = r {
        session.report(e);
    }
}

/// What the user asked of a measured run.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Ask {
    /// Remove it.
    Remove,
    /// Choose its columns again.
    ColumnsAgain,
    /// Place it so.
    Place(tracksim_core::measurement::placement::Placement),
    /// Start the run at its first pose and velocity.
    StartRunAtLog,
}

/// One measured run: its name and buttons, the reader's notes, its placement and its figures;
/// what the user asked of it, if anything.
fn overlay(ui: &mut egui::Ui, i: usize, o: &crate::session::Overlay) -> Option<Ask> {
    use tracksim_core::measurement::placement::Placement;
    let mut asked = None;
    ui.horizontal(|ui| {
        ui.colored_label(palette::measured(i), "——");
        ui.label(&o.measured.name);
        if ui.small_button("Remove").clicked() {
            asked = Some(Ask::Remove);
        }
        let columns = ui
            .add_enabled(o.source.is_some(), egui::Button::new("Columns…").small())
            .on_hover_text(COLUMNS_AGAIN_HINT)
            .on_disabled_hover_text(no_text_kept());
        if columns.clicked() {
            asked = Some(Ask::ColumnsAgain);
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
                asked = Some(Ask::Place(how));
            }
        }
        if ui
            .small_button("start the run at the log's first pose")
            .on_hover_text("sets X0, Y0, psi0 and V0 from the log's first rows")
            .clicked()
        {
            asked = Some(Ask::StartRunAtLog);
        }
    });
    ui.label(figures(o));
    if let Some((l, r)) = o.error.omega_percent {
        ui.label(format!(
            "sprocket speed RMS % error: left {l:.2} %, right {r:.2} %"
        ));
    }
    asked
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
/// recognised, and optionally which hold the heading and the speeds; the choice is remembered for
/// logs with the same header.
pub(crate) fn column_picker(ui: &mut egui::Ui, session: &mut Session) {
    // the waiting log's text can be tens of megabytes: the picker borrows it and copies only
    // the choice it edits
    let Some(p) = session.pending_columns() else {
        return;
    };
    let mut choice = p.choice.clone();
    let mut load = false;
    let mut cancel = false;
    egui::Frame::group(ui.style()).show(ui, |ui| {
        let question = if p.rereads.is_some() {
            format!("Which columns of {} are read?", p.name)
        } else {
            format!("Which columns of {} are time and position?", p.name)
        };
        ui.label(RichText::new(question).strong());
        if let Some(c) = choice.segment_by.as_deref().filter(|c| !c.is_empty()) {
            ui.label(RichText::new(format!("a log of many runs, split by `{c}`")).small());
        }
        egui::Grid::new("pick-required")
            .min_col_width(LABEL_WIDTH)
            .show(ui, |ui| {
                for role in [Role::Time, Role::X, Role::Y] {
                    // the reader found no column of its own for a missing role
                    let none = if p.missing.iter().any(|k| k == role.key()) {
                        "(choose)"
                    } else {
                        BY_NAME
                    };
                    pick_row(ui, &p.header, &mut choice, role, none);
                }
            });
        egui::CollapsingHeader::new("Heading and speeds (optional)")
            .id_salt("pick-optional")
            .show(ui, |ui| {
                egui::Grid::new("pick-optional-grid")
                    .min_col_width(LABEL_WIDTH - ui.spacing().indent)
                    .show(ui, |ui| {
                        for role in OPTIONAL_ROLES {
                            pick_row(ui, &p.header, &mut choice, role, BY_NAME);
                        }
                    });
            });
        ui.horizontal(|ui| {
            load = ui.button("Load with these columns").clicked();
            cancel = ui.button("Cancel").clicked();
        });
    });
    if cancel {
        session.cancel_columns();
    } else if load {
        let _ = session.load_pending_with(choice);
    } else {
        session.choose_columns(choice);
    }
}

/// A picker row's text while no column is picked and the reader finds one by its name.
const BY_NAME: &str = "(by its name)";

/// The columns the picker offers beside time and position: where their names are not the
/// reader's, a log's heading and speeds can be named here as `--columns` names them.
const OPTIONAL_ROLES: [Role; 6] = [
    Role::Psi,
    Role::YawRate,
    Role::OmegaL,
    Role::OmegaR,
    Role::CmdL,
    Role::CmdR,
];

/// The picker's column widths, points: the role, the column's name, its unit (the three fit the
/// side panel's narrowest width).
const LABEL_WIDTH: f32 = 80.0;
/// see [`LABEL_WIDTH`]
const COLUMN_WIDTH: f32 = 100.0;
/// see [`LABEL_WIDTH`]
const UNIT_WIDTH: f32 = 50.0;

/// One row of the picker (a row of its grid): the column of `role` among the `header`'s and its
/// unit among those the core accepts for it ([`Role::units`]); `none` is the text while no
/// column is picked.
fn pick_row(
    ui: &mut egui::Ui,
    header: &[String],
    choice: &mut ColumnChoice,
    role: Role,
    none: &str,
) {
    let (key, units) = (role.key(), role.units());
    let (mut col, mut unit) = choice
        .picks
        .iter()
        .find(|q| q.0 == key)
        .map(|q| (q.1.clone(), q.2.clone()))
        .unwrap_or_default();
    {
        let label = ui
            .label(format!("{}:", role.meaning()))
            .on_hover_text(format!("`{key}=COLUMN:UNIT` in --columns"));
        egui::ComboBox::from_id_salt(format!("pick-{key}"))
            .width(COLUMN_WIDTH)
            .selected_text(if col.is_empty() { none } else { col.as_str() })
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut col, String::new(), none);
                for h in header {
                    ui.selectable_value(&mut col, h.clone(), h.as_str());
                }
            })
            .response
            .labelled_by(label.id);
        // no unit chosen reads the header's (`x [cm]`), or SI where it has none
        let header_unit = name_and_unit(&col).1;
        let shown = match (unit.is_empty(), header_unit.is_empty()) {
            (false, _) => unit.clone(),
            (true, false) => header_unit,
            (true, true) => units[0].to_string(),
        };
        egui::ComboBox::from_id_salt(format!("unit-{key}"))
            .width(UNIT_WIDTH)
            .selected_text(shown)
            .show_ui(ui, |ui| {
                for u in units {
                    ui.selectable_value(&mut unit, u.to_string(), *u);
                }
            })
            .response
            .accessible_name(format!("{key} unit"));
        ui.end_row();
    }
    choice.picks.retain(|q| q.0 != key);
    if !col.is_empty() {
        choice.picks.push((key.into(), col, unit));
    }
}
