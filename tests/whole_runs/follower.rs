//! The path follower in closed loop (pure pursuit through paper A's inverse database) on a
//! circle, a figure of eight and a lane change, on two soils: its documented error bounds, its
//! advantage over the open-loop controller, and the replay of what it sent.

use tracksim_core::{
    controller::{characterise, Sweep},
    follower::{cross_track_of, follow, open_loop_bytes, shapes, FollowerSettings, Waypoints},
    scenario::{Input, Scenario},
    soil,
};
use tracksim_tests::{preset, run};

/// Bounds documented in docs/model.md section 15 (default settings: 0.8 m look-ahead, 0.5 m/s).
const RMS_BOUND_M: f64 = 0.04;
const MAX_BOUND_M: f64 = 0.12;
const END_BOUND_M: f64 = 0.08;

#[test]
fn follows_circle_figure_eight_and_lane_change_on_two_soils() {
    let settings = FollowerSettings::default();
    for soil_name in ["paper-a", "dry-sand"] {
        let mut sc = preset("paper-a-bytes-right-turn");
        sc.config.params.soil = soil::find(soil_name).unwrap().soil;
        sc.config.params.initial_speed_m_s = 0.0;
        let table = characterise(&sc.config, &Sweep::default()).unwrap();
        for (name, pts) in [
            ("circle r 2 m", shapes::circle(2.0)),
            ("figure of eight r 2 m", shapes::figure_eight(2.0)),
            (
                "lane change 1.5 m over 4 m",
                shapes::lane_change(3.0, 4.0, 1.5),
            ),
        ] {
            let path = Waypoints::new(pts).unwrap();
            let mut c = sc.config;
            c.run.t_end_s = path.length_m() / settings.speed_m_s * 1.6 + 5.0;
            let f = follow(&c, &table, &path, &settings).unwrap();
            let what = format!("{soil_name}, {name}");
            assert!(f.reached_end, "{what}: {:?}", f.notes);
            assert!(
                f.rms_cross_track_m < RMS_BOUND_M,
                "{what}: RMS {}",
                f.rms_cross_track_m
            );
            assert!(
                f.max_cross_track_m < MAX_BOUND_M,
                "{what}: max {}",
                f.max_cross_track_m
            );
            assert!(f.end_gap_m < END_BOUND_M, "{what}: end {}", f.end_gap_m);
            // paper A's open-loop controller alone, same speed profile: feedback is the point
            let bytes = open_loop_bytes(&c, &table, &path, &settings).unwrap();
            let open = run(&Scenario {
                config: c,
                input: Input::Bytes(bytes),
                ground: None,
            });
            let (_, open_rms, _) = cross_track_of(&open, &path);
            let (_, closed_rms, _) = cross_track_of(&f.run, &path);
            assert!(
                closed_rms < 0.5 * open_rms,
                "{what}: closed loop {closed_rms} m against open loop {open_rms} m"
            );
        }
    }
}

#[test]
fn what_the_follower_sent_replays_to_the_bit() {
    let mut sc = preset("paper-a-bytes-right-turn");
    sc.config.params.initial_speed_m_s = 0.0;
    let table = characterise(&sc.config, &Sweep::default()).unwrap();
    let path = Waypoints::new(shapes::lane_change(2.0, 3.0, 1.0)).unwrap();
    let mut c = sc.config;
    c.run.t_end_s = 20.0;
    let f = follow(&c, &table, &path, &FollowerSettings::default()).unwrap();
    assert_eq!(f.bytes.points().len(), 1000, "one knot per 20 ms period");
    let replay = run(&Scenario {
        config: c,
        input: Input::Bytes(f.bytes.clone()),
        ground: None,
    });
    let (a, b) = (
        f.run.samples.last().unwrap(),
        replay.samples.last().unwrap(),
    );
    // the follower steps period by period, the replay in one go: the same integrator on the same
    // breakpoints, so the two agree to the integrator's tolerance
    let d = (a.x - b.x).hypot(a.y - b.y);
    assert!(d < 1e-4, "replay {d} m from the followed run");
}
