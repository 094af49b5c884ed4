//! Checkers of how motions are made: the motion modes before each placement, the
//! tilted insertion through a grid, and the grasp check before driving with a load.

use super::runs::runs;
use super::{ConditionOutcome, handling_events, summarize};
use crate::action::Action;
use crate::cell::trace::{Effect, TraceEntry};

/// The mode name of a motion, as task files write it.
pub fn mode_of(action: &Action) -> Option<&'static str> {
    match action {
        Action::MoveTo(_) => Some("move"),
        Action::SlideTo(_) => Some("slide"),
        Action::LiftTo(_) => Some("lift"),
        Action::MoveJoints(_) | Action::GoHome => Some("move_joints"),
        Action::NavigateTo(_) => Some("navigate"),
        Action::FlyTo(_) | Action::TakeOff | Action::Land => Some("fly"),
        _ => None,
    }
}

/// The least travel of a slide or a lift that counts as one, metres.
const MIN_MODE_TRAVEL_M: f64 = 0.01;

/// The motions right before each release are, in order, `modes`, each slide and lift
/// travelling at least [`MIN_MODE_TRAVEL_M`] (they keep the height, or the X and Y, by
/// their definition: the direction is theirs).
pub fn placement_motions(trace: &[TraceEntry], modes: &[String]) -> ConditionOutcome {
    let (mut problems, mut first, mut placements) = (Vec::new(), None, 0);
    for (index, what, object, _) in handling_events(trace) {
        if what != "release" {
            continue;
        }
        placements += 1;
        // The motions back to the last grasp, a run that continues one motion counting
        // as one (runs.rs), the last `modes.len()` of them.
        let handled = |i: &usize| matches!(trace[*i].effect, Some(Effect::Grasped { .. } | Effect::Released { .. }));
        let mut motions: Vec<usize> =
            (0..index).rev().take_while(|i| !handled(i)).filter(|&i| trace[i].is_motion()).collect();
        motions.reverse();
        let all = runs(trace, &motions);
        let before = &all[all.len().saturating_sub(modes.len())..];
        let used: Vec<&str> = before.iter().filter_map(|run| run.mode(trace)).collect();
        if used != modes.iter().map(String::as_str).collect::<Vec<_>>() {
            // The first motion made in the wrong mode.
            let wrong = before.iter().zip(modes).find(|(run, mode)| run.mode(trace) != Some(mode.as_str()));
            first = first.or(wrong.map(|(run, _)| run.first)).or(Some(index));
            problems.push(format!(
                "{object} (action {index}) was placed after {}, not {}",
                used.join(" → "),
                modes.join(" → ")
            ));
        } else if let Some(short) = before.iter().find(|run| {
            matches!(trace[run.first].action, Action::SlideTo(_) | Action::LiftTo(_))
                && run.start(trace).position().distance(&run.end(trace).position()) < MIN_MODE_TRAVEL_M
        }) {
            // A mode by its name only: a slide or a lift that goes nowhere is none.
            let travelled = short.start(trace).position().distance(&short.end(trace).position());
            first = first.or(Some(short.first));
            problems.push(format!(
                "{object} (action {index}): its {} (action {}) travelled {travelled:.3} m, under the {MIN_MODE_TRAVEL_M} m a motion in that mode must make",
                short.mode(trace).unwrap_or("motion"),
                short.first
            ));
        }
    }
    match (problems.is_empty(), placements) {
        (true, 0) => ConditionOutcome::not_reached("nothing was placed"),
        (true, _) => ConditionOutcome::met(format!("each of {placements} placements made by {}", modes.join(" → "))),
        (false, _) => ConditionOutcome::violated(summarize(&problems)).at(first, trace),
    }
}

/// The tool's tilt from the vertical, degrees, whether it points down or up (a piece
/// held from below has roll π): the angle between its axis, whose Z component is
/// cos(pitch)·cos(roll), and the vertical.
fn tilt_deg(pose: &crate::geometry::Pose) -> f64 {
    (pose.pitch.cos() * pose.roll.cos()).abs().min(1.0).acos().to_degrees()
}

/// The tilt where a motion from `from` to `to` crosses the height `plane_z`: the tool's
/// orientation turns along the motion as its position moves (slerp by the same fraction,
/// as the planner interpolates), so a tile turned from +30° to −30° crosses level.
fn tilt_at_crossing(from: &crate::geometry::Pose, to: &crate::geometry::Pose, plane_z: f64) -> f64 {
    let fraction = ((plane_z - from.z) / (to.z - from.z)).clamp(0.0, 1.0);
    let rotation = from.rotation().slerp(to.rotation(), fraction);
    // The angle between the tool's Z axis and the vertical: |R_zz| = |1 − 2(x² + y²)|.
    (1.0 - 2.0 * (rotation.x * rotation.x + rotation.y * rotation.y)).abs().min(1.0).acos().to_degrees()
}

