//! # tracksim-core
//!
//! The dynamics core of tracksim: a 3-DOF (longitudinal, lateral, yaw) model of a tracked vehicle
//! on soil, after paper A (a 150 kg vehicle with in-track DC motors) as docs/model.md reads it.
//!
//! The model in five lines:
//! 1. Body frame x forward, y left, yaw `psi` counter-clockwise; left track at `y = +b`, right at `-b`.
//! 2. Each track's slip `i = (r w - V) / max(|r w|, |V|, v_eps)` gives a Janosi-Hanamoto thrust
//!    `F = F_max sign(i) [1 - K/(|i| L) (1 - exp(-|i| L / K))]`, `F_max = A c + W_t tan(phi)`.
//! 3. Motion resistance `R = mu_x W_t` opposes each track's ground speed.
//! 4. Lateral friction `f_y = mu_y W_t / (2 l)` per unit length opposes the local sliding speed
//!    `v + w s`; its integral gives `F_lat`, `M_lat` and the turning-centre offset `d_s`.
//! 5. `m (u' - v w) = sum F - sum R + m g_x`, `m (v' + u w) = F_lat + m g_y`,
//!    `I w' = b (F_R - R_R) - b (F_L - R_L) + M_lat`, and the pose follows from `(u, v, w)`.
//!
//! All floating-point math goes through [`libm`], so native and wasm builds produce the same bits
//! (checked by a golden digest test, see [`digest`]).
//!
//! ## Features
//! - `std` (default): links the standard library. Everything in the crate works without it
//!   (the error types implement `core::error::Error`); build with `--no-default-features` for
//!   `no_std` + `alloc` targets.
//! - `serde`: `Serialize`/`Deserialize` for parameters, presets' configuration and samples.
//!
//! ## Example
//! ```
//! use tracksim_core::presets;
//! let scenario = presets::find("paper-a-right-turn").unwrap().scenario();
//! let run = scenario.simulate().unwrap();
//! let end = run.samples.last().unwrap();
//! assert!(end.y < 0.0, "turns right (clockwise), so y goes negative");
//! ```
#![no_std]
#![warn(missing_docs)]
#![warn(
    clippy::std_instead_of_core,
    clippy::std_instead_of_alloc,
    clippy::alloc_instead_of_core
)]

extern crate alloc;
#[cfg(feature = "std")]
extern crate std;

// The modules by layer, from the physics up.

// The model: the vehicle, the ground under it and the forces between them.
pub mod contact_patch;
pub mod dynamics;
pub mod friction;
pub mod ground;
pub mod kinematics;
pub mod params;
pub mod slope;
pub mod soil;
pub mod thrust;
pub mod vehicle;

// Its configuration: one registry of every settable key, its range and default.
pub mod config;
pub mod error;
pub mod input_keys;
pub mod typical;

// What turns the sprockets: schedules, the RC chain and DC motors, induction motors, the
// wheel-speed loop; and the controllers on top (characterisation, inverse database, follower).
pub mod controller;
pub mod drive;
pub mod follower;

// A run: the integrators, the run loop, its samples, the scenarios and presets, driving live.
pub mod integrate;
pub mod live;
pub mod presets;
pub mod sample;
pub mod scenario;
pub mod sim;
pub mod steady;

// Studies of runs: fits, validation, slip tables, paper B's sizing, runs from logs and their
// errors, runs spread over the cores.
pub mod fit;
pub mod log_run;
pub mod metrics;
pub mod parallel;
pub mod segment_errors;
pub mod sizing;
pub mod slip;
pub mod validation;

// Text in and out: measured logs, numeric tables, a file's bytes as text, delimited text, the
// golden digests.
pub mod csv;
pub mod digest;
pub mod measurement;
pub mod text_encoding;
pub mod text_table;

// The seeded generator of every crate's property tests.
pub mod rng;

// Numerics used inside (not part of the API).
pub(crate) mod float;
pub(crate) mod lu;

pub use config::{Config, RunSettings};
pub use error::{ParamError, SimError};
pub use params::Params;
pub use sample::{Run, Sample};
pub use scenario::Scenario;
