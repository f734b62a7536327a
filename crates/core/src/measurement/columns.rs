//! Which column of a log is what: header names as robots, ROS and GPS receivers write them, and
//! their units.

use alloc::{format, string::String, vec::Vec};

/// What a column of a measured log holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// Time.
    Time,
    /// Whole seconds of a split ROS 2 stamp (`header.stamp.sec`).
    StampSec,
    /// Nanoseconds of a split ROS 2 stamp (`header.stamp.nanosec`).
    StampNanosec,
    /// Global x (east).
    X,
    /// Global y (north).
    Y,
    /// Heading.
    Psi,
    /// Orientation quaternion components.
    Qx,
    /// see [`Role::Qx`]
    Qy,
    /// see [`Role::Qx`]
    Qz,
    /// see [`Role::Qx`]
    Qw,
    /// Yaw rate (IMU gyro z, odometry twist).
    YawRate,
    /// Left track or wheel speed.
    OmegaL,
    /// Right track or wheel speed.
    OmegaR,
    /// Commanded left track or wheel speed (a speed loop's set point).
    CmdL,
    /// Commanded right track or wheel speed.
    CmdR,
    /// Latitude.
    Lat,
    /// Longitude.
    Lon,
}

impl Role {
    /// The name used in `--columns` and in messages.
    pub fn key(self) -> &'static str {
        match self {
            Role::Time => "t",
            Role::StampSec => "stamp_sec",
            Role::StampNanosec => "stamp_nanosec",
            Role::X => "x",
            Role::Y => "y",
            Role::Psi => "psi",
            Role::Qx => "qx",
            Role::Qy => "qy",
            Role::Qz => "qz",
            Role::Qw => "qw",
            Role::YawRate => "yaw_rate",
            Role::OmegaL => "w_l",
            Role::OmegaR => "w_r",
            Role::CmdL => "cmd_l",
            Role::CmdR => "cmd_r",
            Role::Lat => "lat",
            Role::Lon => "lon",
        }
    }

    /// The largest size a value of this role may have in SI units, with the unit's text, where
    /// it has a bound: positions within the start pose's range (`X0`, `Y0`: 1e7 m), headings
    /// within 1e6 rad, quaternion components within 1, rates and wheel speeds within a sprocket
    /// schedule's 1e4 rad/s. Times and GPS fixes are checked where they are read.
    pub fn limit(self) -> Option<(f64, &'static str)> {
        let pose = crate::config::spec("X0").map_or(1.0e7, |s| s.max);
        let speed = crate::drive::schedule::MAX_SPROCKET_RAD_S;
        match self {
            Role::X | Role::Y => Some((pose, "m")),
            Role::Psi => Some((1.0e6, "rad")),
            Role::Qx | Role::Qy | Role::Qz | Role::Qw => Some((1.0 + 1e-6, "")),
            Role::YawRate | Role::OmegaL | Role::OmegaR | Role::CmdL | Role::CmdR => {
                Some((speed, "rad/s"))
            }
            Role::Time | Role::StampSec | Role::StampNanosec | Role::Lat | Role::Lon => None,
        }
    }

    /// What a column of this role holds, in a few words, for a user naming the columns.
    pub fn meaning(self) -> &'static str {
        match self {
            Role::Time => "time",
            Role::StampSec => "stamp, whole seconds",
            Role::StampNanosec => "stamp, nanoseconds",
            Role::X => "x (east)",
            Role::Y => "y (north)",
            Role::Psi => "heading",
            Role::Qx | Role::Qy | Role::Qz | Role::Qw => "orientation quaternion",
            Role::YawRate => "yaw rate",
            Role::OmegaL => "left speed",
            Role::OmegaR => "right speed",
            Role::CmdL => "left command",
            Role::CmdR => "right command",
            Role::Lat => "latitude",
            Role::Lon => "longitude",
        }
    }

    /// The unit texts a column of this role accepts, the SI one first: the one list behind the
    /// readers' messages ([`factor`]) and the app's column picker. Every text here parses with
    /// [`parse_unit`] to a kind [`factor`] takes for the role; an empty list means no unit.
    pub fn units(self) -> &'static [&'static str] {
        match self {
            Role::Time | Role::StampSec | Role::StampNanosec => &["s", "ms", "us", "ns"],
            Role::X | Role::Y => &["m", "cm", "mm", "km"],
            Role::Psi => &["rad", "deg"],
            Role::YawRate => &["rad/s", "deg/s", "rpm"],
            Role::OmegaL | Role::OmegaR | Role::CmdL | Role::CmdR => {
                &["rad/s", "deg/s", "rpm", "m/s", "cm/s", "mm/s", "km/h"]
            }
            Role::Lat | Role::Lon => &["deg"],
            Role::Qx | Role::Qy | Role::Qz | Role::Qw => &[],
        }
    }

    /// The role of a `--columns` key.
    pub fn from_key(k: &str) -> Option<Role> {
        ROLES.iter().copied().find(|r| r.key() == k)
    }
}

