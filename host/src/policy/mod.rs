//! The safety policy: the one place that may refuse a motion before it happens. Every
//! checked point of a planned motion is tested for collisions of the arm, the effector
//! and the held piece against the floor, tables, obstacles and pieces; joint limits,
//! reach and jumps are checked by the planner at the same points.

pub mod collision;

use crate::action::{ActionError, ActionErrorKind};
use crate::robot::{Plan, Robot};
use crate::sim::World;

/// Refuses a plan that would collide anywhere along its way (a protective stop: the
/// robot does not move).
pub fn check_plan(robot: &Robot, plan: &Plan, world: &World) -> Result<(), ActionError> {
    let scene = collision::scene(world);
    let last = plan.waypoints.len().saturating_sub(1).max(1);
    for (i, q) in plan.waypoints.iter().enumerate().skip(1) {
        let bodies = collision::robot_bodies(robot, q, world);
        if let Some((part, obstacle)) = collision::first_contact(&bodies, &scene) {
            let tool = robot.tool_pose_at(q);
            return Err(ActionError::new(
                ActionErrorKind::Collision,
                format!(
                    "the {part} would hit {obstacle} at {:.0}% of the motion (tool at [{:.3}, {:.3}, {:.3}]); protective stop, the robot did not move",
                    i as f64 * 100.0 / last as f64,
                    tool.x,
                    tool.y,
                    tool.z
                ),
            ));
        }
    }
    Ok(())
}
