//! Checkers of how pieces are fitted in: the drawing-out movement and the alternation of
//! sides.

use super::{ConditionOutcome, handling_events, over_events, summarize, tool_points};
use crate::cell::Cell;
use crate::cell::trace::{Effect, TraceEntry};
use crate::geometry::Vec3;
use crate::task::TaskFile;

/// Distance below which two tool positions count as the same point, metres.
const SAME_POINT_M: f64 = 0.002;
/// How far above or below the place, and how far aside, a motion may go and still be
/// one at the place (a fit-in's), metres.
const AT_PLACE_HEIGHT_M: f64 = 0.01;
const AT_PLACE_M: f64 = 0.5;
/// How far from straight away from the other leaf a drawing-out may point, degrees.
const AWAY_TOLERANCE_DEG: f64 = 30.0;

/// Before each release: the tool arrives at the place, is drawn out `min_m`..`max_m`
/// horizontally, straight away from the other leaf where the targets have sides, and
/// pushed back in. Judged on where the tool went, not on how the motions were cut: the
/// motions at the place before the release (those that stay near its height) are followed through every configuration they swept, so a drawing-out
/// made as one Cartesian path out and back counts as one made of two moves.
pub fn drawing_out(task: &TaskFile, cell: &Cell, min_m: f64, max_m: f64) -> ConditionOutcome {
    let trace = cell.trace();
    let mut problems = Vec::new();
    let mut first = None;
    let mut fits = 0;
    for (index, what, object, at) in handling_events(trace) {
        if what != "release" {
            continue;
        }
        fits += 1;
        let place = at.position().to_vec();
        // Motions at the place keep near its height; the arrival comes from above.
        let near =
            |p: &Vec3| (p.z - place.z).abs() <= AT_PLACE_HEIGHT_M && (*p - place).truncate().length() <= AT_PLACE_M;
        // The motions near the place, nearest the release first, and the one before them;
        // of them, those after the tool first stood at the place are the drawing-out (a
        // waypoint just above the place on the way down is part of the approach).
        let mut motions = trace[..index].iter().rev().filter(|e| e.is_motion());
        let mut walked: Vec<&TraceEntry> = Vec::new();
        for motion in motions.by_ref() {
            walked.push(motion);
            if !tool_points(cell, motion).all(|p| near(&p)) {
                break;
            }
        }
        let at_place = |e: &&TraceEntry| e.tool_after.position().to_vec().distance(place) <= SAME_POINT_M;
        let arrival = (1..walked.len()).rev().find(|&k| at_place(&walked[k]));
        let fitting: &[&TraceEntry] = arrival.map_or(&[], |k| &walked[..k]);
        let points: Vec<Vec3> = fitting.iter().flat_map(|e| tool_points(cell, e)).collect();
        let out = points.iter().copied().max_by(|a, b| a.distance(place).total_cmp(&b.distance(place)));
        let Some(out) = out else {
            first = first.or(Some(index));
            problems
                .push(format!("{object} (action {index}) was released without a drawing-out movement at its place"));
            continue;
        };
        // "Straight away and back": each of its motions straight, not a joint move.
        if let Some(joint) = fitting.iter().find(|e| !e.is_straight()) {
            first = first.or(Some(index));
            problems.push(format!(
                "{object} (action {index}) was drawn out by a joint move ({}), not straight",
                joint.action.name()
            ));
            continue;
        }
        let sideways = (out - place).truncate();
        let level = points.iter().all(|p| (p.z - place.z).abs() <= SAME_POINT_M);
        if !(level && (min_m..=max_m).contains(&sideways.length())) {
            first = first.or(Some(index));
            problems.push(format!(
                "{object} (action {index}) was not drawn out {min_m}–{max_m} m level and pushed back in at its place before release (it went {:.3} m sideways{})",
                sideways.length(),
                if level { "" } else { ", not level" }
            ));
        } else if let Some((own, other)) = leaf_centres(task, object) {
            let away = crate::geometry::Vec2::new(own[0] - other[0], own[1] - other[1]);
            let angle = sideways.angle_to(away).abs().to_degrees();
            if angle > AWAY_TOLERANCE_DEG {
                first = first.or(Some(index));
                let towards = if angle > 90.0 + AWAY_TOLERANCE_DEG {
                    "towards the other leaf, into the cavity"
                } else {
                    "aside, not straight away from the other leaf"
                };
                problems.push(format!(
                    "{object} (action {index}) was drawn out {towards} ({angle:.0}° from straight away from it)"
                ));
            }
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

/// The X and Y of the middle of the targets on `object`'s own side and of those on the
/// other side, where the task gives its targets sides (a vault's two leaves): from the
/// other to its own is straight away from the other leaf.
fn leaf_centres(task: &TaskFile, object: &str) -> Option<([f64; 2], [f64; 2])> {
    let side = task.targets.iter().find(|t| t.object == object)?.side.as_deref()?;
    let centre = |same: bool| {
        let poses: Vec<&[f64; 6]> = task
            .targets
            .iter()
            .filter(|t| t.side.as_deref().is_some_and(|s| (s == side) == same))
            .map(|t| &t.pose)
            .collect();
        let count = poses.len() as f64;
        (count > 0.0)
            .then(|| [poses.iter().map(|p| p[0]).sum::<f64>() / count, poses.iter().map(|p| p[1]).sum::<f64>() / count])
    };
    Some((centre(true)?, centre(false)?))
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
