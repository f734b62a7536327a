//! A two-channel RC transmitter: sticks in `[-1, 1]` to channel bytes, with what a real one has
//! (a neutral dead band, exponential feel, dual rate, trim), for driving paper A's vehicle live.
//!
//! Per channel: `x` in `[-1, 1]`; within the dead band `|x| < d` it is 0, outside it is rescaled
//! to `sign(x) (|x| - d) / (1 - d)`; expo `e` shapes it `y = (1 - e) x + e x^3` (finer control near
//! neutral); dual rate `r` scales it; the byte is `round(128 + 127 r y + trim)` within 0..=255
//! (throttle on Ch2, forward above 128; steering on Ch4, right above 128, paper A's convention).

use crate::input_keys::{MAX_BYTE, NEUTRAL_BYTE};

/// Transmitter settings.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Transmitter {
    /// Trim of Ch2 and Ch4, in bytes.
    pub trim: [f64; 2],
    /// Expo `e` in `[0, 1]` (0 linear).
    pub expo: f64,
    /// Dual rate `r` in `(0, 1]` (the fraction of the full throw).
    pub dual_rate: f64,
    /// Neutral dead band `d` in `[0, 0.5)`, as a fraction of the stick's throw.
    pub dead_band: f64,
}

impl Default for Transmitter {
    /// No trim, 30 % expo, full rate, 5 % dead band.
    fn default() -> Self {
        Self {
            trim: [0.0, 0.0],
            expo: 0.3,
            dual_rate: 1.0,
            dead_band: 0.05,
        }
    }
}

impl Transmitter {
    /// The byte of one channel for stick `x` and trim `trim` (bytes).
    pub fn channel(&self, x: f64, trim: f64) -> f64 {
        let x = if x.is_finite() {
            x.clamp(-1.0, 1.0)
        } else {
            0.0
        };
        let d = self.dead_band.clamp(0.0, 0.49);
        let x = if x.abs() < d {
            0.0
        } else {
            x.signum() * (x.abs() - d) / (1.0 - d)
        };
        let e = self.expo.clamp(0.0, 1.0);
        let y = ((1.0 - e) * x + e * x * x * x) * self.dual_rate.clamp(0.0, 1.0);
        libm::round(NEUTRAL_BYTE + 127.0 * y + trim).clamp(0.0, MAX_BYTE)
    }

    /// `(Ch2, Ch4)` for the throttle and steering sticks.
    pub fn bytes(&self, throttle: f64, steering: f64) -> (f64, f64) {
        (
            self.channel(throttle, self.trim[0]),
            self.channel(steering, self.trim[1]),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sticks_to_bytes() {
        let t = Transmitter::default();
        assert_eq!(t.bytes(0.0, 0.0), (128.0, 128.0));
        assert_eq!(t.bytes(0.04, -0.04), (128.0, 128.0), "inside the dead band");
        assert_eq!(t.bytes(1.0, -1.0), (255.0, 1.0));
        // expo: half stick gives less than half throw
        let half = t.channel(0.5, 0.0) - 128.0;
        assert!(half > 0.0 && half < 0.5 * 127.0, "{half}");
        let r = Transmitter {
            dual_rate: 0.5,
            expo: 0.0,
            dead_band: 0.0,
            trim: [3.0, -2.0],
        };
        assert_eq!(r.bytes(1.0, 0.0), (195.0, 126.0)); // 128 + 63.5 + 3, rounded
        assert_eq!(r.bytes(f64::NAN, 2.0), (131.0, 190.0)); // no stick; full right, 128 + 63.5 - 2
    }
}
