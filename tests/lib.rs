//! Helpers shared by the whole-run tests.
