//! The egui UI: controls, the X-Y path with the vehicle and its forces, time series, the model's
//! terms, measured overlays, exports. It only calls [`Session`]; no physics here.

use std::{cell::RefCell, rc::Rc};

use egui::{Color32, RichText};
use egui_plot::{Arrows, Legend, Line, Plot, PlotPoints, Points, Polygon, VLine};
use tracksim_core::{config, presets, soil, Sample};

use crate::plot_axes::readable;
use crate::{
    footprint::footprint,
    platform::{self, FileKind, Inbox},
    session::Session,
    settings::InputMode,
    share,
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
    /// Draw the force arrows, the lateral friction and the centre of rotation.
    pub teaching: bool,
    /// Files arriving from dialogs.
    pub inbox: Inbox,
    /// A one-line status (saved, copied).
    pub status: String,
    /// Narrow layout: controls shown.
    pub controls_open: bool,
    /// Show the recompute time in the playback bar (off in image snapshots: it varies).
    pub show_timing: bool,
    /// Fit panel: which keys are free, the clock offset, the measurement, the +-% of the study.
    pub fit_free: Vec<bool>,
    /// Fit a clock offset too.
    pub fit_offset: bool,
    /// Fit the shape alone (path-aligned), ignoring the clocks.
    pub fit_path_aligned: bool,
    /// Index of the measurement to fit.
    pub fit_overlay: usize,
    /// Sensitivity +-percent.
    pub sens_percent: f64,
    /// The slip view's state.
    pub slip_view: crate::views::slip::SlipViewState,
    /// Draw the vehicle's outline at every tenth of the run on the X-Y path.
    pub ghosts: bool,
}

/// Footprints on the X-Y path: the outline at `GHOSTS + 1` evenly spaced times.
const GHOSTS: usize = 10;

const COLORS: [Color32; 6] = [
    Color32::from_rgb(230, 120, 20),
    Color32::from_rgb(40, 160, 90),
    Color32::from_rgb(200, 60, 160),
    Color32::from_rgb(20, 150, 200),
    Color32::from_rgb(160, 120, 40),
    Color32::from_rgb(120, 90, 220),
];

