//! Condition checkers: each reads the action trace and the final world and says
//! whether its condition holds, and why not; and the one verdict of a run built on them
//! (verdict.rs). They stand above the cell (they read what it recorded) and read the
//! task's conditions as data.

mod approach;
mod collaboration;
mod fitting;
mod flight;
mod grasping;
mod motions;
mod placement;
mod posture;
mod runs;
mod stations;
mod steps;
pub mod verdict;

use crate::action::ActionErrorKind;
use crate::cell::Cell;
use crate::cell::trace::{Effect, TraceEntry};
use crate::geometry::Pose;
use crate::sim::World;
use crate::task::{ConditionCheck, TaskFile};

/// What a checker found, from the evidence of the run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Judgement {
    Met,
    /// The run did something the condition forbids (a brick placed out of order).
    Violated,
    /// Not met because the run did not get that far (bricks never placed, no landing).
    Unfinished,
    /// Nothing to judge: the grasps, placements or motions the condition is about never
    /// happened. Not met, and not an error.
    Vacuous,
}

/// Whether a condition holds, and a sentence on why not (or what was seen).
#[derive(Clone, Debug, PartialEq)]
pub struct ConditionOutcome {
    pub judgement: Judgement,
    /// The first action at fault (its index in the trace), where there is one.
    pub evidence: Option<usize>,
    /// That action's program line.
    pub line: Option<u32>,
    pub detail: String,
}

impl ConditionOutcome {
    fn new(judgement: Judgement, detail: impl Into<String>) -> Self {
        Self { judgement, evidence: None, line: None, detail: detail.into() }
    }

    fn met(detail: impl Into<String>) -> Self {
        Self::new(Judgement::Met, detail)
    }

    /// Unmet because of something the program did.
    fn violated(detail: impl Into<String>) -> Self {
        Self::new(Judgement::Violated, detail)
    }

    /// Unmet, but only because the run did not get there.
    fn not_reached(detail: impl Into<String>) -> Self {
        Self::new(Judgement::Unfinished, detail)
    }

    /// What the condition is about never happened.
    fn vacuous(detail: impl Into<String>) -> Self {
        Self::new(Judgement::Vacuous, detail)
    }

    /// The same outcome, pointing at the action at fault, the `evidence`-th of `trace`.
    fn at(self, evidence: Option<usize>, trace: &[TraceEntry]) -> Self {
        let line = evidence.and_then(|index| trace.get(index)).and_then(|entry| entry.line);
        Self { evidence, line, ..self }
    }
}

/// Runs one checker on the finished run.
pub fn evaluate(check: &ConditionCheck, task: &TaskFile, cell: &Cell) -> ConditionOutcome {
    let (trace, world) = (cell.trace(), &cell.world);
    match check {
        ConditionCheck::PiecesAtTargets { tolerance_mm, angle_tolerance_deg } => {
            pieces_at_targets(task, trace, world, *tolerance_mm, *angle_tolerance_deg)
        }
        ConditionCheck::PiecesOrientedAsTargets { angle_tolerance_deg } => {
            pieces_at_targets(task, trace, world, f64::INFINITY, *angle_tolerance_deg)
        }
        ConditionCheck::EffectorCheckedBeforeFirstGrasp => checked_before_first_grasp(trace),
        ConditionCheck::PlacedInAssemblyOrder => placed_in_order(task, trace),
        ConditionCheck::NoRefusedActions => no_refusals(trace),
        ConditionCheck::NoCollisions => no_collisions(trace),
        ConditionCheck::SafeApproachRetreat {
            distance_m,
            tolerance_m,
            at,
            approach,
            retreat,
            below,
            fitting_m,
            up_to_z_m,
        } => {
            let rule = approach::Rule {
                distance_m: *distance_m,
                tolerance_m: *tolerance_m,
                at: *at,
                approach: *approach,
                retreat: *retreat,
                below: *below,
                fitting_m: *fitting_m,
                up_to_z_m: *up_to_z_m,
            };
            approach::safe_approach_retreat(cell, &rule)
        }
        ConditionCheck::StructureStable { max_displacement_mm, max_rotation_deg } => {
            structure_stable(cell, *max_displacement_mm, *max_rotation_deg)
        }
        ConditionCheck::ReleasedOnlyAtTargets { tolerance_mm } => {
            placement::released_only_at_targets(task, cell, *tolerance_mm)
        }
        ConditionCheck::GraspOnArrival => grasping::grasp_on_arrival(task, cell),
        ConditionCheck::DrawingOut { min_m, max_m } => fitting::drawing_out(task, cell, *min_m, *max_m),
        ConditionCheck::AlternatingSides => fitting::alternating_sides(task, trace),
        ConditionCheck::TargetYaw { tolerance_deg } => placement::target_yaw(task, cell, *tolerance_deg),
        ConditionCheck::JointGaps { gap_mm, tolerance_mm } => placement::joint_gaps(task, cell, *gap_mm, *tolerance_mm),
        ConditionCheck::TakeOffFirstLandLast { on_area } => {
            let pad = on_area.as_deref().and_then(|name| task.areas.iter().find(|area| area.name == name));
            flight::take_off_first_land_last(cell, pad)
        }
        ConditionCheck::CarryAltitude { clearance_m } => flight::carry_altitude(task, cell, *clearance_m),
        ConditionCheck::WithinPayload => flight::within_payload(cell),
        ConditionCheck::SignalBeforePlacements => collaboration::signal_before_placements(trace),
        ConditionCheck::ClearOfPersonZone => collaboration::clear_of_person_zone(trace),
        ConditionCheck::SupportedOnRelease { max_settle_mm } => {
            collaboration::supported_on_release(trace, *max_settle_mm)
        }
        ConditionCheck::ReleaseHeight { max_gap_mm } => placement::release_height(trace, *max_gap_mm),
        ConditionCheck::TiltedInsertion { plane_z_m, min_tilt_deg } => {
            motions::tilted_insertion(trace, *plane_z_m, *min_tilt_deg)
        }
        ConditionCheck::PlacementMotions { modes } => motions::placement_motions(trace, modes),
        ConditionCheck::ArmHomeBefore { actions } => posture::arm_home_before(cell, actions),
        ConditionCheck::CarryingPoseBefore { actions, ahead_m, z_m } => {
            posture::carrying_pose_before(task, cell, actions, *ahead_m, *z_m)
        }
        ConditionCheck::HandledFromAreas { grasps_at, places_at } => {
            stations::handled_from_areas(task, cell, grasps_at, places_at)
        }
        ConditionCheck::MotionSteps { after, steps, tolerance_m } => {
            steps::motion_steps(cell, *after, steps, *tolerance_m)
        }
        ConditionCheck::GraspCheckedBeforeDriving => motions::grasp_checked_before_driving(trace),
    }
}

