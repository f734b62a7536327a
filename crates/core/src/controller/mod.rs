//! Paper A's open-loop controller: characterise how the vehicle answers the channel bytes
//! (a table of (Ch2, Ch4) -> (V, rho), Fig. 4), and invert that table (eq 18) to find the bytes for
//! a desired speed and turning radius.

pub mod characterise;
pub mod inverse;
pub mod table;
pub mod table_job;

pub use characterise::{characterise, Sweep};
pub use inverse::{InverseDatabase, InverseResult};
pub use table::{CharPoint, CharTable};
pub use table_job::{TableJob, TableJobError};
