//! A characterisation computed a few points at a time (so that an app stays responsive while
//! the inverse database is built): the same points, in the same order, as
//! [`characterise`](super::characterise::characterise).

use alloc::vec::Vec;

use super::{
    characterise::{steady_response, Sweep},
    table::{CharPoint, CharTable},
};
use crate::{config::Config, error::SimError};

/// A characterisation being computed.
#[derive(Clone, Debug)]
pub struct TableJob {
    config: Config,
    sweep: Sweep,
    points: Vec<CharPoint>,
}

/// A point of the sweep that failed: its bytes and why.
#[derive(Clone, Debug, PartialEq)]
pub struct TableJobError {
    /// Channel 2 byte.
    pub ch2: f64,
    /// Channel 4 byte.
    pub ch4: f64,
    /// What failed.
    pub error: SimError,
}

impl core::fmt::Display for TableJobError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "characterisation failed at ch2 = {}, ch4 = {}: {}",
            self.ch2, self.ch4, self.error
        )
    }
}

impl TableJob {
    /// A characterisation of `config`'s vehicle and drive train over `sweep`, nothing done yet.
    pub fn new(config: &Config, sweep: Sweep) -> Self {
        Self {
            config: *config,
            sweep,
            points: Vec::new(),
        }
    }

    /// The configuration it characterises.
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// Points in the sweep.
    pub fn total(&self) -> usize {
        self.sweep.ch2.len() * self.sweep.ch4.len()
    }

    /// Fraction of the points done.
    pub fn progress(&self) -> f64 {
        self.points.len() as f64 / self.total().max(1) as f64
    }

    /// Compute up to `n` more points; the table once every point is done (`Ok(None)` before).
    pub fn step(&mut self, n: usize) -> Result<Option<CharTable>, TableJobError> {
        let total = self.total();
        let per_row = self.sweep.ch4.len();
        for _ in 0..n {
            let k = self.points.len();
            if k == total {
                break;
            }
            let (ch2, ch4) = (self.sweep.ch2[k / per_row], self.sweep.ch4[k % per_row]);
            let p = steady_response(&self.config, ch2, ch4, self.sweep.settle_s)
                .map_err(|error| TableJobError { ch2, ch4, error })?;
            self.points.push(p);
        }
        if self.points.len() < total {
            return Ok(None);
        }
        CharTable::from_points(core::mem::take(&mut self.points))
            .map(Some)
            .map_err(|error| TableJobError {
                ch2: f64::NAN,
                ch4: f64::NAN,
                error,
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_job_gives_the_table_of_characterise() {
        let c = crate::presets::find("paper-a-bytes-right-turn")
            .unwrap()
            .scenario()
            .config;
        let sweep = Sweep {
            ch2: alloc::vec![160.0, 220.0],
            ch4: alloc::vec![60.0, 128.0, 200.0],
            settle_s: 4.0,
        };
        let whole = super::super::characterise(&c, &sweep).unwrap();
        let mut job = TableJob::new(&c, sweep);
        let mut steps = 0;
        let table = loop {
            steps += 1;
            if let Some(t) = job.step(2).unwrap() {
                break t;
            }
            assert!(job.progress() < 1.0);
        };
        assert_eq!(steps, 3);
        assert_eq!(table, whole);
    }
}
