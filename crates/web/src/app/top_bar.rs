//! The top bar: the preset, the menus (files, lessons, the page's choices), the tabs' switches.

use tracksim_core::presets;

use super::TracksimApp;
use crate::{
    platform::{self, FileKind},
    share,
};

impl TracksimApp {
    /// The bar across the top (in a narrow window, with the switch of the controls panel).
    pub(super) fn top_bar(&mut self, ui: &mut egui::Ui, narrow: bool) {
        ui.horizontal_wrapped(|ui| {
            ui.heading("tracksim");
            if narrow {
                let toggle = ui.toggle_value(&mut self.controls_open, "Controls");
                self.record_rect(ui, "controls-toggle", toggle.rect);
            }
            self.preset_choice(ui);
            self.file_buttons(ui);
            self.page_buttons(ui);
        });
    }

    /// The preset, and Reset to it.
    fn preset_choice(&mut self, ui: &mut egui::Ui) {
        let current = self.session.borrow().settings().preset.clone();
        let choices = presets::PRESETS.iter().map(|p| (p.name, p.description));
        let (preset, picked) = crate::choice::named_choice(ui, "preset", &current, choices);
        if let Some(name) = picked {
            let _ = self.session.borrow_mut().load_preset(name);
        }
        self.record_rect(ui, "preset", preset.rect);
        if ui.button("Reset to preset").clicked() {
            let _ = self.session.borrow_mut().load_preset(&current);
        }
    }

    /// Open a measured run, the File menu (exports, loading parameters, ground maps and lessons)
    /// and the link of the settings.
    fn file_buttons(&mut self, ui: &mut egui::Ui) {
        ui.separator();
        let open = ui
            .button("Open CSV…")
            .on_hover_text("a measured run: t, x, y (m) [, psi, w_l, w_r]");
        self.record_rect(ui, "open_csv", open.rect);
        if open.clicked() {
            platform::open_file(FileKind::Measured, &self.inbox, ui.ctx());
        }
        ui.menu_button("File", |ui| {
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
        });
        if ui
            .button("Copy link")
            .on_hover_text("a link whose URL holds every parameter")
            .clicked()
        {
            let link = platform::share_link(&share::fragment(self.session.borrow().settings()));
            ui.ctx().copy_text(link);
            self.status = "link copied".into();
        }
    }

    /// The lessons, presenter mode, the theme, the tour and the text's size.
    fn page_buttons(&mut self, ui: &mut egui::Ui) {
        ui.separator();
        let lessons = ui
            .menu_button("Lessons", |ui| self.lessons_menu(ui))
            .response;
        self.record_rect(ui, "lessons", lessons.rect);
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
        if ui
            .button("?")
            .on_hover_text("the tour of the page")
            .clicked()
        {
            self.session.borrow_mut().start_tour();
        }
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
