//! Drive-motor sizing of a heavy crawler (paper B eqs 1-7), with its Table 1 as defaults.
//!
//! Paper B's formulas use the automotive convention: forces in N, speeds in km/h, powers in kW
//! (`P[kW] = F[N] v[km/h] / 3600`). Inputs it leaves out (vehicle weight, frontal area, wheel radius,
//! steering friction coefficients, overload ratio, lateral acceleration) are explicit inputs here,
//! each with a note of where its default comes from. Nothing is tuned to hit paper B's Table 2:
//! [`Sizing::rows`] puts our numbers beside it with the ratio.

use alloc::vec::Vec;

use libm::{atan, cos, sin};

/// Sizing inputs. Units in the names; `_kmh` speeds are km/h as in paper B.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SizingInputs {
    /// Transmission efficiency motor to driving wheel `eta_ch` (Table 1: 0.95).
    pub eta_ch: f64,
    /// Crawler travel unit efficiency `eta_x` (Table 1: 0.85).
    pub eta_x: f64,
    /// Rolling resistance coefficient `f` (Table 1: 0.2).
    pub f: f64,
    /// Vehicle weight `G`, in N. Not in paper B: 2.15 MN is what eq 1 needs to give its P_e.
    pub weight_n: f64,
    /// Maximum travelling speed `v_max`, in m/min (paper B: 8 m/min).
    pub v_max_m_min: f64,
    /// Air drag coefficient `C_w` (Table 1: 1.0).
    pub c_w: f64,
    /// Frontal area `A`, in m^2. Not in paper B; 40 m^2 is our guess for a spreader (the air term is
    /// negligible at 8 m/min whatever it is).
    pub frontal_area_m2: f64,
    /// Track centre distance `B`, in m (Table 1: 10).
    pub track_centre_m: f64,
    /// Ground contact length `L`, in m (Table 1: 8.6).
    pub contact_length_m: f64,
    /// Motor overload ratio `k_p`. Not in paper B: 1.0 (no overload).
    pub overload_ratio: f64,
    /// Maximum steering friction coefficient `mu_max` (relative radius 0.5). Not in paper B: 0.6,
    /// its crawler-soil attachment coefficient.
    pub mu_max: f64,
    /// Unilateral power steering friction coefficient `mu_0`. Not in paper B: 0.6 likewise.
    pub mu_0: f64,
    /// Lateral acceleration `a_c` in the steering correction of eq 2, in m/s^2. Not in paper B: 0.5.
    pub lateral_accel_m_s2: f64,
    /// Maximum climbing grade, rise over run (paper B: 1:10).
    pub max_grade: f64,
    /// Constant-power ratio `beta = n_max / n_e` (Table 1: 2.4).
    pub beta: f64,
    /// Maximum motor speed `n_max`, in rad/s (Table 2: 159).
    pub n_max_rad_s: f64,
    /// Gearbox ratio `i` (Table 1: 1000).
    pub gear_ratio: f64,
    /// Start-up factor `s_g` (Table 1: 1.2).
    pub start_factor: f64,
    /// Driving-wheel working radius `r`, in m. Not in paper B: 0.84 m gives 8 m/min at 0.159 rad/s.
    pub wheel_radius_m: f64,
}

impl Default for SizingInputs {
    fn default() -> Self {
        Self {
            eta_ch: 0.95,
            eta_x: 0.85,
            f: 0.2,
            weight_n: 2.15e6,
            v_max_m_min: 8.0,
            c_w: 1.0,
            frontal_area_m2: 40.0,
            track_centre_m: 10.0,
            contact_length_m: 8.6,
            overload_ratio: 1.0,
            mu_max: 0.6,
            mu_0: 0.6,
            lateral_accel_m_s2: 0.5,
            max_grade: 0.1,
            beta: 2.4,
            n_max_rad_s: 159.0,
            gear_ratio: 1000.0,
            start_factor: 1.2,
            wheel_radius_m: 0.84,
        }
    }
}

