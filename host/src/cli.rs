//! Command-line interface: `mortar run`, `tasks`, `check`, `suite`, `bench`, `generate`, `eval`,
//! `export`, `mcp`.
//! Exit codes: 0 success, 1 the program or the task failed, 2 bad input or usage.

mod bench;
mod eval;
mod export;
mod generate;
mod mcp;
mod provider;
mod summary;
mod tasks;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use crate::run::{self, Program, PythonChoice, RunError, RunSetup};
use crate::rust_build::RustBuilder;
use crate::sandbox::{Limits, Sandbox, SandboxError, SkillComponent};
use crate::task::Task;

/// Exit code for a run whose program or task failed.
const EXIT_FAILED: u8 = 1;
/// Exit code for bad input or usage.
const EXIT_BAD_INPUT: u8 = 2;

#[derive(Parser)]
#[command(name = "mortar", version, about = "A WebAssembly sandbox for LLM-written robot programs")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a program on a task in the sandbox and report what it did.
    Run(RunArgs),
    /// List the task files of a folder with their robot and condition count.
    Tasks(tasks::TasksArgs),
    /// Check that a task file can be solved: reach, effectors, resting pieces.
    Check(tasks::CheckArgs),
    /// Run every task's reference program and show whether each is met.
    Suite(tasks::SuiteArgs),
    /// Measure cold start, warm instantiation, a host call and a 100-action program.
    Bench(bench::BenchArgs),
    /// Let an LLM write the task's program, round by round, with the sandbox's findings as feedback.
    Generate(generate::GenerateArgs),
    /// Run the closed loop over tasks × methods × settings × samples and report as the paper does.
    Eval(eval::EvalArgs),
    /// Run a program in the sandbox and, if it met every condition, write it in a
    /// robot controller's language (RAPID, URScript, a MAVLink mission, a ROS 2 bag).
    Export(export::ExportArgs),
    /// Serve the sandbox to an agent over the Model Context Protocol (stdio): tools
    /// list_tasks, describe_task, check_task, run_program, and the task files.
    Mcp(mcp::McpArgs),
}

#[derive(Args)]
struct RunArgs {
    /// The task file (tasks/*.toml).
    task: PathBuf,
    /// The program to run: Python (.py), Rust (.rs, built in the guest template) or a
    /// component (.wasm); the task's reference program if omitted.
    #[arg(long)]
    program: Option<PathBuf>,
    /// A skill component (.wasm) whose functions the program may call; repeatable.
    #[arg(long = "skill", value_name = "SKILL.wasm")]
    skills: Vec<PathBuf>,
    /// Write the full JSON report to this file (atomically).
    #[arg(long)]
    report: Option<PathBuf>,
    /// Print the full JSON report on stdout instead of the summary.
    #[arg(long)]
    json: bool,
    /// Write the run's replay: one HTML page that opens offline in a browser (for a
    /// .json file, the replay's data alone).
    #[arg(long, value_name = "FILE.html")]
    replay: Option<PathBuf>,
    /// Write the run's scene and motion as glTF 2.0 binary (.glb).
    #[arg(long, value_name = "FILE.glb")]
    gltf: Option<PathBuf>,
    #[command(flatten)]
    sandbox: SandboxArgs,
}

/// Limits and cache, shared by the commands that run programs.
#[derive(Args, Clone)]
pub struct SandboxArgs {
    /// Fuel (wasm instructions) the program may use.
    #[arg(long, default_value_t = Limits::default().fuel)]
    fuel: u64,
    /// Memory the program may use, MiB.
    #[arg(long, default_value_t = Limits::default().memory_bytes >> 20)]
    memory_mib: usize,
    /// Robot API calls the program may make (a played-back trajectory makes two per point).
    #[arg(long, default_value_t = Limits::default().max_host_calls)]
    max_host_calls: u64,
    /// Folder of precompiled components [default: $MORTAR_CACHE_DIR or ~/.cache/mortar].
    #[arg(long)]
    cache_dir: Option<PathBuf>,
    /// Keep compiled components in memory only.
    #[arg(long, conflicts_with = "cache_dir")]
    no_cache: bool,
    /// The interpreter of Python programs: Monty, CPython, or Monty with CPython for
    /// what Monty lacks.
    #[arg(long, value_enum, default_value_t = PythonChoice::Auto)]
    python: PythonChoice,
}

impl SandboxArgs {
    fn limits(&self) -> Limits {
        Limits {
            fuel: self.fuel,
            memory_bytes: self.memory_mib.saturating_mul(1 << 20),
            max_host_calls: self.max_host_calls,
            ..Limits::default()
        }
    }

    fn cache_dir(&self) -> Option<PathBuf> {
        if self.no_cache { None } else { self.cache_dir.clone().or_else(Sandbox::default_cache_dir) }
    }

