//! What the user has set: the preset it started from, every parameter, and the input.
//! Serialised for persistence, the parameter JSON export and the share link.

use serde::{Deserialize, Serialize};
use tracksim_core::controller::CharTable;
use tracksim_core::{
    config::{self, Config, IntegratorKind},
    drive::{ByteSchedule, SprocketSchedule, TimedInput},
    presets,
    scenario::{Input, Target},
    soil, Scenario,
};

/// Which input drives the run: paper A's three modes (docs/model.md section 10) or paper B's
/// drive.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum InputMode {
    /// (a) Sprocket speeds `w_L`, `w_R`.
    Sprockets,
    /// (b) Channel bytes Ch2, Ch4 through the DC motors.
    Bytes,
    /// (c) Desired speed and radius through the inverse database.
    Target,
    /// Paper B's speed-controlled induction motors (the preset's drive).
    Induction,
}

impl InputMode {
    /// Label for the UI.
    pub fn label(self) -> &'static str {
        match self {
            Self::Sprockets => "Sprocket speeds",
            Self::Bytes => "Channel bytes",
            Self::Target => "Desired V and rho",
            Self::Induction => "Induction motors (paper B)",
        }
    }

    /// The input keys ([`tracksim_core::input_keys::INPUT_KEYS`]) this mode's run reads.
    pub fn input_keys(self) -> &'static [&'static str] {
        match self {
            Self::Sprockets => &["omega_l", "omega_r"],
            Self::Bytes => &["ch2", "ch4"],
            Self::Target => &["v", "rho"],
            Self::Induction => &[],
        }
    }
}

/// Everything that defines the run on screen.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    /// The preset the settings started from.
    pub preset: String,
    /// The soil preset last chosen (`custom` once a soil slider moves).
    pub soil: String,
    /// All physical parameters and solver settings.
    pub config: Config,
    /// The input mode.
    pub mode: InputMode,
    /// Left sprocket speed for mode (a), rad/s.
    pub omega_l: f64,
    /// Right sprocket speed for mode (a), rad/s.
    pub omega_r: f64,
    /// Channel 2 byte for mode (b).
    pub ch2: f64,
    /// Channel 4 byte for mode (b).
    pub ch4: f64,
    /// Desired speed for mode (c), m/s.
    pub speed: f64,
    /// Desired radius for mode (c), m (positive right).
    pub radius: f64,
    /// Paper B's drive, for the heavy-crawler presets.
    #[serde(default)]
    pub induction: Option<tracksim_core::drive::InductionDrive>,
    /// A timed input (a schedule of sprocket speeds or channel bytes, from a preset or a file),
    /// which drives the run in its mode instead of the constant slider values; kept whole through
    /// edits, the share link and the exported parameters.
    #[serde(default)]
    pub schedule: Option<TimedInput>,
    /// Regions of other soil on the ground (a ground map file), kept through edits, the share
    /// link and the exported JSON.
    #[serde(default)]
    pub ground: Option<tracksim_core::ground::Ground>,
    /// Runs pinned for comparison: each with its name and its own settings (recomputed from them,
    /// so they travel with the share link and the exported JSON).
    #[serde(default)]
    pub pins: Vec<Pin>,
}

/// A pinned run: a name and the settings that produce it (without pins of its own).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pin {
    /// Its name in the legend.
    pub name: String,
    /// What it was run with.
    pub settings: Settings,
}

impl Settings {
    /// These settings without their pins: what a run depends on.
    pub fn run_key(&self) -> Settings {
        Settings {
            pins: Vec::new(),
            ..self.clone()
        }
    }
}

impl Default for Settings {
    fn default() -> Self {
        Self::from_preset("paper-a-right-turn")
            .unwrap_or_else(|| Self::from_scenario("custom", presets::PRESETS[0].scenario()))
    }
}

impl Settings {
    /// The settings of a named preset.
    pub fn from_preset(name: &str) -> Option<Self> {
        presets::find(name).map(|p| Self::from_scenario(p.name, p.scenario()))
    }

    fn from_scenario(name: &str, sc: Scenario) -> Self {
        let soil = soil::SOIL_PRESETS
            .iter()
            .find(|s| s.soil == sc.config.params.soil)
            .map_or("custom", |s| s.name);
        let mut s = Self {
            preset: name.into(),
            soil: soil.into(),
            config: sc.config,
            mode: InputMode::Sprockets,
            omega_l: 5.27,
            omega_r: 5.27,
            ch2: 200.0,
            ch4: tracksim_core::input_keys::NEUTRAL_BYTE,
            speed: 0.5,
            radius: 2.0,
            induction: None,
            schedule: TimedInput::of(&sc.input),
            ground: sc.ground.clone(),
            pins: Vec::new(),
        };
        match sc.input {
            Input::Sprockets(sch) => {
                let [l, r] = sch.at(0.0);
                (s.omega_l, s.omega_r) = (l, r);
            }
            Input::Commanded(c) => {
                let [l, r] = sc.config.params.speed_loop.targets(c.commands.at(0.0));
                (s.omega_l, s.omega_r) = (l, r);
            }
            Input::Bytes(b) => {
                let [c2, c4] = b.at(0.0);
                (s.mode, s.ch2, s.ch4) = (InputMode::Bytes, c2, c4);
            }
            Input::Target(t) => {
                (s.mode, s.speed, s.radius) = (InputMode::Target, t.speed_m_s, t.radius_m);
            }
            Input::Induction(d) => {
                s.mode = InputMode::Induction;
                s.induction = Some(d);
            }
        }
        s
    }

