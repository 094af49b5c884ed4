//! Condition checkers: each reads the action trace and the final world and says
//! whether its condition holds, and why not.

use serde::Deserialize;

use crate::cell::trace::{Effect, TraceEntry};
use crate::geometry::Pose;
use crate::sim::World;
use crate::task::TaskFile;

/// The checker a condition uses, with its parameters.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ConditionCheck {
    /// Every piece of the target structure ends at its target pose.
    PiecesAtTargets {
        #[serde(default = "default_position_tolerance_mm")]
        tolerance_mm: f64,
        #[serde(default = "default_angle_tolerance_deg")]
        angle_tolerance_deg: f64,
    },
    /// The gripper is checked or opened before the first grasp.
    EffectorCheckedBeforeFirstGrasp,
    /// Pieces are released in the order of their assembly steps.
    PlacedInAssemblyOrder,
    /// The robot refused no action (no collision, limit or reach error).
    NoRefusedActions,
}

fn default_position_tolerance_mm() -> f64 {
    5.0
}

fn default_angle_tolerance_deg() -> f64 {
    2.0
}

/// Whether a condition holds, and a sentence on why not (or what was seen).
#[derive(Clone, Debug, PartialEq)]
pub struct ConditionOutcome {
    pub met: bool,
    pub detail: String,
}

impl ConditionOutcome {
    fn met(detail: impl Into<String>) -> Self {
        Self {
            met: true,
            detail: detail.into(),
        }
    }

    fn failed(detail: impl Into<String>) -> Self {
        Self {
            met: false,
            detail: detail.into(),
        }
    }
}

/// Runs one checker.
pub fn evaluate(
    check: &ConditionCheck,
    task: &TaskFile,
    trace: &[TraceEntry],
    world: &World,
) -> ConditionOutcome {
    match check {
        ConditionCheck::PiecesAtTargets {
            tolerance_mm,
            angle_tolerance_deg,
        } => pieces_at_targets(task, world, *tolerance_mm, *angle_tolerance_deg),
        ConditionCheck::EffectorCheckedBeforeFirstGrasp => checked_before_first_grasp(trace),
        ConditionCheck::PlacedInAssemblyOrder => placed_in_order(task, trace),
        ConditionCheck::NoRefusedActions => no_refusals(trace),
    }
}

fn pieces_at_targets(
    task: &TaskFile,
    world: &World,
    tolerance_mm: f64,
    angle_tolerance_deg: f64,
) -> ConditionOutcome {
    let mut misses = Vec::new();
    for target in &task.targets {
        let Some(piece) = world.pieces.iter().find(|p| p.name == target.object) else {
            continue;
        };
        let goal = Pose::from_array(target.pose);
        let error_mm = piece.pose.position().distance(&goal.position()) * 1000.0;
        let angle_deg = piece.pose.max_angle_difference(&goal).to_degrees();
        if error_mm > tolerance_mm || angle_deg > angle_tolerance_deg {
            misses.push(format!(
                "{} is {error_mm:.1} mm and {angle_deg:.1}° from its target",
                piece.name
            ));
        }
    }
    if misses.is_empty() {
        ConditionOutcome::met(format!(
            "all {} pieces within {tolerance_mm} mm and {angle_tolerance_deg}°",
            task.targets.len()
        ))
    } else {
        ConditionOutcome::failed(misses.join("; "))
    }
}

fn checked_before_first_grasp(trace: &[TraceEntry]) -> ConditionOutcome {
    let first_grasp = trace
        .iter()
        .position(|e| matches!(e.effect, Some(Effect::Grasped { .. })));
    let first_open = trace.iter().position(|e| {
        e.outcome.is_ok()
            && matches!(
                e.action,
                crate::action::Action::CheckGripper | crate::action::Action::OpenGripper
            )
    });
    match (first_open, first_grasp) {
        (Some(open), Some(grasp)) if open < grasp => ConditionOutcome::met(format!(
            "checked at action {open}, first grasp at action {grasp}"
        )),
        (_, Some(grasp)) => ConditionOutcome::failed(format!(
            "the first grasp (action {grasp}) came before any gripper check"
        )),
        (_, None) => ConditionOutcome::failed("no piece was ever grasped"),
    }
}

fn placed_in_order(task: &TaskFile, trace: &[TraceEntry]) -> ConditionOutcome {
    let releases: Vec<&str> = trace
        .iter()
        .filter_map(|e| match &e.effect {
            Some(Effect::Released { object }) => Some(object.as_str()),
            _ => None,
        })
        .collect();
    let mut steps: Vec<(i64, &str)> = task
        .targets
        .iter()
        .map(|t| (t.order, t.object.as_str()))
        .collect();
    steps.sort_by_key(|(order, _)| *order);
    let order_of = |name: &str| {
        steps
            .iter()
            .find(|(_, object)| *object == name)
            .map(|(order, _)| *order)
    };
    let mut last = i64::MIN;
    for object in &releases {
        let Some(order) = order_of(object) else {
            continue;
        };
        if order < last {
            return ConditionOutcome::failed(format!(
                "{object} (step {order}) was placed after step {last}"
            ));
        }
        last = order;
    }
    ConditionOutcome::met(format!("{} placements in assembly order", releases.len()))
}

fn no_refusals(trace: &[TraceEntry]) -> ConditionOutcome {
    let refused: Vec<String> = trace
        .iter()
        .enumerate()
        .filter_map(|(i, e)| {
            e.outcome
                .as_ref()
                .err()
                .map(|error| format!("action {i} {}: {error}", e.action.name()))
        })
        .collect();
    if refused.is_empty() {
        ConditionOutcome::met("no action was refused")
    } else {
        ConditionOutcome::failed(refused.join("; "))
    }
}
