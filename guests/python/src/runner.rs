//! Drives one script through Monty: answers each suspension (a robot call, a name
//! lookup, an OS request) until the script completes or an exception escapes.

use monty::{MontyRun, RunProgress};
use monty_types::{
    CompileOptions, ExcType, ExtFunctionResult, MontyException, MontyObject, NameLookupResult, PrintWriter,
    ResourceLimits, ResourceTracker,
};

use crate::api::{self, CallError};
use crate::failure;
use crate::lines;
use crate::mortar::robot::console;
use crate::mortar::robot::script::{Failure, ScriptLimits};
use crate::mortar::robot::types::ActionError;
use crate::printer::HostPrinter;
use crate::skill_call::Skills;

/// The last action error handed to the script as an exception, to recognise it if it
/// escapes uncaught.
struct LastRefusal {
    summary: String,
    error: ActionError,
}

/// Runs `source` to completion.
pub fn run(source: String, filename: &str, limits: &ScriptLimits) -> Result<(), Failure> {
    let mut printer = HostPrinter::default();
    let mut last_refusal: Option<LastRefusal> = None;
    let outcome = drive(source, filename, limits, &mut printer, &mut last_refusal);
    printer.flush();
    outcome.map_err(|exception| {
        let summary = exception.summary();
        let refusal = last_refusal.filter(|refusal| refusal.summary == summary);
        let mut failure = failure::from_exception(&exception, refusal.is_some());
        failure.action_error = refusal.map(|refusal| refusal.error);
        failure
    })
}

fn drive(
    source: String,
    filename: &str,
    script_limits: &ScriptLimits,
    printer: &mut HostPrinter,
    last_refusal: &mut Option<LastRefusal>,
) -> Result<(), MontyException> {
    let skills = Skills::load();
    let is_host_function = |name: &str| api::is_robot_function(name) || skills.offers(name);
    let runner =
        MontyRun::new(lines::instrument(&source, is_host_function), filename, Vec::new(), CompileOptions::default())?;
    let limits = ResourceLimits {
        // Without monty's allocator this bounds up-front allocations (`[0] * 10**9`);
        // the host's memory limit bounds everything.
        max_memory: usize::try_from(script_limits.memory_bytes).ok(),
        max_recursion_depth: script_limits.max_recursion_depth as usize,
        // The host counts and caps robot calls; the interpreter need not.
        max_suspensions: usize::MAX,
        ..ResourceLimits::default()
    };
    let mut progress = runner.start(Vec::new(), ResourceTracker::new(limits), PrintWriter::Callback(printer))?;
    loop {
        progress = match progress {
            RunProgress::Complete(_) => return Ok(()),
            RunProgress::NameLookup(lookup) => {
                let answer = if is_host_function(&lookup.name) {
                    NameLookupResult::Value(MontyObject::Function { name: lookup.name.clone(), docstring: None })
                } else {
                    NameLookupResult::Undefined
                };
                lookup.resume(answer, PrintWriter::Callback(printer))?
            }
            RunProgress::FunctionCall(call) => {
                printer.flush();
                let kwargs = take_line(&call.kwargs);
                let result = if skills.offers(&call.function_name) {
                    match skills.call(&call.function_name, &call.args, &kwargs) {
                        Ok(value) => ExtFunctionResult::Return(value),
                        Err(exception) => ExtFunctionResult::Error(exception),
                    }
                } else {
                    robot_call(&call.function_name, &call.args, &kwargs, last_refusal)
                };
                call.resume(result, PrintWriter::Callback(printer))?
            }
            RunProgress::OsCall(call) => {
                let denied = MontyException::new(
                    ExcType::PermissionError,
                    Some(format!(
                        "{}: robot programs have no file, environment, network or clock access",
                        call.function_call
                    )),
                );
                call.resume(ExtFunctionResult::Error(denied), PrintWriter::Callback(printer))?
            }
            RunProgress::ResolveFutures(pending) => {
                let unsupported =
                    MontyException::new(ExcType::RuntimeError, Some("async robot calls are not supported".to_owned()));
                pending.abort(unsupported, PrintWriter::Callback(printer))?
            }
        };
    }
}

/// Calls a robot function; a refusal becomes the exception the script sees, and is
/// remembered to be recognised if it escapes.
fn robot_call(
    name: &str,
    args: &[MontyObject],
    kwargs: &[(MontyObject, MontyObject)],
    last_refusal: &mut Option<LastRefusal>,
) -> ExtFunctionResult {
    match api::call(name, args, kwargs) {
        Ok(value) => ExtFunctionResult::Return(value),
        Err(CallError::Python(exception)) => ExtFunctionResult::Error(exception),
        Err(CallError::Action(error)) => {
            let exception = api::exception_for(name, &error);
            *last_refusal = Some(LastRefusal { summary: exception.summary(), error });
            ExtFunctionResult::Error(exception)
        }
    }
}

/// The keyword arguments without the line marker; the marker's line goes to the host.
fn take_line(kwargs: &[(MontyObject, MontyObject)]) -> Vec<(MontyObject, MontyObject)> {
    let is_marker = |key: &MontyObject| matches!(key, MontyObject::String(k) if k == lines::MARKER);
    for (key, value) in kwargs {
        if let (true, MontyObject::Int(line)) = (is_marker(key), value) {
            console::source_line(u32::try_from(*line).unwrap_or(0));
        }
    }
    kwargs.iter().filter(|(key, _)| !is_marker(key)).cloned().collect()
}
