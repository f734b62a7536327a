//! What the page shows, apart from the physics: the tab, the theme, presenter mode, the lesson
//! and the tour in progress. Held by the [`crate::Session`] so that the UI, the hook and the
//! tests change it through one place; remembered with the app's storage.

use serde::{Deserialize, Serialize};

/// Which view the central panel shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Tab {
    /// The X-Y path.
    #[default]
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
    /// A log of many runs, each predicted from its own start, and a fit over all of them.
    Segments,
    /// Follow a path in closed loop.
    Follow,
    /// Drive the vehicle live.
    Drive,
    /// Inside the contact patch: stress and sliding of every contact point.
    Patch,
}

impl Tab {
    /// Every tab, in the order of the tab bar.
    pub const ALL: [Tab; 10] = [
        Tab::Path,
        Tab::TimeSeries,
        Tab::Terms,
        Tab::Patch,
        Tab::Sizing,
        Tab::Fit,
        Tab::Slip,
        Tab::Segments,
        Tab::Follow,
        Tab::Drive,
    ];

    /// The tab's name for the hook, lessons and the `<name>-plot` rectangles.
    pub fn name(self) -> &'static str {
        match self {
            Tab::Path => "path",
            Tab::TimeSeries => "time-series",
            Tab::Terms => "terms",
            Tab::Sizing => "sizing",
            Tab::Fit => "fit",
            Tab::Slip => "slip",
            Tab::Segments => "segments",
            Tab::Follow => "follow",
            Tab::Drive => "drive",
            Tab::Patch => "patch",
        }
    }

    /// The label on the tab bar.
    pub fn label(self) -> &'static str {
        match self {
            Tab::Path => "X-Y path",
            Tab::TimeSeries => "Time series",
            Tab::Terms => "Model terms",
            Tab::Sizing => "Motor sizing (paper B)",
            Tab::Fit => "Fit & sensitivity",
            Tab::Slip => "Slip (real robot)",
            Tab::Segments => "Segments (real robot)",
            Tab::Follow => "Follow a path",
            Tab::Drive => "Drive",
            Tab::Patch => "Contact patch",
        }
    }

    /// The tab of a name (as [`Tab::name`] writes it).
    pub fn from_name(name: &str) -> Result<Tab, String> {
        Tab::ALL
            .into_iter()
            .find(|t| t.name() == name)
            .ok_or_else(|| {
                let names: Vec<&str> = Tab::ALL.iter().map(|t| t.name()).collect();
                format!("unknown tab `{name}` (tabs: {})", names.join(", "))
            })
    }
}

/// The colour theme.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Theme {
    /// Dark backgrounds (egui's default).
    #[default]
    Dark,
    /// Light backgrounds.
    Light,
}

impl Theme {
    /// `light` or `dark`.
    pub fn name(self) -> &'static str {
        match self {
            Theme::Dark => "dark",
            Theme::Light => "light",
        }
    }

    /// The theme of a name.
    pub fn from_name(name: &str) -> Result<Theme, String> {
        match name {
            "dark" => Ok(Theme::Dark),
            "light" => Ok(Theme::Light),
            _ => Err(format!("unknown theme `{name}` (light or dark)")),
        }
    }
}

/// What of the page is remembered between visits (the app's storage).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Remembered {
    /// The theme.
    pub theme: Theme,
    /// Presenter mode.
    pub presenter: bool,
    /// The tour was finished or dismissed once.
    pub tour_done: bool,
    /// The controls presenter mode shows without a lesson (keys, the teacher's choice).
    pub presenter_keys: Vec<String>,
}

impl Default for Remembered {
    fn default() -> Self {
        Self {
            theme: Theme::Dark,
            presenter: false,
            tour_done: false,
            presenter_keys: [
                "omega_l", "omega_r", "ch2", "ch4", "v", "rho", "mu_y", "phi",
            ]
            .map(String::from)
            .to_vec(),
        }
    }
}

/// The page's state.
#[derive(Clone, Debug, Default)]
pub struct UiState {
    /// The view shown.
    pub tab: Tab,
    /// The remembered choices.
    pub remembered: Remembered,
    /// The step of the tour shown, if the tour is open.
    pub tour_step: Option<usize>,
    /// The size of body text in CSS pixels in the last frame.
    pub text_px: f32,
    /// Zoom factor in the last frame (presenter mode raises it).
    pub zoom: f32,
    /// Whether the page is laid out compactly this frame (a small screen or presenter mode):
    /// the tabs one choice, the X-Y path's switches folded, its buttons in one row.
    pub compact: bool,
    /// Whether the screen was small in the last frame (a phone either way up, a small
    /// projector's page in presenter mode): the controls fold and the top bar is a menu.
    pub small: bool,
    /// Show angles in degrees (headings, side slip) instead of radians.
    pub degrees: bool,
}