fn pieces_at_targets(
    task: &TaskFile,
    trace: &[TraceEntry],
    world: &World,
    tolerance_mm: f64,
    angle_tolerance_deg: f64,
) -> ConditionOutcome {
    let released =
        |name: &str| trace.iter().any(|e| matches!(&e.effect, Some(Effect::Released { object, .. }) if object == name));
    let mut misses = Vec::new();
    let mut misplaced = false;
    let held = world.held().map(|piece| piece.name.clone());
    for target in &task.targets {
        let Some(piece) = world.pieces.iter().find(|p| p.name == target.object) else {
            continue;
        };
        // The robot does not put it down for the program: held at the end, it is not
        // placed (an error of a run that ran to its end).
        if held.as_deref() == Some(piece.name.as_str()) {
            misses.push(format!("{} is still held by the effector, never let go", piece.name));
            continue;
        }
        let goal = Pose::from_array(target.pose);
        let error_mm = piece.pose.position().distance(&goal.position()) * 1000.0;
        let angle_deg = piece.pose.rotation_angle_to(&goal).to_degrees();
        if error_mm > tolerance_mm || angle_deg > angle_tolerance_deg {
            misses.push(format!("{} is {error_mm:.1} mm and {angle_deg:.1}° from its target", piece.name));
            misplaced |= released(&piece.name);
        }
    }
    if misses.is_empty() {
        let within = if tolerance_mm.is_finite() { format!("{tolerance_mm} mm and ") } else { String::new() };
        ConditionOutcome::met(format!("all {} pieces within {within}{angle_tolerance_deg}°", task.targets.len()))
    } else if misplaced {
        ConditionOutcome::violated(summarize(&misses))
    } else {
        ConditionOutcome::not_reached(summarize(&misses))
    }
}

fn checked_before_first_grasp(trace: &[TraceEntry]) -> ConditionOutcome {
    let first_grasp = trace.iter().position(|e| matches!(e.effect, Some(Effect::Grasped { .. })));
    let first_open = trace.iter().position(|e| {
        e.outcome.is_ok()
            && matches!(e.action, crate::action::Action::CheckGripper | crate::action::Action::OpenGripper)
    });
    match (first_open, first_grasp) {
        (Some(open), Some(grasp)) if open < grasp => {
            ConditionOutcome::met(format!("checked at action {open}, first grasp at action {grasp}"))
        }
        (_, Some(grasp)) => {
            ConditionOutcome::violated(format!("the first grasp (action {grasp}) came before any gripper check"))
                .at(Some(grasp), trace)
        }
        (_, None) => ConditionOutcome::not_reached("no piece was ever grasped"),
    }
}

fn placed_in_order(task: &TaskFile, trace: &[TraceEntry]) -> ConditionOutcome {
    let releases: Vec<(&str, usize)> = trace
        .iter()
        .enumerate()
        .filter_map(|(i, e)| match &e.effect {
            Some(Effect::Released { object, .. }) => Some((object.as_str(), i)),
            _ => None,
        })
        .collect();
    let mut steps: Vec<(i64, &str)> = task.targets.iter().map(|t| (t.order, t.object.as_str())).collect();
    steps.sort_by_key(|(order, _)| *order);
    let order_of = |name: &str| steps.iter().find(|(_, object)| *object == name).map(|(order, _)| *order);
    let mut last = i64::MIN;
    for (object, index) in &releases {
        let Some(order) = order_of(object) else {
            continue;
        };
        if order < last {
            return ConditionOutcome::violated(format!("{object} (step {order}) was placed after step {last}"))
                .at(Some(*index), trace);
        }
        last = order;
    }
    if releases.is_empty() {
        return ConditionOutcome::vacuous("nothing was placed");
    }
    ConditionOutcome::met(format!("{} placements in assembly order", releases.len()))
}

