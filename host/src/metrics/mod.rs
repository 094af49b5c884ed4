//! The report: executability, conditions and recall, errors by type, the trace, the
//! working time and what the run used. Built from the sandbox's outcome and the cell.

pub mod host_memory;
pub mod performance;
pub mod pieces;

use serde::Serialize;

use crate::action::ActionError;
use crate::cell::trace::TraceRecord;
use crate::cell::{Cell, Start};
use crate::conditions::evaluate;
use crate::conditions::verdict::{self, Status};
use crate::sandbox::SkillUsage;
use crate::sandbox::interpreters::PythonRun;
use crate::sandbox::{Ended, FailureKind, Limits, SandboxTiming, ScriptFailure, TrapReport};
use crate::task::{ConditionCategory, Task};

/// The four error types of the paper.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ErrorCategory {
    Syntax,
    Runtime,
    WrongAction,
    WrongParameter,
}

/// One error the program made.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ErrorReport {
    pub category: ErrorCategory,
    pub message: String,
    pub line: Option<u32>,
}

/// One task condition and whether the run met it.
#[derive(Clone, Debug, Serialize)]
pub struct ConditionReport {
    pub id: String,
    pub description: String,
    pub category: ConditionCategory,
    /// `met`, `unmet` or `not_reached` (the verdict's, see conditions/verdict.rs).
    pub status: Status,
    /// Whether `status` is `met`.
    pub met: bool,
    pub detail: String,
    /// The action at fault (its index in the trace), where there is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub evidence: Option<usize>,
    /// Whether a failure repeats refusals already counted as errors.
    #[serde(skip)]
    mirrors_refusals: bool,
    /// The program line of the first action at fault.
    #[serde(skip)]
    line: Option<u32>,
}

/// How the program ended.
#[derive(Clone, Debug, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum Termination {
    Completed,
    Failed(ScriptFailure),
    Trapped(TrapReport),
}

/// Wall-clock timings, kept apart: the only part that may differ between two runs.
#[derive(Clone, Debug, Serialize)]
pub struct Timing {
    #[serde(flatten)]
    pub sandbox: SandboxTiming,
    pub total_ms: f64,
    /// The host process's peak resident memory so far, MiB (where the system says).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_memory_mib: Option<f64>,
    /// For a Rust program: built now, or taken from the sealed cache.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rust_build: Option<crate::rust_build::BuildSource>,
}

/// The full report of one run.
#[derive(Serialize)]
pub struct Report<'a> {
    pub mortar_version: &'static str,
    pub task: &'a str,
    pub program: String,
    /// For a Python program: `interpreter` (monty or cpython), and why not Monty
    /// (`interpreter_fallback`) where `auto` chose CPython.
    #[serde(flatten)]
    pub python: Option<&'a PythonRun>,
    pub robot: &'a str,
    pub executable: bool,
    /// The verdict: the program ran to its end, made no error and met every condition.
    pub met: bool,
    pub condition_recall: f64,
    pub conditions: Vec<ConditionReport>,
    pub errors: Vec<ErrorReport>,
    /// Errors past [`MAX_REPORTED_ERRORS`], counted, not listed (the one that ended the
    /// run is always listed).
    #[serde(skip_serializing_if = "is_zero")]
    pub errors_dropped: usize,
    /// The same, by category.
    #[serde(skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub errors_dropped_by_category: std::collections::BTreeMap<ErrorCategory, usize>,
    pub termination: Termination,
    pub trace: Vec<TraceRecord<'a>>,
    pub working_time_s: f64,
    pub energy_j: f64,
    pub construction_efficiency: f64,
    pub position_error_mm: Option<performance::PositionError>,
    /// Every piece where the run left it, settled.
    pub pieces: Vec<pieces::PieceReport>,
    /// The robot and the pieces at the start, for the replay.
    #[serde(skip)]
    pub start: &'a Start,
    #[serde(flatten)]
    pub usage: Usage<'a>,
    pub timing: Timing,
}

/// What the run used and was allowed, and what it printed.
#[derive(Serialize)]
pub struct Usage<'a> {
    pub fuel_consumed: u64,
    pub host_calls: u64,
    /// Units of host work the run caused (see `limits.host_work`).
    pub host_work: u64,
    pub limits: &'a Limits,
    pub output: &'a str,
    pub output_dropped_bytes: u64,
    /// What each skill used (absent from the report when the run loaded none).
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    pub skills: &'a [SkillUsage],
}

impl Report<'_> {
    /// Whether the task is met: the verdict's `met`.
    pub fn task_met(&self) -> bool {
        self.met
    }
}

