//! `mortar bench --compare`: the sandbox beside what runs the same program without it,
//! with the ratios. Mortar's whole process (`mortar run`: start, interpreter, plans,
//! sweeps, physics, judgement, report) against a bare `python3 -I -S` executing the
//! same program with stub robot functions; Monty in the sandbox against Monty linked
//! natively (the `mortar-monty-native` workspace member, in the release profile and,
//! where built, in the guest's) and CPython in the sandbox against the machine's
//! CPython, each on a compute-heavy and a call-heavy program, with fuel counted and
//! without (epoch interruption only).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

use super::stats::{median, show_ms};
use super::stubs;
use crate::run::{self, Program, RunSetup};
use crate::rust_build::RustBuilder;
use crate::sandbox::{Ended, Interpreter, Limits, PythonChoice, Sandbox};
use crate::task::Task;

/// What to compare, and how often.
pub struct Comparison<'a> {
    /// The task whose reference program runs as a whole process, with its program.
    pub whole_task: &'a Path,
    pub whole_program: &'a Path,
    /// The task whose scene the compute- and call-heavy programs run in.
    pub scene: &'a Task,
    pub programs: &'a [PathBuf],
    /// Pairs of whole-process runs (each pair in alternating order).
    pub pairs: usize,
    /// Runs of each program in each setting.
    pub iterations: usize,
}

/// Runs the comparison; one line per figure. An error names what could not run.
pub fn compare(sandbox: &Sandbox, comparison: &Comparison<'_>) -> Result<Vec<String>, String> {
    let folder = crate::sealed::private_temporary_folder("bench").map_err(|e| format!("a work folder: {e}"))?;
    let harness = folder.join("with_stubs.py");
    std::fs::write(&harness, stubs::python_harness()).map_err(|e| format!("{}: {e}", harness.display()))?;
    let table = folder.join("stubs.json");
    std::fs::write(&table, stubs::monty_table()).map_err(|e| format!("{}: {e}", table.display()))?;
    let result = (|| {
        let python = python_executable()?;
        let mut lines = vec![format!(
            "compare (medians; a ratio is mortar's time over the baseline's; the baseline is {}):",
            python_version(&python)
        )];
        lines.extend(whole_process(comparison, &python, &harness)?);
        eprintln!("mortar bench: an engine without fuel compiles the interpreters on first use (then cached)");
        let unfueled = Sandbox::with_fuel(Sandbox::default_cache_dir(), false).map_err(|e| e.to_string())?;
        let baselines = Baselines { python: &python, harness: &harness, table: &table };
        for program in comparison.programs {
            for (interpreter, choice) in super::measure::INTERPRETERS {
                let line = interpreter_line(sandbox, &unfueled, comparison, program, interpreter, choice, &baselines)?;
                lines.push(line);
            }
        }
        Ok(lines)
    })();
    let _ = std::fs::remove_dir_all(&folder);
    result
}

/// `mortar run` of the task against `python3 -I -S` running its program with stubs, in
/// pairs whose order alternates, after one unmeasured run of each (a cold cache is not
/// what is compared).
fn whole_process(comparison: &Comparison<'_>, python: &Path, harness: &Path) -> Result<Vec<String>, String> {
    let mortar = std::env::current_exe().map_err(|e| format!("the mortar binary: {e}"))?;
    let mut mortar_run = Command::new(mortar);
    mortar_run.arg("run").arg(comparison.whole_task).arg("--program").arg(comparison.whole_program);
    let mut python_run = bare_python(python, harness, comparison.whole_program);
    timed(&mut mortar_run, false)?;
    timed(&mut python_run, true)?;
    let (mut ours, mut theirs, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
    for pair in 0..comparison.pairs.max(1) {
        let (m, p) = if pair % 2 == 0 {
            let m = timed(&mut mortar_run, false)?;
            (m, timed(&mut python_run, true)?)
        } else {
            let p = timed(&mut python_run, true)?;
            (timed(&mut mortar_run, false)?, p)
        };
        ours.push(m);
        theirs.push(p);
        ratios.push(m / p);
    }
    Ok(vec![format!(
        "  whole process, {}: `mortar run` {}, `python3 -I -S` with stubs {}: paired ratio {:.2} (median of {} pairs)",
        comparison.whole_task.display(),
        show_ms(median(&ours)),
        show_ms(median(&theirs)),
        median(&ratios),
        ratios.len()
    )])
}

/// What the native baselines run: the interpreter, the harness with its stubs, and
/// native Monty's stub table.
struct Baselines<'a> {
    python: &'a Path,
    harness: &'a Path,
    table: &'a Path,
}

