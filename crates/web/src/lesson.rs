//! Lessons: a guided demo as data. A lesson is a JSON file (docs/lessons.md) naming a preset, the
//! settings to start from and a sequence of steps; each step says one or two sentences, names the
//! control to move (highlighted on the page) and a value worth trying, what to watch, and a
//! question whose answer is revealed on request. The bundled lessons live in `assets/lessons/`;
//! a teacher's own opens like any file, by drop or dialog, and travels in a link.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::{settings::Settings, ui_state::Tab};

/// The bundled lessons (`assets/lessons/*.json`), in the order of the Lessons menu.
pub const BUNDLED: [&str; 8] = [
    include_str!("../../../assets/lessons/turning-wider.json"),
    include_str!("../../../assets/lessons/lateral-friction.json"),
    include_str!("../../../assets/lessons/thrust-slip.json"),
    include_str!("../../../assets/lessons/clay-and-sand.json"),
    include_str!("../../../assets/lessons/slope.json"),
    include_str!("../../../assets/lessons/rc-byte-chain.json"),
    include_str!("../../../assets/lessons/open-and-closed-loop.json"),
    include_str!("../../../assets/lessons/crawler-motors.json"),
];

/// One step of a lesson.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    /// One or two sentences.
    pub text: String,
    /// The key of the control to move (a parameter or an input key; highlighted on the page).
    pub control: String,
    /// A value of `control` worth trying (the lesson's tests set it and check the run changes).
    #[serde(rename = "try")]
    pub try_value: f64,
    /// What to watch.
    pub watch: String,
    /// A question for the class.
    pub question: String,
    /// Its answer, revealed on request.
    pub answer: String,
    /// The tab to show for this step (a [`Tab::name`]); the lesson's tab if left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tab: Option<String>,
    /// Keys set when the step opens (before the student moves the control).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub set: BTreeMap<String, f64>,
}

/// A lesson.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lesson {
    /// Its name in the Lessons menu (and for `startLesson`).
    pub name: String,
    /// What it is about, one sentence.
    #[serde(default)]
    pub summary: String,
    /// The preset it starts from.
    pub preset: String,
    /// The input mode: `sprockets`, `bytes`, `target` or `induction` (the preset's if left out).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mode: Option<String>,
    /// Keys set on top of the preset.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub set: BTreeMap<String, f64>,
    /// The tab it opens on (a [`Tab::name`]; the X-Y path if left out).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tab: Option<String>,
    /// The controls presenter mode keeps on screen besides each step's (keys).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub controls: Vec<String>,
    /// The steps, at least one.
    pub steps: Vec<Step>,
}

/// A lesson being followed.
#[derive(Clone, Debug, PartialEq)]
pub struct LessonProgress {
    /// The lesson.
    pub lesson: Lesson,
    /// The step shown (0-based).
    pub step: usize,
    /// The step's answer is shown.
    pub revealed: bool,
}

impl LessonProgress {
    /// The step shown.
    pub fn current(&self) -> &Step {
        &self.lesson.steps[self.step]
    }

    /// The keys presenter mode shows: the lesson's and every step's control.
    pub fn shown_keys(&self) -> Vec<&str> {
        let mut keys: Vec<&str> = self.lesson.controls.iter().map(String::as_str).collect();
        for s in &self.lesson.steps {
            if !keys.contains(&s.control.as_str()) {
                keys.push(&s.control);
            }
        }
        keys
    }
}

/// The input mode of a lesson's name for it.
pub fn mode_of(name: &str) -> Result<crate::settings::InputMode, String> {
    use crate::settings::InputMode;
    Ok(match name {
        "sprockets" => InputMode::Sprockets,
        "bytes" => InputMode::Bytes,
        "target" => InputMode::Target,
        "induction" => InputMode::Induction,
        _ => {
            return Err(format!(
                "unknown mode `{name}` (sprockets, bytes, target or induction)"
            ))
        }
    })
}

impl Lesson {
    /// Read and check a lesson file: JSON of this struct's shape; every preset, key, value, tab
    /// and mode is checked here, so that a lesson that loads can be followed to its end. The
    /// error names the lesson, the step and what is wrong, on one line.
    pub fn parse(text: &str) -> Result<Lesson, String> {
        let lesson: Lesson = serde_json::from_str(text).map_err(|e| format!("lesson file: {e}"))?;
        lesson.check()?;
        Ok(lesson)
    }

    /// The settings the lesson starts from.
    pub fn settings(&self) -> Result<Settings, String> {
        let at = |e: String| format!("lesson `{}`: {e}", self.name);
        let mut s = Settings::from_preset(&self.preset)
            .ok_or_else(|| at(format!("unknown preset `{}`", self.preset)))?;
        if let Some(m) = &self.mode {
            s.mode = mode_of(m).map_err(at)?;
        }
        for (k, v) in &self.set {
            s.set(k, *v).map_err(at)?;
        }
        Ok(s)
    }