/// The settable sizing keys: `(key, unit, what)`.
pub const SIZING_KEYS: &[(&str, &str, &str)] = &[
    ("eta_ch", "-", "transmission efficiency motor to wheel"),
    ("eta_x", "-", "crawler travel unit efficiency"),
    ("f", "-", "rolling resistance coefficient"),
    ("G", "N", "vehicle weight (not in paper B)"),
    ("v_max", "m/min", "maximum travelling speed"),
    ("C_w", "-", "air drag coefficient"),
    ("A_front", "m^2", "frontal area (not in paper B)"),
    ("B", "m", "track centre distance"),
    ("L", "m", "ground contact length"),
    ("k_p", "-", "motor overload ratio (not in paper B)"),
    (
        "mu_max",
        "-",
        "maximum steering friction coefficient (not in paper B)",
    ),
    (
        "mu_0",
        "-",
        "unilateral power steering friction coefficient (not in paper B)",
    ),
    (
        "a_c",
        "m/s^2",
        "lateral acceleration in eq 2 (not in paper B)",
    ),
    ("grade_max", "-", "maximum climbing grade, rise over run"),
    ("beta", "-", "constant-power ratio n_max / n_e"),
    ("n_max", "rad/s", "maximum motor speed"),
    ("i", "-", "gearbox ratio"),
    ("s_g", "-", "start-up factor"),
    ("r_w", "m", "driving-wheel working radius (not in paper B)"),
];

impl SizingInputs {
    fn slot(&mut self, key: &str) -> Option<&mut f64> {
        Some(match key {
            "eta_ch" => &mut self.eta_ch,
            "eta_x" => &mut self.eta_x,
            "f" => &mut self.f,
            "G" => &mut self.weight_n,
            "v_max" => &mut self.v_max_m_min,
            "C_w" => &mut self.c_w,
            "A_front" => &mut self.frontal_area_m2,
            "B" => &mut self.track_centre_m,
            "L" => &mut self.contact_length_m,
            "k_p" => &mut self.overload_ratio,
            "mu_max" => &mut self.mu_max,
            "mu_0" => &mut self.mu_0,
            "a_c" => &mut self.lateral_accel_m_s2,
            "grade_max" => &mut self.max_grade,
            "beta" => &mut self.beta,
            "n_max" => &mut self.n_max_rad_s,
            "i" => &mut self.gear_ratio,
            "s_g" => &mut self.start_factor,
            "r_w" => &mut self.wheel_radius_m,
            _ => return None,
        })
    }

    /// Read a key of [`SIZING_KEYS`].
    pub fn get(&self, key: &str) -> Option<f64> {
        let mut c = *self;
        c.slot(key).map(|v| *v)
    }

    /// Set a key of [`SIZING_KEYS`], checked against its range ([`sizing_range`]).
    pub fn set(&mut self, key: &str, value: f64) -> Result<(), crate::ParamError> {
        let Some(&(static_key, unit, _)) = SIZING_KEYS.iter().find(|k| k.0 == key) else {
            return Err(crate::ParamError::UnknownKey { key: key.into() });
        };
        let (lo, hi) = sizing_range(static_key);
        let range = alloc::format!("[{lo}, {hi}] {}", if unit == "-" { "" } else { unit })
            .trim_end()
            .into();
        if !value.is_finite() {
            return Err(crate::ParamError::NotFinite {
                key: static_key,
                range,
            });
        }
        if !(lo..=hi).contains(&value) {
            return Err(crate::ParamError::OutOfRange {
                key: static_key,
                value,
                range,
            });
        }
        if let Some(slot) = self.slot(key) {
            *slot = value;
        }
        Ok(())
    }
}

/// The valid range of a sizing key: bounds a real machine could have (from a 1 kg toy to a
/// 100 000 t machine), so that no input can make a figure overflow.
pub fn sizing_range(key: &str) -> (f64, f64) {
    match key {
        "eta_ch" | "eta_x" => (0.05, 1.0),
        "f" => (0.001, 1.0),
        "G" => (1.0, 1.0e9),
        "v_max" => (0.01, 1.0e4),
        "C_w" => (0.01, 5.0),
        "A_front" => (0.001, 1.0e3),
        "B" | "L" => (0.05, 100.0),
        "k_p" => (1.0, 10.0),
        "mu_max" | "mu_0" => (0.01, 2.0),
        "a_c" => (1.0e-4, 50.0),
        "grade_max" => (0.0, 2.0),
        "beta" => (1.0, 20.0),
        "n_max" => (1.0, 1.0e4),
        "i" => (1.0, 1.0e5),
        "s_g" => (1.0, 10.0),
        "r_w" => (0.005, 10.0),
        _ => (0.0, 0.0),
    }
}

/// Paper B's Table 2: `(P_e kW, P_max kW, T_e N m, T_max N m, n_max rad/s)`.
pub const TABLE_2: [f64; 5] = [35.53, 75.0, 385.0, 1035.0, 159.0];

