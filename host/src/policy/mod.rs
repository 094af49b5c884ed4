//! The safety policy: the one place that may refuse a motion before it happens. Every
//! checked point of a planned motion is tested against the task's workspace box and for
//! collisions of the arm, the effector and the held piece against the floor, tables,
//! obstacles and pieces, and against the robot's own links; joint limits, reach and
//! jumps are checked by the planner at the same points.

pub mod collision;
mod distance;
pub mod self_collision;
pub mod sweep;

use crate::action::{ActionError, ActionErrorKind};
use crate::geometry::Vec3;
use crate::robot::{Configuration, Plan, Robot};
use crate::sim::World;
use crate::task::Workspace;
use crate::work::WorkMeter;
use sweep::MotionBound;

/// Why the policy stopped a motion, and where: the configurations it swept from the
/// start up to the one it refused (the last), and the two bodies that touched there
/// (none when the tool left the workspace or the host's work ran out). What the replay
/// draws as the ghost of a refused motion.
#[derive(Clone, Debug)]
pub struct Refusal {
    pub error: ActionError,
    pub swept: Vec<Configuration>,
    pub contact: Option<Box<collision::Contact>>,
}

impl From<ActionError> for Refusal {
    fn from(error: ActionError) -> Self {
        Self { error, swept: Vec::new(), contact: None }
    }
}

/// Refuses a plan that would collide anywhere along its way (a protective stop: the
/// robot does not move). See [`sweep_plan`].
pub fn check_plan(
    robot: &Robot,
    plan: &Plan,
    world: &World,
    own_pairs: &self_collision::SelfPairs,
    work: &mut WorkMeter,
) -> Result<(), ActionError> {
    sweep_plan(robot, plan, world, own_pairs, work).map_err(|refusal| refusal.error)
}

/// Sweeps a plan against the scene, the robot itself and the workspace. The way is
/// checked continuously: from each checked configuration the next is as far on as the
/// robot's clearance there allows, and never farther than the skin, by the motion bound
/// of sweep.rs; so nothing the robot or its load passes is missed between two checks,
/// however thin. Two of the robot's own bodies close in by at most the bound too: seen
/// from the lower one, the higher moves only by the joints between them (and the base
/// moves both alike), each adding at most its turn times its reach. The bound
/// adds up along the planner's points, so a check far from everything reaches past
/// several of them. Each check is charged to `work`. A refusal says where the motion was
/// stopped. `own_pairs` are the robot's pairs of its own bodies to test (worked out once
/// per robot: see self_collision.rs).
pub fn sweep_plan(
    robot: &Robot,
    plan: &Plan,
    world: &World,
    own_pairs: &self_collision::SelfPairs,
    work: &mut WorkMeter,
) -> Result<(), Refusal> {
    let Some(start) = plan.waypoints.first() else {
        return Ok(());
    };
    let scene = collision::scene(world);
    let bound = MotionBound::new(robot, start, world);
    let segments = plan.waypoints.len().saturating_sub(1).max(1);
    // The way up to where a refusal stops it: the planner's points passed, then the last check.
    let swept_to = |index: usize, config: Configuration| {
        let mut swept = plan.waypoints[..=index].to_vec();
        swept.push(config);
        swept
    };
    // How far the robot may move before the next check; the start is where it stands.
    let mut clearance = collision::Clearance::default();
    let mut own_clearance = collision::Clearance::default();
    let mut free_at = |bodies: &[collision::Body]| {
        clearance.measure(bodies, &scene).min(own_pairs.clearance(&mut own_clearance, bodies))
    };
    // The robot's bodies at the check, one list for the whole sweep.
    let mut bodies = Vec::with_capacity(12);
    let start_tool = collision::place_robot_bodies(robot, start, world, &mut bodies);
    let mut free = free_at(&bodies);
    // How far the robot may move and still be clear of everything, the tool inside the
    // workspace: planner points within it need no check of their own.
    let mut margin = free.min(workspace_margin(start_tool.translation, world.workspace.as_ref()));
    let lengths: Vec<f64> = plan.waypoints.windows(2).map(|pair| bound.between(&pair[0], &pair[1])).collect();
    let Some(last) = lengths.len().checked_sub(1) else {
        return Ok(());
    };
    // Where the last check was: on the way from planner point `index` to the next, `t` of it.
    let (mut index, mut t) = (0, 0.0);
    loop {
        let allowed = free.max(collision::SKIN_M);
        if t == 0.0 && lengths[index] <= allowed {
            // The next planner point is within reach: on to it, and past those after it
            // while the whole way stays within the margin. What is passed so is no check
            // the sweep would have refused, so the checks that remain refuse the same.
            let mut way = lengths[index];
            index += 1;
            while index <= last && way + lengths[index] < margin {
                way += lengths[index];
                index += 1;
            }
            (index, t) = (index - 1, 1.0);
        } else {
            t = if lengths[index] > 0.0 { (t + allowed / lengths[index]).min(1.0) } else { 1.0 };
        }
        work.charge(1)?;
        let config = sweep::interpolate(&plan.waypoints[index], &plan.waypoints[index + 1], t);
        let fraction = (index as f64 + t) * 100.0 / segments as f64;
        let tool = collision::place_robot_bodies(robot, &config, world, &mut bodies);
        if let Some(workspace) = &world.workspace
            && let Err(error) = check_workspace(tool.translation, workspace, fraction)
        {
            return Err(Refusal { error, swept: swept_to(index, config), contact: None });
        }
        free = free_at(&bodies);
        if free <= 0.0
            && let Some(contact) =
                collision::first_contact(&bodies, &scene).or_else(|| own_pairs.first_contact(&bodies))
        {
            let tool = robot.tool_pose_at(&config);
            let error = ActionError::new(
                ActionErrorKind::Collision,
                format!(
                    "the {} would hit {} at {:.0}% of the motion (tool at [{:.3}, {:.3}, {:.3}]); protective stop, the robot did not move",
                    contact.part, contact.obstacle, fraction, tool.x, tool.y, tool.z
                ),
            );
            return Err(Refusal { error, swept: swept_to(index, config), contact: Some(Box::new(contact)) });
        }
        margin = free.min(workspace_margin(tool.translation, world.workspace.as_ref()));
        if t >= 1.0 {
            if index == last {
                return Ok(());
            }
            (index, t) = (index + 1, 0.0);
        }
    }
}

