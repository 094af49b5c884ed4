//! One run end to end: the task's cell, the program in the sandbox, the report.

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::api::Session;
use crate::cell::Cell;
use crate::load::{self, LoadError};
use crate::metrics::{Report, RunFacts, Timing, Usage, build_report};
use crate::prompt::{Language, SkillDoc};
use crate::rust_build::{BuildError, RustBuilder};
pub use crate::sandbox::interpreters::{PythonChoice, PythonRun};
use crate::sandbox::{
    CacheSource, CancelFlag, Ended, FailureKind, Guest, Interpreter, Limits, ProgramComponent, RunOutcome, Sandbox,
    SandboxError, SandboxTiming, ScriptFailure, SkillComponent,
};
use crate::task::Task;
use crate::work::WorkMeter;

/// What a program is written in, with its code.
#[derive(Clone, Debug)]
pub enum Code {
    Python(String),
    /// The body of the guest template's `src/program.rs`, built before it runs.
    Rust(String),
    /// A component of the `program` world, from any language.
    Component(Vec<u8>),
}

impl Code {
    /// A program's source in `language`.
    pub fn for_language(language: Language, source: String) -> Self {
        match language {
            Language::Python => Code::Python(source),
            Language::Rust => Code::Rust(source),
        }
    }
}

/// A program to run.
#[derive(Clone, Debug)]
pub struct Program {
    /// The path as given; named in the report and in tracebacks.
    pub path: PathBuf,
    pub code: Code,
}

/// Why a program file cannot be run.
#[derive(Debug, thiserror::Error)]
pub enum ProgramError {
    #[error(transparent)]
    Load(#[from] LoadError),
    #[error("{}: mortar runs Python (.py), Rust (.rs) and component (.wasm) programs; got {kind}", path.display())]
    UnsupportedKind { path: PathBuf, kind: String },
}

impl Program {
    /// A Python program from its source.
    pub fn python(path: impl Into<PathBuf>, source: impl Into<String>) -> Self {
        Self { path: path.into(), code: Code::Python(source.into()) }
    }

    /// Reads a program; its extension says what it is.
    pub fn load(path: &Path) -> Result<Self, ProgramError> {
        let extension = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        let code = match extension {
            "py" => Code::Python(load::text_file(path)?),
            "rs" => Code::Rust(load::text_file(path)?),
            "wasm" => Code::Component(load::bytes_file(path, load::MAX_COMPONENT_BYTES)?),
            _ => {
                return Err(ProgramError::UnsupportedKind {
                    path: path.to_path_buf(),
                    kind: if extension.is_empty() {
                        "a file without extension".into()
                    } else {
                        format!(".{extension}")
                    },
                });
            }
        };
        Ok(Self { path: path.to_path_buf(), code })
    }

    fn filename(&self) -> String {
        self.path.file_name().map_or_else(|| "program".to_owned(), |n| n.to_string_lossy().into_owned())
    }
}

/// The outcome of a run: the sandbox's result and the cell it left behind, from which
/// the report is built.
pub struct Run {
    pub task: Task,
    pub program: Program,
    pub limits: Limits,
    pub outcome: RunOutcome,
    /// For a Python program: the interpreter that ran it.
    pub python: Option<PythonRun>,
    /// For a Rust program: whether it was built or taken from the cache.
    pub rust_build: Option<crate::rust_build::BuildSource>,
    pub total_ms: f64,
}

impl Run {
    pub fn report(&self) -> Report<'_> {
        let session = &self.outcome.session;
        build_report(RunFacts {
            task: &self.task,
            program: self.program.filename(),
            python: self.python.as_ref(),
            cell: &session.cell,
            ended: &self.outcome.ended,
            usage: Usage {
                fuel_consumed: self.outcome.fuel_consumed,
                host_calls: session.host_calls(),
                host_work: session.cell.work().used(),
                limits: &self.limits,
                output: &session.output.text,
                output_dropped_bytes: session.output.dropped_bytes,
                skills: &self.outcome.skills,
            },
            timing: Timing {
                sandbox: self.outcome.timing.clone(),
                total_ms: self.total_ms,
                peak_memory_mib: crate::metrics::host_memory::peak_mib(),
                rust_build: self.rust_build,
            },
        })
    }
}

impl Run {
    /// Writes the run's replay page and its glTF file, where asked for: what `mortar run`
    /// and the MCP server's `run_program` share.
    pub fn write_views(&self, report: &Report<'_>, replay: Option<&Path>, gltf: Option<&Path>) -> Result<(), String> {
        if replay.is_none() && gltf.is_none() {
            return Ok(());
        }
        let document = crate::replay::document(report, &self.task, &report.program, &self.program.code);
        if let Some(path) = replay {
            crate::replay::write_replay(path, &document)?;
        }
        if let Some(path) = gltf {
            crate::replay::write_gltf(path, &document)?;
        }
        Ok(())
    }
}