/// Every intermediate and result.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Sizing {
    /// `v_max` in km/h.
    pub v_max_kmh: f64,
    /// Air drag `C_w A v^2 / 21.15`, in N.
    pub air_drag_n: f64,
    /// Eq 1: rated power per motor, in kW.
    pub rated_power_kw: f64,
    /// Eq 2 (first form): outer-track tractive force `0.5 f G + 0.25 mu_max G L / B`, in N.
    pub steering_force_simple_n: f64,
    /// Eq 2 (full form, `B -> 0.925 B + 0.15 v^2 / (3.6^2 a_c)`): outer-track tractive force, in N.
    pub steering_force_n: f64,
    /// Eq 2: maximum power in skid steering, in kW.
    pub max_power_steering_kw: f64,
    /// Eq 3: maximum power on the steepest slope, in kW (whole vehicle, as printed).
    pub max_power_slope_kw: f64,
    /// `P_max = max(P_max1, P_max2)`, in kW.
    pub max_power_kw: f64,
    /// Eq 4: rated speed `n_e = n_max / beta`, in rad/s.
    pub rated_speed_rad_s: f64,
    /// Rated torque `T_e = P_e / n_e`, in N m.
    pub rated_torque_n_m: f64,
    /// Eq 5: power factor on the slope `D_x`.
    pub d_x: f64,
    /// Eq 6: power factor in two-sided power steering `D_w`.
    pub d_w: f64,
    /// Eq 7: maximum torque `s_g D_max G r / (2 i eta_ch eta_x)`, in N m.
    pub max_torque_n_m: f64,
}

/// Compute paper B's eqs 1-7.
pub fn size(p: &SizingInputs) -> Sizing {
    let eta = p.eta_ch * p.eta_x;
    let v_kmh = p.v_max_m_min * 60.0 / 1000.0;
    let air = p.c_w * p.frontal_area_m2 * v_kmh * v_kmh / 21.15;
    let rated_power_kw = (p.f * p.weight_n + air) * v_kmh / (2.0 * 3600.0 * eta);
    let g = p.weight_n;
    let steering_force_simple_n =
        0.5 * p.f * g + 0.25 * p.mu_max * g * p.contact_length_m / p.track_centre_m;
    let b_eff =
        0.925 * p.track_centre_m + 0.15 * v_kmh * v_kmh / (3.6 * 3.6 * p.lateral_accel_m_s2);
    let steering_force_n = 0.5 * p.f * g + 0.25 * p.mu_max * g * p.contact_length_m / b_eff;
    // the outer track runs at (no less than) the vehicle's maximum speed
    let max_power_steering_kw = p.overload_ratio * steering_force_n * v_kmh / (3600.0 * eta);
    let alpha = atan(p.max_grade);
    let max_power_slope_kw = (p.f * g * cos(alpha) + g * sin(alpha) + air) * v_kmh / (3600.0 * eta);
    let rated_speed_rad_s = p.n_max_rad_s / p.beta;
    let d_x = sin(alpha) + p.f * cos(alpha);
    let d_w = p.f + p.mu_0 * p.contact_length_m / (2.0 * p.track_centre_m);
    let max_torque_n_m =
        p.start_factor * d_x.max(d_w) * g * p.wheel_radius_m / (2.0 * p.gear_ratio * eta);
    Sizing {
        v_max_kmh: v_kmh,
        air_drag_n: air,
        rated_power_kw,
        steering_force_simple_n,
        steering_force_n,
        max_power_steering_kw,
        max_power_slope_kw,
        max_power_kw: max_power_steering_kw.max(max_power_slope_kw),
        rated_speed_rad_s,
        rated_torque_n_m: rated_power_kw * 1000.0 / rated_speed_rad_s,
        d_x,
        d_w,
        max_torque_n_m,
    }
}

/// One line of the comparison with Table 2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SizingRow {
    /// What.
    pub name: &'static str,
    /// Unit.
    pub unit: &'static str,
    /// Ours.
    pub ours: f64,
    /// Paper B's Table 2, where it has the quantity.
    pub paper: Option<f64>,
}