/// One program under one interpreter: in the sandbox with fuel and without, and native.
fn interpreter_line(
    fueled: &Sandbox,
    unfueled: &Sandbox,
    comparison: &Comparison<'_>,
    program: &Path,
    interpreter: Interpreter,
    choice: PythonChoice,
    baselines: &Baselines<'_>,
) -> Result<String, String> {
    let loaded = Program::load(program).map_err(|e| e.to_string())?;
    let in_sandbox = |sandbox: &Sandbox| -> Result<Vec<f64>, String> {
        let rust = RustBuilder::for_sandbox(sandbox);
        let setup = RunSetup { sandbox, skills: &[], rust: &rust, limits: Limits::default(), python: choice };
        (0..comparison.iterations.max(1))
            .map(|_| {
                let run = run::run_with(&setup, comparison.scene.clone(), loaded.clone()).map_err(|e| e.to_string())?;
                match &run.outcome.ended {
                    Ended::Completed => Ok(run.outcome.timing.run_ms),
                    other => Err(format!("{} under {}: {other:?}", program.display(), interpreter.label())),
                }
            })
            .collect()
    };
    let with_fuel = median(&in_sandbox(fueled)?);
    let without_fuel = median(&in_sandbox(unfueled)?);
    let natives = match interpreter {
        Interpreter::Monty => native_monty(baselines.table, program, comparison.iterations)?,
        Interpreter::Cpython => vec![("native CPython", native_cpython(baselines, program, comparison.iterations)?)],
    };
    let label = interpreter.label();
    let in_sandbox = format!(
        "  {} under {label}: in the sandbox {} with fuel, {} epoch only",
        program.display(),
        show_ms(with_fuel),
        show_ms(without_fuel)
    );
    if natives.is_empty() {
        return Ok(format!(
            "{in_sandbox}; native Monty not built: cargo build --release -p mortar-monty-native (and --profile guest)"
        ));
    }
    let against: Vec<String> = natives
        .iter()
        .map(|(name, native)| {
            format!(
                "{name} {}: {:.2}× with fuel, {:.2}× without",
                show_ms(*native),
                with_fuel / native,
                without_fuel / native
            )
        })
        .collect();
    Ok(format!("{in_sandbox}; {}", against.join("; ")))
}

/// The native Monty builds found beside this mortar, each with its name: the release
/// build (`cargo build --release -p mortar-monty-native`, beside this binary) and one
/// compiled as the guest is (`--profile guest`: opt-level s, fat LTO, one codegen unit;
/// in the target folder's guest/), against which what is left is the sandbox's own tax
/// (wasm, wasmtime, fuel), not the guest's compiler settings.
fn native_monty_builds() -> Result<Vec<(&'static str, PathBuf)>, String> {
    let name = format!("mortar-monty-native{}", std::env::consts::EXE_SUFFIX);
    let mortar = std::env::current_exe().map_err(|e| format!("the mortar binary: {e}"))?;
    let beside = mortar.with_file_name(&name);
    let as_the_guest = mortar.parent().and_then(Path::parent).map(|target| target.join("guest").join(&name));
    let builds = [("native Monty", Some(beside)), ("native Monty built as the guest", as_the_guest)];
    Ok(builds
        .into_iter()
        .filter_map(|(label, path)| path.filter(|path| path.is_file()).map(|path| (label, path)))
        .collect())
}

