//! Building a plant of a given kind for a robot.

use super::{LpvModelPlant, NonlinearPlant, PhysicsPlant, Plant, PlantKind, PlantSettings};
use crate::model::Pose;
use crate::robot::Robot;

/// A plant of `kind` for `robot`, at rest at `pose`, with the scene's plant settings and the
/// given static walls (polylines, m; only the physics plant has walls).
pub fn build_plant(
    kind: PlantKind,
    robot: &Robot,
    pose: Pose,
    settings: &PlantSettings,
    walls: &[Vec<(f64, f64)>],
) -> Box<dyn Plant> {
    match kind {
        PlantKind::Lpv => Box::new(LpvModelPlant::new(
            robot.clone(),
            pose,
            settings.lpv_relinearize_period,
        )),
        PlantKind::Nonlinear => Box::new(NonlinearPlant::new(robot.clone(), pose)),
        PlantKind::Physics => Box::new(
            PhysicsPlant::new(robot.clone(), pose)
                .with_walls(walls)
                .with_wheel_contact(settings.wheel_contact),
        ),
    }
}