    /// The sandbox these arguments ask for; a cache folder it does not trust is said on
    /// stderr (the run goes on with the cache in memory).
    fn sandbox(&self) -> Result<Sandbox, ExitCode> {
        let sandbox = Sandbox::new(self.cache_dir()).map_err(|error| bad_input(format!("internal: {error}")))?;
        if let Some(why) = sandbox.cache_refused() {
            eprintln!("warning: {}; compiled components are kept in memory only", crate::terminal::escaped(why));
        }
        Ok(sandbox)
    }
}

/// Parses the command line and runs the command.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Run(args) => run_command(&args),
        Command::Tasks(args) => tasks::list(&args),
        Command::Check(args) => tasks::check(&args),
        Command::Suite(args) => tasks::suite(&args),
        Command::Bench(args) => bench::run(&args),
        Command::Generate(args) => generate::run(&args),
        Command::Eval(args) => eval::run(&args),
        Command::Export(args) => export::run(&args),
        Command::Mcp(args) => mcp::run(&args),
    }
}

fn bad_input(message: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(EXIT_BAD_INPUT)
}

fn run_command(args: &RunArgs) -> ExitCode {
    let run = match run_program(&args.task, args.program.as_deref(), &args.skills, &args.sandbox) {
        Ok(run) => run,
        Err(code) => return code,
    };
    let report = run.report();
    let json = match report_json(&report, args.report.as_deref()) {
        Ok(json) => json,
        Err(code) => return code,
    };
    if let Err(message) = run.write_views(&report, args.replay.as_deref(), args.gltf.as_deref()) {
        return bad_input(message);
    }
    if args.json {
        print!("{json}");
    } else {
        print!("{}", summary::render(&report, args.report.as_deref()));
    }
    if report.task_met() { ExitCode::SUCCESS } else { ExitCode::from(EXIT_FAILED) }
}

/// Loads the task, the program (the task's reference program if none is given) and the
/// skills, and runs the program in the sandbox the arguments ask for: what `run` and
/// `export` share. Bad input is said on stderr and becomes the exit code.
pub(crate) fn run_program(
    task: &std::path::Path,
    program: Option<&std::path::Path>,
    skills: &[PathBuf],
    sandbox_args: &SandboxArgs,
) -> Result<run::Run, ExitCode> {
    let task = Task::load(task).map_err(bad_input)?;
    let program_path = program.map_or_else(|| task.reference_program(), std::path::Path::to_path_buf);
    let program = Program::load(&program_path).map_err(bad_input)?;
    let sandbox = sandbox_args.sandbox()?;
    let skills = load_skills(&sandbox, skills).map_err(bad_input)?;
    let rust = RustBuilder::for_sandbox(&sandbox);
    let setup = RunSetup {
        sandbox: &sandbox,
        skills: &skills,
        rust: &rust,
        limits: sandbox_args.limits(),
        python: sandbox_args.python,
    };
    run::run_with(&setup, task, program).map_err(|error| bad_input(run_error_message(&program_path, &error)))
}

/// The report as JSON, written to `path` (atomically) where one is given.
pub(crate) fn report_json(
    report: &crate::metrics::Report<'_>,
    path: Option<&std::path::Path>,
) -> Result<String, ExitCode> {
    let json = serde_json::to_string_pretty(report)
        .map(|json| json + "\n")
        .map_err(|error| bad_input(format!("internal: cannot serialize the report: {error}")))?;
    if let Some(path) = path
        && let Err(error) = crate::atomic_write::write(path, json.as_bytes())
    {
        return Err(bad_input(format!("{}: cannot write the report: {error}", path.display())));
    }
    Ok(json)
}

/// Reads, compiles and checks the skill components named on the command line.
pub(crate) fn load_skills(sandbox: &Sandbox, paths: &[PathBuf]) -> Result<Vec<SkillComponent>, String> {
    paths
        .iter()
        .map(|path| {
            let name = SkillComponent::name_for(path)?;
            let wasm = crate::load::bytes_file(path, crate::load::MAX_COMPONENT_BYTES).map_err(|e| e.to_string())?;
            sandbox.load_skill(&name, &wasm).map_err(|e| format!("{}: {e}", path.display()))
        })
        .collect()
}

/// A run that could not happen, naming the file at fault: the program's component or
/// build, a skill, or (for anything else) the sandbox itself.
fn run_error_message(program: &std::path::Path, error: &RunError) -> String {
    match error {
        RunError::Sandbox(SandboxError::Skill { .. }) | RunError::Build { .. } => error.to_string(),
        RunError::Sandbox(
            SandboxError::Compile { .. }
            | SandboxError::RefusedImports { .. }
            | SandboxError::NotAProgram { .. }
            | SandboxError::MissingExports { .. }
            | SandboxError::Link { .. },
        ) => format!("{}: {error}", program.display()),
        RunError::Sandbox(_) => format!("internal: {error}"),
    }
}
