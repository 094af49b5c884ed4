//! Shared by the integration tests: one sandbox per test process (the component is
//! compiled once, then read from a disk cache shared by all test binaries), the smoke
//! task, and helpers to run a Python source and read its report as JSON.

#![allow(dead_code)]

pub mod browser;
pub mod components;
pub mod python_env;
pub mod scripted_server;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use mortar::run::{self, Program, PythonChoice, Run, RunSetup};
use mortar::rust_build::RustBuilder;
use mortar::sandbox::{Limits, Sandbox};
use mortar::task::Task;
use serde_json::Value;

/// The repository root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The smoke task: three bricks onto a plinth.
pub fn smoke_task_path() -> PathBuf {
    root().join("tasks/00-pick-and-place.toml")
}

pub fn smoke_task() -> Task {
    Task::load(&smoke_task_path()).expect("the smoke task loads")
}

/// The component cache shared by every test binary of this build.
pub fn cache_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("component-cache")
}

pub fn sandbox() -> &'static Sandbox {
    static SANDBOX: OnceLock<Sandbox> = OnceLock::new();
    SANDBOX.get_or_init(|| Sandbox::new(Some(cache_dir())).expect("the sandbox starts"))
}

/// Runs `source` on the smoke task with `limits`.
pub fn run_with(source: &str, limits: Limits) -> Run {
    let program = Program::python("program.py", source);
    run::run(sandbox(), smoke_task(), program, limits).expect("the sandbox runs the program")
}

/// Runs `source` on the smoke task with default limits and returns the report as JSON.
pub fn report_of(source: &str) -> Value {
    report_json(&run_with(source, Limits::default()))
}

pub fn report_json(run: &Run) -> Value {
    serde_json::to_value(run.report()).expect("the report serializes")
}

/// The report's errors as (category, line, message).
pub fn errors(report: &Value) -> Vec<(String, Option<u64>, String)> {
    report["errors"]
        .as_array()
        .map(|errors| {
            errors
                .iter()
                .map(|e| {
                    (
                        e["category"].as_str().unwrap_or_default().to_owned(),
                        e["line"].as_u64(),
                        e["message"].as_str().unwrap_or_default().to_owned(),
                    )
                })
                .collect()
        })
        .unwrap_or_default()
}

/// The report with its wall-clock `timing` removed: what must be identical between runs.
pub fn without_timing(mut report: Value) -> Value {
    if let Some(object) = report.as_object_mut() {
        object.remove("timing");
    }
    report
}

/// Runs `source` on the task file `task` under the interpreter choice `python`.
pub fn run_in(python: PythonChoice, task: &str, source: &str, limits: Limits) -> Run {
    let task = Task::load(&root().join(task)).expect("the task loads");
    let rust = RustBuilder::for_sandbox(sandbox());
    let setup = RunSetup { sandbox: sandbox(), skills: &[], rust: &rust, limits, python };
    run::run_with(&setup, task, Program::python("program.py", source)).expect("the sandbox runs the program")
}

/// The report of `source` on the smoke task under the interpreter choice `python`.
pub fn report_in(python: PythonChoice, source: &str) -> Value {
    report_json(&run_in(python, "tasks/00-pick-and-place.toml", source, Limits::default()))
}

/// Both interpreters, each on its own.
pub const INTERPRETERS: [PythonChoice; 2] = [PythonChoice::Monty, PythonChoice::Cpython];

/// Runs `source` on the task file `task` (relative to the repository) and returns the report.
pub fn report_for(task: &str, source: &str) -> Value {
    let task = Task::load(&root().join(task)).expect("the task loads");
    let program = Program::python("program.py", source);
    report_json(&run::run(sandbox(), task, program, Limits::default()).expect("the sandbox runs the program"))
}

/// The reference program of the task file `task`.
pub fn reference_of(task: &str) -> String {
    let task = Task::load(&root().join(task)).expect("the task loads");
    std::fs::read_to_string(task.reference_program()).expect("the reference program reads")
}

/// The task's reference program with one piece of text replaced (which must be there).
pub fn variant_of(task: &str, from: &str, to: &str) -> String {
    let source = reference_of(task);
    assert!(source.contains(from), "the reference program has no {from:?}");
    source.replace(from, to)
}

/// The report's condition `id`.
pub fn condition<'a>(report: &'a Value, id: &str) -> &'a Value {
    report["conditions"].as_array().and_then(|c| c.iter().find(|c| c["id"] == id)).expect("the condition exists")
}

/// The detail sentence of the report's condition `id`.
pub fn detail<'a>(report: &'a Value, id: &str) -> &'a str {
    condition(report, id)["detail"].as_str().unwrap_or_default()
}

/// The ids of the unmet conditions.
pub fn unmet(report: &Value) -> Vec<String> {
    report["conditions"]
        .as_array()
        .map(|c| c.iter().filter(|c| c["met"] == false).filter_map(|c| c["id"].as_str().map(str::to_owned)).collect())
        .unwrap_or_default()
}

/// The Python programs of a corpus folder (relative to the repository), sorted by name:
/// each file's name and text.
pub fn python_files(folder: &str) -> Vec<(String, String)> {
    let dir = root().join(folder);
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(Result::ok)
        .map(|entry| entry.path())
        .filter(|path| path.extension().is_some_and(|e| e == "py"))
        .collect();
    paths.sort();
    paths
        .into_iter()
        .map(|path| (path.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read_to_string(&path).unwrap()))
        .collect()
}