/// What a run uses besides the task and the program.
pub struct RunSetup<'a> {
    pub sandbox: &'a Sandbox,
    pub skills: &'a [SkillComponent],
    pub rust: &'a RustBuilder,
    pub limits: Limits,
    pub python: PythonChoice,
}

/// Why a run could not happen at all (as opposed to a program that failed).
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Sandbox(#[from] SandboxError),
    #[error("{}: {message}", path.display())]
    Build { path: PathBuf, message: String },
}

/// The functions of `skills` as the prompts show them: signature and doc with the
/// parameters described.
pub fn skill_docs(sandbox: &Sandbox, skills: &[SkillComponent], task: &Task) -> Result<Vec<SkillDoc>, SandboxError> {
    let limits = Limits::default();
    let session = Session::new(Cell::new(task), limits.max_host_calls, limits.max_output_bytes);
    let functions = sandbox.skill_functions(skills, session, &limits)?;
    Ok(functions
        .into_iter()
        .map(|function| {
            let info = function.info;
            let names: Vec<&str> = info.params.iter().map(|p| p.name.as_str()).collect();
            let params: Vec<String> = info.params.iter().map(|p| format!("{}: {}", p.name, p.description)).collect();
            let doc = if params.is_empty() {
                info.doc.clone()
            } else {
                format!("{} Parameters: {}.", info.doc.trim_end(), params.join("; "))
            };
            SkillDoc { skill: function.skill, signature: format!("{}({})", info.name, names.join(", ")), doc }
        })
        .collect())
}

/// Runs `program` on `task` in `sandbox`, without skills, Python under `auto`.
pub fn run(sandbox: &Sandbox, task: Task, program: Program, limits: Limits) -> Result<Run, RunError> {
    let rust = RustBuilder::for_sandbox(sandbox);
    run_with(&RunSetup { sandbox, skills: &[], rust: &rust, limits, python: PythonChoice::Auto }, task, program)
}

/// Runs `program` on `task` as `setup` says. A Rust program that does not build ends
/// as a `syntax` failure in the report, with nothing run.
pub fn run_with(setup: &RunSetup<'_>, task: Task, program: Program) -> Result<Run, RunError> {
    run_cancellable(setup, task, program, &CancelFlag::new())
}

/// [`run_with`], stopped when `cancel` is set (the report then says the run was
/// cancelled): what the MCP server's `run_program` calls.
pub fn run_cancellable(
    setup: &RunSetup<'_>,
    task: Task,
    program: Program,
    cancel: &CancelFlag,
) -> Result<Run, RunError> {
    let started = Instant::now();
    // A session, and with it the run's wall-clock deadline, starts once the program is
    // ready to run: building a Rust program or compiling a component has limits of its own.
    let new_session = || {
        let deadline = Instant::now() + std::time::Duration::from_millis(setup.limits.deadline_ms);
        let cell = Cell::new(&task).with_work(WorkMeter::new(setup.limits.host_work, Some(deadline)));
        Session::new(cell, setup.limits.max_host_calls, setup.limits.max_output_bytes)
    };
    let filename = program.filename();
    let mut python = None;
    let mut rust_build = None;
    let mut outcome = match &program.code {
        Code::Python(source) => {
            let (mut outcome, ran) = run_python(setup, source, &filename, &new_session, cancel)?;
            if let Ended::ScriptFailed(failure) = &mut outcome.ended {
                note_markdown_fence(failure, source);
            }
            python = Some(ran);
            outcome
        }
        Code::Rust(source) => match setup.rust.build_cancellable(source, cancel) {
            // The source is the program's author's (an LLM's): a capability it may not
            // have is its error, in the report, not bad input.
            Ok(built) => {
                rust_build = Some(built.source());
                match setup.sandbox.load_program(&filename, &built.wasm) {
                    Ok(component) => run_component(setup, &component, new_session(), cancel)?,
                    Err(SandboxError::RefusedImports { imports, .. }) => {
                        not_built(new_session(), refused_capability(&imports))
                    }
                    Err(other) => return Err(other.into()),
                }
            }
            Err(BuildError::Program(failure)) => not_built(new_session(), failure),
            Err(BuildError::Setup(message)) => return Err(RunError::Build { path: program.path.clone(), message }),
        },
        Code::Component(wasm) => {
            let component = setup.sandbox.load_program(&filename, wasm)?;
            run_component(setup, &component, new_session(), cancel)?
        }
    };
    outcome.session.cell.finish();
    let total_ms = started.elapsed().as_secs_f64() * 1000.0;
    Ok(Run { task, program, limits: setup.limits.clone(), outcome, python, rust_build, total_ms })
}

