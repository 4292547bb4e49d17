//! Hostile input: every bad file, flag or number gives exit 2 with a position, never a
//! panic.

mod geometry;
mod numeric;
mod outputs;
mod positions;
mod props;
mod range_props;
mod scene_props;
mod scenes;
mod track_props;
