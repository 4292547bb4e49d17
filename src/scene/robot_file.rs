//! Robot files: `Robot( chassis_mass: .., motor: Motor( .. ) )` in RON, parsed and validated.

use super::error::SceneError;
use super::load::{load_ron, parse_ron};
use crate::robot::Robot;
use std::path::Path;

/// Loads and validates a robot file. The first invalid field is reported with its position.
pub fn load_robot(path: &Path) -> Result<Robot, SceneError> {
    let loaded = load_ron::<Robot>(path)?;
    check_robot(path, &loaded.source, &loaded.value)?;
    Ok(loaded.value)
}

/// Parses and validates robot text (for robots embedded in other files, give their text).
pub fn parse_robot(path: &Path, source: &str) -> Result<Robot, SceneError> {
    let robot: Robot = parse_ron(path, source)?;
    check_robot(path, source, &robot)?;
    Ok(robot)
}

/// Validates a parsed robot, pointing at the first bad field in `source`: first the hard checks
/// of [`Robot::validate`], then the plausible ranges of [`super::ranges`].
pub fn check_robot(path: &Path, source: &str, robot: &Robot) -> Result<(), SceneError> {
    match super::ranges::first_problem(robot) {
        None => Ok(()),
        Some(bad) => Err(SceneError::field(path, source, &bad.field, bad.reason)),
    }
}