impl Sizing {
    /// Every intermediate and result, with Table 2's value where it has one.
    pub fn rows(&self) -> Vec<SizingRow> {
        let r = |name, unit, ours, paper| SizingRow {
            name,
            unit,
            ours,
            paper,
        };
        alloc::vec![
            r("v_max", "km/h", self.v_max_kmh, None),
            r("air drag C_w A v^2 / 21.15", "N", self.air_drag_n, None),
            r(
                "P_e rated power per motor (eq 1)",
                "kW",
                self.rated_power_kw,
                Some(TABLE_2[0])
            ),
            r(
                "outer-track force, eq 2 with B",
                "N",
                self.steering_force_simple_n,
                None
            ),
            r(
                "outer-track force, eq 2 with 0.925 B + ...",
                "N",
                self.steering_force_n,
                None
            ),
            r(
                "P_max1 skid steering (eq 2)",
                "kW",
                self.max_power_steering_kw,
                None
            ),
            r(
                "P_max2 1:10 slope, whole vehicle (eq 3)",
                "kW",
                self.max_power_slope_kw,
                None
            ),
            r(
                "P_max = max(P_max1, P_max2)",
                "kW",
                self.max_power_kw,
                Some(TABLE_2[1])
            ),
            r(
                "n_e rated speed = n_max / beta (eq 4)",
                "rad/s",
                self.rated_speed_rad_s,
                None
            ),
            r(
                "T_e rated torque = P_e / n_e",
                "N m",
                self.rated_torque_n_m,
                Some(TABLE_2[2])
            ),
            r("D_x slope power factor (eq 5)", "-", self.d_x, None),
            r("D_w steering power factor (eq 6)", "-", self.d_w, None),
            r(
                "T_max maximum torque (eq 7)",
                "N m",
                self.max_torque_n_m,
                Some(TABLE_2[3])
            ),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_check_their_values() {
        let mut p = SizingInputs::default();
        assert!(
            p.set("G", -1.0).is_err()
                && p.set("eta_x", 1.5).is_err()
                && p.set("nope", 1.0).is_err()
        );
        assert!(p.set("mu_max", f64::NAN).is_err());
        p.set("G", 1.0e6).unwrap();
        assert_eq!(p.get("G"), Some(1.0e6));
        assert_eq!(
            p,
            SizingInputs {
                weight_n: 1.0e6,
                ..SizingInputs::default()
            }
        );
    }

    #[test]
    fn hand_computed_values() {
        let s = size(&SizingInputs::default());
        // v = 8 m/min = 0.48 km/h; eta = 0.8075
        assert!((s.v_max_kmh - 0.48).abs() < 1e-12);
        // air: 1.0 * 40 * 0.2304 / 21.15 = 0.435745 N
        assert!((s.air_drag_n - 0.435_745).abs() < 1e-6);
        // P_e = (0.2 * 2.15e6 + 0.4357) * 0.48 / (7200 * 0.8075) = 35.5005 kW
        assert!(
            (s.rated_power_kw - 35.5005).abs() < 2e-4,
            "{}",
            s.rated_power_kw
        );
        // D_x = sin(atan 0.1) + 0.2 cos(atan 0.1) = 0.099504 + 0.199007 = 0.298511
        assert!((s.d_x - 0.298_511).abs() < 1e-6);
        // D_w = 0.2 + 0.6 * 8.6 / 20 = 0.458
        assert!((s.d_w - 0.458).abs() < 1e-12);
        // T_max = 1.2 * 0.458 * 2.15e6 * 0.84 / (2000 * 0.8075) = 614.60 N m
        assert!(
            (s.max_torque_n_m - 614.60).abs() < 0.01,
            "{}",
            s.max_torque_n_m
        );
        // n_e = 159 / 2.4 = 66.25 rad/s; T_e = 35500.5 / 66.25 = 535.86 N m
        assert!((s.rated_speed_rad_s - 66.25).abs() < 1e-12);
        assert!((s.rated_torque_n_m - 535.86).abs() < 0.01);
        // P_max2 = (0.2 G cos a + G sin a + air) v / (3600 eta) = 641799.4 * 0.48 / 2907 = 105.973 kW
        assert!(
            (s.max_power_slope_kw - 105.973).abs() < 0.001,
            "{}",
            s.max_power_slope_kw
        );
        // P_max1 = (0.5 f G + 0.25 mu G L / (0.925 B + 0.15 v^2 / (3.6^2 a_c))) v / (3600 eta)
        //        = (215000 + 299665.06) * 0.48 / 2907 = 84.981 kW
        assert!(
            (s.max_power_steering_kw - 84.981).abs() < 0.001,
            "{}",
            s.max_power_steering_kw
        );
        assert!((s.steering_force_simple_n - 492_350.0).abs() < 1e-6);
    }
}
