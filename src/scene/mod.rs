//! Input files in RON: robots and scenes. Every error names the file, the line:column and the
//! field; the CLI turns it into exit status 2.

mod effects_check;
mod error;
mod load;
pub mod mpc_spec;
pub mod names;
pub mod ranges;
mod robot_file;
pub mod run_size;
mod scene_file;
pub mod schema;
mod task;
mod track_file;
mod weights_file;

pub use effects_check::{MAX_DELAY, MAX_PWM_BITS, MAX_TICKS_PER_REV};
pub use error::{field_before, line_col, locate_field, outer_position, SceneError};
pub use load::{
    load_ron, parse_ron, read_capped, read_capped_text, read_source, Loaded, MAX_INPUT_BYTES,
};
pub use robot_file::{check_robot, load_robot, parse_robot};
pub use scene_file::{load_scene, load_scene_with, locate_item_field, Scene, SceneTask};
pub use schema::{CommandPiece, GainsSpec, RobotCase, SceneSpec, Start, Task};
pub use track_file::{load_track, load_track_scaled, parse_track, parse_track_scaled, TrackFile};
pub use weights_file::load_weights;
