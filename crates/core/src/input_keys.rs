//! The constant inputs a user sets beside the parameters: the sprocket speeds, the channel bytes,
//! the desired speed and radius. The app's sliders, the page's `setParam` and `tracksim params`
//! read them here (the CLI sets the same inputs with `--omega`, `--ch2`/`--ch4`, `--v`/`--rho`).

use alloc::string::String;

use crate::{config::num, error::ParamError};

/// One input key: its unit, meaning, valid range and the range its slider shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputKey {
    /// The key.
    pub key: &'static str,
    /// Unit, as text (`byte` for a channel byte).
    pub unit: &'static str,
    /// What it is.
    pub description: &'static str,
    /// Smallest valid value.
    pub min: f64,
    /// Largest valid value.
    pub max: f64,
    /// The range a slider shows (widened to show a value outside it, never clamped).
    pub typical: (f64, f64),
    /// Whole numbers only on a slider (a byte).
    pub integer: bool,
}

/// Every input key, in the order `tracksim params` lists them.
pub const INPUT_KEYS: &[InputKey] = &[
    InputKey {
        key: "omega_l",
        unit: "rad/s",
        description: "left sprocket speed (sprocket-speed input)",
        min: -crate::drive::schedule::MAX_SPROCKET_RAD_S,
        max: crate::drive::schedule::MAX_SPROCKET_RAD_S,
        typical: (-10.0, 10.0),
        integer: false,
    },
    InputKey {
        key: "omega_r",
        unit: "rad/s",
        description: "right sprocket speed (sprocket-speed input)",
        min: -crate::drive::schedule::MAX_SPROCKET_RAD_S,
        max: crate::drive::schedule::MAX_SPROCKET_RAD_S,
        typical: (-10.0, 10.0),
        integer: false,
    },
    InputKey {
        key: "ch2",
        unit: "byte",
        description: "Channel 2, throttle (128 neutral; channel-byte input)",
        min: 0.0,
        max: MAX_BYTE,
        typical: (0.0, MAX_BYTE),
        integer: true,
    },
    InputKey {
        key: "ch4",
        unit: "byte",
        description: "Channel 4, steering (128 neutral, above turns right)",
        min: 0.0,
        max: MAX_BYTE,
        typical: (0.0, MAX_BYTE),
        integer: true,
    },
    InputKey {
        key: "v",
        unit: "m/s",
        description: "desired speed (desired-speed-and-radius input, through the inverse database)",
        min: 0.0,
        max: MAX_TARGET_SPEED_M_S,
        typical: (0.0, 1.5),
        integer: false,
    },
    InputKey {
        key: "rho",
        unit: "m",
        description: "desired turn radius, + right (0: straight)",
        min: -100.0,
        max: 100.0,
        typical: (-10.0, 10.0),
        integer: false,
    },
];

/// The settings of the studies a user runs beside a run: the path follower's look-ahead and set
/// speed, and how far a sensitivity study moves each parameter. The CLI's `--lookahead`,
/// `--speed` and `--percent` and the app's sliders read them here.
pub const STUDY_KEYS: &[InputKey] = &[
    InputKey {
        key: "lookahead",
        unit: "m",
        description: "the path follower's look-ahead distance",
        min: 0.05,
        max: 20.0,
        typical: (0.2, 3.0),
        integer: false,
    },
    InputKey {
        key: "follow_speed",
        unit: "m/s",
        description: "the path follower's set speed",
        min: 0.01,
        max: MAX_TARGET_SPEED_M_S,
        typical: (0.1, 1.5),
        integer: false,
    },
    InputKey {
        key: "percent",
        unit: "%",
        description: "how far a sensitivity study moves each parameter, either way",
        min: 0.1,
        max: 90.0,
        typical: (1.0, 50.0),
        integer: false,
    },
];

/// The study setting named `key` ([`STUDY_KEYS`]).
pub fn study_key(key: &str) -> Option<&'static InputKey> {
    STUDY_KEYS.iter().find(|k| k.key == key)
}

/// The largest desired speed of the desired-speed-and-radius input, m/s.
pub const MAX_TARGET_SPEED_M_S: f64 = 5.0;

/// The neutral channel byte (paper A's RC convention: 0..255 with 128 the stick centred).
pub const NEUTRAL_BYTE: f64 = 128.0;

/// The largest channel byte.
pub const MAX_BYTE: f64 = 255.0;

/// Why `value` of the channel `name` is not a byte (`0..=255`, finite), or `None` when it is: the
/// one byte rule of byte schedules, characterisation tables and a controller's output.
pub fn not_a_byte(name: &str, value: f64) -> Option<String> {
    (!(value.is_finite() && (0.0..=MAX_BYTE).contains(&value))).then(|| {
        alloc::format!(
            "{name} = {} is not a byte 0..={}",
            num(value),
            num(MAX_BYTE)
        )
    })
}

/// The input key named `key`.
pub fn input_key(key: &str) -> Option<&'static InputKey> {
    INPUT_KEYS.iter().find(|k| k.key == key)
}

impl InputKey {
    /// The valid range as text, with the unit: `[0, 255] byte`.
    pub fn range_text(&self) -> String {
        alloc::format!("[{}, {}] {}", num(self.min), num(self.max), self.unit)
    }

    /// Check one value against the valid range (the same messages as the parameters').
    pub fn check(&self, value: f64) -> Result<(), ParamError> {
        let ok = value >= self.min && value <= self.max;
        crate::config::check_value(self.key, value, ok, || self.range_text())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn input_keys_are_checked_and_distinct_from_the_parameters() {
        for k in INPUT_KEYS.iter().chain(STUDY_KEYS) {
            assert!(
                crate::config::spec(k.key).is_none()
                    && (input_key(k.key).is_none() || study_key(k.key).is_none()),
                "{} is also a parameter",
                k.key
            );
            assert!(k.min <= k.typical.0 && k.typical.1 <= k.max, "{}", k.key);
            k.check(k.min).unwrap();
            k.check(k.max).unwrap();
        }
        let e = alloc::format!("{}", input_key("ch2").unwrap().check(300.0).unwrap_err());
        assert!(e.contains("`ch2`") && e.contains("[0, 255] byte"), "{e}");
        assert!(input_key("v").unwrap().check(f64::NAN).is_err());
    }
}