    /// Set a key: a [`config::PARAMS`] key or an input key
    /// ([`tracksim_core::input_keys::INPUT_KEYS`]); checked, nothing changes on error.
    pub fn set(&mut self, key: &str, value: f64) -> Result<(), String> {
        if let Some(spec) = tracksim_core::input_keys::input_key(key) {
            spec.check(value).map_err(|e| e.to_string())?;
            match spec.key {
                "omega_l" => self.omega_l = value,
                "omega_r" => self.omega_r = value,
                "ch2" => self.ch2 = value,
                "ch4" => self.ch4 = value,
                "v" => self.speed = value,
                "rho" => self.radius = value,
                other => return Err(format!("the input key `{other}` has no setting here")),
            }
            return Ok(());
        }
        self.config.set(key, value).map_err(|e| e.to_string())?;
        if matches!(key, "c" | "phi" | "K") {
            self.soil = "custom".into();
        }
        Ok(())
    }

    /// Check everything a run reads: the configuration and every input key's value (the one
    /// check of settings from a link, a parameter file, the stored session and a lesson).
    pub fn validate(&self) -> Result<(), String> {
        self.config.validate().map_err(|e| e.to_string())?;
        for k in tracksim_core::input_keys::INPUT_KEYS {
            let v = self.get(k.key).unwrap_or(f64::NAN);
            k.check(v).map_err(|e| e.to_string())?;
        }
        for p in &self.pins {
            p.settings
                .validate()
                .map_err(|e| format!("pin `{}`: {e}", p.name))?;
        }
        Ok(())
    }

    /// Read a key (either kind).
    pub fn get(&self, key: &str) -> Option<f64> {
        Some(match key {
            "omega_l" => self.omega_l,
            "omega_r" => self.omega_r,
            "ch2" => self.ch2,
            "ch4" => self.ch4,
            "v" => self.speed,
            "rho" => self.radius,
            _ => return self.config.get(key),
        })
    }

    /// Choose a soil preset.
    pub fn set_soil(&mut self, name: &str) -> Result<(), String> {
        let s = soil::find(name).ok_or_else(|| format!("unknown soil `{name}`"))?;
        self.config.params.soil = s.soil;
        self.soil = name.into();
        Ok(())
    }

    /// Whether a run of these settings needs a characterisation table (mode c).
    pub fn needs_table(&self) -> bool {
        self.mode == InputMode::Target
    }

    /// The scenario to run; `table` is required in mode (c). Byte and target runs use the
    /// adaptive (implicit) integrator, which the stiff motor states need.
    pub fn scenario(&self, table: Option<&CharTable>) -> Result<Scenario, String> {
        let mut config = self.config;
        let input = match (self.mode, &self.schedule) {
            (InputMode::Sprockets, Some(TimedInput::Sprockets(s))) => Input::Sprockets(s.clone()),
            (InputMode::Bytes, Some(TimedInput::Bytes(b))) => Input::Bytes(b.clone()),
            _ => self.constant_input(table)?,
        };
        if input.needs_implicit() {
            config.run.integrator = IntegratorKind::Adaptive;
        }
        config.validate().map_err(|e| e.to_string())?;
        Ok(Scenario {
            config,
            input,
            ground: self.ground.clone(),
        })
    }

    /// The schedule that drives the current mode, if any.
    pub fn active_schedule(&self) -> Option<&TimedInput> {
        match (self.mode, &self.schedule) {
            (InputMode::Sprockets, Some(s @ TimedInput::Sprockets(_)))
            | (InputMode::Bytes, Some(s @ TimedInput::Bytes(_))) => Some(s),
            _ => None,
        }
    }

    /// Drive the run by `schedule` (its mode chosen, the duration lengthened to its last row).
    pub fn set_schedule(&mut self, schedule: TimedInput) {
        self.mode = match schedule {
            TimedInput::Bytes(_) => InputMode::Bytes,
            TimedInput::Sprockets(_) => InputMode::Sprockets,
        };
        self.config.run.t_end_s = self.config.run.t_end_s.max(schedule.last_time_s());
        self.schedule = Some(schedule);
    }

