//! Monty as a native program: the baseline of `mortar bench --compare`. Runs a Python
//! program with stub robot functions (each returns the fixed value the stub file gives
//! it, as JSON) under the same resource limits the sandboxed interpreter sets, and
//! prints each run's time in milliseconds, one per line, so that the bench measures
//! the sandbox's tax and nothing else.
//!
//! Usage: mortar-monty-native STUBS.json PROGRAM.py ITERATIONS

use std::borrow::Cow;
use std::collections::HashMap;
use std::process::ExitCode;
use std::time::Instant;

use monty::{MontyRun, RunProgress};
use monty_types::{
    CompileOptions, ExcType, ExtFunctionResult, MontyException, MontyObject, NameLookupResult, PrintWriter,
    PrintWriterCallback, ResourceLimits, ResourceTracker,
};

/// The limits the sandboxed interpreter runs with by default (mortar's `Limits`).
const MAX_MEMORY_BYTES: usize = 256 << 20;
const MAX_RECURSION_DEPTH: usize = 200;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [stubs, program, iterations] = args.as_slice() else {
        eprintln!("usage: mortar-monty-native STUBS.json PROGRAM.py ITERATIONS");
        return ExitCode::from(2);
    };
    let stubs = match read(stubs).and_then(|text| parse_stubs(&text).map_err(|e| format!("{stubs}: {e}"))) {
        Ok(stubs) => stubs,
        Err(message) => return fail(&message),
    };
    let source = match read(program) {
        Ok(source) => source,
        Err(message) => return fail(&message),
    };
    let Ok(iterations) = iterations.parse::<usize>() else {
        return fail(&format!("ITERATIONS must be a number, got {iterations:?}"));
    };
    for _ in 0..iterations.max(1) {
        let started = Instant::now();
        if let Err(message) = run(&source, program, &stubs) {
            return fail(&format!("{program}: {message}"));
        }
        println!("{:.4}", started.elapsed().as_secs_f64() * 1000.0);
    }
    ExitCode::SUCCESS
}

fn fail(message: &str) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(1)
}

fn read(path: &str) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))
}

/// The stub file: a JSON object from function name to the value it returns (null,
/// a bool, a number, or a list of numbers).
fn parse_stubs(text: &str) -> Result<HashMap<String, MontyObject>, String> {
    let serde_json::Value::Object(entries) = serde_json::from_str(text).map_err(|e| e.to_string())? else {
        return Err("the stubs must be a JSON object".into());
    };
    entries
        .into_iter()
        .map(|(name, value)| to_python(&value).map(|v| (name.clone(), v)).ok_or(name))
        .collect::<Result<_, _>>()
        .map_err(|name| format!("stub {name}: not null, a bool, a number or a list of those"))
}

fn to_python(value: &serde_json::Value) -> Option<MontyObject> {
    Some(match value {
        serde_json::Value::Null => MontyObject::none(),
        serde_json::Value::Bool(flag) => MontyObject::bool(*flag),
        serde_json::Value::Number(number) => MontyObject::float(number.as_f64()?),
        serde_json::Value::Array(items) => MontyObject::list(items.iter().map(to_python).collect::<Option<Vec<_>>>()?),
        _ => return None,
    })
}

/// Runs the program once: a stub's call returns its value, printing goes nowhere.
fn run(source: &str, filename: &str, stubs: &HashMap<String, MontyObject>) -> Result<(), String> {
    let shown = |e: MontyException| format!("{e:?}");
    let mut sink = Sink;
    let runner = MontyRun::new(source.to_owned(), filename, Vec::new(), CompileOptions::default()).map_err(shown)?;
    let limits = ResourceLimits {
        max_memory: Some(MAX_MEMORY_BYTES),
        max_recursion_depth: MAX_RECURSION_DEPTH,
        max_suspensions: usize::MAX,
        ..ResourceLimits::default()
    };
    let mut progress =
        runner.start(Vec::new(), ResourceTracker::new(limits), PrintWriter::Callback(&mut sink)).map_err(shown)?;
    loop {
        progress = match progress {
            RunProgress::Complete(_) => return Ok(()),
            RunProgress::NameLookup(lookup) => {
                let answer = if stubs.contains_key(&lookup.name) {
                    NameLookupResult::Value(MontyObject::function(lookup.name.clone(), None))
                } else {
                    NameLookupResult::Undefined
                };
                lookup.resume(answer, PrintWriter::Callback(&mut sink))
            }
            RunProgress::FunctionCall(call) => {
                let result = match stubs.get(&call.function_name) {
                    Some(value) => ExtFunctionResult::Return(value.clone()),
                    None => ExtFunctionResult::NotFound(call.function_name.clone()),
                };
                call.resume(result, PrintWriter::Callback(&mut sink))
            }
            RunProgress::OsCall(call) => call.resume_with(PrintWriter::Callback(&mut sink), |_| {
                ExtFunctionResult::Error(MontyException::new(ExcType::PermissionError, None))
            }),
            RunProgress::ResolveFutures(pending) => pending.abort(
                MontyException::new(ExcType::RuntimeError, Some("no futures".into())),
                PrintWriter::Callback(&mut sink),
            ),
        }
        .map_err(shown)?;
    }
}

/// Where `print()` goes: nowhere (the sandbox keeps it; the cost of that is the host's).
struct Sink;

impl PrintWriterCallback for Sink {
    fn stdout_write(&mut self, _output: Cow<'_, str>) -> Result<(), MontyException> {
        Ok(())
    }

    fn stdout_push(&mut self, _end: char) -> Result<(), MontyException> {
        Ok(())
    }
}
