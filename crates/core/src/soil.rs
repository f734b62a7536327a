//! Soil: shear strength (Mohr-Coulomb `c`, `phi`), the Janosi-Hanamoto shear deformation modulus `K`,
//! and, where known, the Bekker pressure-sinkage terms.
//!
//! The presets are those of docs/model.md (Wong, *Theory of Ground Vehicles*, Table 2.3)
//! plus paper A's own soil as printed.

/// Bekker pressure-sinkage terms `p = (k_c / b + k_phi) z^n`.
///
/// The 3-DOF model does not use sinkage (paper A does not); the terms are carried so that a user
/// sees the whole soil description and a later compaction-resistance model can use them.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Bekker {
    /// Sinkage exponent `n` (dimensionless).
    pub n: f64,
    /// Cohesive modulus `k_c`, in N/m^(n+1).
    pub k_c: f64,
    /// Frictional modulus `k_phi`, in N/m^(n+2).
    pub k_phi: f64,
}

/// Soil shear properties used by the thrust model (paper A eqs 4-5).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Soil {
    /// Apparent cohesion `c`, in Pa.
    pub cohesion_pa: f64,
    /// Angle of internal shearing resistance `phi`, in rad.
    pub friction_angle_rad: f64,
    /// Shear deformation modulus `K` of the Janosi-Hanamoto law, in m.
    pub shear_modulus_m: f64,
    /// Bekker sinkage terms, where the source gives them.
    pub bekker: Option<Bekker>,
}

impl Default for Soil {
    /// Paper A's soil, Table 1, with the cohesion as printed (0.6895 Pa).
    fn default() -> Self {
        SOIL_PRESETS[0].soil
    }
}

/// A named soil.
#[derive(Clone, Copy, Debug)]
pub struct SoilPreset {
    /// Machine name, used by the CLI (`--soil NAME`) and the app.
    pub name: &'static str,
    /// What it is and where it comes from.
    pub description: &'static str,
    /// The values.
    pub soil: Soil,
}

const fn deg(d: f64) -> f64 {
    d * core::f64::consts::PI / 180.0
}

const fn wong(n: f64, k_c_kn: f64, k_phi_kn: f64, c_kpa: f64, phi_deg: f64, k_m: f64) -> Soil {
    Soil {
        cohesion_pa: c_kpa * 1e3,
        friction_angle_rad: deg(phi_deg),
        shear_modulus_m: k_m,
        bekker: Some(Bekker {
            n,
            k_c: k_c_kn * 1e3,
            k_phi: k_phi_kn * 1e3,
        }),
    }
}

/// Every soil preset; the first is the default.
pub const SOIL_PRESETS: &[SoilPreset] = &[
    SoilPreset {
        name: "paper-a",
        description: "paper A Table 1 as printed: c = 68.95e-2 Pa (0.6895 Pa), phi = 0.5934 rad, K = 0.006 m",
        soil: Soil {
            cohesion_pa: 0.6895,
            friction_angle_rad: 0.5934,
            shear_modulus_m: 0.006,
            bekker: None,
        },
    },
    SoilPreset {
        name: "heavy-clay",
        description: "heavy clay (WES), Wong Table 2.3: c = 68.95 kPa, phi = 34 deg; the likely intent of paper A's printed c",
        soil: wong(0.13, 12.70, 1555.95, 68.95, 34.0, 0.006),
    },
    SoilPreset {
        name: "dry-sand",
        description: "dry sand (LLL), Wong Table 2.3",
        soil: wong(1.1, 0.99, 1528.43, 1.04, 28.0, 0.025),
    },
    SoilPreset {
        name: "sandy-loam",
        description: "sandy loam, 15% moisture, Wong Table 2.3",
        soil: wong(0.7, 5.27, 1515.04, 1.72, 29.0, 0.025),
    },
    SoilPreset {
        name: "clayey-soil",
        description: "clayey soil (Thailand), Wong Table 2.3",
        soil: wong(0.5, 13.19, 692.15, 4.14, 13.0, 0.006),
    },
    SoilPreset {
        name: "lean-clay",
        description: "lean clay (WES), Wong Table 2.3",
        soil: wong(0.2, 16.43, 1724.69, 68.95, 20.0, 0.006),
    },
    SoilPreset {
        name: "lete-sand",
        description: "LETE sand, Wong Table 2.3",
        soil: wong(0.79, 102.0, 5301.0, 1.3, 31.1, 0.012),
    },
    SoilPreset {
        name: "snow",
        description: "snow (US), Wong Table 2.3",
        soil: wong(1.6, 4.37, 196.72, 1.03, 19.7, 0.04),
    },
];

/// The soil preset with this name.
pub fn find(name: &str) -> Option<&'static SoilPreset> {
    SOIL_PRESETS.iter().find(|p| p.name == name)
}

/// The soil preset with this name, or the message that lists them.
pub fn lookup(name: &str) -> Result<&'static SoilPreset, alloc::string::String> {
    find(name).ok_or_else(|| {
        let names: alloc::vec::Vec<_> = SOIL_PRESETS.iter().map(|p| p.name).collect();
        alloc::format!(
            "unknown soil `{}`; soils: {}",
            crate::text_table::quote(name),
            names.join(", ")
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heavy_clay_is_paper_a_with_kilopascal_cohesion() {
        let a = find("paper-a").unwrap().soil;
        let h = find("heavy-clay").unwrap().soil;
        assert!((h.cohesion_pa / a.cohesion_pa - 1e5).abs() < 1e-6);
        assert!((h.friction_angle_rad - a.friction_angle_rad).abs() < 1e-4);
        assert_eq!(h.shear_modulus_m, a.shear_modulus_m);
    }

    #[test]
    fn preset_names_are_unique() {
        for (i, p) in SOIL_PRESETS.iter().enumerate() {
            assert!(SOIL_PRESETS[i + 1..].iter().all(|q| q.name != p.name));
        }
    }
}
