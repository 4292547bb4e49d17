//! Scene and robot files (`src/scene`).

mod input_ranges;
mod input_size_cap;
mod robot_files;
mod scene_files;
mod track_scale;
