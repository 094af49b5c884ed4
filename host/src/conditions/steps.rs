//! Motion steps a task states: the motions right after each grasp, or right before each
//! release, end where the task says (an offset from the grasp or release point, or a
//! height), along one straight line where it says so, and tilted or level as it says.
//! Task 7's "lift it 0.02 m off the rails and pull it 0.5 m along -Y, then lower it to
//! 0.9 m", task 9's "a free move to 0.05 m in front of the place and 0.1 m below it".

use super::runs::{Run, runs};
use super::{ConditionOutcome, handling_events, over_events};
use crate::cell::Cell;
use crate::cell::trace::{Effect, TraceEntry};
use crate::geometry::Pose;
use crate::task::{HandlingEvents, MotionStep};

/// How far from its stated tilt a motion may end and count as level or tilted, degrees.
const LEVEL_TOLERANCE_DEG: f64 = 2.0;

/// Every grasp (`after` = grasps) is followed by motions that make `steps` in order, or
/// every release (`after` = places) is preceded by motions that make them, the last
/// ending at the release.
pub(super) fn motion_steps(
    cell: &Cell,
    after: HandlingEvents,
    steps: &[MotionStep],
    tolerance_m: f64,
) -> ConditionOutcome {
    let trace = cell.trace();
    let (mut seen, mut problems, mut first) = (0, Vec::new(), None);
    for (index, what, object, at) in handling_events(trace).filter(|(_, what, ..)| after.includes(what)) {
        seen += 1;
        let motions = motions_beside(trace, index, what == "grasp", steps.len());
        if motions.len() < steps.len() {
            first = first.or(Some(index));
            problems.push(format!(
                "the {what} of {object} (action {index}) had {} of its {} motions",
                motions.len(),
                steps.len()
            ));
            continue;
        }
        for (number, (run, step)) in motions.iter().zip(steps).enumerate() {
            let motion = run.last;
            if let Some(problem) = step_problem(trace, run, step, &at, tolerance_m) {
                first = first.or(Some(motion));
                problems.push(format!(
                    "the {what} of {object} (action {index}): step {} (action {motion}) {problem}",
                    number + 1
                ));
                break;
            }
        }
    }
    let met = format!("{seen} handlings, each with its {} stated motions", steps.len());
    over_events(seen, "nothing was handled", met, &problems, first, trace)
}

/// The `count` motions after the grasp at `event`, or before the release there, in
/// the order they were made (a run of motions that continue one another counts as one:
/// runs.rs); none past another grasp or release.
fn motions_beside(trace: &[TraceEntry], event: usize, after: bool, count: usize) -> Vec<Run> {
    let handled = |i: &usize| matches!(trace[*i].effect, Some(Effect::Grasped { .. } | Effect::Released { .. }));
    let mut motions: Vec<usize> = if after {
        (event + 1..trace.len()).take_while(|i| !handled(i)).filter(|&i| trace[i].is_motion()).collect()
    } else {
        (0..event).rev().take_while(|i| !handled(i)).filter(|&i| trace[i].is_motion()).collect()
    };
    if !after {
        motions.reverse();
    }
    let runs = runs(trace, &motions);
    if after { runs.into_iter().take(count).collect() } else { runs[runs.len().saturating_sub(count)..].to_vec() }
}

/// What is wrong with `motion` as `step`, measured from the handling pose `at`.
fn step_problem(trace: &[TraceEntry], run: &Run, step: &MotionStep, at: &Pose, tolerance_m: f64) -> Option<String> {
    let end = run.end(trace);
    let [dx, dy, dz] = step.end_offset_m;
    let want = [at.x + dx, at.y + dy, step.end_z_m.unwrap_or(at.z + dz)];
    let got = [end.x, end.y, end.z];
    let off = want.iter().zip(&got).map(|(w, g)| (w - g).powi(2)).sum::<f64>().sqrt();
    if off > tolerance_m {
        return Some(format!(
            "ended at [{:.3}, {:.3}, {:.3}], {off:.3} m from where the task says, [{:.3}, {:.3}, {:.3}]",
            got[0], got[1], got[2], want[0], want[1], want[2]
        ));
    }
    if step.straight && !run.is_one_straight_line(trace) {
        return Some("was not one straight line".into());
    }
    let tilt = end.rotation_angle_to(at).to_degrees();
    if step.level && tilt > LEVEL_TOLERANCE_DEG {
        return Some(format!("ended tilted by {tilt:.1}°, not level"));
    }
    match step.min_tilt_deg {
        Some(min) if tilt < min => Some(format!("ended tilted by {tilt:.1}°, under {min}°")),
        _ => None,
    }
}
