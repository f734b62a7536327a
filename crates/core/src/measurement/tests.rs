//! The reader on files of each kind real tools write.

use alloc::{
    format,
    string::{String, ToString},
    vec::Vec,
};

use super::{
    columns::{ColumnChoice, Role},
    placement, read, Layout, ReadError,
};

fn ok(text: &str) -> super::Measurement {
    read(text, &ColumnChoice::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn err(text: &str) -> String {
    alloc::string::ToString::to_string(&read(text, &ColumnChoice::default()).unwrap_err())
}

#[test]
fn the_note_counts_the_rows_read() {
    let one = ok("t,x,y\n0,0,0\n");
    assert!(
        one.notes[0].starts_with("1 row read as a plain log"),
        "{:?}",
        one.notes
    );
    let two = ok("t,x,y\n0,0,0\n1,1,0\n");
    assert!(
        two.notes[0].starts_with("2 rows read as a plain log"),
        "{:?}",
        two.notes
    );
}

#[test]
fn spreadsheet_bom_semicolons_decimal_commas_crlf() {
    let m = ok("\u{feff}time [s];x [m];y [m]\r\n0;0;0\r\n0,5;0,25;1\r\n");
    assert_eq!(m.path, [[0.0, 0.0, 0.0], [0.5, 0.25, 1.0]]);
    assert_eq!(m.layout, Layout::Plain);
    assert_eq!(m.lines, [2, 3]);
}

#[test]
fn units_in_the_header() {
    let m = ok("time (ms),x (cm),y_mm,psi_deg\n0,0,0,0\n500,100,2000,90\n");
    assert_eq!(m.path[1], [0.5, 1.0, 2.0]);
    assert!((m.psi.as_ref().unwrap()[1] - core::f64::consts::FRAC_PI_2).abs() < 1e-12);
    let m = ok("t [us]\tx\ty\n0\t0\t0\n1000000\t1\t1\n");
    assert_eq!(m.path[1][0], 1.0);
    let m = ok("t_ns x y\n0 0 0\n2000000000 1 1\n");
    assert_eq!(m.path[1][0], 2.0);
    assert!(err("t [furlong],x,y\n0,0,0\n").contains("unit `furlong` does not fit t"));
}

#[test]
fn every_role_takes_the_units_it_lists_and_names_them_when_refused() {
    use super::columns::{factor, parse_unit, ROLES};
    for role in ROLES {
        for u in role.units() {
            assert!(parse_unit(u).is_some(), "{u} for {}", role.key());
            let f = factor(role, u).unwrap_or_else(|e| panic!("{e}"));
            assert!(f > 0.0 && f.is_finite(), "{u} for {}", role.key());
        }
        let e = factor(role, "furlong").unwrap_err();
        for u in role.units() {
            assert!(e.contains(u), "{e} lists {u}");
        }
    }
    // the first unit is the SI one (factor 1), where the role has units
    for role in ROLES.iter().filter(|r| !r.units().is_empty()) {
        assert_eq!(factor(*role, role.units()[0]), Ok(1.0), "{}", role.key());
    }
    assert!(err("t,x,y,gyro_z [m/s]\n0,0,0,1\n").contains("(use rad/s, deg/s or rpm)"));
    // a role that is not one, or a pick without `=`: the message lists every role's key
    for spec in ["speed=v", "t"] {
        let e = ColumnChoice::parse(spec).unwrap_err();
        for role in ROLES {
            assert!(e.contains(role.key()), "{e} lists {}", role.key());
        }
    }
}

#[test]
fn epoch_stamps_become_relative() {
    let m = ok("timestamp,x,y\n1734180000.25,0,0\n1734180000.75,1,0\n");
    assert!((m.path[1][0] - 0.5).abs() < 1e-6);
    assert!(m.notes.iter().any(|n| n.contains("relative")));
    // nanoseconds without a unit
    let m = ok("stamp,x,y\n1734180000000000000,0,0\n1734180000100000000,1,0\n");
    assert!((m.path[1][0] - 0.1).abs() < 1e-6, "{:?}", m.path);
}

#[test]
fn comments_quotes_and_whitespace() {
    let m = ok("# exported by logger v2\n\"t\",\"x\",\"y\"\n# start\n\"0\",\"1\",\"2\"\n\n1,2,3\n");
    assert_eq!(m.path.len(), 2);
    assert_eq!(m.lines, [4, 6]);
    let m = ok("  t   x   y\n 0 0 0\n 1 1 1\n");
    assert_eq!(m.path[1], [1.0, 1.0, 1.0]);
}

#[test]
fn ros_odometry_export_with_quaternion() {
    // rostopic echo -p /odom: %time in ns, pose.pose.position, orientation quaternion
    let yaw: f64 = 0.3;
    let (qz, qw) = (libm::sin(yaw / 2.0), libm::cos(yaw / 2.0));
    let mut text = String::from(
        "%time,field.header.seq,field.header.stamp,field.header.frame_id,field.child_frame_id,field.pose.pose.position.x,field.pose.pose.position.y,field.pose.pose.position.z,field.pose.pose.orientation.x,field.pose.pose.orientation.y,field.pose.pose.orientation.z,field.pose.pose.orientation.w,field.twist.twist.linear.x,field.twist.twist.angular.z\n",
    );
    for k in 0..5 {
        let t = 1_734_180_000_000_000_000u64 + k * 20_000_000;
        text += &format!(
            "{t},{k},{t},odom,base_link,{},{},0,0,0,{qz},{qw},0.5,0.1\n",
            0.01 * k as f64,
            0.002 * k as f64
        );
    }
    let e = read(&text, &ColumnChoice::default());
    // frame ids are text: the reader only parses the columns it uses
    let m = e.unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(m.layout, Layout::RosOdometry);
    assert!((m.path[4][0] - 0.08).abs() < 1e-6, "{:?}", m.path[4]);
    assert!((m.path[4][1] - 0.04).abs() < 1e-12);
    assert!((m.psi.as_ref().unwrap()[0] - yaw).abs() < 1e-12);
    assert_eq!(m.yaw_rate.as_ref().unwrap()[0], 0.1);
}

#[test]
fn ros2_split_stamps() {
    let m = ok("header.stamp.sec,header.stamp.nanosec,pose.pose.position.x,pose.pose.position.y\n1734180000,500000000,0,0\n1734180001,0,1,0\n");
    assert!((m.path[1][0] - 0.5).abs() < 1e-9, "{:?}", m.path);
}

#[test]
fn gps_fixes_projected_with_the_error_stated() {
    // 0.001 deg north is about 111 m, 0.001 deg east at 45 deg about 78.8 m
    let m = ok("time,lat,lon\n0,45.0,7.0\n10,45.001,7.0\n20,45.001,7.001\n");
    assert_eq!(m.layout, Layout::Gps);
    assert!((m.path[1][2] - 111.13).abs() < 0.1, "{:?}", m.path);
    assert!((m.path[2][1] - 78.85).abs() < 0.1);
    assert!(m.notes.iter().any(|n| n.contains("projection error")));
    assert!(err("t,lat,lon\n0,95,7\n").contains("not a position on Earth"));
}

#[test]
fn imu_yaw_rate_and_track_speeds() {
    let m = ok("t,x,y,gyro_z [deg/s],w_l [rpm],w_r\n0,0,0,90,60,1\n1,1,0,90,60,1\n");
    assert!((m.yaw_rate.as_ref().unwrap()[0] - core::f64::consts::FRAC_PI_2).abs() < 1e-12);
    let (l, r) = m.omega.as_ref().unwrap();
    assert!((l[0] - 2.0 * core::f64::consts::PI).abs() < 1e-12);
    assert_eq!(r[0], 1.0);
}

#[test]
fn track_surface_speeds_in_m_s_are_kept_and_turned_into_sprocket_speeds() {
    use super::SpeedKind;
    let m2 = ok("t,x,y,w_l [m/s],w_r [mm/s]\n0,0,0,0.3,450\n1,1,0,0.3,450\n");
    assert_eq!(m2.omega_kind, SpeedKind::Surface);
    // columns of other names, chosen (`--columns w_l=v_l,w_r=v_r`), their unit from the header
    let choice = ColumnChoice {
        picks: ["w_l", "w_r"]
            .iter()
            .zip(["v_l", "v_r"])
            .map(|(k, c)| (String::from(*k), String::from(c), String::new()))
            .collect(),
        segment_by: None,
    };
    let m = read(
        "t,x,y,v_l [km/h],v_r [km/h]\n0,0,0,1.08,1.62\n1,1,0,1.08,1.62\n",
        &choice,
    )
    .unwrap();
    assert_eq!(m.omega_kind, SpeedKind::Surface);
    let (l, r) = m.sprocket_speeds(false, 0.15).unwrap();
    assert!(
        (l[0] - 2.0).abs() < 1e-12 && (r[0] - 3.0).abs() < 1e-12,
        "{l:?} {r:?}"
    );
    assert!(m2.notes.iter().any(|n| n.contains("surface speeds (m/s)")));
    let (l, r) = m2.sprocket_speeds(false, 0.15).unwrap();
    assert!(
        (l[0] - 2.0).abs() < 1e-12 && (r[1] - 3.0).abs() < 1e-12,
        "{l:?} {r:?}"
    );
    // angular speeds are as logged whatever the radius
    let a = ok("t,x,y,w_l,w_r\n0,0,0,2,3\n1,1,0,2,3\n");
    assert_eq!(a.omega_kind, SpeedKind::Angular);
    assert_eq!(a.sprocket_speeds(false, 0.15).unwrap().0, [2.0, 2.0]);
    // one row of them is the same as the whole series' row; none past the last row or where
    // the log has no such columns
    for (mm, radius) in [(&m, 0.15), (&m2, 0.15), (&a, 0.15), (&m2, 0.4)] {
        let (l, r) = mm.sprocket_speeds(false, radius).unwrap();
        for row in 0..l.len() {
            assert_eq!(
                mm.sprocket_speeds_at(false, radius, row),
                Some([l[row], r[row]])
            );
        }
        assert_eq!(mm.sprocket_speeds_at(false, radius, l.len()), None);
        assert_eq!(mm.sprocket_speeds_at(true, radius, 0), None);
    }
    // one side angular and the other a surface speed: refused, naming both
    let e = err("t,x,y,w_l [rad/s],w_r [m/s]\n0,0,0,2,0.3\n");
    assert!(e.contains("w_l and w_r must both be"), "{e}");
    // the units listed are every one the reader takes for a wheel speed, each in its kind
    for u in Role::OmegaL.units() {
        assert!(e.contains(u), "{u} in {e}");
    }
    assert!(e.contains("(rad/s, deg/s, rpm)"), "{e}");
    assert!(err("t,x,y,gyro_z [m/s]\n0,0,0,1\n").contains("unit `m/s` does not fit"));
}

#[test]
fn unknown_names_are_asked_for_and_choices_apply() {
    let text = "stamp_us;pos_east;pos_north\n0;0;0\n1000;1;2\n";
    match read(text, &ColumnChoice::default()) {
        Err(ReadError::MissingColumns {
            missing, header, ..
        }) => {
            assert_eq!(missing, ["x", "y"]);
            assert_eq!(header.len(), 3);
        }
        other => panic!("{other:?}"),
    }
    let choice = ColumnChoice::parse("t=stamp_us:us,x=pos_east,y=pos_north").unwrap();
    let m = read(text, &choice).unwrap();
    assert_eq!(m.path[1], [1e-3, 1.0, 2.0]);
    assert!(ColumnChoice::parse("t=a,t=b").is_err());
    assert!(ColumnChoice::parse("speed=a").is_err());
    assert!(ColumnChoice::parse("x=a:kg").is_err());
    let e = alloc::string::ToString::to_string(
        &read(text, &ColumnChoice::parse("x=nope,y=pos_north").unwrap()).unwrap_err(),
    );
    assert!(e.contains("`nope` is not in the header"), "{e}");
}

#[test]
fn bad_rows_name_line_and_column() {
    assert!(err("t,x,y\n0,0,0\n1,inf,0\n").contains("line 3, column `x`"));
    assert!(err("t,x,y\n0,0,0\n1,1e999,0\n").contains("finite"));
    assert!(err("t,x,y\n0,0,0\n0,1,0\n").contains("line 3"));
    assert!(err("t,x,y\n1,0,0\n0,1,0\n").contains("not after"));
    assert!(err("t,x,y\n0,0\n").contains("line 2: 2 cells"));
    assert!(err("").contains("empty"));
    assert!(err("t,x,y\n").contains("no data rows"));
    assert!(err("1,2,3\n4,5,6\n").contains("header"));
    let long = format!("t,x,y\n0,0,{}\n", "z".repeat(100_000));
    let e = err(&long);
    assert!(e.len() < 200, "{} chars", e.len());
}

#[test]
fn rows_with_a_missing_value_are_left_out_and_said() {
    // a logger's dropout (empty), NumPy's and MATLAB's NaN, R's NA: the row goes, the rest stays
    let m = ok("t,x,y,psi\n0,0,0,0\n0.1,,0,0\n0.2,0.2,NaN,0\n0.3,0.3,0,NA\n0.4,0.4,0,0\n");
    assert_eq!(m.lines, [2, 6]);
    assert_eq!(m.left_out_lines, [3, 4, 5]);
    assert_eq!(m.path[1], [0.4, 0.4, 0.0]);
    assert!(
        m.notes.iter().any(
            |n| n == "3 rows with a missing value (empty or NaN) left out, the first at line 3"
        ),
        "{:?}",
        m.notes
    );
    // a column that is not read may have gaps: nothing is left out
    let m = ok("t,x,y,comment\n0,0,0,\n1,1,0,\n");
    assert!(m.left_out_lines.is_empty() && m.notes.iter().all(|n| !n.contains("missing")));
    // garbage and infinities are still errors, naming line and column
    assert!(err("t,x,y\n0,0,0\n1,abc,0\n").contains("line 3, column `x`"));
    assert!(err("t,x,y\n0,0,0\n1,-inf,0\n").contains("line 3, column `x`"));
    // nothing left: said so
    assert!(err("t,x,y\n0,,0\n1,nan,0\n").contains("every data row has a missing value"));
}

#[test]
fn a_segment_s_rows_left_out_name_the_file_s_lines() {
    let text = "run,t,x,y\na,0,0,0\nb,0,0,0\na,1,,0\nb,1,1,0\na,2,2,0\nb,2,null,0\nb,3,3,0\n";
    let segs = super::segments::read_segments(text, &ColumnChoice::default(), "run").unwrap();
    assert_eq!(segs[0].measurement.left_out_lines, [4]);
    assert_eq!(segs[1].measurement.left_out_lines, [7]);
    assert!(segs[1]
        .measurement
        .notes
        .iter()
        .any(|n| n.ends_with("left out: line 7")));
}

#[test]
fn headings_unwrap() {
    let m = ok("t,x,y,yaw\n0,0,0,3.1\n1,0,0,-3.1\n2,0,0,-2.9\n");
    let psi = m.psi.unwrap();
    assert!(
        (psi[1] - (2.0 * core::f64::consts::PI - 3.1)).abs() < 1e-12,
        "{psi:?}"
    );
    assert!(psi[2] > psi[1]);
}

#[test]
fn align_start_moves_the_log_onto_the_run() {
    // a log that starts at (5, 3) heading +Y, then drives 1 m along +Y
    let m = ok("t,x,y\n0,5,3\n1,5,3.5\n2,5,4\n");
    assert!((placement::initial_heading(&m).unwrap() - core::f64::consts::FRAC_PI_2).abs() < 1e-12);
    let a = placement::align_start(&m, [0.0, 0.0, 0.0]).unwrap();
    assert!(
        (a.path[2][1] - 1.0).abs() < 1e-12 && a.path[2][2].abs() < 1e-12,
        "{:?}",
        a.path
    );
    let s = placement::start_state(&m).unwrap();
    assert!((s.pose[0] - 5.0).abs() < 1e-12 && (s.pose[1] - 3.0).abs() < 1e-12);
    assert!((s.pose[2] - core::f64::consts::FRAC_PI_2).abs() < 1e-12);
    // no heading column: it moves along its travel direction, at the speed of its first metre
    assert!(
        (s.u_m_s - 0.5).abs() < 1e-12 && s.v_m_s == 0.0 && s.w_rad_s == 0.0,
        "{s:?}"
    );
    let still = ok("t,x,y\n0,1,1\n1,1,1\n");
    assert!(placement::align_start(&still, [0.0; 3]).is_none());
}

#[test]
fn a_million_rows_parse() {
    let mut text = String::with_capacity(30_000_000);
    text.push_str("t,x,y\n");
    for k in 0..1_000_000u32 {
        let t = f64::from(k) * 0.01;
        text += &format!("{t},{},{}\n", t * 0.5, t * 0.1);
    }
    let m = ok(&text);
    assert_eq!(m.path.len(), 1_000_000);
    let _: Vec<_> = m.lines;
}

#[test]
fn ros_export_prefers_the_message_stamp_and_reads_a_yaw_only_quaternion() {
    // the recorder wrote each message 30 ms after its stamp; the orientation has only z and w
    let yaw: f64 = -0.7;
    let (qz, qw) = (libm::sin(yaw / 2.0), libm::cos(yaw / 2.0));
    let mut text = String::from(
        "%time,field.header.stamp,field.pose.pose.position.x,field.pose.pose.position.y,field.pose.pose.orientation.z,field.pose.pose.orientation.w\n",
    );
    for k in 0..5u64 {
        let stamp =
            1_734_180_000_000_000_000u64 + k * 20_000_000 + if k == 0 { 0 } else { 5_000_000 };
        let written = stamp + 30_000_000;
        text += &format!("{written},{stamp},{},0,{qz},{qw}\n", 0.01 * k as f64);
    }
    let m = read(&text, &ColumnChoice::default()).unwrap_or_else(|e| panic!("{e}"));
    // times from the stamps: 0, 25, 45, 65, 85 ms
    // (an epoch in ns as f64 resolves 256 ns)
    assert!((m.path[1][0] - 0.025).abs() < 1e-6, "{:?}", m.path[1]);
    let psi = m.psi.as_ref().expect("a heading from z and w");
    assert!((psi[0] - yaw).abs() < 1e-12);
    assert!(
        m.notes.iter().any(|n| n.contains("z and w")),
        "{:?}",
        m.notes
    );
}

#[test]
fn column_names_are_the_headers_as_written() {
    assert_eq!(
        super::column_names("# a comment\n\nzeit [ms];ost;nord\n0;1;2\n").unwrap(),
        ["zeit [ms]", "ost", "nord"]
    );
    assert!(super::column_names("")
        .unwrap_err()
        .to_string()
        .contains("empty"));
    assert!(super::column_names("0,1,2\n")
        .unwrap_err()
        .to_string()
        .contains("found numbers"));
}

#[test]
fn iso_date_times_in_the_time_column_read_as_seconds_from_the_first_row() {
    let m = ok("datetime,x,y\n\
                2024-05-01T23:59:59.5Z,0,0\n\
                2024-05-02T00:00:00.000Z,0.4,0\n\
                2024-05-02 02:00:00.5+02:00,0.8,0.01\n");
    let t: Vec<f64> = m.path.iter().map(|p| p[0]).collect();
    assert!(
        (t[0] - 0.0).abs() < 1e-9 && (t[1] - 0.5).abs() < 1e-6 && (t[2] - 1.0).abs() < 1e-6,
        "{t:?}"
    );
    assert!(
        m.notes.iter().any(|n| n.contains("ISO 8601")),
        "{:?}",
        m.notes
    );
    // a unit on the column does not scale a date-time
    let ms = ok("time [ms],x,y\n2024-05-01T12:00:00Z,0,0\n2024-05-01T12:00:02Z,1,0\n");
    assert_eq!(ms.path[1][0], 2.0);
    // a time that is neither is refused, saying what would do
    let e = err("t,x,y\n2024-05-01T12:00:00Z,0,0\n2024-05-01T25:00:00Z,1,0\n");
    assert!(
        e.contains("line 3, column `t`") && e.contains("ISO 8601 date-time"),
        "{e}"
    );
    // times of day alone; Excel's `sep=` line before the header; words apart in names
    let m = ok("sep=;\nTime;X Position (m);Y Position (m)\n23:59:59.5;0;0\n23:59:59.75;0,1;0\n");
    assert_eq!(m.path[1], [0.25, 0.1, 0.0]);
    assert!(
        !m.notes.iter().any(|n| n.contains("midnight")),
        "{:?}",
        m.notes
    );
    // past midnight the log goes on into the next day, and says so; a step back within the
    // day is still refused
    let m = ok("t,x,y\n23:59:59.5,0,0\n00:00:00.25,1,0\n00:00:01,2,0\n");
    assert_eq!((m.path[1][0], m.path[2][0]), (0.75, 1.5));
    assert!(
        m.notes.iter().any(|n| n.contains("pass midnight 1 time:")),
        "{:?}",
        m.notes
    );
    let e = err("t,x,y\n12:00:01,0,0\n12:00:00,1,0\n");
    assert!(
        e.contains("line 3, column `t`") && e.contains("times must increase"),
        "{e}"
    );
    // only the time column takes them
    let e = err("t,x,y\n0,2024-05-01T12:00:00Z,0\n");
    assert!(e.contains("expected a finite number, got"), "{e}");
}
