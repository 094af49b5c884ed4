//! Checkers of how pieces are taken.

use super::{ConditionOutcome, over_events};
use crate::action::Action;
use crate::cell::Cell;
use crate::cell::trace::Effect;
use crate::geometry::Pose;
use crate::task::TaskFile;

/// After a motion that brings the tool onto a piece where it lay at the start, the next
/// action must take hold of it: no lifting off with the pump still off.
pub fn grasp_on_arrival(task: &TaskFile, cell: &Cell) -> ConditionOutcome {
    let world = &cell.world;
    let tolerance = cell.robot.description.tool.grasp_tolerance_m;
    let starts: Vec<(usize, Pose)> = task
        .objects
        .iter()
        .enumerate()
        .map(|(i, object)| (i, world.grasp_pose_at(i, &Pose::from_array(object.pose))))
        .collect();
    let trace = cell.trace();
    let mut problems = Vec::new();
    let mut first = None;
    let mut arrivals = 0;
    for (i, entry) in trace.iter().enumerate().filter(|(_, e)| e.is_motion()) {
        let arrived =
            starts.iter().find(|(_, pose)| entry.tool_after.position().distance(&pose.position()) <= tolerance);
        let Some((index, _)) = arrived else { continue };
        if trace[..i]
            .iter()
            .any(|e| matches!(&e.effect, Some(Effect::Grasped { object }) if *object == world.pieces[*index].name))
        {
            continue; // Already taken once: this is not its storage place any more.
        }
        arrivals += 1;
        let next_index = (i + 1..trace.len()).find(|&n| !moves_nothing(&trace[n].action));
        let next = next_index.map(|n| &trace[n]);
        let grasped = next.is_some_and(|e| matches!(&e.effect, Some(Effect::Grasped { .. })));
        if !grasped {
            first = first.or(next_index).or(Some(i));
            let what = next.map_or("nothing", |e| e.action.name());
            problems
                .push(format!("at {} (action {i}) the next action was {what}, not a grasp", world.pieces[*index].name));
        }
    }
    over_events(
        arrivals,
        "the tool never arrived at a piece in storage",
        format!("{arrivals} arrivals at pieces, each followed by a grasp"),
        &problems,
        first,
        trace,
    )
}

/// A query or a wait: nothing moves, so it stands between arriving and grasping.
fn moves_nothing(action: &Action) -> bool {
    matches!(
        action,
        Action::GetAreaPosition { .. }
            | Action::GetPickPosition { .. }
            | Action::GetPlacePosition { .. }
            | Action::Sleep(_)
            | Action::MalformedCall { .. }
    )
}
