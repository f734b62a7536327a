//! The page's state (tab, theme, presenter mode, the tour) and the lessons: starting one, moving
//! through its steps, loading a teacher's own.

use super::*;
use crate::{
    lesson::{self, Lesson, LessonProgress},
    ui_state::{Tab, Theme, UiState},
};

/// One step of the tour.
#[derive(Clone, Copy, Debug)]
pub struct TourStep {
    /// What it says.
    pub text: &'static str,
    /// The control it points at (a rectangle name of [`Session::ui_rect`]).
    pub target: &'static str,
    /// Where that control is on a small screen, said after the text there (the small layout
    /// folds the controls and gathers the files and the lessons in a menu).
    pub on_small_screen: Option<&'static str>,
}

/// The tour's steps.
pub const TOUR: [TourStep; 5] = [
    TourStep {
        text: "Pick a scenario here: paper A's turns, a pivot turn, a slope, paper B's 60 t crawler, two real robots.",
        target: "preset",
        on_small_screen: None,
    },
    TourStep {
        text: "Every slider changes the run at once. Start with the track speeds, the soil (c, phi, K) and the lateral friction mu_y.",
        target: "controls",
        on_small_screen: Some("The sliders fold away on a small screen: Controls opens them."),
    },
    TourStep {
        text: "The X-Y path: the prediction, its footprints, and the vehicle with its forces at the playback time. Press Play to watch it drive.",
        target: "path-plot",
        on_small_screen: None,
    },
    TourStep {
        text: "Open a measured log (CSV) to see it beside the prediction with its error; fit the model to it in the Fit tab.",
        target: "open_csv",
        on_small_screen: Some("On a small screen Open CSV is in the Menu."),
    },
    TourStep {
        text: "Lessons walk a class through the physics step by step; presenter mode makes the text large for a lecture hall.",
        target: "lessons",
        on_small_screen: Some("On a small screen the lessons and presenter mode are in the Menu."),
    },
];

impl Session {
    /// The page's state.
    pub fn ui(&self) -> &UiState {
        &self.ui
    }

    /// The page's state, to change.
    pub fn ui_mut(&mut self) -> &mut UiState {
        &mut self.ui
    }

    /// Show the tab of `name` ([`Tab::name`]).
    pub fn set_tab(&mut self, name: &str) -> Result<(), SessionError> {
        let tab = Tab::from_name(name).map_err(SessionError::Param);
        match tab {
            Ok(t) => {
                self.ui.tab = t;
                Ok(())
            }
            Err(e) => self.fail(e),
        }
    }

    /// Choose the theme by name (`light` or `dark`).
    pub fn set_theme(&mut self, name: &str) -> Result<(), SessionError> {
        match Theme::from_name(name) {
            Ok(t) => {
                self.ui.remembered.theme = t;
                Ok(())
            }
            Err(e) => self.fail(SessionError::Param(e)),
        }
    }

    /// Presenter mode on or off.
    pub fn set_presenter(&mut self, on: bool) {
        self.ui.remembered.presenter = on;
    }

    /// Open the tour at its first step.
    pub fn start_tour(&mut self) {
        self.ui.tour_step = Some(0);
    }

    /// The tour's next step; past the last it closes and is remembered as done.
    pub fn next_tour_step(&mut self) {
        match self.ui.tour_step {
            Some(k) if k + 1 < TOUR.len() => self.ui.tour_step = Some(k + 1),
            _ => self.close_tour(),
        }
    }

    /// Close the tour and remember that it was seen.
    pub fn close_tour(&mut self) {
        self.ui.tour_step = None;
        self.ui.remembered.tour_done = true;
    }

    /// The names of the bundled lessons, then the loaded ones.
    pub fn lesson_names(&self) -> Vec<String> {
        lesson::bundled()
            .iter()
            .map(|l| l.name.clone())
            .chain(self.lessons.iter().map(|l| l.name.clone()))
            .collect()
    }

    /// The lesson of `name`: a loaded one first (a teacher's edit of a bundled lesson wins).
    fn lesson_named(&self, name: &str) -> Option<Lesson> {
        self.lessons
            .iter()
            .find(|l| l.name == name)
            .cloned()
            .or_else(|| lesson::bundled().iter().find(|l| l.name == name).cloned())
    }

    /// Start the lesson of `name` at its first step: its preset and settings, its tab.
    pub fn start_lesson(&mut self, name: &str) -> Result<(), SessionError> {
        let Some(l) = self.lesson_named(name) else {
            let e = SessionError::Param(format!(
                "unknown lesson `{name}` (lessons: {})",
                self.lesson_names().join("; ")
            ));
            return self.fail(e);
        };
        let settings = l.settings().map_err(SessionError::Param);
        let settings = match settings {
            Ok(s) => s,
            Err(e) => return self.fail(e),
        };
        self.load_settings(settings)?;
        self.lesson = Some(LessonProgress {
            lesson: l,
            step: 0,
            revealed: false,
        });
        self.lesson_step(0)
    }

    /// Go to step `k` (0-based) of the lesson in progress: its tab and the keys it sets.
    pub fn lesson_step(&mut self, k: usize) -> Result<(), SessionError> {
        let Some(p) = &self.lesson else {
            return self.fail(SessionError::Missing("no lesson is in progress"));
        };
        let n = p.lesson.steps.len();
        if k >= n {
            let e = SessionError::Param(format!(
                "lesson `{}` has steps 0 to {} (asked for {k})",
                p.lesson.name,
                n - 1
            ));
            return self.fail(e);
        }
        let (set, tab) = (p.lesson.steps[k].set.clone(), p.lesson.tab_of(k));
        for (key, v) in &set {
            if let Err(e) = self.settings.set(key, *v) {
                return self.fail(SessionError::Param(e));
            }
        }
        self.ui.tab = tab;
        if let Some(p) = &mut self.lesson {
            p.step = k;
            p.revealed = false;
        }
        self.last_error = None;
        self.update();
        Ok(())
    }

    /// The lesson in progress.
    pub fn lesson(&self) -> Option<&LessonProgress> {
        self.lesson.as_ref()
    }

    /// Show the answer of the step shown.
    pub fn reveal_answer(&mut self) {
        if let Some(p) = &mut self.lesson {
            p.revealed = true;
        }
    }

    /// Leave the lesson (the settings stay as they are).
    pub fn end_lesson(&mut self) {
        self.lesson = None;
    }

    /// Read a lesson file, keep it among the lessons (replacing one of the same name) and start it.
    pub fn load_lesson(&mut self, text: &str) -> Result<(), SessionError> {
        let l = Lesson::parse(text).map_err(SessionError::File);
        let l = match l {
            Ok(l) => l,
            Err(e) => return self.fail(e),
        };
        let name = l.name.clone();
        self.lessons.retain(|x| x.name != name);
        self.lessons.push(l);
        self.start_lesson(&name)
    }
}
