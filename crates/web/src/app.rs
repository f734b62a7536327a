//! The egui UI: controls, the X-Y path with the vehicle and its forces, time series, the model's
//! terms, measured overlays, exports. It only calls [`Session`]; no physics here.

use std::{cell::RefCell, rc::Rc};

use egui::{Color32, RichText};
use tracksim_core::{config, presets, soil};

use crate::{
    platform::{self, FileKind, Inbox},
    session::Session,
    settings::InputMode,
    share, views,
};

/// Storage key of the remembered column choices of measured logs.
const COLUMNS_KEY: &str = "tracksim.columns";

/// Storage key of the persisted settings.
pub const STORAGE_KEY: &str = "tracksim-settings";
/// Below this width (points) the controls fold into a collapsible panel above the views.
pub const NARROW_WIDTH: f32 = 720.0;

/// Which view the central panel shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tab {
    /// The X-Y path.
    Path,
    /// Signals over time.
    TimeSeries,
    /// The model's terms at the playback time.
    Terms,
    /// Paper B's drive-motor sizing beside its Table 2.
    Sizing,
    /// Fit to a measurement, and the sensitivity of the path.
    Fit,
    /// A real robot's measured steady-state slip against the model, and a fit to it.
    Slip,
}

/// The app.
pub struct TracksimApp {
    /// The state, shared with the scripting hook on the web.
    pub session: Rc<RefCell<Session>>,
    /// The view shown.
    pub tab: Tab,
    /// Playback running.
    pub playing: bool,
    /// Presentation zoom (1 = normal).
    pub zoom: f32,
    /// Files arriving from dialogs.
    pub inbox: Inbox,
    /// A one-line status (saved, copied).
    pub status: String,
    /// Narrow layout: controls shown.
    pub controls_open: bool,
    /// Show the recompute time in the playback bar (off in image snapshots: it varies).
    pub show_timing: bool,
    /// The path view's overlays.
    pub path_view: views::path::PathViewState,
    /// The fit view's choices.
    pub fit_view: views::fit::FitViewState,
    /// The slip view's choices.
    pub slip_view: views::slip::SlipViewState,
}

impl TracksimApp {
    /// An app showing `session` (tests and the shells).
    pub fn with_session(session: Session) -> Self {
        Self {
            session: Rc::new(RefCell::new(session)),
            tab: Tab::Path,
            playing: false,
            zoom: 1.0,
            inbox: Inbox::default(),
            status: String::new(),
            controls_open: false,
            show_timing: true,
            path_view: Default::default(),
            fit_view: Default::default(),
            slip_view: Default::default(),
        }
    }

