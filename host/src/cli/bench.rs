//! `mortar bench`: parses its arguments and prints what bench/ measures.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use super::{EXIT_FAILED, bad_input};
use crate::bench::compare::{self, Comparison};
use crate::bench::measure::{INTERPRETERS, first_run_in_a_new_process, measure, measure_end_to_end};
use crate::run::{Program, RunError, RunSetup};
use crate::rust_build::RustBuilder;
use crate::sandbox::{Limits, Sandbox};
use crate::task::Task;

#[derive(Args)]
pub struct BenchArgs {
    /// The task whose scene the benchmark programs use.
    #[arg(long, default_value = "tasks/00-pick-and-place.toml")]
    task: PathBuf,
    /// A task whose reference program is timed end to end (instantiate, run, simulate,
    /// settle, metrics).
    #[arg(long, default_value = "tasks/01-brick-wall.toml")]
    end_to_end: PathBuf,
    /// The program timed end to end (.py, .rs or .wasm) instead of the task's reference.
    #[arg(long)]
    program: Option<PathBuf>,
    /// A skill the end-to-end program may call; repeatable.
    #[arg(long = "skill", value_name = "SKILL.wasm")]
    skills: Vec<PathBuf>,
    /// Repetitions of each measurement.
    #[arg(long, default_value_t = 50)]
    iterations: usize,
    /// Instead, the sandbox beside the same programs run without it, with the ratios:
    /// the end-to-end task as a whole `mortar run` process against `python3 -I -S` with
    /// stub robot functions, and each `--compare-program` under Monty (against Monty
    /// native: build it with `cargo build --release -p mortar-monty-native`, and with
    /// `--profile guest` too for Monty compiled as the guest is) and CPython (against
    /// python3), with fuel and without.
    #[arg(long)]
    compare: bool,
    /// Pairs of whole-process runs the comparison takes.
    #[arg(long, default_value_t = 15)]
    pairs: usize,
    /// A program the comparison runs under each interpreter; repeatable.
    #[arg(long = "compare-program", value_name = "PROGRAM.py", default_values = ["bench/programs/compute_heavy.py", "bench/programs/call_heavy.py"])]
    compare_programs: Vec<PathBuf>,
}

pub fn run(args: &BenchArgs) -> ExitCode {
    let task = match Task::load(&args.task) {
        Ok(task) => task,
        Err(error) => return bad_input(error),
    };
    let end_to_end = match Task::load(&args.end_to_end) {
        Ok(task) => task,
        Err(error) => return bad_input(error),
    };
    let program_path = args.program.clone().unwrap_or_else(|| end_to_end.reference_program());
    let program = match Program::load(&program_path) {
        Ok(program) => program,
        Err(error) => return bad_input(error),
    };
    let sandbox = match Sandbox::new(Sandbox::default_cache_dir()) {
        Ok(sandbox) => sandbox,
        Err(error) => return bad_input(format!("internal: {error}")),
    };
    let skills = match super::load_skills(&sandbox, &args.skills) {
        Ok(skills) => skills,
        Err(message) => return bad_input(message),
    };
    if args.compare {
        let comparison = Comparison {
            whole_task: &args.end_to_end,
            whole_program: &program_path,
            scene: &task,
            programs: &args.compare_programs,
            pairs: args.pairs,
            iterations: args.iterations.max(1),
        };
        return match compare::compare(&sandbox, &comparison) {
            Ok(lines) => print_lines(&lines),
            Err(error) => {
                eprintln!("error: {error}");
                ExitCode::from(EXIT_FAILED)
            }
        };
    }
    let rust = RustBuilder::for_sandbox(&sandbox);
    let iterations = args.iterations.max(1);
    let mut lines = Vec::new();
    let measured = INTERPRETERS.iter().try_for_each(|&(interpreter, python)| {
        let setup = RunSetup { sandbox: &sandbox, skills: &skills, rust: &rust, limits: Limits::default(), python };
        lines.push(format!("{}:", interpreter.label()));
        lines.extend(first_run_in_a_new_process(&args.end_to_end, &program_path, interpreter));
        lines.extend(measure(&setup, &task, iterations)?);
        lines.extend(measure_end_to_end(&setup, &end_to_end, &program, iterations)?);
        Ok::<_, RunError>(())
    });
    match measured {
        Ok(()) => print_lines(&lines),
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::from(EXIT_FAILED)
        }
    }
}

fn print_lines(lines: &[String]) -> ExitCode {
    for line in lines {
        println!("{line}");
    }
    ExitCode::SUCCESS
}