/// Median run of the program in each native Monty build (parse, compile, run; the
/// binary times itself); none where none has been built.
fn native_monty(table: &Path, program: &Path, iterations: usize) -> Result<Vec<(&'static str, f64)>, String> {
    native_monty_builds()?
        .into_iter()
        .map(|(label, binary)| {
            let output = Command::new(&binary)
                .arg(table)
                .arg(program)
                .arg(iterations.max(1).to_string())
                .output()
                .map_err(|e| format!("{}: {e}", binary.display()))?;
            if !output.status.success() {
                return Err(format!("{}: {}", binary.display(), String::from_utf8_lossy(&output.stderr).trim()));
            }
            let samples: Vec<f64> =
                String::from_utf8_lossy(&output.stdout).lines().filter_map(|l| l.trim().parse().ok()).collect();
            Ok((label, median(&samples)))
        })
        .collect()
}

/// Median time CPython took to execute the program (after starting and reading it), a
/// fresh `python3 -I -S` each run.
fn native_cpython(baselines: &Baselines<'_>, program: &Path, iterations: usize) -> Result<f64, String> {
    let samples = (0..iterations.max(1))
        .map(|_| {
            let output = bare_python(baselines.python, baselines.harness, program)
                .output()
                .map_err(|e| format!("python3: {e}"))?;
            let stderr = String::from_utf8_lossy(&output.stderr);
            if !output.status.success() {
                return Err(format!("python3 -I -S {}: {}", program.display(), stderr.trim()));
            }
            stderr
                .lines()
                .find_map(|line| line.strip_prefix("exec_ms ")?.trim().parse::<f64>().ok())
                .ok_or_else(|| format!("python3 -I -S {}: no time reported", program.display()))
        })
        .collect::<Result<Vec<f64>, String>>()?;
    Ok(median(&samples))
}

/// `python3 -I -S HARNESS PROGRAM`: isolated, no site packages, as harnesses run programs.
fn bare_python(python: &Path, harness: &Path, program: &Path) -> Command {
    let mut command = Command::new(python);
    command.args(["-I", "-S"]).arg(harness).arg(program);
    command
}

/// Wall time of one run of `command`, ms. A failed run is an error where `must_succeed`
/// (`mortar run` exits 1 for a task not met, which is still a whole run).
fn timed(command: &mut Command, must_succeed: bool) -> Result<f64, String> {
    let started = Instant::now();
    let status =
        command.stdout(Stdio::null()).stderr(Stdio::null()).status().map_err(|e| format!("{command:?}: {e}"))?;
    let ms = started.elapsed().as_secs_f64() * 1000.0;
    if (must_succeed && !status.success()) || status.code().is_none_or(|code| code > 1) {
        return Err(format!("{command:?} ended {status}"));
    }
    Ok(ms)
}

/// The interpreter `python3` names, itself: a launcher on the way (pyenv's shim, a
/// shell script, adds some 60 ms) is not part of a bare start.
fn python_executable() -> Result<PathBuf, String> {
    let output = Command::new("python3")
        .args(["-I", "-S", "-c", "import sys; print(sys.executable)"])
        .output()
        .map_err(|e| format!("python3 (the baseline): {e}"))?;
    let path = String::from_utf8_lossy(&output.stdout).trim().to_owned();
    if !output.status.success() || path.is_empty() {
        return Err(format!(
            "python3 (the baseline) did not say where it is: {}",
            String::from_utf8_lossy(&output.stderr).trim()
        ));
    }
    Ok(PathBuf::from(path))
}

/// The baseline interpreter's name and version.
fn python_version(python: &Path) -> String {
    Command::new(python)
        .arg("--version")
        .output()
        .ok()
        .map(|output| String::from_utf8_lossy(&output.stdout).trim().to_owned())
        .filter(|version| !version.is_empty())
        .map_or_else(|| python.display().to_string(), |version| format!("{version} ({})", python.display()))
}