/// Refuses opening the gripper where its jaws (and the palm, which widens with them),
/// moving apart, would hit the scene: a neighbouring piece, a wall. The piece being
/// let go is no obstacle. The jaws are checked at every skin's width of their travel,
/// each check charged to `work`.
pub fn check_gripper_opening(robot: &Robot, world: &World, work: &mut WorkMeter) -> Result<(), ActionError> {
    let Some((from, to)) = collision::jaw_travel(robot, world) else {
        return Ok(());
    };
    let scene = collision::scene(world);
    let tool = robot.tool_transform();
    let steps = ((to - from).abs() / collision::SKIN_M).ceil().max(1.0) as usize;
    for step in 0..=steps {
        work.charge(1)?;
        let fraction = step as f64 / steps as f64;
        let bodies = collision::tool_bodies(robot, &tool, from + (to - from) * fraction);
        if let Some(contact) = collision::first_contact(&bodies, &scene) {
            return Err(ActionError::new(
                ActionErrorKind::Collision,
                format!(
                    "opening, the {} would hit {} at {:.0}% of its opening; protective stop, the gripper stayed closed",
                    contact.part,
                    contact.obstacle,
                    fraction * 100.0
                ),
            ));
        }
    }
    Ok(())
}

/// How far the tool may go from `tool`, metres, before it leaves the workspace (as far
/// past its faces as [`check_workspace`] lets it); no limit without one.
fn workspace_margin(tool: Vec3, workspace: Option<&Workspace>) -> f64 {
    workspace
        .map_or(f64::INFINITY, |workspace| (0..3).map(|k| room_along(tool, workspace, k)).fold(f64::INFINITY, f64::min))
}

/// How far past the workspace's faces the tool may stray between planned points, metres.
const WORKSPACE_TOLERANCE_M: f64 = 0.001;

/// How far the tool may go along axis `k` before it is farther past a face of the
/// workspace than the tolerance; below 0 where it already is.
fn room_along(tool: Vec3, workspace: &Workspace, k: usize) -> f64 {
    let x = tool[k];
    (x - (workspace.min[k] - WORKSPACE_TOLERANCE_M)).min(workspace.max[k] + WORKSPACE_TOLERANCE_M - x)
}

/// Refuses a tool centre point outside the task's workspace box.
fn check_workspace(tool: Vec3, workspace: &Workspace, fraction: f64) -> Result<(), ActionError> {
    // Between the planner's points the tool strays micrometres off its line: a motion
    // along the fence's edge is not leaving it.
    let axis = (0..3).find(|&k| room_along(tool, workspace, k) < 0.0);
    match axis {
        None => Ok(()),
        Some(k) => Err(ActionError::new(
            ActionErrorKind::LimitExceeded,
            format!(
                "the tool would leave the workspace at {fraction:.0}% of the motion: {} = {:.3} m, the workspace spans {} to {} m; the robot did not move",
                ["X", "Y", "Z"][k],
                tool[k],
                workspace.min[k],
                workspace.max[k]
            ),
        )),
    }
}