/// Every role, in the order columns are looked for.
pub const ROLES: [Role; 17] = [
    Role::Time,
    Role::StampSec,
    Role::StampNanosec,
    Role::X,
    Role::Y,
    Role::Psi,
    Role::Qx,
    Role::Qy,
    Role::Qz,
    Role::Qw,
    Role::YawRate,
    Role::OmegaL,
    Role::OmegaR,
    Role::CmdL,
    Role::CmdR,
    Role::Lat,
    Role::Lon,
];

/// Every role's key ([`Role::key`]), comma-separated, for messages.
fn role_keys() -> String {
    ROLES.map(Role::key).join(", ")
}

/// Names recognised for each role (after lower-casing, dropping a leading `%` and `field.`, and
/// removing the unit). Dotted names (ROS exports) also match by their last parts:
/// `field.pose.pose.position.x` matches `position.x`.
fn aliases(role: Role) -> &'static [&'static str] {
    match role {
        Role::Time => &[
            "t",
            "time",
            "timestamp",
            "stamp",
            "header.stamp",
            "time_stamp",
            "elapsed",
            "gps_time",
            "utc",
            "datetime",
            "date_time",
        ],
        Role::StampSec => &["header.stamp.sec", "header.stamp.secs", "stamp.sec", "sec"],
        Role::StampNanosec => &[
            "header.stamp.nanosec",
            "header.stamp.nsecs",
            "stamp.nanosec",
            "nanosec",
            "nsecs",
        ],
        Role::X => &[
            "x",
            "pos_x",
            "x_pos",
            "x_position",
            "position_x",
            "position.x",
            "px",
            "east",
            "easting",
        ],
        Role::Y => &[
            "y",
            "pos_y",
            "y_pos",
            "y_position",
            "position_y",
            "position.y",
            "py",
            "north",
            "northing",
        ],
        Role::Psi => &["psi", "yaw", "heading", "theta", "course"],
        Role::Qx => &["orientation.x", "qx", "quat_x"],
        Role::Qy => &["orientation.y", "qy", "quat_y"],
        Role::Qz => &["orientation.z", "qz", "quat_z"],
        Role::Qw => &["orientation.w", "qw", "quat_w"],
        Role::YawRate => &[
            "yaw_rate",
            "yawrate",
            "w",
            "wz",
            "gyro_z",
            "gz",
            "omega_z",
            "angular_velocity.z",
            "twist.angular.z",
            "angular.z",
        ],
        Role::OmegaL => &[
            "w_l",
            "omega_l",
            "left_speed",
            "wheel_l",
            "speed_l",
            "meas_l",
            "meas_left",
        ],
        Role::OmegaR => &[
            "w_r",
            "omega_r",
            "right_speed",
            "wheel_r",
            "speed_r",
            "meas_r",
            "meas_right",
        ],
        Role::CmdL => &["cmd_l", "cmd_left", "cmd_w_l", "command_l", "command_left"],
        Role::CmdR => &[
            "cmd_r",
            "cmd_right",
            "cmd_w_r",
            "command_r",
            "command_right",
        ],
        Role::Lat => &["lat", "latitude", "lat_deg"],
        Role::Lon => &["lon", "lng", "long", "longitude", "lon_deg"],
    }
}

