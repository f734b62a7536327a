//! The lesson in progress: the step's text, what to move and watch, the question and its
//! answer on request, and moving between steps.

use egui::RichText;

use crate::{palette, session::Session};

/// Draw the lesson panel (under the views).
pub fn show(ui: &mut egui::Ui, session: &mut Session) {
    let Some(p) = session.lesson().cloned() else {
        return;
    };
    let step = p.current().clone();
    let n = p.lesson.steps.len();
    ui.horizontal_wrapped(|ui| {
        ui.strong(format!("Lesson: {}", p.lesson.name));
        ui.label(format!("step {} of {n}", p.step + 1));
        if ui
            .add_enabled(p.step > 0, egui::Button::new("< Back"))
            .clicked()
        {
            let _ = session.lesson_step(p.step - 1);
        }
        if ui
            .add_enabled(p.step + 1 < n, egui::Button::new("Next >"))
            .on_hover_text("or Page Down (a presentation remote): the answer, then the next step")
            .clicked()
        {
            let _ = session.lesson_step(p.step + 1);
        }
        if ui.button("End lesson").clicked() {
            session.end_lesson();
        }
    });
    ui.label(&step.text);
    let label = control_label(&step.control);
    ui.horizontal_wrapped(|ui| {
        ui.label(RichText::new("Move:").strong().color(palette::HIGHLIGHT));
        ui.label(format!("{label} (try {})", step.try_value));
        if ui
            .small_button("set it")
            .on_hover_text("put the suggested value on the control")
            .clicked()
        {
            let _ = session.set_param(&step.control, step.try_value);
        }
    });
    ui.horizontal_wrapped(|ui| {
        ui.label(RichText::new("Watch:").strong());
        ui.label(&step.watch);
    });
    ui.horizontal_wrapped(|ui| {
        ui.label(RichText::new("Question:").strong());
        ui.label(&step.question);
    });
    if p.revealed {
        ui.label(RichText::new(format!("Answer: {}", step.answer)).italics());
    } else if ui.button("Show the answer").clicked() {
        session.reveal_answer();
        // where the answer will stand, in view (the panel scrolls on a phone)
        ui.scroll_to_cursor(Some(egui::Align::Center));
    }
}

/// A presentation remote's keys (they send Page Down and Page Up): forward reveals the step's
/// answer, then goes to the next step; back goes to the step before. The keys are consumed, so
/// that no scroll area under the lesson takes them too.
pub fn remote_keys(ctx: &egui::Context, session: &mut Session) {
    let Some(p) = session.lesson().cloned() else {
        return;
    };
    let (forward, back) = ctx.input_mut(|i| {
        (
            i.consume_key(egui::Modifiers::NONE, egui::Key::PageDown),
            i.consume_key(egui::Modifiers::NONE, egui::Key::PageUp),
        )
    });
    if forward {
        if !p.revealed {
            session.reveal_answer();
        } else if p.step + 1 < p.lesson.steps.len() {
            let _ = session.lesson_step(p.step + 1);
        }
    } else if back && p.step > 0 {
        let _ = session.lesson_step(p.step - 1);
    }
}

/// What the controls call a key: its registry description.
pub fn control_label(key: &str) -> String {
    if let Some(s) = tracksim_core::config::spec(key) {
        return format!("`{key}` ({})", s.description);
    }
    if let Some(s) = tracksim_core::input_keys::input_key(key) {
        return format!("`{key}` ({})", s.description);
    }
    format!("`{key}`")
}
