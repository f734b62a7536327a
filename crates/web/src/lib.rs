//! tracksim's app as a library, free of platform code: the eframe shell (`main.rs`) only starts it,
//! natively or in the browser.
//!
//! - [`session`]: the state and every operation on it (the UI, the scripting hook and the tests call
//!   the same functions);
//! - [`settings`]: what the user has set (persisted, exported, shared in the link);
//! - [`studies`]: the studies beside the run (path following, live driving, a slip table, a log
//!   of many runs), each owning its state and its per-frame work;
//! - [`measured`]: measured runs from CSV; [`log_text`]: a log's text, borrowed or shared; [`share`]: the link; [`footprint`]: drawing geometry;
//! - [`app`]: the egui UI.

pub mod app;
pub mod choice;
pub mod footprint;
#[cfg(target_arch = "wasm32")]
pub mod hook;
pub mod lesson;
pub mod log_text;
pub mod measured;
pub mod palette;
pub mod panels;
pub mod platform;
pub mod plot_axes;
pub mod session;
pub mod settings;
pub mod share;
pub mod studies;
pub mod ui_state;
pub mod views;

pub use app::TracksimApp;
pub use session::Session;
pub use settings::Settings;
