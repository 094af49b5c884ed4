//! `mortar tasks` and `mortar check`: what task files there are, and whether one can be
//! solved.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use super::{EXIT_BAD_INPUT, EXIT_FAILED, bad_input};
use crate::task::{Task, check};

#[derive(Args)]
pub struct TasksArgs {
    /// The folder of task files.
    #[arg(default_value = "tasks")]
    dir: PathBuf,
}

#[derive(Args)]
pub struct CheckArgs {
    /// The task file to check.
    task: PathBuf,
}

/// Lists every `*.toml` task of the folder, in name order. A file that does not load is
/// named with its error, and the command exits 2 after listing the rest.
pub fn list(args: &TasksArgs) -> ExitCode {
    let entries = match std::fs::read_dir(&args.dir) {
        Ok(entries) => entries,
        Err(error) => return bad_input(format!("{}: cannot read the folder: {error}", args.dir.display())),
    };
    let mut paths: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|entry| entry.path())
        .filter(|path| path.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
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
    println!("{}: {} problems", args.task.display(), findings.len());
    for finding in &findings {
        println!("  {}: {}", finding.subject, finding.problem);
    }
    ExitCode::from(EXIT_FAILED)
}
