//! Walls and the Rapier step of the physics plant.
//!
//! [`PhysicsPlant::with_walls`] adds static polyline colliders. Rapier's contact solver stops
//! the chassis; the next contact solve puts the wheels back on the floor's constraints or cones
//! (a wall impulse can leave at most one Rapier step of lateral slip). Collisions are found by
//! scanning the narrow phase's contact pairs of the chassis collider after each Rapier step (no
//! event channel, so nothing depends on channel or hash-map order): a
//! [`PlantEvent::Collision`] is emitted when the chassis starts touching a wall (deepest contact
//! closer than [`CONTACT_DISTANCE`]) after not touching one.
//!
//! Rapier's solver runs [`WALL_SOLVER_ITERATIONS`] iterations (substeps) in a step whose start
//! finds the chassis with a contact pair (bounding boxes, enlarged by the prediction distance,
//! overlapping a wall), and one otherwise: with no constraint to solve, Rapier then only
//! integrates the pose. Contact recycling is off so that contact distances are fresh.

use super::{glam, PhysicsPlant};
use crate::plant::PlantEvent;
use rapier2d_f64::prelude::ColliderBuilder;

/// A chassis-wall contact counts as touching when its signed distance is below this, m.
pub const CONTACT_DISTANCE: f64 = 1e-3;

/// Rapier solver iterations (its TGS substeps) while the chassis has a contact pair with a wall
/// (Rapier's default); away from walls there is nothing to solve and one iteration, which only
/// integrates the pose, is used (it saves about a third of the step's cost).
pub const WALL_SOLVER_ITERATIONS: usize = 4;

impl PhysicsPlant {
    /// Adds static polyline walls (track borders), each a list of (x, y) vertices in m; a
    /// closed border repeats its first vertex at the end.
    #[must_use]
    pub fn with_walls(mut self, polylines: &[Vec<(f64, f64)>]) -> PhysicsPlant {
        for line in polylines.iter().filter(|l| l.len() >= 2) {
            let vertices = line.iter().map(|&(x, y)| glam(x, y)).collect();
            self.world.insert_collider(
                ColliderBuilder::polyline(vertices, None)
                    .friction(0.3)
                    .restitution(0.0),
                None,
            );
        }
        self.world.integration_parameters.dt = 0.0;
        self.world.step();
        // Only rapier_step keeps the heading cache; after any other step, read the body again.
        self.last_angle = None;
        self
    }

    /// Step 3 of the module docs: one Rapier step of `h` seconds (pose integration, wall
    /// contacts), then the heading bookkeeping and the collision scan.
    pub(super) fn rapier_step(&mut self, h: f64) {
        if self.diverged {
            return;
        }
        // The heading at the end of the last Rapier step (nothing else turns the body between
        // steps: store_q and set_state set velocities only), else read from the body.
        let before = self
            .last_angle
            .take()
            .unwrap_or_else(|| self.world.bodies[self.body].rotation().angle());
        self.world.integration_parameters.dt = h;
        self.world.integration_parameters.num_solver_iterations = if self.near_wall {
            WALL_SOLVER_ITERATIONS
        } else {
            1
        };
        self.world.step();
        if !self.world.quarantine().bodies().is_empty() {
            self.diverged = true;
            return;
        }
        let after = self.world.bodies[self.body].rotation().angle();
        // A turn of exactly +-pi in one Rapier step is ambiguous either way, so `>` / `>=`
        // (and `<` / `<=` below) differ only on that exact tie.
        let mut dtheta = after - before;
        if dtheta > std::f64::consts::PI {
            dtheta -= std::f64::consts::TAU;
        } else if dtheta < -std::f64::consts::PI {
            dtheta += std::f64::consts::TAU;
        }
        self.theta += dtheta;
        self.last_dtheta = dtheta;
        self.last_angle = Some(after);

        // (`c.dist < CONTACT_DISTANCE` or `<=`: the two differ only at a distance of exactly
        // 1 mm.)
        let touching = self
            .world
            .narrow_phase
            .contact_pairs_with(self.chassis)
            .any(|p| {
                p.find_deepest_contact()
                    .is_some_and(|(_, c)| c.dist < CONTACT_DISTANCE)
            });
        if touching && !self.touching {
            let p = self.world.bodies[self.body].translation();
            self.events.push(PlantEvent::Collision {
                t: self.t + h,
                x: p.x,
                y: p.y,
            });
        }
        self.touching = touching;
        self.near_wall = self
            .world
            .narrow_phase
            .contact_pairs_with(self.chassis)
            .next()
            .is_some();
        self.t += h;
    }
}
