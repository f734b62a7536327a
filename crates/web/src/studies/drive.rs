//! Driving live: the transmitter's settings, the live run, and the session's pause, slow motion
//! and reset. No UI here (`views/drive.rs` reads the keys, the stick and the clock) and no physics
//! (the core's `live` and `drive::transmitter` do it).

use tracksim_core::{drive::Transmitter, live::LiveRun, Config};

/// The receiver's frame rate, Hz.
pub const RECEIVER_HZ: f64 = 50.0;

/// The most wall-clock time one frame advances the run by, s: a machine slower than 4 frames a
/// second drives slower than real time, and says so ([`DriveStudy::realtime`]).
pub const MAX_FRAME_S: f64 = 0.25;

/// The live-driving state.
#[derive(Clone, Debug, Default)]
pub struct DriveStudy {
    /// The transmitter's settings.
    pub transmitter: Transmitter,
    /// The run being driven (none before the first start or after a reset).
    pub live: Option<LiveRun>,
    /// Time runs (false: paused).
    pub running: bool,
    /// Slow motion: simulated time runs at a quarter of the wall clock's.
    pub slow_motion: bool,
    /// The last bytes sent `[ch2, ch4]`.
    pub bytes: [f64; 2],
    /// Where the sticks came from in the last frame: "keyboard", "stick", "gamepad" or "".
    pub source: &'static str,
    /// The Drive view was asked for (by the page's hook); the app shows it and clears this.
    pub show_requested: bool,
    /// The real-time factor of the last frames (simulated time over the time asked for,
    /// smoothed): below 1 when frames come slower than [`MAX_FRAME_S`].
    pub realtime: f64,
}

impl DriveStudy {
    /// Start (or resume) driving `config`'s vehicle on `ground` (if any); a new run if there is
    /// none.
    pub fn start(
        &mut self,
        config: &Config,
        ground: Option<&tracksim_core::ground::Ground>,
    ) -> Result<(), String> {
        if self.live.is_none() {
            let mut live = LiveRun::new(config, RECEIVER_HZ).map_err(|e| e.to_string())?;
            if let Some(g) = ground {
                live = live.on_ground(g).map_err(|e| e.to_string())?;
            }
            self.live = Some(live);
        }
        self.running = true;
        Ok(())
    }

    /// Back to the start, nothing recorded.
    pub fn reset(&mut self) {
        self.live = None;
        self.running = false;
    }

    /// Advance by `wall_dt_s` of wall-clock time with the sticks at `(throttle, steering)`.
    pub fn tick(&mut self, wall_dt_s: f64, throttle: f64, steering: f64) -> Result<(), String> {
        if !self.running {
            return Ok(());
        }
        let Some(live) = self.live.as_mut() else {
            return Ok(());
        };
        let speed = if self.slow_motion { 0.25 } else { 1.0 };
        let wall = wall_dt_s.max(0.0);
        let dt = wall.min(MAX_FRAME_S) * speed;
        let factor = if wall > 0.0 {
            wall.min(MAX_FRAME_S) / wall
        } else {
            1.0
        };
        self.realtime = if self.realtime > 0.0 {
            0.8 * self.realtime + 0.2 * factor
        } else {
            factor
        };
        let (ch2, ch4) = self.transmitter.bytes(throttle, steering);
        self.bytes = [ch2, ch4];
        let target = live.time_s() + dt;
        live.drive_until(target, self.bytes[0], self.bytes[1])
            .map_err(|e| e.to_string())
    }

    /// The recording as `t,ch2,ch4` CSV (what `tracksim simulate --bytes` replays).
    pub fn recorded_csv(&mut self) -> Option<String> {
        let live = self.live.as_mut()?;
        let mut s = String::from("t,ch2,ch4\n");
        for p in live.recorded() {
            tracksim_core::sample::push_csv_row(&mut s, &[p.t_s, p.ch2, p.ch4]);
        }
        Some(s)
    }
}
