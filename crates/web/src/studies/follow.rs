//! The path-following study: a reference path (clicked, a shape, a file or a measured run), the
//! follower's closed-loop run through paper A's inverse database, and the open loop beside it.
//! No UI here (`views/follow.rs` draws it) and no physics (the core's `follower` does it).

use tracksim_core::{
    controller::{characterise, CharTable, Sweep},
    follower::{cross_track_of, follow, open_loop_bytes, Followed, FollowerSettings, Waypoints},
    scenario::{Input, Scenario},
    Config, Run,
};

/// The follower's result beside the open loop's.
#[derive(Clone, Debug)]
pub struct FollowResult {
    /// The closed-loop run and its figures.
    pub closed: Followed,
    /// The open-loop run (the inverse database on the reference's own curvature).
    pub open: Run,
    /// The open loop's cross-track error over time `[t, e]`, its RMS and maximum, m.
    pub open_cross_track: (Vec<[f64; 2]>, f64, f64),
}

/// The study.
#[derive(Clone, Debug, Default)]
pub struct FollowStudy {
    /// The reference waypoints `[X, Y]`, m.
    pub reference: Vec<[f64; 2]>,
    /// The follower's settings.
    pub settings: FollowerSettings,
    /// The last result.
    pub result: Option<FollowResult>,
    /// The characterisation it used, with the configuration it is for.
    table: Option<(Config, CharTable)>,
}

impl FollowStudy {
    /// Follow the reference with `config`'s vehicle and drive train from its initial pose (at
    /// rest), for as long as the path takes at the set speed plus margin.
    pub fn run(&mut self, config: &Config) -> Result<(), String> {
        let path = Waypoints::new(self.reference.clone()).map_err(|e| e.to_string())?;
        let mut key = *config;
        key.run = tracksim_core::RunSettings::default();
        let table = match &self.table {
            Some((k, t)) if *k == key => t.clone(),
            _ => {
                let t = characterise(config, &Sweep::default()).map_err(|e| e.to_string())?;
                self.table = Some((key, t.clone()));
                t
            }
        };
        let mut c = *config;
        c.params.initial_speed_m_s = 0.0;
        c.run.t_end_s = (path.length_m() / self.settings.speed_m_s * 1.6 + 5.0).min(600.0);
        let closed = follow(&c, &table, &path, &self.settings).map_err(|e| e.to_string())?;
        let bytes =
            open_loop_bytes(&c, &table, &path, &self.settings).map_err(|e| e.to_string())?;
        let open = Scenario {
            config: c,
            input: Input::Bytes(bytes),
            ground: None,
        }
        .simulate()
        .map_err(|e| e.to_string())?;
        let open_cross_track = cross_track_of(&open, &path);
        self.result = Some(FollowResult {
            closed,
            open,
            open_cross_track,
        });
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn follows_a_lane_change_better_than_the_open_loop() {
        let mut st = FollowStudy {
            reference: tracksim_core::follower::shapes::lane_change(2.0, 3.0, 1.0),
            ..FollowStudy::default()
        };
        let mut c = tracksim_core::presets::find("paper-a-bytes-right-turn")
            .unwrap()
            .scenario()
            .config;
        c.run.integrator = tracksim_core::config::IntegratorKind::Adaptive;
        st.run(&c).unwrap();
        let r = st.result.as_ref().unwrap();
        assert!(r.closed.reached_end);
        assert!(r.closed.rms_cross_track_m < 0.5 * r.open_cross_track.1);
        // one point is not a path
        st.reference.truncate(1);
        assert!(st.run(&c).unwrap_err().contains("two distinct waypoints"));
    }
}
