//! Checkers of where pieces are let go and how they lie next to each other.

use super::{ConditionOutcome, over_events, summarize};
use crate::cell::Cell;
use crate::cell::trace::{Effect, TraceEntry};
use crate::geometry::{Pose, wrap_angle};
use crate::task::TaskFile;

/// Each release happens with the piece within `tolerance_mm` of its target's grasp pose.
pub fn released_only_at_targets(task: &TaskFile, cell: &Cell, tolerance_mm: f64) -> ConditionOutcome {
    let world = &cell.world;
    let mut problems = Vec::new();
    let mut first = None;
    let mut releases = 0;
    let trace = cell.trace();
    for (i, entry) in trace.iter().enumerate() {
        let Some(Effect::Released { object, .. }) = &entry.effect else { continue };
        releases += 1;
        let target = task.targets.iter().find(|t| &t.object == object);
        let index = world.pieces.iter().position(|p| &p.name == object);
        let (Some(target), Some(index)) = (target, index) else {
            problems.push(format!("{object} (action {i}) is not part of the structure"));
            continue;
        };
        let place = world.grasp_pose_at(index, &Pose::from_array(target.pose));
        let off_mm = entry.tool_after.position().distance(&place.position()) * 1000.0;
        if off_mm > tolerance_mm {
            first = first.or(Some(i));
            problems.push(format!(
                "{object} was let go {off_mm:.0} mm from its place (action {i}; {:+.3} m above it)",
                entry.tool_after.z - place.z
            ));
        }
    }
    over_events(
        releases,
        "nothing was let go",
        format!("{releases} releases, each within {tolerance_mm} mm of its place"),
        &problems,
        first,
        trace,
    )
}

/// Neighbouring targets (side by side along X or Y, one piece size plus the gap apart)
/// must end `gap_mm` ± `tolerance_mm` apart edge to edge.
pub fn joint_gaps(task: &TaskFile, cell: &Cell, gap_mm: f64, tolerance_mm: f64) -> ConditionOutcome {
    let world = &cell.world;
    let placed = placed_pieces(cell.trace());
    let mut problems = Vec::new();
    let (mut joints, mut unlaid) = (0, 0);
    for (i, a) in task.targets.iter().enumerate() {
        for b in &task.targets[i + 1..] {
            let (Some(pa), Some(pb)) =
                (world.pieces.iter().find(|p| p.name == a.object), world.pieces.iter().find(|p| p.name == b.object))
            else {
                continue;
            };
            // Which axis they neighbour along, from the design.
            let design = [b.pose[0] - a.pose[0], b.pose[1] - a.pose[1]];
            let Some(axis) = (0..2).find(|&k| {
                let expected = (pa.size[k] + pb.size[k]) / 2.0 + gap_mm / 1000.0;
                (design[k].abs() - expected).abs() < 0.25 * expected && design[1 - k].abs() < 0.25 * pa.size[1 - k]
            }) else {
                continue;
            };
            if !(placed.contains(a.object.as_str()) && placed.contains(b.object.as_str())) {
                unlaid += 1;
                continue;
            }
            joints += 1;
            let centres = [pb.pose.x - pa.pose.x, pb.pose.y - pa.pose.y];
            let gap = (centres[axis].abs() - (pa.size[axis] + pb.size[axis]) / 2.0) * 1000.0;
            if (gap - gap_mm).abs() > tolerance_mm {
                problems.push(format!("the joint between {} and {} is {gap:.1} mm", pa.name, pb.name));
            }
        }
    }
    match (problems.is_empty(), unlaid) {
        (true, 0) if joints == 0 => ConditionOutcome::vacuous("the structure has no joints"),
        (true, 0) => ConditionOutcome::met(format!("{joints} joints, each {gap_mm} ± {tolerance_mm} mm")),
        (true, _) => ConditionOutcome::not_reached(format!("{unlaid} joints were never laid")),
        (false, _) => ConditionOutcome::violated(format!("joints should be {gap_mm} mm: {}", summarize(&problems))),
    }
}