/// Everything a report is built from.
pub struct RunFacts<'a> {
    pub task: &'a Task,
    pub program: String,
    pub python: Option<&'a PythonRun>,
    pub cell: &'a Cell,
    pub ended: &'a Ended,
    pub usage: Usage<'a>,
    pub timing: Timing,
}

/// Evaluates the conditions and classifies the errors.
pub fn build_report<'a>(facts: RunFacts<'a>) -> Report<'a> {
    let RunFacts { task, cell, ended, .. } = facts;
    let executable = matches!(ended, Ended::Completed);
    let conditions: Vec<ConditionReport> = task
        .file
        .conditions
        .iter()
        .map(|condition| {
            let outcome = evaluate(&condition.check, &task.file, cell);
            let status = Status::of(outcome.judgement, executable);
            ConditionReport {
                id: condition.id.clone(),
                description: condition.description.clone(),
                category: condition.category,
                status,
                met: status == Status::Met,
                detail: outcome.detail,
                evidence: outcome.evidence,
                mirrors_refusals: condition.check.mirrors_refusals(),
                line: outcome.line,
            }
        })
        .collect();
    let statuses: Vec<Status> = conditions.iter().map(|c| c.status).collect();
    let condition_recall = verdict::recall(&statuses);
    let (errors, ending) = classify_errors(cell, ended, &conditions);
    let met = verdict::task_met(executable, &statuses, errors.len());
    let (errors, errors_dropped_by_category) = capped(errors, ending);
    let errors_dropped = errors_dropped_by_category.values().sum();
    let termination = match ended {
        Ended::Completed => Termination::Completed,
        Ended::ScriptFailed(failure) => Termination::Failed(failure.clone()),
        Ended::Trapped(trap) => Termination::Trapped(trap.clone()),
    };
    Report {
        mortar_version: env!("CARGO_PKG_VERSION"),
        task: &task.file.id,
        program: facts.program,
        python: facts.python,
        robot: &task.robot.robot.name,
        executable,
        met,
        condition_recall,
        conditions,
        errors,
        errors_dropped,
        errors_dropped_by_category,
        termination,
        trace: cell.trace().iter().enumerate().map(|(i, e)| e.record(i, &task.robot)).collect(),
        working_time_s: cell.clock_s(),
        energy_j: performance::energy_j(cell),
        construction_efficiency: performance::construction_efficiency(task, cell),
        position_error_mm: performance::position_error_mm(task, cell),
        pieces: pieces::pieces(task, cell),
        start: cell.start(),
        usage: facts.usage,
        timing: facts.timing,
    }
}

/// The most errors a report lists (a program can make thousands); the rest are counted.
pub const MAX_REPORTED_ERRORS: usize = 100;

fn is_zero(count: &usize) -> bool {
    *count == 0
}

/// The category of a refused action.
fn refusal_category(error: &ActionError) -> ErrorCategory {
    if error.kind.is_wrong_action() { ErrorCategory::WrongAction } else { ErrorCategory::WrongParameter }
}

/// The first [`MAX_REPORTED_ERRORS`] of `errors`, always with the one at `ending` (the
/// error that ended the run) among them, and how many of each category were left out.
fn capped(
    errors: Vec<ErrorReport>,
    ending: Option<usize>,
) -> (Vec<ErrorReport>, std::collections::BTreeMap<ErrorCategory, usize>) {
    let mut dropped = std::collections::BTreeMap::new();
    if errors.len() <= MAX_REPORTED_ERRORS {
        return (errors, dropped);
    }
    // Room for the ending error when it lies past the cap.
    let room = match ending {
        Some(index) if index >= MAX_REPORTED_ERRORS => MAX_REPORTED_ERRORS - 1,
        _ => MAX_REPORTED_ERRORS,
    };
    let mut kept = Vec::with_capacity(MAX_REPORTED_ERRORS);
    for (index, error) in errors.into_iter().enumerate() {
        if index < room || Some(index) == ending {
            kept.push(error);
        } else {
            *dropped.entry(error.category).or_insert(0) += 1;
        }
    }
    (kept, dropped)
}

