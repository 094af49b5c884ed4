//! Turning an exception that escaped the script into the WIT `failure` record.

use monty_types::{ExcType, MontyException};

use crate::lines;
use crate::mortar::robot::script::{Failure, FailureKind};

/// Builds the failure for an uncaught exception. `raised_by_action` tells whether the
/// exception is the one a refused robot action raised (then the report counts it as
/// that action's error rather than as a generic runtime error).
pub fn from_exception(exception: &MontyException, raised_by_action: bool) -> Failure {
    let kind = if exception.exc_type() == ExcType::SyntaxError {
        FailureKind::Syntax
    } else if raised_by_action {
        FailureKind::Action
    } else {
        FailureKind::Runtime
    };
    Failure {
        kind,
        message: explain(exception),
        line: innermost_line(exception),
        traceback: readable_traceback(&exception.to_string()),
        action_error: None,
    }
}

/// The traceback as the program's author wrote the code: the line markers taken out,
/// and the caret line under a marked line dropped (its columns no longer fit).
fn readable_traceback(traceback: &str) -> String {
    let mut out = Vec::new();
    let mut skip_carets = false;
    for line in traceback.lines() {
        let is_carets = !line.trim().is_empty() && line.trim().chars().all(|c| c == '^' || c == '~');
        if skip_carets && is_carets {
            skip_carets = false;
            continue;
        }
        let restored = lines::restore(line);
        skip_carets = restored != line;
        out.push(restored);
    }
    out.join("\n")
}

/// The line of the innermost frame that has one.
fn innermost_line(exception: &MontyException) -> Option<u32> {
    exception.traceback().iter().rev().map(|frame| frame.start.line).find(|line| *line > 0)
}

/// The exception's summary, with a note where wasm32's limits explain it: a size
/// that does not fit a 32-bit index is beyond what the sandbox's memory can hold.
fn explain(exception: &MontyException) -> String {
    let summary = exception.summary();
    let oversized = exception.exc_type() == ExcType::OverflowError
        && exception.message().is_some_and(|m| m.contains("index-sized integer"));
    if oversized { format!("{summary} (the size asked for is beyond the sandbox's memory)") } else { summary }
}
