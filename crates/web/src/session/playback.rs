//! The playback: which run the playback bar plays, its time and the sample there.

use super::*;

impl Session {
    /// The playback time, s.
    pub fn playback_t(&self) -> f64 {
        self.playback_t
    }

    /// Move the playback time (clamped to the played run: 0 to its end).
    pub fn set_playback_t(&mut self, t_s: f64) {
        let end = self.playback_end_s();
        self.playback_t = if t_s.is_finite() {
            t_s.clamp(0.0, end)
        } else {
            0.0
        };
    }

    /// The run the playback bar plays: on the segments view the segment shown (its own time
    /// from 0 at its first row), elsewhere the controls' run.
    pub fn played_run(&self) -> Option<std::borrow::Cow<'_, tracksim_core::Run>> {
        if self.ui.tab == crate::ui_state::Tab::Segments && self.segments.is_some() {
            return match self.selected_segment_run()? {
                Ok((run, _)) => Some(std::borrow::Cow::Owned(run)),
                Err(_) => None,
            };
        }
        self.run.as_ref().map(std::borrow::Cow::Borrowed)
    }

    /// The end time of [`Session::played_run`], s (0 without one).
    pub fn playback_end_s(&self) -> f64 {
        self.played_run()
            .and_then(|r| r.samples.last().map(|s| s.t))
            .unwrap_or(0.0)
    }

    /// The sample of [`Session::played_run`] nearest the playback time.
    pub fn playback_sample(&self) -> Option<tracksim_core::Sample> {
        self.played_run()?
            .sample_at_or_after(self.playback_t)
            .copied()
    }
}