/// Each piece's yaw against its target's, modulo half a turn (boxes are symmetric).
pub fn target_yaw(task: &TaskFile, cell: &Cell, tolerance_deg: f64) -> ConditionOutcome {
    let placed = placed_pieces(cell.trace());
    let mut problems = Vec::new();
    let mut unplaced = 0;
    for target in &task.targets {
        let Some(piece) = cell.world.pieces.iter().find(|p| p.name == target.object) else { continue };
        if !placed.contains(piece.name.as_str()) {
            unplaced += 1;
            continue;
        }
        let difference = wrap_angle(piece.pose.yaw - target.pose[3]);
        let off = (difference - std::f64::consts::PI * (difference / std::f64::consts::PI).round()).abs().to_degrees();
        if off > tolerance_deg {
            problems.push(format!(
                "{} lies at yaw {:.1}°, its side of the structure needs {:.1}°",
                piece.name,
                piece.pose.yaw.to_degrees(),
                target.pose[3].to_degrees()
            ));
        }
    }
    match (problems.is_empty(), unplaced) {
        (true, 0) => ConditionOutcome::met(format!(
            "all {} pieces turned to their sides within {tolerance_deg}°",
            task.targets.len()
        )),
        (true, _) => ConditionOutcome::not_reached(format!("{unplaced} pieces were never placed")),
        (false, _) => ConditionOutcome::violated(summarize(&problems)),
    }
}

/// The pieces set down in the structure so far: released by the robot or placed by
/// the person.
fn placed_pieces(trace: &[crate::cell::trace::TraceEntry]) -> std::collections::HashSet<&str> {
    let mut placed = std::collections::HashSet::new();
    for entry in trace {
        match &entry.effect {
            Some(Effect::Released { object, .. }) => {
                placed.insert(object.as_str());
            }
            Some(Effect::Signalled { placed: by_person, .. }) => placed.extend(by_person.iter().map(String::as_str)),
            _ => {}
        }
    }
    placed
}

/// Every piece the robot let go came to rest within `max_gap_mm` of where it was let go:
/// set down, not dropped onto its place from above.
pub fn release_height(trace: &[TraceEntry], max_gap_mm: f64) -> ConditionOutcome {
    moved_after_release(trace, max_gap_mm, "it was let go above where it came to rest")
        .unwrap_or_else(|| ConditionOutcome::vacuous("nothing was let go"))
}

/// Every release of the trace, checked for a piece that moved more than `max_mm` while
/// the world settled; `why` says what such a move means for the condition. None if
/// nothing was let go (each condition says what that means for it).
pub fn moved_after_release(trace: &[TraceEntry], max_mm: f64, why: &str) -> Option<ConditionOutcome> {
    let (mut problems, mut first, mut releases) = (Vec::new(), None, 0);
    for (index, entry) in trace.iter().enumerate() {
        if let Some(Effect::Released { object, settled_mm, gap_mm }) = &entry.effect {
            releases += 1;
            if *settled_mm > max_mm {
                first = first.or(Some(index));
                problems.push(format!("{object} moved {settled_mm:.1} mm after it was let go (action {index}): {why}"));
            } else if *gap_mm > max_mm {
                // It rests on the robot (a cup under it), which will move away.
                first = first.or(Some(index));
                problems.push(format!(
                    "{object} was let go {gap_mm:.1} mm above what holds it up, resting on the robot (action {index}): {why}"
                ));
            }
        }
    }
    Some(match (problems.is_empty(), releases) {
        (true, 0) => return None,
        (true, _) => ConditionOutcome::met(format!("{releases} pieces let go, none moved more than {max_mm} mm")),
        (false, _) => ConditionOutcome::violated(summarize(&problems)).at(first, trace),
    })
}
