//! The arm's posture before an action: retracted (at its home joints) before the base
//! drives, or before the robot waits while a person works beside it.

use crate::cell::Cell;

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
    let mut seen = 0;
    let mut problems = Vec::new();
    let mut first = None;
    for (index, entry) in trace.iter().enumerate() {
        if !actions.iter().any(|name| name == entry.action.name()) {
            continue;
        }
        seen += 1;
        let before = index.checked_sub(1).map_or(&cell.start().robot, |i| &trace[i].robot_after);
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