impl TracksimApp {
    /// An app showing `session` (tests and the shells).
    pub fn with_session(session: Session) -> Self {
        Self {
            session: Rc::new(RefCell::new(session)),
            tab: Tab::Path,
            playing: false,
            zoom: 1.0,
            teaching: true,
            inbox: Inbox::default(),
            status: String::new(),
            controls_open: false,
            show_timing: true,
            fit_free: crate::session::FIT_KEYS
                .iter()
                .map(|k| matches!(*k, "mu_y" | "K"))
                .collect(),
            fit_offset: true,
            fit_path_aligned: false,
            fit_overlay: 0,
            sens_percent: 10.0,
            slip_view: Default::default(),
            ghosts: true,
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
                Tab::Path => self.path_view(ui),
                Tab::TimeSeries => self.time_series(ui),
                Tab::Terms => self.terms(ui),
                Tab::Sizing => self.sizing(ui),
                Tab::Fit => self.fit_view(ui),
                Tab::Slip => {
                    let mut s = self.session.borrow_mut();
                    crate::views::slip::show(ui, &mut s, &mut self.slip_view);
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
                    ui.colored_label(COLORS[i % COLORS.len()], "——");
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

    fn path_view(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.checkbox(&mut self.teaching, "forces, lateral friction, centre of rotation");
            ui.checkbox(&mut self.ghosts, "footprints").on_hover_text("the vehicle's outline at every tenth of the run");
            ui.label(RichText::new("thrust green, resistance red (1 m per 1000 N); lateral friction orange; centre of rotation violet").small());
        });
        let s = self.session.borrow();
        let Some(run) = &s.run else {
            ui.label("no run yet");
            return;
        };
        let path = decimate(&run.samples, 2000, |p| [p.x, p.y]);
        let params = s.settings.config.params;
        let at = s.playback_sample().copied();
        let teaching = self.teaching;
        let ghosts = self.ghosts && !run.samples.is_empty();
        let plot = readable(Plot::new("xy"), "X (m)", "Y (m)")
            .data_aspect(1.0)
            .legend(Legend::default())
            .show(ui, |p| {
                p.line(
                    Line::new("prediction", PlotPoints::from(path))
                        .color(Color32::from_rgb(60, 110, 220))
                        .width(2.0),
                );
                for (i, o) in s.overlays.iter().enumerate() {
                    // the decimated path (exact to a pixel), borrowed: no copy per frame
                    p.line(
                        Line::new(
                            o.measured.name.clone(),
                            PlotPoints::Borrowed(&o.measured.display),
                        )
                        .color(COLORS[i % COLORS.len()])
                        .width(1.5),
                    );
                }
                if let (Some(first), Some(last)) = (run.samples.first(), run.samples.last()) {
                    p.points(
                        Points::new("start", vec![[first.x, first.y]])
                            .radius(5.0)
                            .color(Color32::from_rgb(40, 170, 40)),
                    );
                    p.points(
                        Points::new("end", vec![[last.x, last.y]])
                            .radius(5.0)
                            .color(Color32::from_rgb(200, 40, 40)),
                    );
                }
                if ghosts {
                    // the vehicle's outline at eleven evenly spaced times: a pivot turn or a
                    // skid shows at a glance, without scrubbing
                    let n = run.samples.len();
                    for k in 0..=GHOSTS {
                        let sm = &run.samples[k * (n - 1) / GHOSTS];
                        let f = footprint(&params, sm);
                        p.polygon(
                            Polygon::new("footprints", PlotPoints::from(f.body))
                                .stroke((1.0, Color32::from_rgba_unmultiplied(150, 150, 170, 110)))
                                .fill_color(Color32::TRANSPARENT),
                        );
                        p.line(
                            Line::new(
                                "footprints",
                                PlotPoints::from(vec![f.heading.from, f.heading.to]),
                            )
                            .color(Color32::from_rgba_unmultiplied(150, 150, 170, 110)),
                        );
                    }
                }
                if let Some(sm) = at {
                    draw_vehicle(p, &params, &sm, teaching);
                }
            });
        drop(s);
        self.record_rect(ui, "xy-plot", plot.response.rect);
    }

    fn time_series(&mut self, ui: &mut egui::Ui) {
        let s = self.session.borrow();
        let Some(run) = &s.run else { return };
        let t_now = s.playback_t;
        let extra = |name: &str| run.extra_columns.iter().position(|c| c == name);
        let mut panels: Vec<(&str, Vec<Series<'_>>)> = vec![
            (
                "speeds (m/s)",
                vec![
                    ("u", decimate(&run.samples, 1500, |p| [p.t, p.u])),
                    ("v", decimate(&run.samples, 1500, |p| [p.t, p.v])),
                ],
            ),
            (
                "yaw rate w (rad/s)",
                vec![("w", decimate(&run.samples, 1500, |p| [p.t, p.w]))],
            ),
            (
                "slip",
                vec![
                    ("slip_l", decimate(&run.samples, 1500, |p| [p.t, p.slip_l])),
                    ("slip_r", decimate(&run.samples, 1500, |p| [p.t, p.slip_r])),
                ],
            ),
            (
                "thrust (N)",
                vec![
                    ("F_L", decimate(&run.samples, 1500, |p| [p.t, p.f_l])),
                    ("F_R", decimate(&run.samples, 1500, |p| [p.t, p.f_r])),
                ],
            ),
            (
                "turning-centre offset d_s (m)",
                vec![("d_s", decimate(&run.samples, 1500, |p| [p.t, p.d_s]))],
            ),
        ];
        if let (Some(tl), Some(tr)) = (extra("torque_l"), extra("torque_r")) {
            panels.push((
                "driving-wheel torque (N m)",
                vec![
                    (
                        "torque_l",
                        decimate(&run.samples, 1500, |p| [p.t, p.extra[tl]]),
                    ),
                    (
                        "torque_r",
                        decimate(&run.samples, 1500, |p| [p.t, p.extra[tr]]),
                    ),
                ],
            ));
        }
        if let (Some(il), Some(ir)) = (extra("i_l"), extra("i_r")) {
            panels.push((
                "motor currents (A)",
                vec![
                    ("i_l", decimate(&run.samples, 1500, |p| [p.t, p.extra[il]])),
                    ("i_r", decimate(&run.samples, 1500, |p| [p.t, p.extra[ir]])),
                ],
            ));
        }
        let h = ((ui.available_height() - 10.0) / panels.len() as f32).max(150.0);
        let link = egui::Id::unique("time-link");
        egui::ScrollArea::vertical().show(ui, |ui| {
            for (title, lines) in panels {
                ui.label(title);
                // the title above says what it is; the axis says the unit
                let unit = title
                    .rsplit_once('(')
                    .map_or("-", |(_, u)| u.trim_end_matches(')'));
                readable(Plot::new(title), "t (s)", unit)
                    .height(h - 20.0)
                    .legend(Legend::default())
                    .link_axis(link, [true, false])
                    .link_cursor(link, [true, false])
                    .y_axis_min_width(48.0)
                    .include_y(0.0)
                    .show(ui, |p| {
                        for (name, pts) in lines {
                            p.line(Line::new(name, PlotPoints::from(pts)));
                        }
                        p.vline(VLine::new("now", t_now).color(Color32::from_rgb(230, 180, 40)));
                    });
            }
        });
    }

    fn terms(&mut self, ui: &mut egui::Ui) {
        let s = self.session.borrow();
        let Some(sm) = s.playback_sample() else {
            return;
        };
        ui.label(format!("Model terms at t = {:.2} s", sm.t));
        egui::Grid::new("terms")
            .striped(true)
            .num_columns(4)
            .show(ui, |ui| {
                for (name, value, unit, eq) in [
                    (
                        "slip left i_L",
                        sm.slip_l,
                        "",
                        "i = (r ω − V) / max(|r ω|, |V|, v_ε)",
                    ),
                    (
                        "slip right i_R",
                        sm.slip_r,
                        "",
                        "V_L = u − b w,  V_R = u + b w",
                    ),
                    (
                        "thrust F_L",
                        sm.f_l,
                        "N",
                        "F = F_max sign(i) [1 − K/(|i| L) (1 − e^(−|i| L/K))]",
                    ),
                    ("thrust F_R", sm.f_r, "N", "F_max = A c + W_t tan φ"),
                    (
                        "resistance R_L",
                        sm.r_l,
                        "N",
                        "R = μ_x W_t, against the track's ground speed",
                    ),
                    ("resistance R_R", sm.r_r, "N", ""),
                    (
                        "lateral force F_lat",
                        sm.f_lat,
                        "N",
                        "F_lat = 4 f_y d_s (Coulomb limit)",
                    ),
                    (
                        "lateral moment M_lat",
                        sm.m_lat,
                        "N m",
                        "M_lat = −2 f_y (l² − d_s²) sign(w)",
                    ),
                    (
                        "turning-centre offset d_s",
                        sm.d_s,
                        "m",
                        "d_s = clamp(−v / w, −l, l)",
                    ),
                    (
                        "forward speed u",
                        sm.u,
                        "m/s",
                        "m (u' − v w) = F_L + F_R − R_L − R_R",
                    ),
                    ("lateral speed v", sm.v, "m/s", "m (v' + u w) = F_lat"),
                    (
                        "yaw rate w",
                        sm.w,
                        "rad/s",
                        "I w' = b (F_R − R_R) − b (F_L − R_L) + M_lat",
                    ),
                    ("sprocket power P_L", sm.p_l, "W", "P = F r ω"),
                    ("sprocket power P_R", sm.p_r, "W", ""),
                ] {
                    ui.label(name);
                    ui.label(RichText::new(format!("{value:.4}")).monospace());
                    ui.label(unit);
                    ui.label(RichText::new(eq).small());
                    ui.end_row();
                }
            });
        ui.label(
            RichText::new(
                "Why the path bends: the faster track's thrust minus its resistance, times b, turns the vehicle against \
                 M_lat; the lateral force needed for the turn shifts the turning centre forward by d_s.",
            )
            .small(),
        );
    }
}

impl TracksimApp {
    fn fit_view(&mut self, ui: &mut egui::Ui) {
        use crate::session::FIT_KEYS;
        egui::ScrollArea::vertical().show(ui, |ui| {
            ui.heading("Fit parameters to a measured run");
            let names: Vec<String> = self.session.borrow().overlays.iter().map(|o| o.measured.name.clone()).collect();
            if names.is_empty() {
                ui.label("Load a measured run first (Open CSV… or drop a file).");
            } else {
                self.fit_overlay = self.fit_overlay.min(names.len() - 1);
                egui::ComboBox::from_label("measurement")
                    .selected_text(names[self.fit_overlay].as_str())
                    .show_ui(ui, |ui| {
                        for (i, n) in names.iter().enumerate() {
                            ui.selectable_value(&mut self.fit_overlay, i, n.as_str());
                        }
                    });
                ui.horizontal_wrapped(|ui| {
                    ui.label("free:");
                    for (k, key) in FIT_KEYS.iter().enumerate() {
                        ui.checkbox(&mut self.fit_free[k], *key);
                    }
                    ui.checkbox(&mut self.fit_offset, "clock offset (±1 s)");
                    ui.checkbox(&mut self.fit_path_aligned, "path-aligned (shape only, no clocks)");
                    if self.fit_path_aligned {
                        self.fit_offset = false;
                    }
                });
                ui.label(RichText::new("Bounds: a quarter to four times the current value, within the valid range. Bounded Levenberg-Marquardt from 3 starts on the time-aligned position error; the runs use the adaptive integrator.").small());
                let running = self.session.borrow().fit_progress();
                ui.horizontal(|ui| {
                    if let Some(p) = running {
                        ui.add(egui::ProgressBar::new(p as f32).text(format!("fitting {:.0} %", 100.0 * p)).desired_width(240.0));
                        if ui.button("Cancel").clicked() {
                            self.session.borrow_mut().cancel_fit();
                        }
                    } else if ui.button("Fit").clicked() {
                        let keys: Vec<&str> = FIT_KEYS.iter().zip(&self.fit_free).filter(|(_, f)| **f).map(|(k, _)| *k).collect();
                        let mut s = self.session.borrow_mut();
                        if let Err(e) = s.start_fit(self.fit_overlay, &keys, self.fit_offset, self.fit_path_aligned) {
                            s.last_error = Some(e);
                        }
                    }
                });
            }
            let result = self.session.borrow().fit_result.clone();
            if let Some((r, overlay, path)) = result {
                egui::Grid::new("fit").striped(true).num_columns(5).show(ui, |ui| {
                    for h in ["parameter", "before", "fitted", "std error", "identifiable"] {
                        ui.strong(h);
                    }
                    ui.end_row();
                    for p in &r.params {
                        ui.label(&p.key);
                        ui.label(RichText::new(format!("{:.6}", p.initial)).monospace());
                        ui.label(RichText::new(format!("{:.6}", p.value)).monospace());
                        ui.label(RichText::new(format!("{:.2e}", p.std_error)).monospace());
                        ui.label(if p.identifiable { "yes" } else { "NO" });
                        ui.end_row();
                    }
                });
                ui.label(format!(
                    "time-aligned RMS position error {:.4} m before, {:.4} m after ({} iterations, {} runs)",
                    r.rms_before_m, r.rms_after_m, r.iterations, r.simulations
                ));
                for n in &r.notes {
                    ui.label(RichText::new(n).color(Color32::from_rgb(220, 140, 40)));
                }
                if ui.button("Apply (put the fitted values on the sliders)").clicked() {
                    let mut s = self.session.borrow_mut();
                    if let Err(e) = s.apply_fit() {
                        s.last_error = Some(e);
                    }
                }
                let s = self.session.borrow();
                let before = s.run.as_ref().map(|r| decimate(&r.samples, 1500, |p| [p.x, p.y])).unwrap_or_default();
                let meas: Vec<[f64; 2]> = s.overlays.get(overlay).map(|o| o.measured.path.iter().map(|q| [q[1], q[2]]).collect()).unwrap_or_default();
                let after: Vec<[f64; 2]> = path.iter().map(|q| [q[1], q[2]]).collect();
                readable(Plot::new("fit-paths"), "X (m)", "Y (m)").data_aspect(1.0).height(300.0).legend(Legend::default()).show(ui, |p| {
                    p.line(Line::new("measured", PlotPoints::from(meas)).color(COLORS[0]));
                    p.line(Line::new("on screen (before applying)", PlotPoints::from(before)).color(Color32::from_rgb(60, 110, 220)));
                    p.line(Line::new("fitted", PlotPoints::from(after)).color(Color32::from_rgb(40, 170, 40)));
                });
            }
            ui.separator();
            ui.heading("Sensitivity of the path");
            ui.horizontal(|ui| {
                ui.add(egui::Slider::new(&mut self.sens_percent, 1.0..=50.0).text("± percent").suffix(" %"));
                if ui.button("Compute").clicked() {
                    let mut s = self.session.borrow_mut();
                    if let Err(e) = s.run_sensitivity(self.sens_percent) {
                        s.last_error = Some(e);
                    }
                }
            });
            let s = self.session.borrow();
            if let Some((pct, rows)) = &s.sensitivity {
                ui.label(format!("End-point change for −{pct} % / +{pct} % of each parameter (tornado, largest on top) and the fan of varied paths."));
                let n = rows.len();
                let bars_minus: Vec<egui_plot::Bar> = rows.iter().enumerate().map(|(i, r)| egui_plot::Bar::new((n - i) as f64, -r.minus_m).name(format!("{} −", r.key)).width(0.6)).collect();
                let bars_plus: Vec<egui_plot::Bar> = rows.iter().enumerate().map(|(i, r)| egui_plot::Bar::new((n - i) as f64, r.plus_m).name(format!("{} +", r.key)).width(0.6)).collect();
                let labels: Vec<(f64, String)> = rows.iter().enumerate().map(|(i, r)| ((n - i) as f64, r.key.clone())).collect();
                Plot::new("tornado")
                    .height(260.0)
                    .x_axis_label("end-point change (m): − side left, + side right")
                    .y_axis_formatter(move |m, _| labels.iter().find(|(v, _)| (*v - m.value).abs() < 1e-9).map(|(_, k)| k.clone()).unwrap_or_default())
                    .show(ui, |p| {
                        p.bar_chart(egui_plot::BarChart::new("−", bars_minus).horizontal().color(Color32::from_rgb(200, 80, 80)));
                        p.bar_chart(egui_plot::BarChart::new("+", bars_plus).horizontal().color(Color32::from_rgb(60, 140, 200)));
                    });
                readable(Plot::new("fan"), "X (m)", "Y (m)").data_aspect(1.0).height(320.0).show(ui, |p| {
                    if let Some(run) = &s.run {
                        p.line(Line::new("nominal", PlotPoints::from(decimate(&run.samples, 1500, |q| [q.x, q.y]))).width(2.0).color(Color32::WHITE));
                    }
                    for (i, r) in rows.iter().enumerate() {
                        for path in &r.paths {
                            let pts: Vec<[f64; 2]> = path.iter().step_by(4).map(|q| [q[1], q[2]]).collect();
                            p.line(Line::new(r.key.clone(), PlotPoints::from(pts)).color(COLORS[i % COLORS.len()]).width(1.0));
                        }
                    }
                });
            }
        });
    }

