//! The central views, each a function of the session and its own UI state (the redesign of
//! issue 12 moves the other views here one by one; `app.rs` keeps the frame).

pub mod slip;