    /// The input of the slider values (mode (c) needs `table`).
    fn constant_input(&self, table: Option<&CharTable>) -> Result<Input, String> {
        Ok(match self.mode {
            InputMode::Sprockets => Input::Sprockets(
                SprocketSchedule::new(vec![tracksim_core::drive::SchedulePoint {
                    t_s: 0.0,
                    omega_l_rad_s: self.omega_l,
                    omega_r_rad_s: self.omega_r,
                }])
                .map_err(|e| e.to_string())?,
            ),
            InputMode::Bytes => Input::Bytes(
                ByteSchedule::new(vec![tracksim_core::drive::BytePoint {
                    t_s: 0.0,
                    ch2: self.ch2,
                    ch4: self.ch4,
                }])
                .map_err(|e| e.to_string())?,
            ),
            InputMode::Induction => Input::Induction(
                self.induction
                    .clone()
                    .ok_or("no induction drive: load a paper-b preset")?,
            ),
            InputMode::Target => Input::Target(Target {
                speed_m_s: self.speed,
                radius_m: self.radius,
                table: Some(
                    table
                        .ok_or("the characterisation table is not ready yet")?
                        .clone(),
                ),
            }),
        })
    }

    /// Whether the induction mode can be offered (a paper B preset was loaded).
    pub fn has_induction(&self) -> bool {
        self.induction.is_some()
    }

    /// The config that the characterisation table depends on (everything but the run length and
    /// the input): two settings with equal table keys share a table.
    pub fn table_key(&self) -> Config {
        let mut c = self.config;
        c.run = config::RunSettings::default();
        c.params.initial_speed_m_s = 0.0;
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each mode's keys are input keys the settings hold, and every input key belongs to a mode.
    #[test]
    fn every_input_key_has_its_mode() {
        let modes = [
            InputMode::Sprockets,
            InputMode::Bytes,
            InputMode::Target,
            InputMode::Induction,
        ];
        for m in modes {
            for k in m.input_keys() {
                assert!(tracksim_core::input_keys::input_key(k).is_some(), "{k}");
                assert!(Settings::default().get(k).is_some(), "{k}");
            }
        }
        for k in tracksim_core::input_keys::INPUT_KEYS {
            assert!(
                modes.iter().any(|m| m.input_keys().contains(&k.key)),
                "{}",
                k.key
            );
        }
    }

    #[test]
    fn presets_round_trip_and_keys_check() {
        for p in presets::PRESETS {
            let s = Settings::from_preset(p.name).unwrap();
            let sc = s.scenario(None);
            assert!(sc.is_ok() || s.needs_table(), "{}", p.name);
        }
        let mut s = Settings::default();
        assert!(s.set("ch4", 300.0).unwrap_err().contains("`ch4`"));
        assert!(s.set("m", f64::NAN).unwrap_err().contains("`m`"));
        s.set("c", 100.0).unwrap();
        assert_eq!(s.soil, "custom");
        s.set("ch4", 200.0).unwrap();
        assert_eq!(s.get("ch4"), Some(200.0));
        let json = serde_json::to_string(&s).unwrap();
        assert_eq!(serde_json::from_str::<Settings>(&json).unwrap(), s);
    }

    #[test]
    fn schedules_of_any_length_survive_settings_link_and_export() {
        // 20 000 byte rows (a 200 s recorded drive at 100 Hz), from a scenario
        let points: Vec<tracksim_core::drive::BytePoint> = (0..20_000)
            .map(|k| tracksim_core::drive::BytePoint {
                t_s: k as f64 * 0.01,
                ch2: 150.0 + (k % 90) as f64,
                ch4: 128.0 + ((k / 7) % 40) as f64 - 20.0,
            })
            .collect();
        let schedule = ByteSchedule::new(points).unwrap();
        let mut sc = presets::find("paper-a-bytes-right-turn")
            .unwrap()
            .scenario();
        sc.input = Input::Bytes(schedule.clone());
        let s = Settings::from_scenario("custom", sc);
        assert_eq!(s.mode, InputMode::Bytes);
        let run_input = s.scenario(None).unwrap().input;
        assert!(
            run_input == Input::Bytes(schedule.clone()),
            "every row drives the run"
        );
        // editing another parameter keeps it
        let mut edited = s.clone();
        edited.set("mu_y", 0.4).unwrap();
        assert!(edited.scenario(None).unwrap().input == Input::Bytes(schedule.clone()));
        // the exported JSON and the share link carry it whole
        // (serde_json's `float_roundtrip` feature: without it 0.35000000000000003 came back 1 ulp off)
        let json = serde_json::to_string(&edited).unwrap();
        assert!(
            serde_json::from_str::<Settings>(&json).unwrap() == edited,
            "JSON round trip"
        );
        let back = crate::share::parse_fragment(&crate::share::fragment(&edited)).unwrap();
        assert!(back == edited, "share-link round trip");
        // settings saved before schedules existed still load
        let mut old: serde_json::Value = serde_json::from_str(&json).unwrap();
        old.as_object_mut().unwrap().remove("schedule");
        let old: Settings = serde_json::from_value(old).unwrap();
        assert_eq!(old.schedule, None);
    }
}
