//! Checkers of human–robot collaboration: the robot waits for the person's signal
//! before each of its placements, stays out of their zone while they work, and holds
//! each piece until it is supported.

use super::{ConditionOutcome, summarize};
use crate::action::{Action, ActionErrorKind};
use crate::cell::trace::{Effect, TraceEntry};

/// Every release by the robot follows a signal received since its previous release.
pub fn signal_before_placements(trace: &[TraceEntry]) -> ConditionOutcome {
    let mut signalled = false;
    let (mut problems, mut first, mut placements) = (Vec::new(), None, 0);
    for (index, entry) in trace.iter().enumerate() {
        match &entry.effect {
            Some(Effect::Signalled { .. }) => signalled = true,
            Some(Effect::Released { object, .. }) => {
                placements += 1;
                if !signalled {
                    first = first.or(Some(index));
                    problems
                        .push(format!("{object} was placed (action {index}) without waiting for the person's signal"));
                }
                signalled = false;
            }
            _ => {}
        }
    }
    match (problems.is_empty(), placements) {
        (true, 0) => ConditionOutcome::not_reached("the robot placed nothing"),
        (true, _) => ConditionOutcome::met(format!("each of {placements} placements came after a signal")),
        (false, _) => ConditionOutcome::violated(summarize(&problems)).at(first, trace),
    }
}

/// No hand-over to the person was refused because the robot was in their zone.
pub fn clear_of_person_zone(trace: &[TraceEntry]) -> ConditionOutcome {
    let refused = trace.iter().enumerate().find(|(_, e)| {
        e.action == Action::WaitForSignal
            && e.outcome.as_ref().is_err_and(|error| error.kind == ActionErrorKind::Collision)
    });
    match refused {
        Some((index, entry)) => ConditionOutcome::violated(format!(
            "action {index}: {}",
            entry.outcome.as_ref().err().map_or_else(String::new, |error| error.message.clone())
        ))
        .at(Some(index), trace),
        None if !trace.iter().any(|e| e.action == Action::WaitForSignal) => {
            ConditionOutcome::vacuous("the person never worked: no signal was waited for")
        }
        None => ConditionOutcome::met("the robot was out of the person's zone whenever they worked"),
    }
}

/// Every piece the robot let go stayed where it was let go (within `max_settle_mm`):
/// it was held until something supported it.
pub fn supported_on_release(trace: &[TraceEntry], max_settle_mm: f64) -> ConditionOutcome {
    super::placement::moved_after_release(trace, max_settle_mm, "it was not supported")
        .unwrap_or_else(|| ConditionOutcome::not_reached("the robot let go of nothing"))
}
