//! The egui UI: controls, the X-Y path with the vehicle and its forces, time series, the model's
//! terms, measured overlays, exports. It only calls [`Session`]; no physics here.

use std::{cell::RefCell, rc::Rc};

mod playback;
mod top_bar;

use crate::{
    panels,
    platform::{self, FileKind, Inbox},
    session::{Session, SessionError},
    share, views,
};

/// Storage key of the remembered column choices of measured logs.
const COLUMNS_KEY: &str = "tracksim.columns";

/// Storage key of the persisted settings.
pub const STORAGE_KEY: &str = "tracksim-settings";
/// Below this width (points) the page is laid out for a small screen: the controls fold into a
/// collapsible panel above the views, the top bar keeps the preset and a menu.
pub const NARROW_WIDTH: f32 = 720.0;
/// Below this height (points) the page is laid out for a small screen too (a phone on its side:
/// 844 x 390); presenter mode on a 1280 x 800 screen is 500 points high and is not.
pub const SHORT_HEIGHT: f32 = 480.0;
/// The largest share of an upright small screen's height the lesson panel takes (its text
/// scrolls within).
const LESSON_PANEL_MAX_SHARE: f32 = 0.4;
/// The share of a small landscape screen's width the lesson panel takes beside the view.
const LESSON_SIDE_SHARE: f32 = 0.4;
/// The lesson panel's height beyond its text's (its frame's margins), points.
const LESSON_PANEL_MARGIN_PT: f32 = 12.0;

pub use crate::ui_state::Tab;

/// Storage key of the remembered page choices (theme, presenter mode, the tour seen).
const UI_KEY: &str = "tracksim.ui";

/// Body text size (points) at zoom 1 (egui's default body font).
pub const BODY_TEXT_PT: f32 = 12.5;
/// The smallest body text presenter mode shows, in CSS pixels.
pub const PRESENTER_TEXT_PX: f32 = 20.0;

/// The app.
pub struct TracksimApp {
    /// The state, shared with the scripting hook on the web.
    pub session: Rc<RefCell<Session>>,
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
    /// The segments view's state.
    pub segments_view: views::segments::SegmentsViewState,
    /// The drive view's stick.
    pub drive_view: views::drive::DriveViewState,
}

impl TracksimApp {
    /// An app showing `session` (tests and the shells).
    pub fn with_session(session: Session) -> Self {
        Self {
            session: Rc::new(RefCell::new(session)),
            playing: false,
            zoom: 1.0,
            inbox: Inbox::default(),
            status: String::new(),
            controls_open: false,
            show_timing: true,
            path_view: Default::default(),
            fit_view: Default::default(),
            slip_view: Default::default(),
            segments_view: Default::default(),
            drive_view: Default::default(),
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
                .filter(|s| s.validate().is_ok());
        }
        let lesson = platform::url_fragment().and_then(|f| crate::lesson::from_fragment(&f));
        let app = Self::with_session(Session::new(settings.unwrap_or_default()));
        let remembered = cc
            .storage
            .and_then(|s| s.get_string(UI_KEY))
            .and_then(|text| serde_json::from_str(&text).ok());
        {
            let mut s = app.session.borrow_mut();
            if let Some(r) = remembered {
                s.ui_mut().remembered = r;
            }
            // a first visit gets the tour (not when a link opens a lesson, nor for a test's
            // automated browser)
            if !s.ui().remembered.tour_done && lesson.is_none() && !platform::automated() {
                s.start_tour();
            }
            match lesson {
                Some(Ok(l)) => {
                    if let Ok(text) = serde_json::to_string(&l) {
                        let _ = s.load_lesson(&text);
                    }
                }
                Some(Err(e)) => s.report(SessionError::File(e)),
                None => {}
            }
        }
        if let Some(memory) = cc
            .storage
            .and_then(|s| s.get_string(COLUMNS_KEY))
            .and_then(|text| serde_json::from_str(&text).ok())
        {
            app.session.borrow_mut().set_column_memory(memory);
        }
        if !note.is_empty() {
            app.session.borrow_mut().report(SessionError::File(note));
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
            let mut note = None;
            let r = f.text.map_err(SessionError::File).and_then(|(text, how)| {
                note = how;
                match f.kind {
                    FileKind::Measured => {
                        if s.segment_column_of(&text).is_some() {
                            self.segments_view = Default::default();
                        }
                        s.load_csv(&f.name, &text)
                    }
                    FileKind::Params => s.import_params(&text),
                }
            });
            match r {
                Ok(()) => {
                    self.status = match note {
                        Some(n) => format!("loaded {} ({n})", f.name),
                        None => format!("loaded {}", f.name),
                    }
                }
                Err(e) => s.report(e.in_file(&f.name)),
            }
        }
    }