/// A header cell split into its name and unit: `x [m]`, `time (ms)`, `t_s`, `y_m`, `psi_deg`,
/// `%time`, `field.pose.pose.position.x`. The one rule of every reader (measured logs, schedules,
/// tables).
pub fn name_and_unit(cell: &str) -> (String, String) {
    let c = cell.trim().trim_matches('"').to_ascii_lowercase();
    let c = c.strip_prefix('%').unwrap_or(&c);
    let c = c.strip_prefix("field.").unwrap_or(c);
    for (open, close) in [('[', ']'), ('(', ')')] {
        if let (Some(a), Some(b)) = (c.find(open), c.rfind(close)) {
            if a < b {
                let unit = String::from(c[a + 1..b].trim());
                return (String::from(c[..a].trim()), unit);
            }
        }
    }
    // suffix units: `t_s`, `x_m`, `t_ms`, `psi_deg`, `x_mm`, `w_l_rpm`, `p_l_w`; a one-letter
    // name keeps a one-letter suffix other than s or m whole (`w_l` is a name, not `w` in litres)
    for u in [
        "rad_s", "deg_s", "m_s", "rpm", "ms", "us", "ns", "mm", "cm", "deg", "rad", "s", "m", "a",
        "n", "w", "v",
    ] {
        if let Some(stem) = c.strip_suffix(u).and_then(|s| s.strip_suffix('_')) {
            let name_letter = stem.len() == 1 && u.len() == 1 && !matches!(u, "s" | "m");
            if !stem.is_empty() && !name_letter {
                return (String::from(stem), String::from(u));
            }
        }
    }
    (String::from(c), String::new())
}

/// The role of a normalised column name ([`name_and_unit`]'s), if it has one; words apart
/// (`x position`, `yaw-rate`) are read joined by `_`.
pub fn role_of(name: &str) -> Option<Role> {
    // words apart as spreadsheets write them (`X Position`, `yaw-rate`) read as one name
    let joined: String;
    let name = if name.contains([' ', '-']) {
        joined = name
            .split([' ', '-'])
            .filter(|w| !w.is_empty())
            .collect::<Vec<_>>()
            .join("_");
        joined.as_str()
    } else {
        name
    };
    ROLES.iter().copied().find(|&r| {
        aliases(r).iter().any(|a| {
            name == *a
                || (a.contains('.')
                    && name.len() > a.len()
                    && name.ends_with(a)
                    && name.as_bytes()[name.len() - a.len() - 1] == b'.')
        })
    })
}

/// What a unit text means: the factor to SI and the kind it measures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Unit {
    /// Time with this many seconds per unit.
    Time(f64),
    /// Length with this many metres per unit.
    Length(f64),
    /// Angle with this many radians per unit.
    Angle(f64),
    /// Angular speed with this many rad/s per unit.
    AngularSpeed(f64),
    /// Speed with this many m/s per unit (a track's or a wheel's surface speed).
    Speed(f64),
    /// Degrees of latitude or longitude.
    Degrees,
}

/// Parse a unit text (`s`, `ms`, `us`, `µs`, `ns`, `m`, `cm`, `mm`, `km`, `rad`, `deg`, `°`,
/// `rad/s`, `deg/s`, `rpm`, `m/s`, `cm/s`, `mm/s`, `km/h`).
pub fn parse_unit(u: &str) -> Option<Unit> {
    let u = u.trim().replace(' ', "");
    use core::f64::consts::PI;
    Some(match u.as_str() {
        "s" | "sec" | "secs" | "second" | "seconds" => Unit::Time(1.0),
        "ms" | "msec" => Unit::Time(1e-3),
        "us" | "µs" | "μs" | "usec" => Unit::Time(1e-6),
        "ns" | "nsec" => Unit::Time(1e-9),
        "m" => Unit::Length(1.0),
        "cm" => Unit::Length(1e-2),
        "mm" => Unit::Length(1e-3),
        "km" => Unit::Length(1e3),
        "rad" => Unit::Angle(1.0),
        "deg" | "°" | "degrees" => Unit::Angle(PI / 180.0),
        "rad/s" | "rad_s" | "rads" => Unit::AngularSpeed(1.0),
        "deg/s" | "deg_s" | "°/s" => Unit::AngularSpeed(PI / 180.0),
        "rpm" | "rev/min" => Unit::AngularSpeed(2.0 * PI / 60.0),
        "m/s" | "m_s" | "mps" => Unit::Speed(1.0),
        "cm/s" | "cm_s" => Unit::Speed(1e-2),
        "mm/s" | "mm_s" => Unit::Speed(1e-3),
        "km/h" | "kmh" | "kph" => Unit::Speed(1.0 / 3.6),
        _ => return None,
    })
}