    /// The app eframe starts: settings from the link if there is one, else the last session's.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        let mut settings = None;
        let mut note = String::new();
        if let Some(fragment) = platform::url_fragment() {
            match share::parse_fragment(&fragment) {
                Ok(s) => settings = Some(s),
                Err(e) => note = e,
            }
        }
        if settings.is_none() {
            settings = cc
                .storage
                .and_then(|s| s.get_string(STORAGE_KEY))
                .and_then(|text| serde_json::from_str::<crate::Settings>(&text).ok())
                .filter(|s| s.config.validate().is_ok());
        }
        let app = Self::with_session(Session::new(settings.unwrap_or_default()));
        if let Some(memory) = cc
            .storage
            .and_then(|s| s.get_string(COLUMNS_KEY))
            .and_then(|text| serde_json::from_str(&text).ok())
        {
            app.session.borrow_mut().column_memory = memory;
        }
        if !note.is_empty() {
            app.session.borrow_mut().last_error = Some(note);
        }
        app
    }

    fn take_incoming(&mut self, ctx: &egui::Context) {
        let dropped: Vec<egui::DroppedFileHandle> = ctx.input(|i| i.raw.dropped_files.clone());
        for f in dropped {
            platform::read_dropped(f, &self.inbox, ctx);
        }
        let incoming: Vec<_> = self.inbox.borrow_mut().drain(..).collect();
        let mut s = self.session.borrow_mut();
        for f in incoming {
            let r = f.text.and_then(|text| match f.kind {
                FileKind::Measured => {
                    if tracksim_core::slip::SlipTable::looks_like(&text) {
                        self.tab = Tab::Slip;
                    }
                    s.load_csv(&f.name, &text)
                }
                FileKind::Params => s.import_params(&text),
            });
            match r {
                Ok(()) => self.status = format!("loaded {}", f.name),
                Err(e) => {
                    s.last_error = Some(if e.starts_with(&f.name) {
                        e
                    } else {
                        format!("{}: {e}", f.name)
                    })
                }
            }
        }
    }

    /// The whole UI for one frame.
    pub fn show(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        ctx.set_zoom_factor(self.zoom);
        self.take_incoming(&ctx);
        let busy_run = self.session.borrow_mut().update();
        let busy_fit = self.session.borrow_mut().update_fit();
        let busy_fit = self.session.borrow_mut().update_slip_fit() || busy_fit;
        let busy = busy_run || busy_fit;
        if busy {
            ctx.request_repaint();
        }
        if self.playing {
            let dt = f64::from(ctx.input(|i| i.stable_dt)).min(0.1);
            let mut s = self.session.borrow_mut();
            let t_end = s.end_point().map_or(0.0, |e| e.t);
            s.playback_t += dt;
            if s.playback_t > t_end {
                s.playback_t = 0.0;
            }
            ctx.request_repaint();
        }
        let narrow = ctx.content_rect().width() < NARROW_WIDTH;

        egui::Panel::top("top").show(ui, |ui| self.top_bar(ui, narrow));
        egui::Panel::bottom("playback").show(ui, |ui| self.playback_bar(ui));
        if narrow {
            if self.controls_open {
                egui::Panel::top("controls_narrow")
                    .resizable(true)
                    .default_size(280.0)
                    .show(ui, |ui| {
                        egui::ScrollArea::vertical().show(ui, |ui| self.controls(ui));
                    });
            }
        } else {
            egui::Panel::left("controls")
                .resizable(true)
                .default_size(330.0)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical().show(ui, |ui| self.controls(ui));
                });
        }
        egui::CentralPanel::default().show(ui, |ui| {
            self.messages(ui);
            // wrapped, so that on a phone the tabs take two lines instead of widening the view
            ui.horizontal_wrapped(|ui| {
                ui.selectable_value(&mut self.tab, Tab::Path, "X-Y path");
                ui.selectable_value(&mut self.tab, Tab::TimeSeries, "Time series");
                ui.selectable_value(&mut self.tab, Tab::Terms, "Model terms");
                ui.selectable_value(&mut self.tab, Tab::Sizing, "Motor sizing (paper B)");
                ui.selectable_value(&mut self.tab, Tab::Fit, "Fit & sensitivity");
                ui.selectable_value(&mut self.tab, Tab::Slip, "Slip (real robot)");
            });
            ui.separator();
            match self.tab {
                Tab::Path => {
                    views::path::show(ui, &mut self.session.borrow_mut(), &mut self.path_view)
                }
                Tab::TimeSeries => views::time_series::show(ui, &mut self.session.borrow_mut()),
                Tab::Terms => views::terms::show(ui, &mut self.session.borrow_mut()),
                Tab::Sizing => views::sizing::show(ui, &mut self.session.borrow_mut()),
                Tab::Fit => {
                    views::fit::show(ui, &mut self.session.borrow_mut(), &mut self.fit_view)
                }
                Tab::Slip => {
                    views::slip::show(ui, &mut self.session.borrow_mut(), &mut self.slip_view)
                }
            }
        });
        // error figures of big overlays: computed at the end of the first frame without a new run
        if self.session.borrow_mut().end_frame() {
            ctx.request_repaint();
        }
    }

    fn top_bar(&mut self, ui: &mut egui::Ui, narrow: bool) {
        ui.horizontal_wrapped(|ui| {
            ui.heading("tracksim");
            if narrow {
                ui.toggle_value(&mut self.controls_open, "Controls");
            }
            let current = self.session.borrow().settings.preset.clone();
            egui::ComboBox::from_label("preset")
                .selected_text(current.as_str())
                .show_ui(ui, |ui| {
                    for p in presets::PRESETS {
                        if ui
                            .selectable_label(p.name == current, p.name)
                            .on_hover_text(p.description)
                            .clicked()
                        {
                            let _ = self.session.borrow_mut().load_preset(p.name);
                        }
                    }
                });
            if ui.button("Reset to preset").clicked() {
                let _ = self.session.borrow_mut().load_preset(&current);
            }
            ui.separator();
            let open = ui
                .button("Open CSV…")
                .on_hover_text("a measured run: t, x, y (m) [, psi, w_l, w_r]");
            self.record_rect(ui, "open_csv", open.rect);
            if open.clicked() {
                platform::open_file(FileKind::Measured, &self.inbox, ui.ctx());
            }
            if ui.button("Export run CSV").clicked() {
                let text = self
                    .session
                    .borrow()
                    .run
                    .as_ref()
                    .map(tracksim_core::Run::to_csv);
                if let Some(text) = text {
                    self.report(platform::save_file("tracksim-run.csv", &text));
                }
            }
            if ui.button("Export parameters").clicked() {
                let text = self.session.borrow().params_json();
                self.report(platform::save_file("tracksim-parameters.json", &text));
            }
            if ui.button("Load parameters…").clicked() {
                platform::open_file(FileKind::Params, &self.inbox, ui.ctx());
            }
            if ui
                .button("Copy link")
                .on_hover_text("a link whose URL holds every parameter")
                .clicked()
            {
                let link = platform::share_link(&share::fragment(&self.session.borrow().settings));
                ui.ctx().copy_text(link);
                self.status = "link copied".into();
            }
            ui.separator();
            ui.label("Text size");
            if ui.button("A−").clicked() {
                self.zoom = (self.zoom - 0.25).max(0.75);
            }
            if ui
                .button("A+")
                .on_hover_text("presentation zoom for projectors")
                .clicked()
            {
                self.zoom = (self.zoom + 0.25).min(3.0);
            }
        });
    }

    fn record_rect(&self, ui: &egui::Ui, name: &str, r: egui::Rect) {
        let z = ui.ctx().zoom_factor();
        self.session.borrow_mut().ui_rects.insert(
            name.into(),
            [r.min.x * z, r.min.y * z, r.width() * z, r.height() * z],
        );
    }

    fn report(&mut self, r: Result<String, String>) {
        match r {
            Ok(m) => self.status = m,
            Err(e) => self.session.borrow_mut().last_error = Some(e),
        }
    }

    fn messages(&mut self, ui: &mut egui::Ui) {
        let s = self.session.borrow();
        if let Some(p) = s.run_progress() {
            ui.add(egui::ProgressBar::new(p as f32).text(format!(
                "computing the run {:.0} % (the last run stays on screen)",
                100.0 * p
            )));
        }
        if let Some(p) = s.table_progress() {
            ui.add(egui::ProgressBar::new(p as f32).text(format!(
                "characterising the drive (inverse database) {:.0} %",
                100.0 * p
            )));
        }
        if let Some(e) = &s.last_error {
            ui.label(RichText::new(format!("Error: {e}")).color(Color32::from_rgb(220, 50, 50)));
        }
        if !self.status.is_empty() {
            ui.label(RichText::new(&self.status).weak());
        }
    }

    fn playback_bar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            if self.show_timing {
                ui.label(
                    RichText::new(format!("run {:.1} ms", self.session.borrow().recompute_ms))
                        .weak(),
                )
                .on_hover_text("wall time of the last recompute");
            }
            if ui
                .button(if self.playing { "Pause" } else { "Play" })
                .clicked()
            {
                self.playing = !self.playing;
            }
            let mut s = self.session.borrow_mut();
            let t_end = s.end_point().map_or(0.0, |e| e.t);
            ui.add(
                egui::Slider::new(&mut s.playback_t, 0.0..=t_end.max(1e-3))
                    .text("playback time")
                    .suffix(" s"),
            );
            if let Some(sm) = s.playback_sample() {
                ui.label(format!(
                    "x {:.3} m  y {:.3} m  ψ {:.3} rad  u {:.3} m/s  w {:.3} rad/s",
                    sm.x, sm.y, sm.psi, sm.u, sm.w
                ));
            }
        });
    }

    /// A slider for `key`: its typical range and scale and its unit from the core's registry
    /// ([`ParamSpec::typical`](tracksim_core::config::ParamSpec::typical)).
    fn param(&mut self, ui: &mut egui::Ui, key: &str, label: &str) {
        let Some(spec) = config::spec(key) else {
            return;
        };
        let typical = spec.typical();
        let mut s = self.session.borrow_mut();
        let mut v = (spec.get)(&s.settings.config);
        // a value outside the slider's typical range widens it: the slider never shows (or
        // silently sets) a clamped value
        let lo = typical.lo.min(v);
        let hi = typical.hi.max(v);
        let unit = if spec.unit == "-" {
            String::new()
        } else {
            format!(" {}", spec.unit)
        };
        let r = ui
            .add(
                egui::Slider::new(&mut v, lo..=hi)
                    .logarithmic(typical.decades)
                    .text(label)
                    .suffix(unit),
            )
            .on_hover_text(format!(
                "`{key}`: {}; valid range {}",
                spec.description,
                spec.range_text()
            ));
        if r.changed() {
            let _ = s.set_param(key, v);
        }
    }

    fn input_slider(
        &mut self,
        ui: &mut egui::Ui,
        key: &str,
        label: &str,
        range: (f64, f64),
        unit: &str,
        integer: bool,
    ) {
        let mut s = self.session.borrow_mut();
        let mut v = s.settings.get(key).unwrap_or(0.0);
        let (lo, hi) = (range.0.min(v), range.1.max(v));
        let mut slider = egui::Slider::new(&mut v, lo..=hi).text(label).suffix(unit);
        if integer {
            slider = slider.integer();
        }
        if ui.add(slider).changed() {
            let _ = s.set_param(key, v);
        }
    }

    /// The sliders of input `mode`.
    fn input_sliders(&mut self, ui: &mut egui::Ui, mode: InputMode) {
        match mode {
            InputMode::Sprockets => {
                self.input_slider(
                    ui,
                    "omega_l",
                    "ω_L left sprocket",
                    (-10.0, 10.0),
                    " rad/s",
                    false,
                );
                self.input_slider(
                    ui,
                    "omega_r",
                    "ω_R right sprocket",
                    (-10.0, 10.0),
                    " rad/s",
                    false,
                );
            }
            InputMode::Bytes => {
                self.input_slider(ui, "ch2", "Ch2 throttle", (0.0, 255.0), "", true);
                self.input_slider(ui, "ch4", "Ch4 steering", (0.0, 255.0), "", true);
                ui.horizontal(|ui| {
                    ui.label(RichText::new("128 = neutral; Ch4 > 128 turns right").small());
                    if ui.small_button("Ch4 neutral").clicked() {
                        let _ = self.session.borrow_mut().set_param("ch4", 128.0);
                    }
                });
            }
            InputMode::Induction => {
                ui.label(
                    RichText::new(
                        "Paper B's crawler: each side's induction motor under field-oriented speed control; \
                         the wheel-speed references are the preset's (time series show wheel speeds, torques, currents, powers).",
                    )
                    .small(),
                );
            }
            InputMode::Target => {
                self.input_slider(ui, "v", "V desired speed", (0.0, 1.5), " m/s", false);
                self.input_slider(
                    ui,
                    "rho",
                    "ρ desired radius (+ right)",
                    (-10.0, 10.0),
                    " m",
                    false,
                );
            }
        }
    }

    /// The control panel.
    pub fn controls(&mut self, ui: &mut egui::Ui) {
        ui.heading("Input");
        let mode = self.session.borrow().settings.mode;
        ui.horizontal_wrapped(|ui| {
            let has_induction = self.session.borrow().settings.has_induction();
            for m in [
                InputMode::Sprockets,
                InputMode::Bytes,
                InputMode::Target,
                InputMode::Induction,
            ] {
                if m == InputMode::Induction && !has_induction {
                    continue;
                }
                if ui.selectable_label(mode == m, m.label()).clicked() && mode != m {
                    let mut s = self.session.borrow_mut();
                    s.settings.mode = m;
                    s.update();
                }
            }
        });
        let schedule = self
            .session
            .borrow()
            .settings
            .active_schedule()
            .map(|t| (t.len(), t.last_time_s()));
        if let Some((rows, last)) = schedule {
            ui.label(format!(
                "driven by a timed schedule: {rows} rows, 0 to {last} s (the sliders are not used)"
            ));
            if ui.button("Use constant values instead").clicked() {
                self.session.borrow_mut().clear_schedule();
            }
        }
        ui.add_enabled_ui(schedule.is_none(), |ui| self.input_sliders(ui, mode));

        ui.separator();
        ui.heading("Soil");
        let soil_name = self.session.borrow().settings.soil.clone();
        egui::ComboBox::from_label("soil preset")
            .selected_text(&soil_name)
            .show_ui(ui, |ui| {
                for sp in soil::SOIL_PRESETS {
                    if ui
                        .selectable_label(sp.name == soil_name, sp.name)
                        .on_hover_text(sp.description)
                        .clicked()
                    {
                        let mut s = self.session.borrow_mut();
                        let _ = s.settings.set_soil(sp.name);
                        s.update();
                    }
                }
            });
        self.param(ui, "c", "c cohesion");
        self.param(ui, "phi", "φ friction angle");
        self.param(ui, "K", "K shear modulus");
        self.param(ui, "mu_x", "μ_x resistance");
        self.param(ui, "mu_y", "μ_y lateral friction");
        if let Some(b) = self.session.borrow().settings.config.params.soil.bekker {
            ui.label(
                RichText::new(format!(
                    "Bekker: n {}, k_c {} N/m^(n+1), k_φ {} N/m^(n+2) (not used: no sinkage in this model)",
                    b.n, b.k_c, b.k_phi
                ))
                .small(),
            );
        }

        ui.separator();
        ui.heading("Vehicle");
        self.param(ui, "m", "m mass");
        self.param(ui, "I", "I yaw inertia");
        self.param(ui, "b", "b half track");
        self.param(ui, "l", "l half length");
        self.param(ui, "r", "r sprocket radius");
        self.param(ui, "A", "A contact area");
        self.param(ui, "V0", "V0 initial speed");

        ui.separator();
        ui.heading("Slope");
        self.param(ui, "grade", "grade (rise/run)");
        self.param(ui, "grade_dir", "uphill direction");

        ui.separator();
        ui.heading("Run");
        self.param(ui, "t_end", "duration");
        self.param(ui, "dt", "RK4 step");
        self.param(ui, "v_eps", "stick-band speed");
        {
            let mut s = self.session.borrow_mut();
            let mut adaptive = s.settings.config.run.integrator == config::IntegratorKind::Adaptive;
            let r = ui.checkbox(
                &mut adaptive,
                "adaptive integrator (byte and target runs always use it)",
            );
            let mut printed = !s.settings.config.params.velocity_coupling;
            let r2 = ui
                .checkbox(&mut printed, "paper A's eqs 1-2 as printed (no v w, u w terms)")
                .on_hover_text("teaching option: without the coupling terms v stays 0 and the turning centre never shifts");
            if r.changed() {
                s.settings.config.run.integrator = if adaptive {
                    config::IntegratorKind::Adaptive
                } else {
                    config::IntegratorKind::Rk4
                };
                s.update();
            }
            if r2.changed() {
                let _ = s.set_param("as_printed", if printed { 1.0 } else { 0.0 });
            }
        }
        egui::CollapsingHeader::new("Drive train (byte and target runs)").show(ui, |ui| {
            self.param(ui, "V_batt", "battery");
            self.param(ui, "R_a", "armature resistance");
            self.param(ui, "k_e", "back-EMF constant");
            self.param(ui, "k_t", "torque constant");
            self.param(ui, "N", "gear ratio");
            self.param(ui, "eta", "gear efficiency");
            self.param(ui, "dead_band", "channel dead band");
        });

        ui.separator();
        self.measured_panel(ui);
    }

    fn measured_panel(&mut self, ui: &mut egui::Ui) {
        use tracksim_core::measurement::placement::Placement;
        ui.heading("Measured runs");
        ui.label(
            RichText::new(
                "Open CSV… or drop a file on the page: t,x,y[,psi] logs (units in the header: s/ms/us/ns, m/cm/mm, rad/deg), \
                 ROS odometry exports, GPS lat/lon (projected to metres), IMU yaw rate, w_l/w_r.",
            )
            .small(),
        );
        self.column_picker(ui);
        let mut remove = None;
        let mut place: Option<(usize, Placement)> = None;
        let mut start_at = None;
        {
            let s = self.session.borrow();
            for (i, o) in s.overlays.iter().enumerate() {
                ui.horizontal(|ui| {
                    ui.colored_label(views::COLORS[i % views::COLORS.len()], "——");
                    ui.label(&o.measured.name);
                    if ui.small_button("Remove").clicked() {
                        remove = Some(i);
                    }
                });
                if let Some(n) = o.measured.notes.first() {
                    ui.label(RichText::new(n).small());
                }
                for n in o.measured.notes.iter().skip(1) {
                    ui.label(RichText::new(n).small().weak());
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
                match o.error.trajectory {
                    Some(t) => {
                        let pct = |p: Option<f64>| {
                            p.map(|p| format!("{p:.2} % of extent"))
                                .unwrap_or_else(|| "no extent for a %".into())
                        };
                        ui.label(format!(
                            "time-aligned RMS {:.3} m = {}; path-aligned RMS {:.3} m = {} ({})",
                            t.rms_m,
                            pct(t.rms_percent),
                            t.path_rms_m,
                            pct(t.path_rms_percent),
                            o.measured.placement.describe()
                        ));
                    }
                    None => {
                        ui.label("no overlap in time with the run");
                    }
                }
                if let Some((l, r)) = o.error.omega_percent {
                    ui.label(format!(
                        "sprocket speed RMS % error: left {l:.2} %, right {r:.2} %"
                    ));
                }
            }
            if !s.overlays.is_empty() {
                ui.label(
                    RichText::new(
                        "Time-aligned: the prediction at each measured time; path-aligned: each measured point to the nearest \
                         predicted point. Extent: the measured path's bounding-box diagonal.",
                    )
                    .small(),
                );
            }
        }
        let mut s = self.session.borrow_mut();
        if let Some(i) = remove {
            s.remove_overlay(i);
        }
        if let Some((i, how)) = place {
            if let Err(e) = s.set_placement(i, how) {
                s.last_error = Some(e);
            }
        }
        if let Some(i) = start_at {
            if let Err(e) = s.start_run_at_log(i) {
                s.last_error = Some(e);
            }
        }
    }

    /// Ask which columns of a log are time, x and y (and their units) when their names are not
    /// recognised; the choice is remembered for logs with the same header.
    fn column_picker(&mut self, ui: &mut egui::Ui) {
        let Some(mut p) = self.session.borrow().pending_columns.clone() else {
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
            for (role, units) in [
                ("t", &["s", "ms", "us", "ns"][..]),
                ("x", &["m", "cm", "mm"][..]),
                ("y", &["m", "cm", "mm"][..]),
            ] {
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
        let mut s = self.session.borrow_mut();
        if cancel {
            s.pending_columns = None;
            s.last_error = None;
        } else if load {
            let _ = s.load_csv_with(&p.name.clone(), &p.text.clone(), &p.choice);
        } else {
            s.pending_columns = Some(p);
        }
    }
}

impl TracksimApp {}

impl eframe::App for TracksimApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        if let Some(cpu) = frame.info().cpu_usage {
            self.session.borrow_mut().frame_ms = f64::from(cpu) * 1e3;
        }
        self.show(ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        if let Ok(text) = serde_json::to_string(&self.session.borrow().settings) {
            storage.set_string(STORAGE_KEY, text);
        }
        if let Ok(text) = serde_json::to_string(&self.session.borrow().column_memory) {
            storage.set_string(COLUMNS_KEY, text);
        }
    }

    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(&mut *self)
    }
}