    /// The lesson's panel below the views: on a phone as tall as its text (last frame's) up to
    /// [`LESSON_PANEL_MAX_SHARE`] of the screen's height and half of what the bars leave,
    /// scrolled within, so that a step's text (presenter mode's large text above all) does not
    /// cover the view; on a small landscape screen beside the view instead.
    fn lesson_panel(&mut self, ui: &mut egui::Ui, small: bool) {
        let ctx = ui.ctx().clone();
        let screen = ctx.content_rect();
        if small && screen.width() > screen.height() {
            // a small landscape screen (a phone on its side, or a small projector in presenter
            // mode's large text: 1024 x 768 is 640 points wide): the lesson beside the view,
            // which keeps the whole height
            egui::Panel::right("lesson-side")
                .resizable(false)
                .exact_size(LESSON_SIDE_SHARE * screen.width())
                .show(ui, |ui| self.scrolled_lesson(ui));
            return;
        }
        let lesson = egui::Panel::bottom("lesson");
        if small {
            // and at most half of what the top bar and the playback bar leave, the rest the view's
            let most = (LESSON_PANEL_MAX_SHARE * screen.height()).min(0.5 * ui.available_height());
            let id = egui::Id::unique("lesson-text-height");
            let text_h = ctx.data(|d| d.get_temp::<f32>(id)).unwrap_or(most);
            lesson
                .resizable(false)
                .exact_size((text_h + LESSON_PANEL_MARGIN_PT).min(most))
                .show(ui, |ui| {
                    let h = self.scrolled_lesson(ui).content_size.y;
                    if (h - text_h).abs() > 0.5 {
                        ctx.data_mut(|d| d.insert_temp(id, h));
                        ctx.request_repaint();
                    }
                });
        } else {
            lesson.show(ui, |ui| {
                panels::lesson::show(ui, &mut self.session.borrow_mut())
            });
        }
    }

    /// The lesson's text in a scroll area filling the panel.
    fn scrolled_lesson(&mut self, ui: &mut egui::Ui) -> egui::scroll_area::ScrollAreaOutput<()> {
        egui::ScrollArea::vertical()
            .auto_shrink([false, false])
            .show(ui, |ui| {
                panels::lesson::show(ui, &mut self.session.borrow_mut())
            })
    }

    /// The tabs: a row of them, wrapped (a small laptop window takes two lines instead of
    /// widening the view), or in the compact layout one choice; the tab chosen.
    fn tab_choice(&mut self, ui: &mut egui::Ui, compact: bool) -> Tab {
        let mut tab = self.session.borrow().ui().tab;
        if compact {
            // on a phone the ten tabs would wrap over four rows (seven in presenter mode's
            // large text), on a projector over three, and push the view down: one choice
            egui::ComboBox::from_label("view")
                .selected_text(tab.label())
                .show_ui(ui, |ui| {
                    for t in Tab::ALL {
                        ui.selectable_value(&mut tab, t, t.label());
                    }
                });
        } else {
            // wrapped, so that a small laptop window takes two lines instead of widening
            // the view
            ui.horizontal_wrapped(|ui| {
                for t in Tab::ALL {
                    ui.selectable_value(&mut tab, t, t.label());
                }
            });
        }
        self.session.borrow_mut().ui_mut().tab = tab;
        tab
    }