/// The SI factor of `unit` for a column of `role`, or a message saying what fits.
pub fn factor(role: Role, unit: &str) -> Result<f64, String> {
    let expected = match role.units() {
        [] => String::from("no unit"),
        [one] => String::from(*one),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    };
    if unit.is_empty() {
        return Ok(match role {
            Role::StampNanosec => 1e-9,
            _ => 1.0,
        });
    }
    let got = parse_unit(unit);
    let f = match (role, got) {
        (Role::Time | Role::StampSec | Role::StampNanosec, Some(Unit::Time(f))) => Some(f),
        (Role::X | Role::Y, Some(Unit::Length(f))) => Some(f),
        (Role::Psi, Some(Unit::Angle(f))) => Some(f),
        (
            Role::YawRate | Role::OmegaL | Role::OmegaR | Role::CmdL | Role::CmdR,
            Some(Unit::AngularSpeed(f)),
        ) => Some(f),
        (Role::OmegaL | Role::OmegaR | Role::CmdL | Role::CmdR, Some(Unit::Speed(f))) => Some(f),
        (Role::Lat | Role::Lon, Some(Unit::Angle(f))) if (f - 1.0).abs() > 0.5 => Some(1.0),
        _ => None,
    };
    f.ok_or_else(|| {
        format!(
            "unit `{}` does not fit {} (use {expected})",
            crate::text_table::quote(unit),
            role.key()
        )
    })
}

/// A user's choice of columns by name (`--columns t=stamp,x=px,y=py`, or the app's picker),
/// with optional units (`t=stamp:ms`); it overrides what the names alone would say.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ColumnChoice {
    /// `(role key, column name as in the header, unit or "")`.
    pub picks: Vec<(String, String, String)>,
    /// The column that tells the log's runs apart ([`super::segments`]): `Some("")` says the log
    /// is one run whatever its header; `None` leaves it to the header's names.
    #[cfg_attr(feature = "serde", serde(default))]
    pub segment_by: Option<String>,
}

impl ColumnChoice {
    /// Parse `t=NAME[:UNIT],x=NAME[:UNIT],...`; role keys are [`Role::key`]s.
    pub fn parse(spec: &str) -> Result<Self, String> {
        let mut picks: Vec<(String, String, String)> = Vec::new();
        for part in spec.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let (k, v) = part.split_once('=').ok_or_else(|| {
                format!(
                    "`{}`: expected ROLE=COLUMN (roles: {})",
                    crate::text_table::quote(part),
                    role_keys()
                )
            })?;
            let k = k.trim();
            if Role::from_key(k).is_none() {
                return Err(format!(
                    "`{}` is not a column role (roles: {})",
                    crate::text_table::quote(k),
                    role_keys()
                ));
            }
            if picks.iter().any(|p| p.0 == k) {
                return Err(format!("role `{k}` is given twice"));
            }
            let (name, unit) = v.split_once(':').unwrap_or((v, ""));
            if let Some(role) = Role::from_key(k) {
                factor(role, unit.trim())?;
            }
            picks.push((k.into(), name.trim().into(), unit.trim().into()));
        }
        Ok(Self {
            picks,
            segment_by: None,
        })
    }

    /// The pick of a role.
    pub fn get(&self, role: Role) -> Option<(&str, &str)> {
        self.picks
            .iter()
            .find(|p| p.0 == role.key())
            .map(|p| (p.1.as_str(), p.2.as_str()))
    }
}
