//! The ground map under the run: loading a file, drawing, and editing its regions.

use super::*;

impl Session {
    /// Lay a ground map (JSON, `docs/model.md` section 16) under the run; on error nothing changes
    /// and the message names the region or the place in the file.
    pub fn load_ground(&mut self, text: &str) -> Result<(), SessionError> {
        let r = serde_json::from_str::<tracksim_core::ground::Ground>(text)
            .map_err(|e| SessionError::File(format!("ground map: {e}")))
            .and_then(|g| {
                g.check()
                    .map(|()| g)
                    .map_err(|e| SessionError::File(e.to_string()))
            });
        match r {
            Ok(g) => {
                self.settings.ground = Some(g);
                self.last_error = None;
                self.update();
                Ok(())
            }
            Err(e) => self.fail(e),
        }
    }

    /// Remove region `k` of the ground map (the last one removes the map).
    pub fn remove_ground_region(&mut self, k: usize) {
        if let Some(g) = self.settings.ground.as_mut() {
            if k < g.regions.len() {
                g.regions.remove(k);
            }
            if g.regions.is_empty() {
                self.settings.ground = None;
            }
        }
        self.update();
    }

    /// Give region `k` of the ground map a soil preset.
    pub fn set_ground_soil(&mut self, k: usize, preset: &str) -> Result<(), SessionError> {
        let soil = tracksim_core::soil::find(preset)
            .ok_or_else(|| SessionError::Param(format!("unknown soil `{preset}`")))?;
        self.edit_ground(|g| {
            let r = g.regions.get_mut(k).ok_or("no such region")?;
            r.soil = Some(soil.soil);
            Ok(())
        })
    }

    /// Give region `k` of the ground map its own plane slope (a ramp), or none (the slope below).
    pub fn set_ground_slope(
        &mut self,
        k: usize,
        slope: Option<tracksim_core::slope::Slope>,
    ) -> Result<(), SessionError> {
        self.edit_ground(|g| {
            let r = g.regions.get_mut(k).ok_or("no such region")?;
            r.slope = slope;
            Ok(())
        })
    }

    /// Add a region on top of the ground map (a drawn polygon); refused, with nothing changed,
    /// when it fails the map's check (fewer than three vertices, neither soil nor slope).
    pub fn add_ground_region(
        &mut self,
        region: tracksim_core::ground::Region,
    ) -> Result<(), SessionError> {
        if self.settings.ground.is_none() {
            self.settings.ground = Some(tracksim_core::ground::Ground::default());
        }
        let r = self.edit_ground(|g| {
            g.regions.push(region);
            Ok(())
        });
        if r.is_err()
            && self
                .settings
                .ground
                .as_ref()
                .is_some_and(|g| g.regions.is_empty())
        {
            self.settings.ground = None;
        }
        r
    }

    /// Change the ground map; kept only if the changed map passes its check, and the run
    /// recomputed.
    pub(super) fn edit_ground(
        &mut self,
        edit: impl FnOnce(&mut tracksim_core::ground::Ground) -> Result<(), &'static str>,
    ) -> Result<(), SessionError> {
        let g = self
            .settings
            .ground
            .as_ref()
            .ok_or(SessionError::Missing("no ground map"))?;
        let mut changed = g.clone();
        edit(&mut changed).map_err(SessionError::Missing)?;
        changed
            .check()
            .map_err(|e| SessionError::Param(e.to_string()))?;
        self.settings.ground = Some(changed);
        self.update();
        Ok(())
    }
}
