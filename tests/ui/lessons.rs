//! Lessons, presenter mode and the tour, through the app as a student or teacher uses them.

use super::*;

/// The run on screen as text (every channel of every sample).
fn run_csv(h: &Harness<'_, TracksimApp>) -> String {
    h.state()
        .session
        .borrow()
        .run()
        .map(tracksim_core::Run::to_csv)
        .expect("a run")
}

/// Frames until the run is computed (table, sliced runs).
fn settle(h: &mut Harness<'_, TracksimApp>) {
    for _ in 0..400 {
        h.step();
        let s = h.state().session.borrow();
        if s.table_progress().is_none() && s.run_progress().is_none() {
            break;
        }
    }
    h.run_steps(2);
}

#[test]
fn every_bundled_lesson_walks_through_and_every_control_exists_and_changes_the_run() {
    let lessons = tracksim_web::lesson::bundled();
    assert!(lessons.len() >= 8);
    let mut h = harness(app("paper-a-right-turn"), (1280.0, 800.0));
    // presenter mode: the lesson's controls, and only those, are on screen
    h.state().session.borrow_mut().set_presenter(true);
    h.state().session.borrow_mut().close_tour();
    for l in lessons {
        h.state()
            .session
            .borrow_mut()
            .start_lesson(&l.name)
            .unwrap();
        settle(&mut h);
        for (k, step) in l.steps.iter().enumerate() {
            h.state().session.borrow_mut().lesson_step(k).unwrap();
            settle(&mut h);
            let at = format!("lesson `{}`, step {}", l.name, k + 1);
            assert_eq!(h.state().session.borrow().ui().tab, l.tab_of(k), "{at}");
            let rect = h
                .state()
                .session
                .borrow()
                .ui_rect(&format!("control:{}", step.control));
            assert!(
                rect.is_some(),
                "{at}: no control `{}` on screen",
                step.control
            );
            // the step's text is on the page
            let head: String = step.text.chars().take(40).collect();
            h.get_by_label_contains(&head);
            let before = run_csv(&h);
            h.state()
                .session
                .borrow_mut()
                .set_param(&step.control, step.try_value)
                .unwrap();
            settle(&mut h);
            assert_ne!(
                run_csv(&h),
                before,
                "{at}: `{}` = {} changes nothing",
                step.control,
                step.try_value
            );
        }
        // the answer is revealed on request
        h.get_by_label("Show the answer").click();
        h.run();
        let answer: String = l.steps.last().unwrap().answer.chars().take(30).collect();
        h.get_by_label_contains(&answer);
    }
}

/// Close the tour and open the second bundled lesson from the Lessons menu.
fn open_second_lesson(h: &mut Harness<'_, TracksimApp>) {
    h.state().session.borrow_mut().close_tour();
    h.run();
    // on a phone the lessons are in the top bar's menu
    if h.query_by_label("Menu").is_some() {
        h.get_by_label("Menu").click();
        h.run();
    }
    h.get_by_label("Lessons").click();
    h.run();
    let name = tracksim_web::lesson::bundled()[1].name.clone();
    h.get_by_label(&name).click();
    h.run();
}

#[test]
fn a_lesson_is_followed_with_the_buttons_and_a_teacher_s_own_file_loads() {
    let mut h = harness(app("paper-a-right-turn"), (1280.0, 800.0));
    open_second_lesson(&mut h);
    assert_eq!(h.state().session.borrow().lesson().unwrap().step, 0);
    h.get_by_label("Next >").click();
    h.run();
    assert_eq!(h.state().session.borrow().lesson().unwrap().step, 1);
    h.get_by_label("< Back").click();
    h.run();
    assert_eq!(h.state().session.borrow().lesson().unwrap().step, 0);
    // a teacher's lesson, dropped as a file, starts; a bad one is refused naming its step
    let mut mine = tracksim_web::lesson::bundled()[0].clone();
    mine.name = "My own lesson".into();
    mine.steps.truncate(1);
    let text = serde_json::to_string(&mine).unwrap();
    drop_file(&mut h, FileKind::Params, "mine.json", text);
    h.run();
    assert_eq!(
        h.state().session.borrow().lesson().unwrap().lesson.name,
        "My own lesson"
    );
    assert!(h
        .state()
        .session
        .borrow()
        .lesson_names()
        .contains(&"My own lesson".to_string()));
    mine.steps[0].control = "warp".into();
    drop_file(
        &mut h,
        FileKind::Params,
        "bad.json",
        serde_json::to_string(&mine).unwrap(),
    );
    h.run();
    let e = h
        .state()
        .session
        .borrow()
        .last_error()
        .unwrap()
        .message()
        .to_owned();
    assert!(e.contains("step 1") && e.contains("`warp`"), "{e}");
    // what was there stays
    assert_eq!(
        h.state().session.borrow().lesson().unwrap().lesson.name,
        "My own lesson"
    );
    h.get_by_label("End lesson").click();
    h.run();
    assert!(h.state().session.borrow().lesson().is_none());
}

