//! Checkers of how pieces are fitted in: the drawing-out movement and the alternation of
//! sides.

use super::{ConditionOutcome, handling_events, over_events, summarize};
use crate::cell::trace::{Effect, TraceEntry};
use crate::task::TaskFile;

/// Distance below which two tool positions count as the same point, metres.
const SAME_POINT_M: f64 = 0.002;

/// Before each release: a motion to the place, a horizontal motion of `min_m`..`max_m`
/// away from it, and a motion back to it.
pub fn drawing_out(task: &TaskFile, trace: &[TraceEntry], min_m: f64, max_m: f64) -> ConditionOutcome {
    let mut problems = Vec::new();
    let mut first = None;
    let mut fits = 0;
    for (index, what, object, at) in handling_events(trace) {
        if what != "release" {
            continue;
        }
        fits += 1;
        let motions: Vec<&TraceEntry> = trace[..index].iter().rev().filter(|e| e.is_motion()).take(3).collect();
        let [back_in, out, to_place] = motions[..] else {
            first = first.or(Some(index));
            problems.push(format!("{object} (action {index}) was released without a drawing-out movement"));
            continue;
        };
        let out_point = out.tool_after;
        let horizontal = ((out_point.x - at.x).powi(2) + (out_point.y - at.y).powi(2)).sqrt();
        let level = (out_point.z - at.z).abs() <= SAME_POINT_M;
        let returns = back_in.tool_after.position().distance(&at.position()) <= SAME_POINT_M
            && to_place.tool_after.position().distance(&at.position()) <= SAME_POINT_M;
        if !(returns && level && (min_m..=max_m).contains(&horizontal)) {
            first = first.or(Some(index));
            problems.push(format!(
                "{object} (action {index}) was not drawn out {min_m}–{max_m} m and pushed back in at its place before release (the moves before it went {horizontal:.3} m sideways)"
            ));
        } else if let Some(other) = other_leaf_centre(task, object)
            && (out_point.x - at.x) * (at.x - other[0]) + (out_point.y - at.y) * (at.y - other[1]) <= 0.0
        {
            // Drawn out towards the other leaf is into the cavity, not out of the wall.
            first = first.or(Some(index));
            problems.push(format!(
                "{object} (action {index}) was drawn out towards the other leaf, into the cavity, not away from it"
            ));
        }
    }
    over_events(
        fits,
        "nothing was fitted in",
        format!("{fits} fit-ins, each after a drawing-out movement of {min_m}–{max_m} m"),
        &problems,
        first,
        trace,
    )
}

/// The X and Y of the middle of the targets on the other side than `object`'s, where
/// the task gives its targets sides (a vault's two leaves).
fn other_leaf_centre(task: &TaskFile, object: &str) -> Option<[f64; 2]> {
    let side = task.targets.iter().find(|t| t.object == object)?.side.as_deref()?;
    let others: Vec<&[f64; 6]> =
        task.targets.iter().filter(|t| t.side.as_deref().is_some_and(|s| s != side)).map(|t| &t.pose).collect();
    if others.is_empty() {
        return None;
    }
    let count = others.len() as f64;
    Some([others.iter().map(|p| p[0]).sum::<f64>() / count, others.iter().map(|p| p[1]).sum::<f64>() / count])
}

/// Consecutive releases go to targets of different sides.
pub fn alternating_sides(task: &TaskFile, trace: &[TraceEntry]) -> ConditionOutcome {
    let side_of = |object: &str| task.targets.iter().find(|t| t.object == object).and_then(|t| t.side.clone());
    let sides: Vec<(String, Option<String>, usize)> = trace
        .iter()
        .enumerate()
        .filter_map(|(i, e)| match &e.effect {
            Some(Effect::Released { object, .. }) => Some((object.clone(), side_of(object), i)),
            _ => None,
        })
        .collect();
    let first = sides.windows(2).find(|pair| pair[0].1 == pair[1].1).map(|pair| pair[1].2);
    let repeats: Vec<String> = sides
        .windows(2)
        .filter(|pair| pair[0].1 == pair[1].1)
        .map(|pair| {
            let side = pair[1].1.as_deref().unwrap_or("no side");
            format!("{} followed {} on the same side ({side})", pair[1].0, pair[0].0)
        })
        .collect();
    if sides.len() < 2 {
        ConditionOutcome::vacuous(format!("{} placements: too few to alternate", sides.len()))
    } else if repeats.is_empty() {
        ConditionOutcome::met(format!("{} placements alternating sides", sides.len()))
    } else {
        ConditionOutcome::violated(summarize(&repeats)).at(first, trace)
    }
}