    /// The tab of step `k`.
    pub fn tab_of(&self, k: usize) -> Tab {
        self.steps
            .get(k)
            .and_then(|s| s.tab.as_deref())
            .or(self.tab.as_deref())
            .and_then(|t| Tab::from_name(t).ok())
            .unwrap_or_default()
    }

    fn check(&self) -> Result<(), String> {
        if self.name.trim().is_empty() {
            return Err("lesson file: the lesson has no `name`".into());
        }
        let base = self.settings()?;
        if let Some(t) = &self.tab {
            Tab::from_name(t).map_err(|e| format!("lesson `{}`: {e}", self.name))?;
        }
        for k in &self.controls {
            if base.get(k).is_none() {
                return Err(format!(
                    "lesson `{}`: `controls` names an unknown key `{k}`",
                    self.name
                ));
            }
        }
        if self.steps.is_empty() {
            return Err(format!("lesson `{}` has no steps", self.name));
        }
        let mut s = base;
        for (i, step) in self.steps.iter().enumerate() {
            let at = |e: String| format!("lesson `{}`, step {}: {e}", self.name, i + 1);
            if let Some(t) = &step.tab {
                Tab::from_name(t).map_err(at)?;
            }
            for (k, v) in &step.set {
                s.set(k, *v).map_err(at)?;
            }
            if s.get(&step.control).is_none() {
                return Err(at(format!("unknown control `{}`", step.control)));
            }
            let mut tried = s.clone();
            tried.set(&step.control, step.try_value).map_err(at)?;
            if step.text.trim().is_empty() {
                return Err(at("the step has no `text`".into()));
            }
        }
        Ok(())
    }
}

/// The bundled lessons, read once (each is checked by the tests).
pub fn bundled() -> &'static [Lesson] {
    static PARSED: std::sync::OnceLock<Vec<Lesson>> = std::sync::OnceLock::new();
    PARSED.get_or_init(|| {
        BUNDLED
            .iter()
            .filter_map(|t| Lesson::parse(t).ok())
            .collect()
    })
}

/// The share-link fragment (without `#`) that opens `lesson`: `lesson=` + base64url JSON.
pub fn fragment(lesson: &Lesson) -> String {
    let json = serde_json::to_string(lesson).unwrap_or_default();
    format!("lesson={}", crate::share::base64url_encode(json.as_bytes()))
}

/// The lesson in a link's fragment, if it has one; an error says what is wrong with it.
pub fn from_fragment(fragment: &str) -> Option<Result<Lesson, String>> {
    let data = fragment
        .trim_start_matches('#')
        .split('&')
        .find_map(|kv| kv.strip_prefix("lesson="))?;
    Some(
        crate::share::base64url_decode(data)
            .ok_or_else(|| "the link's lesson is not valid base64url".to_string())
            .and_then(|b| String::from_utf8(b).map_err(|_| "the link's lesson is not UTF-8".into()))
            .and_then(|t| Lesson::parse(&t)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_bundled_lesson_reads_and_names_are_unique() {
        let mut names = Vec::new();
        for t in BUNDLED {
            let l = Lesson::parse(t).unwrap_or_else(|e| panic!("{e}"));
            assert!(!names.contains(&l.name), "two lessons named {}", l.name);
            names.push(l.name);
        }
        assert_eq!(bundled().len(), BUNDLED.len());
    }

    #[test]
    fn a_bad_lesson_is_refused_naming_the_step() {
        let mut l = bundled()[0].clone();
        l.steps[1].control = "nope".into();
        let e = Lesson::parse(&serde_json::to_string(&l).unwrap()).unwrap_err();
        assert!(e.contains("step 2") && e.contains("`nope`"), "{e}");
        let mut l = bundled()[0].clone();
        l.steps[0].try_value = 1e9;
        let e = Lesson::parse(&serde_json::to_string(&l).unwrap()).unwrap_err();
        assert!(e.contains("step 1"), "{e}");
        let e = Lesson::parse("{\"name\": \"x\"}").unwrap_err();
        assert!(e.starts_with("lesson file:"), "{e}");
        let e = Lesson::parse(r#"{"name": "x", "preset": "nope", "steps": []}"#).unwrap_err();
        assert!(e.contains("unknown preset"), "{e}");
    }

    #[test]
    fn a_lesson_travels_in_a_link() {
        let l = bundled()[3].clone();
        let back = from_fragment(&format!("#{}", fragment(&l)))
            .unwrap()
            .unwrap();
        assert_eq!(back, l);
        assert!(from_fragment("#s=abc").is_none());
        assert!(from_fragment("#lesson=*").unwrap().is_err());
    }
}
