//! The RC channel mixer of paper A: channel bytes Ch2 (throttle) and Ch4 (steering) to one PWM
//! duty per track motor.
//!
//! Convention (docs/model.md section 10): bytes are 0..=255 with 128 neutral, read as signed counts
//! `s = byte - neutral`. Paper A: "the sign of Channel 4 dictates the turning direction, where
//! positive is for right turning". Mixing: `left = s2 + s4`, `right = s2 - s4`, so Ch4 above neutral
//! speeds the left track and turns the vehicle right (clockwise); duty `= clamp(counts / full_scale,
//! -1, 1)`. Speed then grows with Ch2 and the turning radius shrinks as |Ch4| grows, which are
//! paper A's observations (V ~ Ch2, rho ~ 1 / Ch4).

/// Mixer settings.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Mixer {
    /// The neutral byte (128).
    pub neutral: f64,
    /// Counts around neutral that read as zero, per channel (0 = none).
    pub dead_band: f64,
    /// Counts that give full duty (127: byte 255 at neutral 128).
    pub full_scale: f64,
}

impl Default for Mixer {
    fn default() -> Self {
        Self {
            neutral: crate::input_keys::NEUTRAL_BYTE,
            dead_band: 0.0,
            full_scale: 127.0,
        }
    }
}

impl Mixer {
    /// Signed counts of one channel byte, clamped to 0..=255 first, with the dead band removed
    /// (counts inside it are 0; outside, the band is subtracted so the response stays continuous).
    pub fn counts(&self, byte: f64) -> f64 {
        let s = byte.clamp(0.0, crate::input_keys::MAX_BYTE) - self.neutral;
        if s.abs() <= self.dead_band {
            0.0
        } else if s > 0.0 {
            s - self.dead_band
        } else {
            s + self.dead_band
        }
    }

    /// Duties `[left, right]` in [-1, 1] for bytes Ch2, Ch4.
    pub fn duties(&self, ch2: f64, ch4: f64) -> [f64; 2] {
        let (s2, s4) = (self.counts(ch2), self.counts(ch4));
        let scale = self.full_scale - self.dead_band;
        [
            ((s2 + s4) / scale).clamp(-1.0, 1.0),
            ((s2 - s4) / scale).clamp(-1.0, 1.0),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signs_and_clamping() {
        let m = Mixer::default();
        assert_eq!(m.duties(128.0, 128.0), [0.0, 0.0]);
        assert_eq!(m.duties(255.0, 128.0), [1.0, 1.0]);
        assert_eq!(m.duties(1.0, 128.0), [-1.0, -1.0]);
        // Ch4 above neutral: left faster (right turn)
        let d = m.duties(200.0, 160.0);
        assert!(d[0] > d[1]);
        assert!((d[0] - 104.0 / 127.0).abs() < 1e-12 && (d[1] - 40.0 / 127.0).abs() < 1e-12);
        // saturation of the mix and of out-of-range bytes
        assert_eq!(m.duties(255.0, 255.0), [1.0, 0.0]);
        assert_eq!(m.duties(400.0, -20.0), m.duties(255.0, 0.0));
    }

    #[test]
    fn dead_band_is_continuous() {
        let m = Mixer {
            dead_band: 4.0,
            ..Mixer::default()
        };
        assert_eq!(m.counts(131.0), 0.0);
        assert_eq!(m.counts(124.0), 0.0);
        assert!((m.counts(132.5) - 0.5).abs() < 1e-12);
        assert!((m.counts(123.5) + 0.5).abs() < 1e-12);
        assert_eq!(m.duties(255.0, 128.0), [1.0, 1.0]);
    }
}
