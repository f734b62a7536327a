//! Named scenarios. Each starts at the origin heading +X; paper A's runs start at `u = V0 = 0.79 m/s`.

use crate::{
    config::{Config, IntegratorKind},
    drive::{ByteSchedule, SprocketSchedule},
    sim::{Input, Scenario},
};

/// A named, documented scenario.
#[derive(Clone, Copy)]
pub struct Preset {
    /// Machine name (`tracksim simulate --preset NAME`).
    pub name: &'static str,
    /// What it does.
    pub description: &'static str,
    build: fn() -> Scenario,
}

impl core::fmt::Debug for Preset {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Preset").field("name", &self.name).finish()
    }
}

impl Preset {
    /// A fresh copy of the scenario.
    pub fn scenario(&self) -> Scenario {
        (self.build)()
    }
}

fn sprockets(omega_l: f64, omega_r: f64, edit: fn(&mut Config)) -> Scenario {
    let mut config = Config::default();
    edit(&mut config);
    Scenario {
        config,
        input: Input::Sprockets(SprocketSchedule::constant(omega_l, omega_r)),
    }
}

/// Constant channel bytes through the default drive train, with the adaptive (implicit)
/// integrator: the motor current and the sprocket inertia against the thrust-slip slope are stiff
/// (time constants well under a millisecond).
fn bytes(ch2: f64, ch4: f64) -> Scenario {
    let mut config = Config::default();
    config.run.integrator = IntegratorKind::Adaptive;
    Scenario {
        config,
        input: Input::Bytes(ByteSchedule::constant(ch2, ch4)),
    }
}

/// Every preset.
pub const PRESETS: &[Preset] = &[
    Preset {
        name: "paper-a-right-turn",
        description: "w_L 7.65, w_R 2.83 rad/s for 10 s from u = 0.79 m/s: turns right (clockwise); paper A calls it its left manoeuvre",
        build: || sprockets(7.65, 2.83, |_| {}),
    },
    Preset {
        name: "paper-a-left-turn",
        description: "w_L 3.07, w_R 7.47 rad/s for 10 s from u = 0.79 m/s: turns left (counter-clockwise); paper A calls it its right manoeuvre",
        build: || sprockets(3.07, 7.47, |_| {}),
    },
    Preset {
        name: "paper-a-straight",
        description: "w_L = w_R = 5.27 rad/s (r w = 0.79 m/s) for 10 s from u = 0.79 m/s: straight ahead",
        build: || sprockets(5.27, 5.27, |_| {}),
    },
    Preset {
        name: "pivot-turn",
        description: "w_L 3, w_R -3 rad/s for 10 s from rest: turns on the spot, clockwise",
        build: || sprockets(3.0, -3.0, |c| c.params.initial_speed_m_s = 0.0),
    },
    Preset {
        name: "slope-climb",
        description: "w_L = w_R = 5.27 rad/s for 10 s from u = 0.79 m/s straight up a 1:10 grade rising along +X",
        build: || sprockets(5.27, 5.27, |c| c.params.slope.grade = 0.1),
    },
    Preset {
        name: "paper-a-bytes-right-turn",
        description: "Ch2 219, Ch4 208 for 10 s from u = 0.79 m/s: the inverse database's bytes for paper-a-right-turn's V and rho (clamped to 0.48 m/s: the default motors cannot make a 0.8 m turn at 0.79 m/s)",
        build: || bytes(219.0, 208.0),
    },
    Preset {
        name: "paper-a-bytes-left-turn",
        description: "Ch2 206, Ch4 64 for 10 s from u = 0.79 m/s: the inverse database's bytes for paper-a-left-turn's V and rho (clamped likewise)",
        build: || bytes(206.0, 64.0),
    },
];

/// The preset with this name.
pub fn find(name: &str) -> Option<&'static Preset> {
    PRESETS.iter().find(|p| p.name == name)
}