#[test]
fn presenter_mode_shows_text_of_twenty_pixels_at_1280_wide_and_only_the_chosen_controls() {
    let mut h = harness(app("paper-a-right-turn"), (1280.0, 800.0));
    h.state().session.borrow_mut().close_tour();
    h.run();
    assert!(h.state().session.borrow().ui().text_px < 20.0);
    assert!(h.state().session.borrow().ui_rect("control:m").is_some());
    h.get_by_label("Presenter").click();
    h.run_steps(3);
    let s = h.state().session.borrow();
    assert!(s.ui().remembered.presenter);
    assert!(s.ui().text_px >= 20.0, "{}", s.ui().text_px);
    drop(s);
    // the mass slider is gone; the track speeds stay
    h.state().session.borrow_mut().ui_mut().tab = Tab::Path;
    let gone = {
        // rectangles persist: clear and draw again
        let mut s = h.state().session.borrow_mut();
        s.clear_rects();
        drop(s);
        h.run_steps(2);
        h.state().session.borrow().ui_rect("control:m").is_none()
    };
    assert!(gone, "the mass slider is shown in presenter mode");
    assert!(h
        .state()
        .session
        .borrow()
        .ui_rect("control:omega_l")
        .is_some());
}

#[test]
fn the_tour_opens_on_a_first_visit_steps_through_and_is_remembered() {
    let mut h = harness(app("paper-a-right-turn"), (1280.0, 800.0));
    h.state().session.borrow_mut().start_tour();
    h.run();
    h.get_by_label_contains("Pick a scenario here");
    for _ in 0..tracksim_web::session::TOUR.len() - 1 {
        h.get_by_label("Next").click();
        h.run();
    }
    h.get_by_label("Done").click();
    h.run();
    let s = h.state().session.borrow();
    assert!(s.ui().tour_step.is_none() && s.ui().remembered.tour_done);
    drop(s);
    // the help button opens it again
    h.get_by_label("?").click();
    h.run();
    assert_eq!(h.state().session.borrow().ui().tour_step, Some(0));
    h.get_by_label("Skip the tour").click();
    h.run();
    assert!(h.state().session.borrow().ui().tour_step.is_none());
}

#[test]
fn the_tour_on_a_phone_points_at_the_controls_switch_and_the_menu_and_says_so() {
    let mut h = harness(app("paper-a-right-turn"), (390.0, 844.0));
    h.state().session.borrow_mut().start_tour();
    h.run();
    h.get_by_label("Next").click();
    h.run();
    // the controls are folded: the step points at their switch and says where they are
    h.get_by_label_contains("Controls opens them");
    let toggle = rect_of(&h, "controls-toggle");
    assert_eq!(rect_of(&h, "controls"), toggle);
    h.get_by_label("Next").click();
    h.run();
    h.get_by_label("Next").click();
    h.run();
    h.get_by_label_contains("Open CSV is in the Menu");
    // on a wide screen the same steps say nothing of a menu
    let mut wide = harness(app("paper-a-right-turn"), (1280.0, 800.0));
    wide.state().session.borrow_mut().start_tour();
    wide.run();
    for _ in 0..3 {
        wide.get_by_label("Next").click();
        wide.run();
    }
    wide.get_by_label_contains("Open a measured log");
    assert!(wide.query_by_label_contains("in the Menu").is_none());
}

#[test]
fn a_lesson_on_a_phone_leaves_the_view_its_room_and_scrolls_in_presenter_mode() {
    // on a phone the lesson panel is as tall as its step's text, up to 40 % of the screen: the
    // X-Y plot keeps most of its height; in presenter mode's large text the step scrolls
    // within the panel and the playback slider shrinks to the width
    let mut a = app("paper-a-right-turn");
    a.show_timing = false;
    let mut h = gpu_harness(a, (390.0, 844.0));
    open_second_lesson(&mut h);
    h.snapshot("lesson_phone");
    h.get_by_label("Show the answer");
    let xy = rect_of(&h, "xy-plot");
    assert!(xy[3] > 200.0, "the X-Y plot beside the lesson: {xy:?}");
    h.get_by_label("Menu").click();
    h.run();
    h.get_by_label("Presenter").click();
    h.run();
    // rectangles persist: clear and draw again
    h.state().session.borrow_mut().clear_rects();
    h.run_steps(2);
    h.snapshot("lesson_presenter_phone");
    h.get_by_label("Next >");
    assert!(h.state().session.borrow().ui().remembered.presenter);
    // twenty-pixel text leaves a phone about thirty rows: the plot keeps three or more of them
    let xy = rect_of(&h, "xy-plot");
    assert!(
        xy[3] >= 60.0,
        "the X-Y plot beside the lesson in presenter mode: {xy:?}"
    );
}