    /// The whole UI for one frame.
    pub fn show(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.session.borrow_mut().clear_rects();
        self.apply_page_choices(&ctx);
        self.take_incoming(&ctx);
        panels::lesson::remote_keys(&ctx, &mut self.session.borrow_mut());
        if self.session.borrow_mut().tick() {
            ctx.request_repaint();
        }
        if self.playing {
            let dt = f64::from(ctx.input(|i| i.stable_dt)).min(0.1);
            let mut s = self.session.borrow_mut();
            let t_end = s.playback_end_s();
            let t = s.playback_t() + dt;
            s.set_playback_t(if t > t_end { 0.0 } else { t });
            ctx.request_repaint();
        }
        if std::mem::take(&mut self.session.borrow_mut().drive_mut().show_requested) {
            self.session.borrow_mut().ui_mut().tab = Tab::Drive;
        }
        let screen = ctx.content_rect();
        let small = screen.width() < NARROW_WIDTH || screen.height() < SHORT_HEIGHT;
        let presenter = self.session.borrow().ui().remembered.presenter;
        // what a projector or a phone leaves the view: every row counts
        let compact = small || presenter;
        self.session.borrow_mut().ui_mut().compact = compact;
        self.session.borrow_mut().ui_mut().small = small;
        // in presenter mode on a wide screen the lesson goes under the few chosen controls,
        // where the column has room, and the view keeps the whole height
        let lesson_open = self.session.borrow().lesson().is_some();
        let lesson_in_controls = lesson_open && presenter && !small;

        egui::Panel::top("top").show(ui, |ui| self.top_bar(ui, small));
        egui::Panel::bottom("playback").show(ui, |ui| self.playback_bar(ui));
        if lesson_open && !lesson_in_controls {
            self.lesson_panel(ui, small);
        }
        let controls = |ui: &mut egui::Ui, s: &mut Session| {
            if presenter {
                panels::controls::show_chosen(ui, s);
                if lesson_in_controls {
                    ui.separator();
                    panels::lesson::show(ui, s);
                }
            } else {
                panels::controls::show(ui, s)
            }
        };
        if small {
            if self.controls_open {
                egui::Panel::top("controls_narrow")
                    .resizable(true)
                    .default_size(280.0)
                    .show(ui, |ui| {
                        egui::ScrollArea::vertical()
                            .show(ui, |ui| controls(ui, &mut self.session.borrow_mut()));
                    });
            }
        } else {
            // a fixed width: what is loaded never moves the tabs
            let r = egui::Panel::left("controls")
                .resizable(false)
                .exact_size(if presenter { 300.0 } else { 330.0 })
                .show(ui, |ui| {
                    egui::ScrollArea::vertical()
                        .show(ui, |ui| controls(ui, &mut self.session.borrow_mut()));
                });
            self.record_rect(ui, "controls", r.response.rect);
        }
        egui::CentralPanel::default().show(ui, |ui| {
            self.messages(ui);
            let tab = self.tab_choice(ui, compact);
            ui.separator();
            // each tab its own id space: a view's scroll offset does not carry into the next
            let view = ui
                .push_id(tab.name(), |ui| self.view(ui, tab))
                .response
                .rect;
            let name = format!("{}-plot", tab.name());
            // a view that drew a main plot recorded it this frame; otherwise its whole area
            if self.session.borrow().ui_rect(&name).is_none() {
                self.record_rect(ui, &name, view);
            }
        });
        panels::tour::show(&ctx, &mut self.session.borrow_mut());
        // error figures of big overlays: computed at the end of the first frame without a new run
        let interval_ms = 1000.0 * f64::from(ctx.input(|i| i.unstable_dt));
        let budget_ms = crate::session::error_budget_ms(interval_ms);
        let t0 = crate::platform::now_ms();
        let more = self.session.borrow_mut().end_frame(budget_ms);
        self.session
            .borrow_mut()
            .note_figures_ms(crate::platform::now_ms() - t0);
        if more {
            ctx.request_repaint();
        }
    }

