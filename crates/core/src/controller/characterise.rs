//! The virtual experiment of paper A's Fig. 4: sweep a Ch2 x Ch4 grid, run each pair of bytes to
//! a steady state, record speed, turning radius and sprocket speeds.

use alloc::vec::Vec;

use super::table::{CharPoint, CharTable};
use crate::{
    config::{Config, IntegratorKind},
    drive::{ByteSchedule, ChannelDrive},
    error::SimError,
    sim::simulate_with,
};

/// The grid and how long each point runs.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Sweep {
    /// Ch2 bytes (forward throttle).
    pub ch2: Vec<f64>,
    /// Ch4 bytes (both turning directions).
    pub ch4: Vec<f64>,
    /// Time each point runs from rest before it is read, in s.
    pub settle_s: f64,
}

impl Default for Sweep {
    /// Ch2 148..255 in 7 steps (forward only), Ch4 48..208 every 16 bytes (neutral included), 15 s.
    fn default() -> Self {
        Self {
            ch2: alloc::vec![148.0, 166.0, 184.0, 202.0, 220.0, 238.0, 255.0],
            ch4: (0..11).map(|k| 48.0 + 16.0 * k as f64).collect(),
            settle_s: 15.0,
        }
    }
}

/// Steady response to constant bytes: run `settle_s` from rest with the adaptive integrator and
/// read the last sample. Each point may take at most [`POINT_MAX_STEPS`] integrator steps (a normal
/// point takes a few thousand), so a model too stiff to characterise fails in about a second with
/// the byte pair named, instead of running for minutes. Radius `V / -w` (positive turning right), infinite when
/// `|w| < 1e-9 rad/s` (a straight run: at neutral Ch4 the two motors agree to rounding only).
pub fn steady_response(
    config: &Config,
    ch2: f64,
    ch4: f64,
    settle_s: f64,
) -> Result<CharPoint, SimError> {
    let mut c = *config;
    c.params.initial_speed_m_s = 0.0;
    c.run.t_end_s = settle_s;
    c.run.out_dt_s = settle_s;
    c.run.integrator = IntegratorKind::Adaptive;
    c.run.max_steps = c.run.max_steps.min(POINT_MAX_STEPS);
    let run = simulate_with(
        &c,
        &ChannelDrive::for_config(&c, ByteSchedule::constant(ch2, ch4)),
    )
    .map_err(|e| match e {
        SimError::Diverged { .. } => SimError::Study {
            what: alloc::format!("characterisation point ch2 = {ch2}, ch4 = {ch4}: {e}"),
        },
        e => e,
    })?;
    let e = run.samples[run.samples.len() - 1];
    let v = libm::hypot(e.u, e.v);
    Ok(CharPoint {
        ch2,
        ch4,
        speed_m_s: v,
        radius_m: if e.w.abs() < 1e-9 {
            f64::INFINITY
        } else {
            -v / e.w
        },
        omega_l_rad_s: e.omega_l,
        omega_r_rad_s: e.omega_r,
    })
}

/// Step budget of one characterisation point.
pub const POINT_MAX_STEPS: f64 = 1.0e6;

/// Run the sweep with `config`'s vehicle, soil and drive train.
pub fn characterise(config: &Config, sweep: &Sweep) -> Result<CharTable, SimError> {
    characterise_with(config, sweep, &mut |_| {})
}

/// [`characterise`], telling `progress` the fraction of points done after each one.
pub fn characterise_with(
    config: &Config,
    sweep: &Sweep,
    progress: &mut dyn FnMut(f64),
) -> Result<CharTable, SimError> {
    // the same points, one at a time, as the app's job computes them a few per frame
    let mut job = super::TableJob::new(config, sweep.clone());
    loop {
        match job.step(1) {
            Ok(Some(table)) => {
                progress(1.0);
                return Ok(table);
            }
            Ok(None) => progress(job.progress()),
            Err(e) => return Err(e.error),
        }
    }
}
