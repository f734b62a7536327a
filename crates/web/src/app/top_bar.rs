//! The top bar: the preset, the menus (files, lessons, the page's choices), the tabs' switches.

use tracksim_core::presets;

use super::TracksimApp;
use crate::{
    platform::{self, FileKind},
    share,
};

impl TracksimApp {
    /// The bar across the top. On a small screen (a phone either way up, or a small projector's
    /// page in presenter mode) it holds the switch of the controls panel, a menu with everything
    /// else but the preset, and the preset: one or two rows where the whole bar would wrap over
    /// three to five and leave the view little of the screen.
    pub(super) fn top_bar(&mut self, ui: &mut egui::Ui, small: bool) {
        ui.horizontal_wrapped(|ui| {
            ui.heading("tracksim");
            if small {
                let toggle = ui.toggle_value(&mut self.controls_open, "Controls");
                self.record_rect(ui, "controls-toggle", toggle.rect);
                // the tour points at the switch while the controls are folded (the panel,
                // drawn later in the frame, takes the name over when it is open)
                self.record_rect(ui, "controls", toggle.rect);
                let menu = ui
                    .menu_button("Menu", |ui| {
                        if ui.button("Reset to preset").clicked() {
                            self.reset_to_preset();
                            ui.close();
                        }
                        ui.separator();
                        self.open_csv_button(ui);
                        self.file_menu(ui);
                        self.copy_link_button(ui);
                        ui.separator();
                        ui.menu_button("Lessons", |ui| self.lessons_menu(ui));
                        self.page_buttons(ui);
                    })
                    .response;
                // the tour points at what holds the log's opening and the lessons
                self.record_rect(ui, "open_csv", menu.rect);
                self.record_rect(ui, "lessons", menu.rect);
                self.preset_choice(ui);
            } else {
                self.preset_choice(ui);
                if ui.button("Reset to preset").clicked() {
                    self.reset_to_preset();
                }
                ui.separator();
                let open = self.open_csv_button(ui);
                self.record_rect(ui, "open_csv", open.rect);
                ui.menu_button("File", |ui| self.file_menu(ui));
                self.copy_link_button(ui);
                ui.separator();
                let lessons = ui
                    .menu_button("Lessons", |ui| self.lessons_menu(ui))
                    .response;
                self.record_rect(ui, "lessons", lessons.rect);
                self.page_buttons(ui);
            }
        });
    }

    /// The preset.
    fn preset_choice(&mut self, ui: &mut egui::Ui) {
        let current = self.session.borrow().settings().preset.clone();
        let choices = presets::PRESETS.iter().map(|p| (p.name, p.description));
        let (preset, picked) = crate::choice::named_choice(ui, "preset", &current, choices);
        if let Some(name) = picked {
            let _ = self.session.borrow_mut().load_preset(name);
        }
        self.record_rect(ui, "preset", preset.rect);
    }

    /// Every setting back to the current preset's.
    fn reset_to_preset(&mut self) {
        let current = self.session.borrow().settings().preset.clone();
        let _ = self.session.borrow_mut().load_preset(&current);
    }

    /// Open a measured run.
    fn open_csv_button(&mut self, ui: &mut egui::Ui) -> egui::Response {
        let open = ui
            .button("Open CSV…")
            .on_hover_text("a measured run: t, x, y (m) [, psi, w_l, w_r]");
        if open.clicked() {
            platform::open_file(FileKind::Measured, &self.inbox, ui.ctx());
            ui.close();
        }
        open
    }

    /// The File menu's items: exports, and loading parameters, ground maps and lessons.
    fn file_menu(&mut self, ui: &mut egui::Ui) {
        if ui.button("Export run CSV").clicked() {
            let text = self.session.borrow().run().map(tracksim_core::Run::to_csv);
            if let Some(text) = text {
                self.report(platform::save_file("tracksim-run.csv", &text));
            }
            ui.close();
        }
        if ui.button("Export parameters").clicked() {
            let text = self.session.borrow().params_json();
            self.report(platform::save_file("tracksim-parameters.json", &text));
            ui.close();
        }
        if ui
            .button("Load parameters, a ground map or a lesson…")
            .clicked()
        {
            platform::open_file(FileKind::Params, &self.inbox, ui.ctx());
            ui.close();
        }
    }

    /// The link of the settings, to the clipboard.
    fn copy_link_button(&mut self, ui: &mut egui::Ui) {
        if ui
            .button("Copy link")
            .on_hover_text("a link whose URL holds every parameter")
            .clicked()
        {
            let link = platform::share_link(&share::fragment(self.session.borrow().settings()));
            ui.ctx().copy_text(link);
            self.status = "link copied".into();
            ui.close();
        }
    }

    /// Presenter mode, the theme, full screen, the tour and the text's size.
    fn page_buttons(&mut self, ui: &mut egui::Ui) {
        let mut presenter = self.session.borrow().ui().remembered.presenter;
        if ui
            .toggle_value(&mut presenter, "Presenter")
            .on_hover_text("large text, the plot and only the chosen controls, high contrast")
            .changed()
        {
            self.session.borrow_mut().set_presenter(presenter);
        }
        let light = self.session.borrow().ui().remembered.theme == crate::ui_state::Theme::Light;
        if ui
            .button(if light { "Dark" } else { "Light" })
            .on_hover_text("switch the colour theme")
            .clicked()
        {
            let _ = self
                .session
                .borrow_mut()
                .set_theme(if light { "dark" } else { "light" });
        }
        let full = platform::is_fullscreen(ui.ctx());
        let label = if full {
            "Leave full screen"
        } else {
            "Full screen"
        };
        let button = ui
            .button(label)
            .on_hover_text("the page fills the screen, for a projector (Esc leaves it too)");
        self.record_rect(ui, "fullscreen", button.rect);
        if button.clicked() {
            if let Err(e) = platform::set_fullscreen(ui.ctx(), !full) {
                self.status = e;
            }
            ui.close();
        }
        if ui
            .button("?")
            .on_hover_text("the tour of the page")
            .clicked()
        {
            self.session.borrow_mut().start_tour();
        }
        ui.horizontal(|ui| {
            ui.separator();
            if ui.button("A−").on_hover_text("smaller text").clicked() {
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

    /// The Lessons menu: every lesson, opening a lesson file, and the link to the one in progress.
    fn lessons_menu(&mut self, ui: &mut egui::Ui) {
        let names = self.session.borrow().lesson_names();
        for name in names {
            if ui.button(&name).clicked() {
                let _ = self.session.borrow_mut().start_lesson(&name);
                ui.close();
            }
        }
        ui.separator();
        if ui
            .button("Open a lesson file…")
            .on_hover_text("a lesson in JSON (docs/lessons.md); dropping it on the page works too")
            .clicked()
        {
            platform::open_file(FileKind::Params, &self.inbox, ui.ctx());
            ui.close();
        }
        let lesson = self.session.borrow().lesson().map(|p| p.lesson.clone());
        if let Some(l) = lesson {
            if ui
                .button("Copy a link to this lesson")
                .on_hover_text("the link holds the whole lesson: send it to the class")
                .clicked()
            {
                ui.ctx()
                    .copy_text(platform::share_link(&crate::lesson::fragment(&l)));
                self.status = "lesson link copied".into();
                ui.close();
            }
        }
    }
}