/// The errors of a run: every refused action, the way the program ended, and every
/// unmet condition that is not already one of those errors, with the index of the
/// error that ended the run, if one did. A run that stopped early counts only the
/// conditions it visibly violated, not those it never got to.
fn classify_errors(cell: &Cell, ended: &Ended, conditions: &[ConditionReport]) -> (Vec<ErrorReport>, Option<usize>) {
    let mut errors: Vec<ErrorReport> = cell
        .trace()
        .iter()
        .filter_map(|entry| {
            entry.outcome.as_ref().err().map(|error| ErrorReport {
                category: refusal_category(error),
                message: format!("{}: {error}", entry.action.name()),
                line: entry.line,
            })
        })
        .collect();
    match ended {
        Ended::Completed => {}
        Ended::ScriptFailed(failure) => attach_failure(&mut errors, cell, failure),
        Ended::Trapped(trap) => {
            errors.push(ErrorReport { category: ErrorCategory::Runtime, message: trap.message.clone(), line: None })
        }
    }
    let ending = (!matches!(ended, Ended::Completed)).then(|| errors.len().saturating_sub(1));
    let counted = |c: &&ConditionReport| c.status == Status::Unmet && !c.mirrors_refusals;
    errors.extend(conditions.iter().filter(counted).map(|c| ErrorReport {
        category: match c.category {
            ConditionCategory::Action => ErrorCategory::WrongAction,
            ConditionCategory::Parameter => ErrorCategory::WrongParameter,
        },
        message: format!("condition {} not met: {} ({})", c.id, c.description, c.detail),
        line: c.line,
    }));
    (errors, ending)
}

/// Adds the failure that ended the script. A refusal that escaped uncaught is the last
/// refused action of the trace: it gets the line instead of a second entry.
fn attach_failure(errors: &mut Vec<ErrorReport>, cell: &Cell, failure: &ScriptFailure) {
    let category = match failure.kind {
        FailureKind::Syntax | FailureKind::UnsupportedSyntax => ErrorCategory::Syntax,
        FailureKind::Runtime | FailureKind::UnsupportedFeature => ErrorCategory::Runtime,
        FailureKind::Action => failure.action_error.as_ref().map_or(ErrorCategory::Runtime, refusal_category),
    };
    if let Some(escaped) = &failure.action_error {
        let last_refusal = cell.trace().iter().rev().find_map(|e| e.outcome.as_ref().err());
        if last_refusal == Some(escaped)
            && let Some(last) = errors.last_mut()
        {
            last.line = failure.line;
            return;
        }
    }
    errors.push(ErrorReport { category, message: failure.message.clone(), line: failure.line });
}

#[cfg(test)]
mod tests {
    use super::{ErrorCategory, ErrorReport, MAX_REPORTED_ERRORS, capped};

    fn error(category: ErrorCategory, message: &str) -> ErrorReport {
        ErrorReport { category, message: message.to_owned(), line: None }
    }

    #[test]
    fn a_capped_list_keeps_the_error_that_ended_the_run_and_counts_the_rest_by_category() {
        let mut errors: Vec<ErrorReport> =
            (0..150).map(|i| error(ErrorCategory::WrongParameter, &format!("refusal {i}"))).collect();
        errors.push(error(ErrorCategory::Runtime, "the program made more than 150 robot API calls"));
        errors.push(error(ErrorCategory::WrongAction, "condition x not met"));
        let (kept, dropped) = capped(errors, Some(150));
        assert_eq!(kept.len(), MAX_REPORTED_ERRORS);
        assert_eq!(kept.last().map(|e| e.message.as_str()), Some("the program made more than 150 robot API calls"));
        assert_eq!(kept[MAX_REPORTED_ERRORS - 2].message, "refusal 98");
        assert_eq!(dropped.get(&ErrorCategory::WrongParameter), Some(&51));
        assert_eq!(dropped.get(&ErrorCategory::WrongAction), Some(&1));
        assert_eq!(dropped.get(&ErrorCategory::Runtime), None);
        let json = serde_json::to_value(&dropped).expect("serializes");
        assert_eq!(json, serde_json::json!({"wrong_action": 1, "wrong_parameter": 51}));
    }

    #[test]
    fn a_list_within_the_cap_or_an_ending_within_it_is_kept_as_it_is() {
        let errors = vec![error(ErrorCategory::Syntax, "a"), error(ErrorCategory::Runtime, "b")];
        let (kept, dropped) = capped(errors.clone(), Some(1));
        assert_eq!((kept, dropped.len()), (errors, 0));
        let many: Vec<ErrorReport> = (0..120).map(|i| error(ErrorCategory::Runtime, &i.to_string())).collect();
        let (kept, dropped) = capped(many, Some(3));
        assert_eq!(kept.len(), MAX_REPORTED_ERRORS);
        assert_eq!(kept[99].message, "99");
        assert_eq!(dropped.get(&ErrorCategory::Runtime), Some(&20));
    }
}
