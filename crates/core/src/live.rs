//! A run driven live: channel bytes written once per receiver period (50 Hz, an RC receiver's
//! frame rate) as they arrive, the run advanced period by period on the fixed grid `k / rate`,
//! and what was sent recorded. The grid, not the caller's frame timing, decides every step, and the
//! integrator restarts afresh at each knot either way, so the recording replayed as a byte schedule
//! (`tracksim simulate --bytes`) is the same run to the bit.

use alloc::vec::Vec;

use crate::{
    config::{Config, IntegratorKind},
    drive::{BytePoint, ByteSchedule, ChannelDrive},
    error::SimError,
    sample::{Run, Sample},
    sim::{OwnedDrive, Simulation},
};

/// The longest live session, s (the samples are kept: 0.01 s for an hour is 360 000).
pub const MAX_LIVE_S: f64 = 3600.0;

/// A live run.
#[derive(Clone, Debug)]
pub struct LiveRun {
    sim: Simulation,
    rate_hz: f64,
    tick: u64,
}

impl LiveRun {
    /// A run of `config`'s vehicle and DC motors from its initial state, bytes neutral, at the
    /// receiver rate `rate_hz` (1 to 1000 Hz).
    pub fn new(config: &Config, rate_hz: f64) -> Result<Self, SimError> {
        if !(rate_hz.is_finite() && (1.0..=1000.0).contains(&rate_hz)) {
            return Err(SimError::Input {
                what: alloc::format!(
                    "receiver rate {} Hz is out of range; valid range [1, 1000] Hz",
                    crate::config::num(rate_hz)
                ),
            });
        }
        let mut c = *config;
        c.run.integrator = IntegratorKind::Adaptive;
        c.run.t_end_s = MAX_LIVE_S;
        let drive = OwnedDrive::Channel(ChannelDrive::for_config(&c, ByteSchedule::neutral()));
        Ok(Self {
            sim: Simulation::new(c, drive, Vec::new())?,
            rate_hz,
            tick: 0,
        })
    }

    /// Drive on `ground` (checked): each track on the soil under it, as
    /// [`Simulation::on_ground`]; a replay with the same map is the same run to the bit.
    pub fn on_ground(mut self, ground: &crate::ground::Ground) -> Result<Self, SimError> {
        self.sim = self.sim.on_ground(ground)?;
        Ok(self)
    }

    /// Simulated time reached, s.
    pub fn time_s(&self) -> f64 {
        self.tick as f64 / self.rate_hz
    }

    /// Drive with `(ch2, ch4)` until simulated time `until_s`: every receiver period that ends by
    /// then gets these bytes (one knot per period) and is run.
    pub fn drive_until(&mut self, until_s: f64, ch2: f64, ch4: f64) -> Result<(), SimError> {
        let until = until_s.min(MAX_LIVE_S);
        while (self.tick + 1) as f64 / self.rate_hz <= until + 1e-12 {
            let t = self.tick as f64 / self.rate_hz;
            if let Some(b) = self.sim.bytes_mut() {
                b.hold_from(t, ch2, ch4)?;
            }
            self.sim.refresh_sample_now();
            self.tick += 1;
            self.sim.advance_to(self.tick as f64 / self.rate_hz)?;
        }
        Ok(())
    }

    /// The samples so far.
    pub fn samples(&self) -> &[Sample] {
        self.sim.samples()
    }

    /// What was sent, one knot per period: the schedule that replays this run.
    pub fn recorded(&mut self) -> Vec<BytePoint> {
        let n = self.tick as usize;
        self.sim
            .bytes_mut()
            .map(|b| b.points().iter().take(n.max(1)).copied().collect())
            .unwrap_or_default()
    }

    /// The run so far (its configuration's duration is the session's limit; the samples end at
    /// [`LiveRun::time_s`]).
    pub fn run(&self) -> Run {
        self.sim.clone().finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{Input, Scenario};

    #[test]
    fn a_live_run_replays_to_the_bit_whatever_the_frame_timing() {
        replays_to_the_bit(None);
    }

    #[test]
    fn a_live_run_on_a_ground_map_replays_to_the_bit() {
        // a sand strip under the left side and a ramp ahead
        let sand = crate::soil::find("dry-sand").unwrap().soil;
        let g = crate::ground::Ground {
            regions: alloc::vec![
                crate::ground::Region {
                    name: "sand".into(),
                    shape: crate::ground::Shape::Rect {
                        x0: -10.0,
                        y0: 0.2,
                        x1: 10.0,
                        y1: 10.0,
                    },
                    soil: Some(sand),
                    mu_x: None,
                    mu_y: None,
                    slope: None,
                },
                crate::ground::Region {
                    name: "ramp".into(),
                    shape: crate::ground::Shape::Rect {
                        x0: 1.0,
                        y0: -10.0,
                        x1: 10.0,
                        y1: 10.0,
                    },
                    soil: None,
                    mu_x: None,
                    mu_y: None,
                    slope: Some(crate::slope::Slope {
                        grade: 0.1,
                        uphill_dir_rad: 0.0,
                    }),
                },
            ],
        };
        replays_to_the_bit(Some(g));
    }

    fn replays_to_the_bit(ground: Option<crate::ground::Ground>) {
        let c = crate::presets::find("paper-a-bytes-right-turn")
            .unwrap()
            .scenario()
            .config;
        let mut live = LiveRun::new(&c, 50.0).unwrap();
        if let Some(g) = &ground {
            live = live.on_ground(g).unwrap();
        }
        // frames of uneven length, the sticks moving between them
        let mut t = 0.0;
        let mut k = 0;
        while t < 6.0 {
            t += [0.016, 0.033, 0.007, 0.05][k % 4];
            let (ch2, ch4) = if t < 2.0 {
                (220.0, 128.0)
            } else {
                (200.0, 60.0 + (k % 9) as f64 * 10.0)
            };
            live.drive_until(t, ch2, ch4).unwrap();
            k += 1;
        }
        let until = live.time_s();
        let rec = live.recorded();
        assert_eq!(rec.len() as f64, (until * 50.0).round());
        let mut rc = c;
        rc.run.t_end_s = until;
        rc.run.integrator = IntegratorKind::Adaptive;
        let replay = Scenario {
            config: rc,
            input: Input::Bytes(ByteSchedule::new(rec).unwrap()),
            ground: ground.clone(),
        }
        .simulate()
        .unwrap();
        let live_samples = live.samples();
        assert_eq!(live_samples.len(), replay.samples.len());
        for (a, b) in live_samples.iter().zip(&replay.samples) {
            assert_eq!(
                a.values().map(f64::to_bits),
                b.values().map(f64::to_bits),
                "t {}",
                a.t
            );
        }
    }
}
