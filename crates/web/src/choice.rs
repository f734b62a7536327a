//! A combo box of named choices (presets, soils), each with its description on hover.

/// Show the combo box `label` with `current` selected over `choices` (name, description); the
/// box's response and the name clicked this frame, if any.
pub fn named_choice<'a>(
    ui: &mut egui::Ui,
    label: &str,
    current: &str,
    choices: impl Iterator<Item = (&'a str, &'a str)>,
) -> (egui::Response, Option<&'a str>) {
    let mut picked = None;
    let inner = egui::ComboBox::from_label(label)
        .selected_text(current)
        .show_ui(ui, |ui| {
            for (name, description) in choices {
                if ui
                    .selectable_label(name == current, name)
                    .on_hover_text(description)
                    .clicked()
                {
                    picked = Some(name);
                }
            }
        });
    (inner.response, picked)
}
