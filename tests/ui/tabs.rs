//! Every tab on a phone (390 points wide) and a laptop (1280): an image snapshot of each, and
//! the check that nothing runs off the right edge.

use super::*;

/// A measured run of the right turn, slightly off the prediction, so that the views that show a
/// log's figures have one.
fn measured_right_turn() -> String {
    let run = Settings::from_preset("paper-a-right-turn")
        .unwrap()
        .scenario(None)
        .unwrap()
        .simulate()
        .unwrap();
    let mut text = String::from("t,x,y\n");
    for s in run.samples.iter().step_by(50) {
        text.push_str(&format!("{},{},{}\n", s.t, s.x * 1.03, s.y * 0.97 + 0.02));
    }
    text
}

fn every_tab_at(width: f32, height: f32) {
    let mut h = snapshot_harness("paper-a-right-turn", (width, height));
    h.state()
        .session
        .borrow_mut()
        .load_csv("measured.csv", &measured_right_turn())
        .unwrap();
    h.run();
    for tab in Tab::ALL {
        h.state().session.borrow_mut().ui_mut().tab = tab;
        h.run_steps(3);
        h.snapshot(format!("tab_{}_{}", tab.name(), width as u32));
        let name = format!("{}-plot", tab.name());
        let r = h.state().session.borrow().ui_rect(&name);
        let r = r.unwrap_or_else(|| panic!("{name} is recorded"));
        assert!(
            r[0] >= 0.0 && r[0] + r[2] <= width + 0.5,
            "{} at {width} wide runs off the edge: {r:?}",
            tab.name()
        );
    }
}

#[test]
fn every_tab_fits_a_phone() {
    every_tab_at(390.0, 844.0);
}

#[test]
fn every_tab_fits_a_laptop() {
    every_tab_at(1280.0, 800.0);
}

#[test]
fn on_a_phone_the_view_is_one_choice_and_the_menu_holds_the_page_s_buttons() {
    let mut h = harness(app("paper-a-right-turn"), (390.0, 844.0));
    h.state().session.borrow_mut().close_tour();
    h.run();
    // the tabs are not a row of buttons there
    assert!(h.query_by_label("Time series").is_none());
    h.get_by_label("view").click();
    h.run();
    h.get_by_label("Time series").click();
    h.run();
    assert_eq!(h.state().session.borrow().ui().tab, Tab::TimeSeries);
    // the page's buttons are in the menu; the theme switches from there
    assert!(h.query_by_label("Copy link").is_none());
    h.get_by_label("Menu").click();
    h.run();
    h.get_by_label("Copy link");
    h.get_by_label("Full screen");
    let dark = h.state().session.borrow().ui().remembered.theme;
    h.get_by_label(if dark == tracksim_web::ui_state::Theme::Light {
        "Dark"
    } else {
        "Light"
    })
    .click();
    h.run();
    assert_ne!(h.state().session.borrow().ui().remembered.theme, dark);
}