/// The second bundled lesson open on a `size` screen (rendered, for snapshots), in presenter mode
/// or not, drawn afresh so that every rectangle is this layout's.
fn lesson_on(size: (f32, f32), presenter: bool) -> Harness<'static, TracksimApp> {
    let mut a = app("paper-a-right-turn");
    a.show_timing = false;
    let mut h = gpu_harness(a, size);
    open_second_lesson(&mut h);
    h.state().session.borrow_mut().set_presenter(presenter);
    h.run_steps(3);
    // rectangles persist: clear and draw again
    h.state().session.borrow_mut().clear_rects();
    h.run_steps(2);
    h
}

/// The rectangle `name` recorded in the last frame.
fn rect_of(h: &Harness<'_, TracksimApp>, name: &str) -> [f32; 4] {
    let r = h.state().session.borrow().ui_rect(name);
    r.unwrap_or_else(|| panic!("{name} is recorded"))
}

#[test]
fn a_lesson_in_presenter_mode_on_a_small_projector_keeps_the_plot_large() {
    // a 1024 x 768 projector: presenter mode's text makes the page 640 points wide, so the
    // controls fold and the top bar and the tabs take the phone's compact form
    let mut h = lesson_on((1024.0, 768.0), true);
    h.snapshot("lesson_presenter_projector");
    assert!(h.state().session.borrow().ui().text_px >= 20.0);
    assert!(h.query_by_label("Menu").is_some(), "the compact top bar");
    h.get_by_label("Next >");
    let xy = rect_of(&h, "xy-plot");
    assert!(
        xy[3] > 250.0 && xy[0] + xy[2] <= 1024.5,
        "the X-Y plot beside the lesson on a projector: {xy:?}"
    );
}

#[test]
fn a_lesson_in_presenter_mode_on_a_laptop_stands_under_the_chosen_controls() {
    // 1280 x 800 in presenter mode's text: the lesson goes into the controls' column, which the
    // few chosen controls leave nearly empty, and the view keeps the whole height
    let mut h = lesson_on((1280.0, 800.0), true);
    h.snapshot("lesson_presenter_1280");
    let (xy, controls) = (rect_of(&h, "xy-plot"), rect_of(&h, "controls"));
    assert!(xy[3] > 350.0, "the X-Y plot in presenter mode: {xy:?}");
    let next = h.get_by_label("Next >").rect();
    assert!(
        next.max.x <= controls[0] + controls[2] + 0.5,
        "the lesson is in the controls' column: {next:?}, {controls:?}"
    );
}

#[test]
fn a_lesson_on_a_phone_on_its_side_stands_beside_the_view() {
    // 844 x 390: too short for the laptop's layout (its tabs, switches and the lesson below
    // left the X-Y plot no room): the controls fold, the lesson stands beside the view
    let mut h = lesson_on((844.0, 390.0), false);
    h.snapshot("lesson_phone_landscape");
    let xy = rect_of(&h, "xy-plot");
    assert!(xy[3] > 150.0, "the X-Y plot on a phone on its side: {xy:?}");
    let next = h.get_by_label("Next >").rect();
    assert!(
        next.min.x >= xy[0] + xy[2],
        "the lesson beside the plot: {next:?}, {xy:?}"
    );
    assert!(h.state().session.borrow().ui_rect("control:mu_y").is_none());
}

#[test]
fn a_presentation_remote_s_page_keys_reveal_the_answer_and_move_between_steps() {
    let mut h = harness(app("paper-a-right-turn"), (1280.0, 800.0));
    open_second_lesson(&mut h);
    let at = |h: &Harness<'_, TracksimApp>| {
        let s = h.state().session.borrow();
        let p = s.lesson().unwrap();
        (p.step, p.revealed)
    };
    assert_eq!(at(&h), (0, false));
    h.key_press(egui::Key::PageDown);
    h.run();
    assert_eq!(at(&h), (0, true), "forward reveals the answer first");
    h.get_by_label_contains("Answer:");
    h.key_press(egui::Key::PageDown);
    h.run();
    assert_eq!(at(&h), (1, false), "then goes to the next step");
    h.key_press(egui::Key::PageUp);
    h.run();
    assert_eq!(at(&h), (0, false));
    h.key_press(egui::Key::PageUp);
    h.run();
    assert_eq!(at(&h), (0, false), "no step before the first");
    // past the last step's answer forward stays there
    let n = h
        .state()
        .session
        .borrow()
        .lesson()
        .unwrap()
        .lesson
        .steps
        .len();
    for _ in 0..2 * n + 2 {
        h.key_press(egui::Key::PageDown);
        h.run();
    }
    assert_eq!(at(&h), (n - 1, true));
}
