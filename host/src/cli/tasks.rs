//! `mortar tasks` and `mortar check`: what task files there are, and whether one can be
//! solved.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;

use super::{EXIT_BAD_INPUT, EXIT_FAILED, SandboxArgs, bad_input};
use crate::check;
use crate::run::{self, Program};
use crate::task::Task;

#[derive(Args)]
pub struct TasksArgs {
    /// The folder of task files.
    #[arg(default_value = "tasks")]
    dir: PathBuf,
}

#[derive(Args)]
pub struct SuiteArgs {
    /// The folder of task files.
    #[arg(default_value = "tasks")]
    dir: PathBuf,
    #[command(flatten)]
    sandbox: SandboxArgs,
    /// Tasks run at once, on worker threads sharing the engine (default: one per core);
    /// the reports are the same as with one, the wall time of each task is not.
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    jobs: Option<u16>,
}

#[derive(Args)]
pub struct CheckArgs {
    /// The task file to check.
    task: PathBuf,
}

/// Lists every `*.toml` task of the folder, in name order. A file that does not load is
/// named with its error, and the command exits 2 after listing the rest.
pub fn list(args: &TasksArgs) -> ExitCode {
    let paths = match task_files(&args.dir) {
        Ok(paths) => paths,
        Err(code) => return code,
    };
    println!("{:<22} {:<22} {:<22} {:>10}  title", "task", "robot", "type", "conditions");
    let mut broken = 0;
    for path in &paths {
        match Task::load(path) {
            Ok(task) => println!(
                "{:<22} {:<22} {:<22} {:>10}  {}",
                task.file.id,
                task.robot.robot.name,
                task.robot.robot.robot_type.label(),
                task.file.conditions.len(),
                task.file.title
            ),
            Err(error) => {
                broken += 1;
                eprintln!("error: {error}");
            }
        }
    }
    if broken > 0 { ExitCode::from(EXIT_BAD_INPUT) } else { ExitCode::SUCCESS }
}

/// The `*.toml` files of a folder, in name order; a folder that cannot be read is bad input.
pub(super) fn task_files(dir: &Path) -> Result<Vec<PathBuf>, ExitCode> {
    crate::task::task_files(dir)
        .map_err(|error| bad_input(format!("{}: cannot read the folder: {error}", dir.display())))
}

/// Runs the reference program of every task of the folder in one process and prints
/// a line per task; exit 0 when every task is met, 1 otherwise, 2 for a file that does
/// not load.
pub fn suite(args: &SuiteArgs) -> ExitCode {
    let paths = match task_files(&args.dir) {
        Ok(paths) => paths,
        Err(code) => return code,
    };
    let sandbox = match args.sandbox.sandbox() {
        Ok(sandbox) => sandbox,
        Err(code) => return code,
    };
    println!("{:<22} {:>6} {:>8} {:>10} {:>9}", "task", "recall", "errors", "working s", "wall ms");
    let started = std::time::Instant::now();
    let run_one = |path: &PathBuf| -> Result<SuiteLine, ExitCode> {
        let loaded = Task::load(path).map_err(|e| e.to_string()).and_then(|task| {
            let program = Program::load(&task.reference_program()).map_err(|e| e.to_string())?;
            Ok((task, program))
        });
        let (task, program) = match loaded {
            Ok(loaded) => loaded,
            Err(error) => return Ok(SuiteLine::Broken(error)),
        };
        let task_started = std::time::Instant::now();
        let rust = crate::rust_build::RustBuilder::for_sandbox(&sandbox);
        let setup = run::RunSetup {
            sandbox: &sandbox,
            skills: &[],
            rust: &rust,
            limits: args.sandbox.limits(),
            python: args.sandbox.python,
        };
        let run = run::run_with(&setup, task, program).map_err(|error| bad_input(format!("internal: {error}")))?;
        let report = run.report();
        let line = format!(
            "{:<22} {:>6.2} {:>8} {:>10.1} {:>9.1}",
            report.task,
            report.condition_recall,
            report.errors.len(),
            report.working_time_s,
            task_started.elapsed().as_secs_f64() * 1000.0
        );
        Ok(if report.task_met() { SuiteLine::Met(line) } else { SuiteLine::Unmet(line) })
    };
    let workers = args.jobs.map_or_else(crate::workers::cores, usize::from);
    let (mut failed, mut broken) = (0, 0);
    for outcome in crate::workers::map_in_order(&paths, workers, run_one) {
        match outcome {
            Ok(SuiteLine::Met(line)) => println!("{line}"),
            Ok(SuiteLine::Unmet(line)) => {
                failed += 1;
                println!("{line}");
            }
            Ok(SuiteLine::Broken(error)) => {
                broken += 1;
                eprintln!("error: {error}");
            }
            Err(code) => return code,
        }
    }
    println!(
        "{} tasks, {} met, {failed} failed, in {:.0} ms",
        paths.len() - broken,
        paths.len() - broken - failed,
        started.elapsed().as_secs_f64() * 1000.0
    );
    match (broken, failed) {
        (0, 0) => ExitCode::SUCCESS,
        (0, _) => ExitCode::from(EXIT_FAILED),
        _ => ExitCode::from(EXIT_BAD_INPUT),
    }
}

/// What `suite` prints for one task: its line, met or not, or why its files did not load.
enum SuiteLine {
    Met(String),
    Unmet(String),
    Broken(String),
}

/// Checks one task: exit 0 when nothing is wrong, 1 with the problems listed, 2 when
/// the file does not load at all.
pub fn check(args: &CheckArgs) -> ExitCode {
    let task = match Task::load(&args.task) {
        Ok(task) => task,
        Err(error) => return bad_input(error),
    };
    let findings = check::check(&task);
    if findings.is_empty() {
        println!(
            "{}: ok — {} pieces, {} targets and {} conditions; every piece and target is within reach of {}",
            args.task.display(),
            task.file.objects.len(),
            task.file.targets.len(),
            task.file.conditions.len(),
            task.robot.robot.name
        );
        return ExitCode::SUCCESS;
    }
    let noun = if findings.len() == 1 { "problem" } else { "problems" };
    println!("{}: {} {noun}", args.task.display(), findings.len());
    for finding in &findings {
        println!("  {}: {}", finding.subject, finding.problem);
    }
    ExitCode::from(EXIT_FAILED)
}
