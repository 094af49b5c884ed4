//! The action trace: every call a program made, its outcome and its simulated timing.

use serde::Serialize;

use crate::action::{Action, ActionError};

/// What an action changed in the world, for the condition checkers.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Effect {
    Grasped { object: String },
    Released { object: String },
    Opened,
}

/// One call in the trace.
#[derive(Clone, Debug)]
pub struct TraceEntry {
    pub action: Action,
    pub outcome: Result<(), ActionError>,
    pub effect: Option<Effect>,
    /// Simulated start time, seconds.
    pub start_s: f64,
    /// Simulated duration, seconds.
    pub duration_s: f64,
}

/// The trace entry as the report shows it.
#[derive(Serialize)]
pub struct TraceRecord<'a> {
    pub index: usize,
    pub action: &'static str,
    pub arguments: serde_json::Value,
    pub outcome: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<&'a ActionError>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub effect: Option<&'a Effect>,
    pub start_s: f64,
    pub duration_s: f64,
}

impl TraceEntry {
    pub fn record(&self, index: usize) -> TraceRecord<'_> {
        TraceRecord {
            index,
            action: self.action.name(),
            arguments: self.action.arguments(),
            outcome: if self.outcome.is_ok() {
                "ok"
            } else {
                "refused"
            },
            error: self.outcome.as_ref().err(),
            effect: self.effect.as_ref(),
            start_s: self.start_s,
            duration_s: self.duration_s,
        }
    }
}
