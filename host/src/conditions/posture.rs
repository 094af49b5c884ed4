//! The arm's posture before an action: retracted (at its home joints) before the base
//! drives, or before the robot waits while a person works beside it; or at a carrying
//! pose the task states (the tool ahead of the base at a height, pointing along X).

use crate::cell::Cell;
use crate::cell::trace::{RobotState, TraceEntry};
use crate::geometry::{Pose, Vec3};
use crate::task::TaskFile;

use super::{ConditionOutcome, over_events};

/// How far each joint may be from home and still count as home, degrees.
const HOME_TOLERANCE_DEG: f64 = 1.0;

/// Every call of one of `actions` (robot function names) finds the arm at home: its
/// joints, where the action before left them (or where the run began), each within
/// [`HOME_TOLERANCE_DEG`] of the robot's home joints.
pub(super) fn arm_home_before(cell: &Cell, actions: &[String]) -> ConditionOutcome {
    let trace = cell.trace();
    let Some(home) = cell.robot.description.arm.as_ref().map(|arm| arm.home) else {
        return ConditionOutcome::vacuous("the robot has no arm");
    };
    let (mut seen, mut problems, mut first) = (0, Vec::new(), None);
    for (index, entry, before) in calls_of(cell, actions) {
        seen += 1;
        let off_deg = (0..6).map(|j| (before.config.joints[j] - home[j]).abs().to_degrees()).fold(0.0, f64::max);
        if off_deg > HOME_TOLERANCE_DEG {
            first = first.or(Some(index));
            problems.push(format!(
                "{} (action {index}) began with the arm {off_deg:.0}° from home, not retracted",
                entry.action.name()
            ));
        }
    }
    let met = format!("the arm was at home before each of {seen} calls");
    over_events(seen, &format!("no call of {}", actions.join(" or ")), met, &problems, first, trace)
}

/// How far from the stated carrying pose the tool may be, metres, and its axis from
/// the stated direction, degrees.
const POSE_TOLERANCE_M: f64 = 0.01;
const AXIS_TOLERANCE_DEG: f64 = 2.0;

/// Every call of one of `actions` made holding a piece finds the tool `ahead_m` ahead of
/// the base's centre (along X, the base's heading) at the height `z_m`, its axis
/// pointing along +X, and the piece turned as it will stand at its target (a slab
/// upright, not on a corner).
pub(super) fn carrying_pose_before(
    task: &TaskFile,
    cell: &Cell,
    actions: &[String],
    ahead_m: f64,
    z_m: f64,
) -> ConditionOutcome {
    let trace = cell.trace();
    let (mut seen, mut problems, mut first) = (0, Vec::new(), None);
    for (index, entry, before) in calls_of(cell, actions).filter(|(.., before)| before.held.is_some()) {
        seen += 1;
        let tool = cell.robot.tool_transform_at(&before.config);
        let base = before.config.base;
        let want = Vec3::new(base.x + ahead_m, base.y, z_m);
        let off = tool.translation.distance(want);
        let axis = (tool.rotation * Vec3::Z).angle_between(Vec3::X).to_degrees();
        let turned = before.held.and_then(|held| {
            let piece = cell.world.pieces.get(held.index)?;
            let target = task.targets.iter().find(|t| t.object == piece.name)?;
            let carried = Pose::from_transform(&(tool * held.in_tool));
            Some(carried.rotation_angle_to(&Pose::from_array(target.pose)).to_degrees())
        });
        if off > POSE_TOLERANCE_M || axis > AXIS_TOLERANCE_DEG {
            first = first.or(Some(index));
            problems.push(format!(
                "{} (action {index}) began with the tool {off:.3} m from the carrying pose and its axis {axis:.0}° from +X",
                entry.action.name()
            ));
        } else if let Some(turned) = turned.filter(|&deg| deg > AXIS_TOLERANCE_DEG) {
            first = first.or(Some(index));
            problems.push(format!(
                "{} (action {index}) began with the piece turned {turned:.0}° from how it stands at its target",
                entry.action.name()
            ));
        }
    }
    let met = format!("the arm was at the carrying pose before each of {seen} calls made holding a piece");
    over_events(seen, &format!("no call of {} holding a piece", actions.join(" or ")), met, &problems, first, trace)
}

/// Each call of one of `actions` in the trace: its index, its entry, and the robot as
/// the action before left it (or as the run began).
fn calls_of<'a>(
    cell: &'a Cell,
    actions: &'a [String],
) -> impl Iterator<Item = (usize, &'a TraceEntry, &'a RobotState)> {
    let trace = cell.trace();
    trace.iter().enumerate().filter(|(_, entry)| actions.iter().any(|name| name == entry.action.name())).map(
        move |(index, entry)| {
            let before = index.checked_sub(1).map_or(&cell.start().robot, |i| &trace[i].robot_after);
            (index, entry, before)
        },
    )
}
