//! The sandbox's own figures, for each interpreter: the first run in a new process on
//! an empty cache, warm instantiation, one host call round trip, a 100-action program
//! and a task end to end, each over repeated runs (median and spread).

use std::path::Path;

use super::stats::{describe_ms, median};
use crate::run::{self, Program, Run, RunError, RunSetup};
use crate::sandbox::{Interpreter, PythonChoice};
use crate::task::Task;

/// Host calls in the round-trip measurement.
const ROUND_TRIP_CALLS: usize = 1000;

/// The interpreters measured, with the choice that runs each alone.
pub const INTERPRETERS: [(Interpreter, PythonChoice); 2] =
    [(Interpreter::Monty, PythonChoice::Monty), (Interpreter::Cpython, PythonChoice::Cpython)];

/// `mortar run` of the end-to-end task as a new process with an empty cache, as on a
/// fresh machine (the interpreters come precompiled in the binary).
pub fn first_run_in_a_new_process(task: &Path, program: &Path, interpreter: Interpreter) -> Vec<String> {
    let Ok(mortar) = std::env::current_exe() else {
        return vec!["  first run: cannot find the mortar binary".into()];
    };
    let cache = std::env::temp_dir().join(format!("mortar-bench-{}-{}", std::process::id(), interpreter.name()));
    let _ = std::fs::remove_dir_all(&cache);
    let started = std::time::Instant::now();
    let status = std::process::Command::new(mortar)
        .arg("run")
        .arg(task)
        .arg("--program")
        .arg(program)
        .args(["--python", interpreter.name(), "--cache-dir"])
        .arg(&cache)
        .stdout(std::process::Stdio::null())
        .status();
    let elapsed_ms = started.elapsed().as_secs_f64() * 1000.0;
    let _ = std::fs::remove_dir_all(&cache);
    match status {
        Ok(status) => vec![format!(
            "  first run in a new process, empty cache (`mortar run`, {:.1} MB component built in): {elapsed_ms:.0} ms ({status})",
            interpreter.component_size() as f64 / 1e6
        )],
        Err(error) => vec![format!("  first run: cannot start mortar: {error}")],
    }
}

pub fn measure(setup: &RunSetup<'_>, task: &Task, iterations: usize) -> Result<Vec<String>, RunError> {
    let object = task.file.objects.first().map_or("brick_1", |o| o.name.as_str()).to_owned();
    let mut lines = Vec::new();
    let warm = repeat(iterations, || execute(setup, task, "pass\n").map(|r| r.outcome.timing.instantiate_ms))?;
    lines.push(format!("  warm instantiate: {}", describe_ms(&warm)));

    let loop_only = format!("for i in range({ROUND_TRIP_CALLS}):\n    p = [0.0, 0.0, 0.0]\n");
    let with_calls = format!("for i in range({ROUND_TRIP_CALLS}):\n    p = get_pick_position({object:?})\n");
    let base = repeat(iterations, || execute(setup, task, &loop_only).map(|r| r.outcome.timing.run_ms))?;
    let calls = repeat(iterations, || execute(setup, task, &with_calls).map(|r| r.outcome.timing.run_ms))?;
    let per_call_us = (median(&calls) - median(&base)) * 1000.0 / ROUND_TRIP_CALLS as f64;
    lines.push(format!("  host call round trip (Python → host → Python): {per_call_us:.2} µs"));

    let program = hundred_actions(task);
    let runs = repeat(iterations, || execute(setup, task, &program).map(|r| r.total_ms))?;
    let check = execute(setup, task, &program)?;
    lines.push(format!(
        "  100-action program end to end ({} actions, {:.0} s simulated): {}",
        check.outcome.session.host_calls(),
        check.outcome.session.cell.clock_s(),
        describe_ms(&runs)
    ));
    Ok(lines)
}

/// A task's program, end to end, in one process with a warm sandbox (a Rust program is
/// built, or read from the cache, before the first timed run).
pub fn measure_end_to_end(
    setup: &RunSetup<'_>,
    task: &Task,
    program: &Program,
    iterations: usize,
) -> Result<Vec<String>, RunError> {
    let once = || {
        let started = std::time::Instant::now();
        let run = run::run_with(setup, task.clone(), program.clone())?;
        let report = run.report();
        let met = report.task_met();
        let simulated = report.working_time_s;
        Ok::<_, RunError>((started.elapsed().as_secs_f64() * 1000.0, simulated, met, report.usage.fuel_consumed))
    };
    let (_, simulated, met, fuel) = once()?;
    let wall = repeat(iterations, || once().map(|(ms, ..)| ms))?;
    let ratio = simulated * 1000.0 / median(&wall);
    Ok(vec![format!(
        "  {} with {} end to end (instantiate, run, physics, settle, metrics; task met: {met}; {fuel} fuel): {}; {simulated:.1} s simulated, {ratio:.0}× faster than real time",
        task.file.id,
        program.path.display(),
        describe_ms(&wall)
    )])
}

/// A program of exactly 100 robot calls: moves up and down over the first piece.
fn hundred_actions(task: &Task) -> String {
    let object = task.file.objects.first().map_or("brick_1", |o| o.name.as_str());
    format!(
        "p = get_pick_position({object:?})\n\
         for i in range(33):\n    move_to([p[0], p[1], p[2] + 0.3, p[3], p[4], p[5]])\n    move_to([p[0], p[1], p[2] + 0.1, p[3], p[4], p[5]])\n    check_gripper()\n"
    )
}

pub fn execute(setup: &RunSetup<'_>, task: &Task, source: &str) -> Result<Run, RunError> {
    run::run_with(setup, task.clone(), Program::python("bench.py", source))
}

pub fn repeat(n: usize, mut sample: impl FnMut() -> Result<f64, RunError>) -> Result<Vec<f64>, RunError> {
    (0..n).map(|_| sample()).collect()
}
