//! An input schedule read from a file: channel bytes (`t,ch2,ch4`, what a transmitter log or a
//! recorded drive holds) or sprocket speeds (`t,w_l,w_r`), told apart by the header. One rule for
//! the CLI and the app.

use crate::{
    drive::{ByteSchedule, SprocketSchedule},
    error::SimError,
    scenario::Input,
};

/// A timed input.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum TimedInput {
    /// Channel bytes through the mixer and DC motors.
    Bytes(ByteSchedule),
    /// Prescribed sprocket speeds.
    Sprockets(SprocketSchedule),
}

impl TimedInput {
    /// Whether `text`'s header is a schedule's: a time column (`t` or `time`) with `ch2` and
    /// `ch4`, or with both sprocket speeds (`w_l`/`omega_l`, `w_r`/`omega_r`) and no position,
    /// GPS or slip column (a measured log may carry track speeds beside its path).
    pub fn looks_like(text: &str) -> bool {
        let names = crate::text_table::header_names(text);
        let has = |k: &str| names.iter().any(|n| n == k);
        let timed = has("t") || has("time");
        let bytes = has("ch2") && has("ch4");
        let sprockets = (has("w_l") || has("omega_l")) && (has("w_r") || has("omega_r"));
        let measured = ["x", "y", "lat", "lon", "latitude", "longitude", "beta_l"]
            .iter()
            .any(|k| has(k));
        timed && (bytes || (sprockets && !measured))
    }

    /// Read a schedule file (bytes if it has `ch2`, else sprocket speeds); errors name the line.
    pub fn from_csv(text: &str) -> Result<Self, SimError> {
        if crate::text_table::header_names(text)
            .iter()
            .any(|n| n == "ch2")
        {
            ByteSchedule::from_csv(text).map(Self::Bytes)
        } else {
            SprocketSchedule::from_csv(text).map(Self::Sprockets)
        }
    }

    /// Rows.
    pub fn len(&self) -> usize {
        match self {
            Self::Bytes(b) => b.points().len(),
            Self::Sprockets(s) => s.points().len(),
        }
    }

    /// Whether it has no rows (never, once built).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Time of the last row, s.
    pub fn last_time_s(&self) -> f64 {
        match self {
            Self::Bytes(b) => b.points().last().map_or(0.0, |p| p.t_s),
            Self::Sprockets(s) => s.points().last().map_or(0.0, |p| p.t_s),
        }
    }

    /// The run input.
    pub fn input(&self) -> Input {
        match self {
            Self::Bytes(b) => Input::Bytes(b.clone()),
            Self::Sprockets(s) => Input::Sprockets(s.clone()),
        }
    }

    /// The timed input of `input`, if it is a schedule of more than one row.
    pub fn of(input: &Input) -> Option<Self> {
        match input {
            Input::Bytes(b) if b.points().len() > 1 => Some(Self::Bytes(b.clone())),
            Input::Sprockets(s) if s.points().len() > 1 => Some(Self::Sprockets(s.clone())),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schedules_are_told_from_logs_and_read() {
        let bytes = "t,ch2,ch4\n0,128,128\n1,200,100\n";
        assert!(TimedInput::looks_like(bytes));
        assert!(
            matches!(TimedInput::from_csv(bytes), Ok(TimedInput::Bytes(b)) if b.points().len() == 2)
        );
        let sprockets = "# recorded\ntime;w_l;w_r\n0;1;1\n2;3;1\n";
        assert!(TimedInput::looks_like(sprockets));
        let s = TimedInput::from_csv(sprockets).unwrap();
        assert_eq!((s.len(), s.last_time_s()), (2, 2.0));
        assert!(TimedInput::of(&s.input()).is_some());
        // a measured log with track speeds, a slip table, a path: not schedules
        assert!(!TimedInput::looks_like("t,x,y,w_l,w_r\n0,0,0,1,1\n"));
        assert!(!TimedInput::looks_like(
            "omega_l,omega_r,beta_l,beta_r,alpha\n1,1,0,0,0\n"
        ));
        assert!(!TimedInput::looks_like("t,x,y\n0,0,0\n"));
        // a broken one says where
        let e = TimedInput::from_csv("t,ch2,ch4\n0,128,128\n1,300,128\n").unwrap_err();
        assert!(alloc::format!("{e}").contains("line 3"), "{e}");
    }
}