/// Runs a Python program as `setup.python` says. Under `auto` a program that Monty
/// refuses for what it lacks runs again from the start, in a fresh cell, in CPython:
/// Monty's attempt leaves nothing in the report but the reason.
fn run_python(
    setup: &RunSetup<'_>,
    source: &str,
    filename: &str,
    new_session: &dyn Fn() -> Session,
    cancel: &CancelFlag,
) -> Result<(RunOutcome, PythonRun), RunError> {
    let run_in = |interpreter: Interpreter| {
        let guest = Guest::Python { source, filename, interpreter };
        setup.sandbox.run_cancellable(guest, new_session(), setup.skills, &setup.limits, cancel)
    };
    let first = match setup.python {
        PythonChoice::Cpython => Interpreter::Cpython,
        PythonChoice::Monty | PythonChoice::Auto => Interpreter::Monty,
    };
    let mut outcome = run_in(first)?;
    if let Ended::ScriptFailed(failure) = &outcome.ended
        && failure.kind.is_unsupported()
    {
        if setup.python == PythonChoice::Auto && Interpreter::Cpython.is_built_in() {
            let fallback = Some(unsupported_reason(failure));
            return Ok((run_in(Interpreter::Cpython)?, PythonRun { interpreter: Interpreter::Cpython, fallback }));
        }
        outcome.ended = Ended::ScriptFailed(unsupported_failure(failure, first));
    }
    Ok((outcome, PythonRun { interpreter: first, fallback: None }))
}

/// A syntax error at a Markdown fence line (```python) left in the code says so.
fn note_markdown_fence(failure: &mut ScriptFailure, source: &str) {
    let at_fence = failure
        .line
        .and_then(|line| source.lines().nth((line as usize).saturating_sub(1)))
        .is_some_and(|text| text.trim_start().starts_with("```"));
    if failure.kind == FailureKind::Syntax && at_fence {
        failure.message.push_str(" (the line is a Markdown fence, not Python: send only the code inside it)");
    }
}

/// What Monty did not support, for the report of the CPython run that replaced it.
fn unsupported_reason(failure: &ScriptFailure) -> String {
    let line = failure.line.map_or(String::new(), |line| format!(" (line {line})"));
    format!("Monty does not support what the program uses{line}: {}", failure.message)
}

/// What the chosen interpreter lacks, as the program's error that says so: a syntax
/// error for syntax it refuses, a runtime error for a module or builtin it lacks.
fn unsupported_failure(failure: &ScriptFailure, interpreter: Interpreter) -> ScriptFailure {
    let hint = match interpreter {
        Interpreter::Monty if Interpreter::Cpython.is_built_in() => " (CPython runs it: --python cpython or auto)",
        _ => "",
    };
    let kind = match failure.kind {
        FailureKind::UnsupportedSyntax => FailureKind::Syntax,
        _ => FailureKind::Runtime,
    };
    ScriptFailure {
        kind,
        message: format!("{} does not support this{hint}: {}", interpreter.label(), failure.message),
        ..failure.clone()
    }
}

fn run_component(
    setup: &RunSetup<'_>,
    component: &ProgramComponent,
    session: Session,
    cancel: &CancelFlag,
) -> Result<RunOutcome, RunError> {
    Ok(setup.sandbox.run_cancellable(Guest::Component(component), session, setup.skills, &setup.limits, cancel)?)
}

/// A Rust program whose component imports what mortar does not grant (`std::fs`,
/// `std::net`, ...): a runtime error of the program, as `open()` is in Python.
fn refused_capability(imports: &[String]) -> ScriptFailure {
    ScriptFailure::runtime(format!(
        "the program uses {}, which robot programs do not have (no file, network or environment access)",
        imports.join(", ")
    ))
}

/// The outcome of a program that did not build or load: it ended before it started.
fn not_built(session: Session, failure: ScriptFailure) -> RunOutcome {
    RunOutcome {
        ended: Ended::ScriptFailed(failure),
        fuel_consumed: 0,
        session,
        skills: Vec::new(),
        timing: SandboxTiming { component_source: CacheSource::Memory, load_ms: 0.0, instantiate_ms: 0.0, run_ms: 0.0 },
    }
}