/// Every placed piece crossed the plane at `plane_z_m` upwards tilted by at least
/// `min_tilt_deg`, and was level when let go.
pub fn tilted_insertion(trace: &[TraceEntry], plane_z_m: f64, min_tilt_deg: f64) -> ConditionOutcome {
    let (mut problems, mut first, mut placements) = (Vec::new(), None, 0);
    let mut crossings: Vec<f64> = Vec::new();
    for (index, entry) in trace.iter().enumerate() {
        match &entry.effect {
            Some(Effect::Grasped { .. }) => crossings.clear(),
            Some(Effect::Released { object, .. }) => {
                placements += 1;
                let level = tilt_deg(&entry.tool_after) <= 2.0;
                match crossings.iter().copied().reduce(f64::min) {
                    Some(tilt) if tilt >= min_tilt_deg && level => {}
                    Some(tilt) if tilt >= min_tilt_deg => {
                        first = first.or(Some(index));
                        problems.push(format!("{object} (action {index}) was let go tilted, not levelled"));
                    }
                    Some(tilt) => {
                        first = first.or(Some(index));
                        problems.push(format!(
                            "{object} went up through the grid plane tilted only {tilt:.1}°, at least {min_tilt_deg}° is needed"
                        ));
                    }
                    None => problems.push(format!("{object} (action {index}) never went up through the grid plane")),
                }
                crossings.clear();
            }
            _ => {}
        }
        if entry.is_motion() && entry.tool_before.z < plane_z_m && entry.tool_after.z > plane_z_m {
            crossings.push(tilt_at_crossing(&entry.tool_before, &entry.tool_after, plane_z_m));
        }
    }
    match (problems.is_empty(), placements) {
        (true, 0) => ConditionOutcome::not_reached("nothing was placed"),
        (true, _) => ConditionOutcome::met(format!(
            "each of {placements} pieces passed the grid tilted at least {min_tilt_deg}° and was levelled"
        )),
        (false, _) => ConditionOutcome::violated(summarize(&problems)).at(first, trace),
    }
}

/// Before the base drives with a piece, the grasp was checked (is_holding) since the piece
/// was taken.
pub fn grasp_checked_before_driving(trace: &[TraceEntry]) -> ConditionOutcome {
    let (mut holding, mut checked) = (None::<String>, false);
    let (mut problems, mut first, mut drives) = (Vec::new(), None, 0);
    for (index, entry) in trace.iter().enumerate() {
        match &entry.effect {
            Some(Effect::Grasped { object }) => (holding, checked) = (Some(object.clone()), false),
            Some(Effect::Released { .. }) => holding = None,
            _ => {}
        }
        if entry.action == Action::IsHolding {
            checked = true;
        }
        if let (Some(object), true) = (&holding, entry.outcome.is_ok() && matches!(entry.action, Action::NavigateTo(_)))
        {
            drives += 1;
            if !checked {
                first = first.or(Some(index));
                problems.push(format!("the base drove with {object} (action {index}) before the grasp was checked"));
            }
        }
    }
    match (problems.is_empty(), drives) {
        (true, 0) => ConditionOutcome::not_reached("the base never drove with a piece"),
        (true, _) => ConditionOutcome::met(format!("{drives} loaded drives, each after a grasp check")),
        (false, _) => ConditionOutcome::violated(summarize(&problems)).at(first, trace),
    }
}

#[cfg(test)]
mod tests {
    use super::tilt_at_crossing;
    use crate::geometry::Pose;

    #[test]
    fn a_tile_turned_from_one_tilt_to_the_opposite_crosses_the_plane_level() {
        let (plus, minus) = (30f64.to_radians(), -30f64.to_radians());
        let from = Pose::from_array([1.4, 0.6, 0.9, 0.0, 0.0, plus]);
        let to = Pose::from_array([1.4, 0.6, 1.4, 0.0, 0.0, minus]);
        assert!(tilt_at_crossing(&from, &to, 1.15) < 1e-6, "level at the middle");
        let kept = Pose::from_array([1.4, 0.6, 1.4, 0.0, 0.0, plus]);
        assert!((tilt_at_crossing(&from, &kept, 1.15) - 30.0).abs() < 1e-6);
        // A quarter of the way up, a quarter of the turn: 15° still.
        assert!((tilt_at_crossing(&from, &to, 1.025) - 15.0).abs() < 1e-6);
    }
}