fn no_refusals(trace: &[TraceEntry]) -> ConditionOutcome {
    let refused: Vec<String> = trace
        .iter()
        .enumerate()
        .filter_map(|(i, e)| e.outcome.as_ref().err().map(|error| format!("action {i} {}: {error}", e.action.name())))
        .collect();
    if trace.is_empty() {
        ConditionOutcome::vacuous("the program asked the robot for nothing")
    } else if refused.is_empty() {
        ConditionOutcome::met("no action was refused")
    } else {
        ConditionOutcome::violated(refused.join("; "))
    }
}

fn no_collisions(trace: &[TraceEntry]) -> ConditionOutcome {
    let collisions: Vec<String> = trace
        .iter()
        .enumerate()
        .filter_map(|(i, e)| match &e.outcome {
            Err(error) if error.kind == ActionErrorKind::Collision => {
                Some(format!("action {i} {}: {}", e.action.name(), error.message))
            }
            _ => None,
        })
        .collect();
    if collisions.is_empty() && !trace.iter().any(TraceEntry::asks_to_move) {
        ConditionOutcome::vacuous("the robot was never asked to move")
    } else if collisions.is_empty() {
        ConditionOutcome::met("no motion would have collided")
    } else {
        ConditionOutcome::violated(collisions.join("; "))
    }
}

/// The grasps and releases of the trace, with their trace index and tool pose.
/// Where the tool went in `motion`: its two ends and, for a motion that is not one
/// straight line (a joint move, a Cartesian path of several segments), the tool at every
/// configuration the policy swept. A check of a convex region (a tube, a ball) needs no
/// more: a straight line between two points inside stays inside.
fn tool_points<'a>(cell: &'a Cell, motion: &'a TraceEntry) -> impl Iterator<Item = crate::geometry::Vec3> + 'a {
    let swept: &[crate::robot::Configuration] = if motion.is_one_straight_line() { &[] } else { &motion.path };
    [motion.tool_before, motion.tool_after]
        .into_iter()
        .map(|pose| pose.position().to_vec())
        .chain(swept.iter().map(|config| cell.robot.tool_pose_at(config).position().to_vec()))
}

fn handling_events(trace: &[TraceEntry]) -> impl Iterator<Item = (usize, &'static str, &str, Pose)> {
    trace.iter().enumerate().filter_map(|(i, e)| match &e.effect {
        Some(Effect::Grasped { object }) => Some((i, "grasp", object.as_str(), e.tool_after)),
        Some(Effect::Released { object, .. }) => Some((i, "release", object.as_str(), e.tool_after)),
        _ => None,
    })
}

/// The verdict of a checker that looked at `seen` events of its kind: vacuous where there
/// were none (`none` says so), met where none had a problem (`met` says what was seen),
/// else violated, pointing at the first action at fault.
fn over_events(
    seen: usize,
    none: &str,
    met: String,
    problems: &[String],
    first: Option<usize>,
    trace: &[TraceEntry],
) -> ConditionOutcome {
    if seen == 0 {
        ConditionOutcome::vacuous(none)
    } else if problems.is_empty() {
        ConditionOutcome::met(met)
    } else {
        ConditionOutcome::violated(summarize(problems)).at(first, trace)
    }
}

/// The first few problems of a list, and how many more there are.
fn summarize(problems: &[String]) -> String {
    const SHOWN: usize = 3;
    let mut text = problems.iter().take(SHOWN).cloned().collect::<Vec<_>>().join("; ");
    if problems.len() > SHOWN {
        text.push_str(&format!("; and {} more", problems.len() - SHOWN));
    }
    text
}

fn structure_stable(cell: &Cell, max_displacement_mm: f64, max_rotation_deg: f64) -> ConditionOutcome {
    let Some(drift) = cell.drift() else {
        return ConditionOutcome::not_reached("the stability run did not happen");
    };
    let built =
        cell.trace().iter().any(|e| matches!(e.effect, Some(Effect::Released { .. }) | Some(Effect::Signalled { .. })));
    if !built {
        return ConditionOutcome::vacuous("nothing was built");
    }
    let moved: Vec<String> = drift
        .iter()
        .filter(|d| d.displacement_mm > max_displacement_mm || d.rotation_deg > max_rotation_deg)
        .map(|d| format!("{} moved {:.1} mm and turned {:.1}°", d.object, d.displacement_mm, d.rotation_deg))
        .collect();
    if moved.is_empty() {
        ConditionOutcome::met(format!(
            "nothing moved more than {max_displacement_mm} mm or {max_rotation_deg}° in {} s of physics after the last action",
            crate::cell::STABILITY_RUN_S
        ))
    } else {
        ConditionOutcome::violated(format!("the structure moved when physics ran on: {}", moved.join("; ")))
    }
}
