//! GPS fixes to a local east-north frame in metres.
//!
//! A local tangent-plane (equirectangular) projection about the first fix with the WGS-84 radii of
//! curvature there: `east = (lon - lon0) N cos(lat0)`, `north = (lat - lat0) M`, with
//! `M = a (1 - e^2) / (1 - e^2 sin^2 lat0)^1.5` (meridian) and `N = a / sqrt(1 - e^2 sin^2 lat0)`
//! (prime vertical). Its error grows with the distance `d` from the first fix as about
//! `d^2 |tan lat0| / R + d^3 / R^2` (the change of the east scale with latitude, and the Earth's
//! curvature), which [`projection_error_m`] reports for a log's extent: a millimetre at 100 m at
//! mid latitudes, 0.1 m at 1 km.

use libm::{cos, fabs, sin, tan};

use crate::float::sqrt;

/// WGS-84 semi-major axis, in m.
pub const A_M: f64 = 6_378_137.0;
/// WGS-84 first eccentricity squared.
pub const E2: f64 = 6.694_379_990_14e-3;

/// The projection about a reference fix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalFrame {
    /// Reference latitude, in rad.
    pub lat0_rad: f64,
    /// Reference longitude, in rad.
    pub lon0_rad: f64,
    /// Metres per radian of latitude there (`M`).
    pub m_per_rad_lat: f64,
    /// Metres per radian of longitude there (`N cos lat0`).
    pub m_per_rad_lon: f64,
}

impl LocalFrame {
    /// The frame about the fix `(lat, lon)` in degrees.
    pub fn at_deg(lat_deg: f64, lon_deg: f64) -> Self {
        let lat0 = lat_deg.to_radians();
        let s = sin(lat0);
        let w = 1.0 - E2 * s * s;
        let n = A_M / sqrt(w);
        let m = A_M * (1.0 - E2) / (w * sqrt(w));
        Self {
            lat0_rad: lat0,
            lon0_rad: lon_deg.to_radians(),
            m_per_rad_lat: m,
            m_per_rad_lon: n * cos(lat0),
        }
    }

    /// East and north of a fix in degrees, in m.
    pub fn project_deg(&self, lat_deg: f64, lon_deg: f64) -> [f64; 2] {
        let mut dlon = lon_deg.to_radians() - self.lon0_rad;
        // across the antimeridian
        if dlon > core::f64::consts::PI {
            dlon -= 2.0 * core::f64::consts::PI;
        } else if dlon < -core::f64::consts::PI {
            dlon += 2.0 * core::f64::consts::PI;
        }
        [
            dlon * self.m_per_rad_lon,
            (lat_deg.to_radians() - self.lat0_rad) * self.m_per_rad_lat,
        ]
    }
}

/// Estimated largest position error of the projection for fixes up to `distance_m` from the
/// reference, in m.
pub fn projection_error_m(frame: &LocalFrame, distance_m: f64) -> f64 {
    let r = frame.m_per_rad_lat;
    let d = distance_m;
    d * d * fabs(tan(frame.lat0_rad)) / r + d * d * d / (r * r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_degree_of_latitude_and_longitude() {
        // at 45 deg: 1 deg of latitude is 111.13 km, of longitude 78.85 km (WGS-84)
        let f = LocalFrame::at_deg(45.0, 7.0);
        let n = f.project_deg(46.0, 7.0);
        assert!((n[1] - 111_132.0).abs() < 200.0, "{n:?}");
        let e = f.project_deg(45.0, 8.0);
        assert!((e[0] - 78_847.0).abs() < 50.0, "{e:?}");
        assert!(projection_error_m(&f, 100.0) < 0.01);
        assert!(projection_error_m(&f, 1000.0) < 0.3);
    }
}
