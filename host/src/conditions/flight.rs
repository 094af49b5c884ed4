//! Checkers of the UAV's flight rules: take off first and land last, carry pieces
//! above the structure, and stay within the payload.

use super::{ConditionOutcome, over_events};
use crate::action::{Action, ActionErrorKind};
use crate::cell::Cell;
use crate::cell::trace::{Effect, TraceEntry};
use crate::geometry::{Pose, Vec3};
use crate::task::{Area, TaskFile};

/// How far from the pick or the place, horizontally, a flight still counts as the vertical
/// climb from the one or descent onto the other, metres.
const VERTICAL_ONLY_M: f64 = 0.01;

/// The robot's first motion is a take-off and its last a landing, on `pad` if given.
pub fn take_off_first_land_last(cell: &Cell, pad: Option<&Area>) -> ConditionOutcome {
    let trace = cell.trace();
    let first_index = trace.iter().position(TraceEntry::is_motion);
    let last_index = trace.iter().rposition(TraceEntry::is_motion);
    let (first, last) = (first_index.map(|i| &trace[i]), last_index.map(|i| &trace[i]));
    match first {
        None => ConditionOutcome::not_reached("the UAV never moved"),
        Some(first) if first.action != Action::TakeOff => {
            ConditionOutcome::violated(format!("the first motion was {}(), not take_off()", first.action.name()))
                .at(first_index, trace)
        }
        Some(_) => match last {
            Some(last) if last.action == Action::Land && !cell.robot.airborne => match pad {
                Some(pad) if !on_footprint(pad, cell.robot.base) => ConditionOutcome::violated(format!(
                    "landed at [{:.3}, {:.3}], off {} ({} × {} m around [{}, {}])",
                    cell.robot.base.x,
                    cell.robot.base.y,
                    pad.name,
                    pad.size[0],
                    pad.size[1],
                    pad.center[0],
                    pad.center[1]
                ))
                .at(last_index, trace),
                Some(pad) => ConditionOutcome::met(format!(
                    "took off before its first flight and landed on {} after the last",
                    pad.name
                )),
                None => ConditionOutcome::met("took off before its first flight and landed after the last"),
            },
            // Unmet, but a run that stopped early did not get to its landing: counted
            // only for a run that ended.
            Some(last) => {
                let ended = if cell.robot.airborne { "still in the air" } else { "on the ground" };
                ConditionOutcome::not_reached(format!(
                    "the last motion was {}(), not land(); the run ended with the UAV {ended}",
                    last.action.name()
                ))
                .at(last_index, trace)
            }
            None => ConditionOutcome::not_reached("the UAV never moved"),
        },
    }
}

/// Whether the point's X and Y lie on the area's footprint.
fn on_footprint(area: &Area, point: Vec3) -> bool {
    (point.x - area.center[0]).abs() <= area.size[0] / 2.0 && (point.y - area.center[1]).abs() <= area.size[1] / 2.0
}

/// Every flight that carries a piece sideways keeps the piece's underside at least
/// `clearance_m` above the top of the finished structure.
pub fn carry_altitude(task: &TaskFile, cell: &Cell, clearance_m: f64) -> ConditionOutcome {
    let structure_top = task
        .targets
        .iter()
        .filter_map(|t| {
            let piece = cell.world.pieces.iter().find(|p| p.name == t.object)?;
            Some(Pose::from_array(t.pose).z + piece.size[2] / 2.0)
        })
        .fold(f64::NEG_INFINITY, f64::max);
    let floor = structure_top + clearance_m;
    // The piece held, and the tool's X and Y where it was taken and where it is let go:
    // only straight up from the one and straight down onto the other may be low.
    let mut holding: Option<(String, [f64; 2], Option<[f64; 2]>)> = None;
    let trace = cell.trace();
    let (mut problems, mut first, mut flights) = (Vec::new(), None, 0);
    for (index, entry) in trace.iter().enumerate() {
        match &entry.effect {
            Some(Effect::Grasped { object }) => {
                let taken = [entry.tool_after.x, entry.tool_after.y];
                let let_go = trace[index + 1..]
                    .iter()
                    .find(|later| matches!(later.effect, Some(Effect::Released { .. })))
                    .map(|later| [later.tool_after.x, later.tool_after.y]);
                holding = Some((object.clone(), taken, let_go));
            }
            Some(Effect::Released { .. }) => holding = None,
            _ => {}
        }
        let Some((object, taken, let_go)) = &holding else { continue };
        if !(entry.outcome.is_ok() && matches!(entry.action, Action::FlyTo(_))) {
            continue;
        }
        let (from, to) = (entry.tool_before, entry.tool_after);
        // However short each hop, a flight is vertical only above the pick or the place.
        let above = |point: &[f64; 2]| {
            (from.x - point[0]).hypot(from.y - point[1]) <= VERTICAL_ONLY_M
                && (to.x - point[0]).hypot(to.y - point[1]) <= VERTICAL_ONLY_M
        };
        if above(taken) || let_go.as_ref().is_some_and(above) {
            continue;
        }
        flights += 1;
        let Some(piece) = cell.world.pieces.iter().find(|p| &p.name == object) else { continue };
        // The tool holds the piece at its grasp point; the underside is below that.
        let depth = piece.grasp_offset().z + piece.size[2] / 2.0;
        let lowest = from.z.min(to.z) - depth;
        if lowest < floor - 1e-6 {
            first = first.or(Some(index));
            problems.push(format!(
                "action {index} flew {object} across with its underside at {lowest:.3} m, below {floor:.3} m (the structure's top {structure_top:.3} m + {clearance_m} m)"
            ));
        }
    }
    over_events(
        flights,
        "nothing was carried across",
        format!("{flights} carrying flights, each above {floor:.3} m"),
        &problems,
        first,
        trace,
    )
}

/// No grasp was refused for exceeding the payload.
pub fn within_payload(cell: &Cell) -> ConditionOutcome {
    let trace = cell.trace();
    let refused = trace.iter().position(|e| {
        matches!(e.action, Action::CloseGripper | Action::TurnOnSuctionPump)
            && e.outcome.as_ref().is_err_and(|error| error.kind == ActionErrorKind::LimitExceeded)
    });
    match refused {
        Some(index) => ConditionOutcome::violated(
            trace[index].outcome.as_ref().err().map_or_else(String::new, |error| error.message.clone()),
        )
        .at(Some(index), trace),
        None if !cell.trace().iter().any(|e| matches!(e.action, Action::CloseGripper | Action::TurnOnSuctionPump)) => {
            ConditionOutcome::vacuous("nothing was lifted")
        }
        None => ConditionOutcome::met(format!("every lift within the {} kg payload", cell.robot.payload_limit_kg())),
    }
}
