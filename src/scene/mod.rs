//! Input files in RON: robots and (later) scenes. Every error names the file, the line:column and
//! the field; the CLI turns it into exit status 2.

mod error;
mod load;
mod robot_file;

pub use error::{field_before, line_col, locate_field, SceneError};
pub use load::{load_ron, parse_ron, Loaded};
pub use robot_file::{check_robot, load_robot, parse_robot};
