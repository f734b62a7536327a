//! The scenario a simulate-like command builds: the preset, the `--set` keys, the soil, the ground map and the input mode.

use super::*;

impl SimulateArgs {
    fn input_of(&self, o: &InputOverride) -> Result<Input, UsageError> {
        let fail = |e: tracksim_core::SimError, path: &str| bad(format!("{}: {e}", quote(path)));
        Ok(match o {
            // the follower drives the preset's DC motors with bytes it computes as it goes
            InputOverride::Follow(_) => Input::Bytes(ByteSchedule::neutral()),
            InputOverride::Bytes(c2, c4) => Input::Bytes(ByteSchedule::constant(
                c2.unwrap_or(tracksim_core::input_keys::NEUTRAL_BYTE),
                c4.unwrap_or(tracksim_core::input_keys::NEUTRAL_BYTE),
            )),
            InputOverride::BytesFile(p) => {
                Input::Bytes(ByteSchedule::from_csv(&read(p)?).map_err(|e| fail(e, p))?)
            }
            InputOverride::ScheduleFile(p) => {
                Input::Sprockets(SprocketSchedule::from_csv(&read(p)?).map_err(|e| fail(e, p))?)
            }
            InputOverride::Omega(l, r) => Input::Sprockets(
                SprocketSchedule::new(vec![tracksim_core::drive::SchedulePoint {
                    t_s: 0.0,
                    omega_l_rad_s: *l,
                    omega_r_rad_s: *r,
                }])
                .map_err(|e| fail(e, "--omega"))?,
            ),
            InputOverride::Target(v, rho) => {
                let (Some(v), Some(rho)) = (v, rho) else {
                    return Err(usage("a target run needs both --v M_PER_S and --rho M"));
                };
                Target::check(*v, *rho).map_err(|e| bad(e.to_string()))?;
                let table = self.table.as_deref().map(read_table).transpose()?;
                Input::Target(Target {
                    speed_m_s: *v,
                    radius_m: *rho,
                    table,
                })
            }
        })
    }

    /// The scenario these options describe, every value checked.
    pub fn scenario(&self) -> Result<Scenario, UsageError> {
        let name = if self.preset.is_empty() {
            "paper-a-straight"
        } else {
            &self.preset
        };
        let preset = presets::lookup(name).map_err(bad)?;
        let mut sc = preset.scenario();
        if let Some(name) = &self.soil {
            sc.config.params.soil = soil::lookup(name).map_err(bad)?.soil;
        }
        for (k, v) in &self.sets {
            sc.config.set(k, *v).map_err(|e| bad(e.to_string()))?;
        }
        if let Some(input) = &self.input {
            sc.input = self.input_of(input)?;
        }
        if let Some(i) = self.integrator {
            sc.config.run.integrator = i;
        }
        sc.config.validate().map_err(|e| bad(e.to_string()))?;
        if let Some(path) = &self.ground {
            let g: tracksim_core::ground::Ground = serde_json::from_str(&read(path)?)
                .map_err(|e| bad(format!("{}: {e}", quote(path))))?;
            g.check()
                .map_err(|e| bad(format!("{}: {e}", quote(path))))?;
            sc.ground = Some(g);
        }
        Ok(sc)
    }
}
