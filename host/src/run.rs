//! One run end to end: the task's cell, the program in the sandbox, the report.

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::api::ApiHost;
use crate::cell::Cell;
use crate::load::{self, LoadError};
use crate::metrics::{Report, RunFacts, Timing, Usage, build_report};
use crate::sandbox::{Limits, RunOutcome, Sandbox, SandboxError};
use crate::task::Task;

/// A program to run.
#[derive(Clone, Debug)]
pub struct Program {
    /// The path as given; named in the report and in tracebacks.
    pub path: PathBuf,
    pub source: String,
}

/// Why a program file cannot be run.
#[derive(Debug, thiserror::Error)]
pub enum ProgramError {
    #[error(transparent)]
    Load(#[from] LoadError),
    #[error("{}: mortar runs Python programs (.py); got {kind}", path.display())]
    UnsupportedKind { path: PathBuf, kind: String },
}

impl Program {
    /// Reads a Python program.
    pub fn load(path: &Path) -> Result<Self, ProgramError> {
        let extension = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        if extension != "py" {
            return Err(ProgramError::UnsupportedKind {
                path: path.to_path_buf(),
                kind: if extension.is_empty() { "a file without extension".into() } else { format!(".{extension}") },
            });
        }
        Ok(Self { path: path.to_path_buf(), source: load::text_file(path)? })
    }

    fn filename(&self) -> String {
        self.path.file_name().map_or_else(|| "program.py".to_owned(), |n| n.to_string_lossy().into_owned())
    }
}

/// The outcome of a run: the sandbox's result and the cell it left behind, from which
/// the report is built.
pub struct Run {
    pub task: Task,
    pub program: Program,
    pub limits: Limits,
    pub outcome: RunOutcome,
    pub total_ms: f64,
}

impl Run {
    pub fn report(&self) -> Report<'_> {
        let api = &self.outcome.api;
        build_report(RunFacts {
            task: &self.task,
            program: self.program.filename(),
            cell: &api.cell,
            ended: &self.outcome.ended,
            usage: Usage {
                fuel_consumed: self.outcome.fuel_consumed,
                host_calls: api.host_calls(),
                limits: &self.limits,
                output: &api.output.text,
                output_dropped_bytes: api.output.dropped_bytes,
            },
            timing: Timing { sandbox: self.outcome.timing.clone(), total_ms: self.total_ms },
        })
    }
}

/// Runs `program` on `task` in `sandbox`.
pub fn run(sandbox: &Sandbox, task: Task, program: Program, limits: Limits) -> Result<Run, SandboxError> {
    let started = Instant::now();
    let api = ApiHost::new(Cell::new(&task), limits.max_host_calls, limits.max_output_bytes);
    let mut outcome = sandbox.run_python(&program.source, &program.filename(), api, &limits)?;
    outcome.api.cell.finish();
    let total_ms = started.elapsed().as_secs_f64() * 1000.0;
    Ok(Run { task, program, limits, outcome, total_ms })
}