    /// The view of `tab`.
    fn view(&mut self, ui: &mut egui::Ui, tab: Tab) {
        {
            match tab {
                Tab::Path => {
                    views::path::show(ui, &mut self.session.borrow_mut(), &mut self.path_view)
                }
                Tab::TimeSeries => views::time_series::show(ui, &mut self.session.borrow_mut()),
                Tab::Terms => views::terms::show(ui, &mut self.session.borrow_mut()),
                Tab::Patch => views::contact::show(ui, &mut self.session.borrow_mut()),
                Tab::Sizing => views::sizing::show(ui, &mut self.session.borrow_mut()),
                Tab::Fit => {
                    let mut s = self.session.borrow_mut();
                    views::fit::show(ui, &mut s, &mut self.fit_view);
                    if s.segments().is_some() {
                        views::segments::fit(ui, &mut s, &mut self.segments_view);
                    }
                }
                Tab::Segments => views::segments::show(
                    ui,
                    &mut self.session.borrow_mut(),
                    &mut self.segments_view,
                ),
                Tab::Slip => {
                    views::slip::show(ui, &mut self.session.borrow_mut(), &mut self.slip_view)
                }
                Tab::Follow => views::follow::show(ui, &mut self.session.borrow_mut()),
                Tab::Drive => {
                    views::drive::show(ui, &mut self.session.borrow_mut(), &mut self.drive_view)
                }
            }
        }
    }

    /// Apply the theme, the zoom (presenter mode's large text) and high contrast; say what they
    /// give in CSS pixels.
    fn apply_page_choices(&mut self, ctx: &egui::Context) {
        let (theme, presenter) = {
            let s = self.session.borrow();
            (s.ui().remembered.theme, s.ui().remembered.presenter)
        };
        let mut visuals = match theme {
            crate::ui_state::Theme::Dark => egui::Visuals::dark(),
            crate::ui_state::Theme::Light => egui::Visuals::light(),
        };
        let zoom = if presenter {
            self.zoom.max(PRESENTER_TEXT_PX / BODY_TEXT_PT)
        } else {
            self.zoom
        };
        if presenter {
            // high contrast: pure text colour, stronger lines
            visuals.override_text_color = Some(match theme {
                crate::ui_state::Theme::Dark => egui::Color32::WHITE,
                crate::ui_state::Theme::Light => egui::Color32::BLACK,
            });
            visuals.widgets.noninteractive.bg_stroke.width = 1.5;
            visuals.widgets.inactive.fg_stroke.width = 2.0;
        }
        let egui_theme = match theme {
            crate::ui_state::Theme::Dark => egui::Theme::Dark,
            crate::ui_state::Theme::Light => egui::Theme::Light,
        };
        if ctx.theme() != egui_theme {
            ctx.set_theme(egui_theme);
        }
        if ctx.global_style().visuals != visuals {
            ctx.set_visuals_of(egui_theme, visuals);
        }
        ctx.set_zoom_factor(zoom);
        let mut s = self.session.borrow_mut();
        s.ui_mut().zoom = zoom;
        s.ui_mut().text_px = BODY_TEXT_PT * zoom;
    }

    fn record_rect(&self, ui: &egui::Ui, name: &str, r: egui::Rect) {
        views::record_rect(ui, &mut self.session.borrow_mut(), name, r);
    }

    fn report(&mut self, r: Result<String, String>) {
        match r {
            Ok(m) => self.status = m,
            Err(e) => self.session.borrow_mut().report(SessionError::File(e)),
        }
    }
}

impl eframe::App for TracksimApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        if let Some(cpu) = frame.info().cpu_usage {
            self.session.borrow_mut().set_frame_ms(f64::from(cpu) * 1e3);
        }
        self.show(ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        if let Ok(text) = serde_json::to_string(&self.session.borrow().settings()) {
            storage.set_string(STORAGE_KEY, text);
        }
        if let Ok(text) = serde_json::to_string(&self.session.borrow().column_memory()) {
            storage.set_string(COLUMNS_KEY, text);
        }
        if let Ok(text) = serde_json::to_string(&self.session.borrow().ui().remembered) {
            storage.set_string(UI_KEY, text);
        }
    }

    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(&mut *self)
    }
}
