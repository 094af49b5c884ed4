//! `run_program`: a program from the client, run on a task through [`crate::run`] with
//! the server's warm sandbox, under limits the client may ask for but never past the
//! server's own. The run itself is blocking work on its own thread; a cancelled call
//! sets the run's [`CancelFlag`], which stops the guest at the next epoch tick.

use std::path::PathBuf;

use rmcp::ErrorData;
use serde::Deserialize;
use serde_json::{Value, json};

use super::McpConfig;
use super::tools::{bad_input, find_task};
use crate::metrics::{Report, Termination};
use crate::prompt::Language;
use crate::run::{self, Code, Program, RunSetup};
use crate::rust_build::RustBuilder;
use crate::sandbox::{CancelFlag, Limits};
use crate::task::Task;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunArgs {
    task: String,
    code: String,
    #[serde(default)]
    language: Language,
    fuel: Option<u64>,
    timeout_s: Option<f64>,
}

/// A call checked and ready to run.
pub struct Prepared {
    task: Task,
    program: Program,
    limits: Limits,
    /// The requests the server's limits lowered, in words.
    capped: Vec<String>,
}

impl Prepared {
    /// The run's wall-clock deadline, seconds.
    pub fn timeout_s(&self) -> f64 {
        self.limits.deadline_ms as f64 / 1000.0
    }
}

/// Checks the arguments: the task exists, the program is within the size limit, the
/// limits asked for are numbers the server can grant (lowered to its own where higher).
pub fn prepare(config: &McpConfig, args: RunArgs) -> Result<Prepared, ErrorData> {
    let max_bytes = crate::load::MAX_TEXT_BYTES;
    if args.code.len() as u64 > max_bytes {
        return Err(bad_input(format!(
            "run_program: `code` is {} bytes; a program may have at most {max_bytes} bytes",
            args.code.len()
        )));
    }
    let task = find_task(&config.tasks_dir, &args.task)?;
    let mut limits = config.limits.clone();
    let mut capped = Vec::new();
    if let Some(fuel) = args.fuel {
        if fuel == 0 {
            return Err(bad_input("run_program: `fuel` must be at least 1"));
        }
        if fuel > config.max_fuel {
            capped.push(format!("fuel {fuel} lowered to the server's limit of {}", config.max_fuel));
        }
        limits.fuel = fuel.min(config.max_fuel);
    }
    if let Some(timeout_s) = args.timeout_s {
        if !timeout_s.is_finite() || timeout_s <= 0.0 {
            return Err(bad_input(format!(
                "run_program: `timeout_s` must be a positive number of seconds; got {timeout_s}"
            )));
        }
        if timeout_s > config.max_timeout_s {
            capped.push(format!("timeout_s {timeout_s} lowered to the server's limit of {}", config.max_timeout_s));
        }
        limits.deadline_ms = (timeout_s.min(config.max_timeout_s) * 1000.0).ceil().max(1.0) as u64;
    }
    let path = PathBuf::from(format!("program.{}", args.language.extension()));
    let program = Program { path, code: Code::for_language(args.language, args.code) };
    Ok(Prepared { task, program, limits, capped })
}

/// Runs a prepared call to its end (blocking) and returns the structured result; `run`
/// numbers the replay page.
pub fn execute(
    config: &McpConfig,
    rust: &RustBuilder,
    prepared: Prepared,
    cancel: &CancelFlag,
    run_number: u64,
) -> Result<Value, ErrorData> {
    let Prepared { task, program, limits, capped } = prepared;
    let setup = RunSetup { sandbox: &config.sandbox, skills: &[], rust, limits: limits.clone(), python: config.python };
    let id = task.file.id.clone();
    let run = run::run_cancellable(&setup, task, program, cancel).map_err(|error| {
        // The server's own set-up (its toolchain, its jail) is its operator's business:
        // the client learns that it failed, the server's log where and why.
        eprintln!("run_program: the run could not happen: {}", crate::terminal::escaped(&error.to_string()));
        let said = match &error {
            run::RunError::Build { .. } => {
                "the Rust program could not be built on this server: its build set-up is missing (see the server's log)"
                    .to_owned()
            }
            other => format!("the run could not happen: {other}"),
        };
        ErrorData::internal_error(said, None)
    })?;
    let report = run.report();
    let replay = config.replay_dir.as_ref().and_then(|dir| {
        let path = dir.join(format!("run-{run_number}-{id}.html"));
        match run.write_views(&report, Some(&path), None) {
            Ok(()) => Some(path.display().to_string()),
            Err(error) => {
                eprintln!("warning: the replay was not written: {}", crate::terminal::escaped(&error));
                None
            }
        }
    });
    let report_json = serde_json::to_value(&report)
        .map_err(|error| ErrorData::internal_error(format!("internal: cannot serialize the report: {error}"), None))?;
    Ok(json!({
        "task": id,
        "met": report.task_met(),
        "condition_recall": report.condition_recall,
        "ended": ended(&report),
        "limits": {"fuel": limits.fuel, "timeout_s": limits.deadline_ms as f64 / 1000.0, "capped": capped},
        "replay": replay,
        "report": report_json,
    }))
}

/// How the program ended, in words.
fn ended(report: &Report<'_>) -> String {
    match &report.termination {
        Termination::Completed => "the program ran to its end".to_owned(),
        Termination::Failed(failure) => failure.message.clone(),
        Termination::Trapped(trap) => trap.message.clone(),
    }
}
