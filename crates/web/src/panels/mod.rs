//! The side panels, each a function of the session (`app/` places them).

pub mod controls;
pub mod lesson;
pub mod measurements;
pub mod tour;