    fn sizing(&mut self, ui: &mut egui::Ui) {
        use tracksim_core::sizing::{size, SIZING_KEYS};
        ui.label(
            "Paper B's heavy crawler (a mining spreader): eqs 1-7 with its Table 1. Inputs marked \
             'not in paper B' are our assumptions; nothing is tuned to hit Table 2.",
        );
        let mut s = self.session.borrow_mut();
        egui::ScrollArea::vertical().show(ui, |ui| {
            egui::Grid::new("sizing-inputs")
                .num_columns(3)
                .striped(true)
                .show(ui, |ui| {
                    for (key, unit, what) in SIZING_KEYS {
                        let mut v = s.sizing.get(key).unwrap_or(f64::NAN);
                        ui.label(*key);
                        let speed = v.abs() * 0.005;
                        let r = ui.add(
                            egui::DragValue::new(&mut v)
                                .speed(speed)
                                .suffix(format!(" {unit}")),
                        );
                        if r.changed() {
                            if let Err(e) = s.sizing.set(key, v) {
                                s.last_error = Some(e.to_string());
                            }
                        }
                        ui.label(RichText::new(*what).small());
                        ui.end_row();
                    }
                });
            ui.separator();
            egui::Grid::new("sizing-results")
                .num_columns(5)
                .striped(true)
                .show(ui, |ui| {
                    for h in ["result", "tracksim", "paper B Table 2", "ratio", "unit"] {
                        ui.strong(h);
                    }
                    ui.end_row();
                    for r in size(&s.sizing).rows() {
                        ui.label(r.name);
                        ui.label(RichText::new(format!("{:.4}", r.ours)).monospace());
                        match r.paper {
                            Some(p) => {
                                ui.label(RichText::new(format!("{p:.2}")).monospace());
                                ui.label(RichText::new(format!("{:.3}", r.ours / p)).monospace());
                            }
                            None => {
                                ui.label("");
                                ui.label("");
                            }
                        }
                        ui.label(r.unit);
                        ui.end_row();
                    }
                });
        });
    }
}

fn draw_vehicle(
    p: &mut egui_plot::PlotUi<'_>,
    params: &tracksim_core::Params,
    sm: &Sample,
    teaching: bool,
) {
    let f = footprint(params, sm);
    let grey = Color32::from_gray(120);
    p.polygon(
        Polygon::new("vehicle", PlotPoints::from(f.body.clone()))
            .stroke((1.5, grey))
            .fill_color(Color32::from_rgba_unmultiplied(120, 120, 120, 40)),
    );
    for t in &f.tracks {
        p.polygon(
            Polygon::new("vehicle", PlotPoints::from(t.clone()))
                .stroke((1.0, Color32::from_gray(60)))
                .fill_color(Color32::from_rgba_unmultiplied(60, 60, 60, 90)),
        );
    }
    p.arrows(Arrows::new("heading", vec![f.heading.from], vec![f.heading.to]).color(grey));
    if !teaching {
        return;
    }
    let arrows = |name: &str, a: &[crate::footprint::Arrow], c: Color32| {
        Arrows::new(
            name,
            a.iter().map(|x| x.from).collect::<Vec<_>>(),
            a.iter().map(|x| x.to).collect::<Vec<_>>(),
        )
        .color(c)
    };
    p.arrows(arrows("thrust", &f.thrust, Color32::from_rgb(30, 160, 60)));
    p.arrows(arrows(
        "resistance",
        &f.resistance,
        Color32::from_rgb(210, 50, 50),
    ));
    p.arrows(arrows(
        "lateral friction",
        &f.lateral,
        Color32::from_rgb(240, 150, 30),
    ));
    p.points(
        Points::new("d_s", vec![f.offset_point])
            .radius(3.0)
            .color(Color32::from_rgb(140, 70, 200)),
    );
    if let Some(icr) = f.icr {
        p.points(
            Points::new("centre of rotation", vec![icr])
                .radius(4.0)
                .color(Color32::from_rgb(140, 70, 200)),
        );
    }
}

/// A named series of `[t, value]` points.
type Series<'a> = (&'a str, Vec<[f64; 2]>);

/// At most about `max` points of a series (every k-th sample plus the last).
fn decimate(samples: &[Sample], max: usize, f: impl Fn(&Sample) -> [f64; 2]) -> Vec<[f64; 2]> {
    let step = samples.len().div_ceil(max.max(1)).max(1);
    let mut out: Vec<[f64; 2]> = samples.iter().step_by(step).map(&f).collect();
    if let Some(last) = samples.last() {
        if (samples.len() - 1) % step != 0 {
            out.push(f(last));
        }
    }
    out
}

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
