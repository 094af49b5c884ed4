//! Drives one script through Monty: answers each suspension (a robot call, a name
//! lookup, an OS request) until the script completes or an exception escapes.

use monty::{MontyRun, RunProgress};
use monty_types::{
    CompileOptions, DateTimeSource, ExcType, ExtFunctionResult, MontyException, MontyObject, NameLookupResult,
    OsFunctionCall, OsPolicy, PrintWriter, ProcessTime, RandomStart, ResourceLimits, ResourceTracker, SandboxTimeZone,
    SleepMode, SourceRange, UrandomArgs,
};

use crate::api::{self, CallError};
use crate::clock::ScriptClock;
use crate::failure::{self, Stage};
use crate::mortar::robot::console;
use crate::mortar::robot::script::{Failure, ScriptLimits};
use crate::mortar::robot::types::ActionError;
use crate::printer::HostPrinter;
use crate::skill_call::Skills;

/// The most bytes one `os.urandom()` call may ask for.
const MAX_URANDOM_BYTES: u64 = 1 << 20;

/// What the run remembers to explain an exception that escapes it.
#[derive(Default)]
pub struct Remembered {
    /// The last action error handed to the script as an exception, to recognise it if it
    /// escapes uncaught.
    pub last_refusal: Option<LastRefusal>,
    /// The modules the script imported that Monty does not provide (each raised
    /// ModuleNotFoundError in the script).
    pub missing_modules: Vec<String>,
}

/// An action error handed to the script as an exception.
pub struct LastRefusal {
    pub summary: String,
    pub error: ActionError,
    /// The script line of the refused call: the line the failure names if the refusal
    /// escapes, as CPython names it (Monty's traceback of an exception that passed an
    /// `except` clause of another type names a line of that clause instead).
    pub line: Option<u32>,
}

/// Runs `source` to completion.
pub fn run(source: String, filename: &str, limits: &ScriptLimits) -> Result<(), Failure> {
    let source = universal_newlines(source);
    if let Some(failure) = crate::module_syntax::check(&source, filename) {
        return Err(failure);
    }
    let mut printer = HostPrinter::default();
    let mut remembered = Remembered::default();
    let outcome = drive(source, filename, limits, &mut printer, &mut remembered);
    printer.flush();
    outcome.map_err(|(stage, exception)| failure::from_exception(&exception, stage, filename, remembered))
}

/// The source with every line break a `\n`: Python reads `\r\n` and a lone `\r` as one
/// (CPython's tokenizer translates them), Monty counts lines by `\n` only.
fn universal_newlines(source: String) -> String {
    if source.contains('\r') { source.replace("\r\n", "\n").replace('\r', "\n") } else { source }
}

fn drive(
    source: String,
    filename: &str,
    script_limits: &ScriptLimits,
    printer: &mut HostPrinter,
    remembered: &mut Remembered,
) -> Result<(), (Stage, MontyException)> {
    let skills = Skills::load();
    let is_host_function = |name: &str| api::is_robot_function(name) || skills.offers(name);
    let lines = LineIndex::new(&source, filename);
    let runner = MontyRun::new(source, filename, Vec::new(), CompileOptions::default())
        .map_err(|exception| (Stage::Compile, exception))?
        .with_os_policy(os_policy());
    let limits = ResourceLimits {
        // Without monty-alloc as the global allocator Monty cannot see live memory, so
        // this bounds single up-front allocations (`[0] * 10**9`, `'x' * 10**9`); the
        // host's memory limit bounds everything.
        max_memory: usize::try_from(script_limits.memory_bytes).ok(),
        max_recursion_depth: script_limits.max_recursion_depth as usize,
        // The host counts and caps robot calls; the interpreter need not.
        max_suspensions: usize::MAX,
        ..ResourceLimits::default()
    };
    let clock = ScriptClock;
    let run_error = |exception| (Stage::Run, exception);
    let mut progress =
        runner.start(Vec::new(), ResourceTracker::new(limits), PrintWriter::Callback(printer)).map_err(run_error)?;
    loop {
        progress = match progress {
            RunProgress::Complete(_) => return Ok(()),
            // A name the script reads but never binds, not in a call (`f = move_to`).
            RunProgress::NameLookup(lookup) => {
                let answer = if lookup.object_id().is_none() && is_host_function(&lookup.name) {
                    NameLookupResult::Value(MontyObject::function(lookup.name.clone(), None))
                } else {
                    NameLookupResult::Undefined
                };
                lookup.resume(answer, PrintWriter::Callback(printer))
            }
            // Calling a name the script never binds suspends as a call, with no lookup
            // first: robot and skill functions go to the host, any other name
            // (`teleport(p)`) is a NameError.
            RunProgress::FunctionCall(call) if !is_host_function(&call.function_name) => {
                let name = call.function_name.clone();
                call.resume(ExtFunctionResult::NotFound(name), PrintWriter::Callback(printer))
            }
            RunProgress::FunctionCall(call) => {
                printer.flush();
                let line = lines.line_of(&call.position);
                if let Some(line) = line {
                    console::source_line(line);
                }
                let args: Vec<MontyObject> = call.args.args().map(|arg| arg.to_owned()).collect();
                let kwargs: Vec<(MontyObject, MontyObject)> =
                    call.args.kwargs().map(|(key, value)| (key.to_owned(), value.to_owned())).collect();
                let result = if skills.offers(&call.function_name) {
                    match skills.call(&call.function_name, &args, &kwargs) {
                        Ok(value) => ExtFunctionResult::Return(value),
                        Err(exception) => ExtFunctionResult::Error(exception),
                    }
                } else {
                    robot_call(&call.function_name, &args, &kwargs, line, &mut remembered.last_refusal)
                };
                call.resume(result, PrintWriter::Callback(printer))
            }
            RunProgress::OsCall(call) => {
                let line = lines.line_of(&call.position);
                if let Some(line) = line {
                    console::source_line(line);
                }
                call.resume_with(PrintWriter::Callback(printer), |request| {
                    answer_os_call(request, &clock, line, remembered)
                })
            }
            RunProgress::ResolveFutures(pending) => {
                // Every robot call is answered at once, so no future is ever pending.
                let unsupported =
                    MontyException::new(ExcType::RuntimeError, Some("async robot calls are not supported".to_owned()));
                pending.abort(unsupported, PrintWriter::Callback(printer))
            }
        }
        .map_err(run_error)?;
    }
}

/// Clocks, sleeps and randomness as the sandbox serves them: the clocks and sleeps come
/// to the guest (`CallHost`), which answers from the simulated clock; `random` seeds
/// itself from OS entropy, which is WASI random, seeded by the host.
fn os_policy() -> OsPolicy {
    OsPolicy {
        datetime: DateTimeSource::CallHost,
        timezone: SandboxTimeZone::utc(),
        sleep: SleepMode::CallHost,
        process_time: ProcessTime::Zero,
        random_start: RandomStart::System,
    }
}

/// Answers an OS request: clocks from the simulated clock, sleeps by the host (the robot
/// stands still while simulated time passes; a refused one is a refusal like a robot
/// call's), entropy from WASI random, imports of modules Monty lacks as not found, and
/// everything else (files, environment, network) with PermissionError.
fn answer_os_call(
    request: OsFunctionCall,
    clock: &ScriptClock,
    line: Option<u32>,
    remembered: &mut Remembered,
) -> ExtFunctionResult {
    let answer = match request {
        OsFunctionCall::Time(_) => Ok(MontyObject::float(clock.unix_seconds())),
        OsFunctionCall::DateToday => clock.today(),
        OsFunctionCall::DateTimeNow(tz) => clock.datetime_now(tz),
        OsFunctionCall::Sleep(delay)
        | OsFunctionCall::SystemSleep(delay)
        | OsFunctionCall::AsyncSleep(delay)
        | OsFunctionCall::AsyncSystemSleep(delay) => console::sleep(delay.as_secs_f64())
            .map(|()| MontyObject::none())
            .map_err(|error| refusal("time.sleep", error, line, &mut remembered.last_refusal)),
        OsFunctionCall::Urandom(UrandomArgs { size }) => entropy(size),
        OsFunctionCall::Import(module) => {
            remembered.missing_modules.push(module.clone());
            return ExtFunctionResult::NotFound(module);
        }
        OsFunctionCall::ImportStubs(_) => return ExtFunctionResult::NotFound(String::new()),
        other => Err(denied(&other)),
    };
    answer.map_or_else(ExtFunctionResult::Error, ExtFunctionResult::Return)
}

/// `os.urandom(size)`: bytes from WASI random.
fn entropy(size: u64) -> Result<MontyObject, MontyException> {
    let too_many = || {
        MontyException::new(
            ExcType::MemoryError,
            Some(format!("os.urandom({size}): at most {MAX_URANDOM_BYTES} bytes")),
        )
    };
    let size = usize::try_from(size).ok().filter(|&size| size as u64 <= MAX_URANDOM_BYTES).ok_or_else(too_many)?;
    let mut bytes = vec![0; size];
    getrandom::fill(&mut bytes).map_err(|error| MontyException::new(ExcType::OSError, Some(error.to_string())))?;
    Ok(MontyObject::bytes(bytes))
}

/// The PermissionError for an OS request the sandbox does not serve.
fn denied(request: &OsFunctionCall) -> MontyException {
    let what = match request.fs_primary_path() {
        Some(path) => format!("{}('{path}')", request.name()),
        None => request.name().to_owned(),
    };
    MontyException::new(
        ExcType::PermissionError,
        Some(format!("{what}: robot programs have no file, environment or network access")),
    )
}

/// The exception the script sees for a refusal of `name`, remembered to be recognised
/// if it escapes.
fn refusal(
    name: &str,
    error: ActionError,
    line: Option<u32>,
    last_refusal: &mut Option<LastRefusal>,
) -> MontyException {
    let exception = api::exception_for(name, &error);
    *last_refusal = Some(LastRefusal { summary: exception.summary(), error, line });
    exception
}

/// Calls a robot function; a refusal becomes the exception the script sees, and is
/// remembered to be recognised if it escapes.
fn robot_call(
    name: &str,
    args: &[MontyObject],
    kwargs: &[(MontyObject, MontyObject)],
    line: Option<u32>,
    last_refusal: &mut Option<LastRefusal>,
) -> ExtFunctionResult {
    match api::call(name, args, kwargs) {
        Ok(value) => ExtFunctionResult::Return(value),
        Err(CallError::Python(exception)) => ExtFunctionResult::Error(exception),
        Err(CallError::Action(error)) => ExtFunctionResult::Error(refusal(name, error, line, last_refusal)),
        // The host counted it as the invalid argument it remembers here, so that if the
        // TypeError escapes it is that refusal, not a second error.
        Err(CallError::Unbound(message)) => {
            let exception = MontyException::new(ExcType::TypeError, Some(message.clone()));
            let error = ActionError::InvalidArgument(message);
            *last_refusal = Some(LastRefusal { summary: exception.summary(), error, line });
            ExtFunctionResult::Error(exception)
        }
    }
}

/// Byte offsets to 1-based lines in the script, for the positions Monty reports.
struct LineIndex {
    /// The file name as a position carries it (Monty cuts long names).
    filename: String,
    /// Offsets of the script's line breaks.
    newlines: Vec<usize>,
}

impl LineIndex {
    fn new(source: &str, filename: &str) -> Self {
        Self {
            filename: SourceRange::new(filename, 0, 0).filename,
            newlines: source.match_indices('\n').map(|(at, _)| at).collect(),
        }
    }

    /// The line `position` starts on, if it is in the script (a call inside `eval()`
    /// or `exec()` text has a position in that text, not in the script).
    fn line_of(&self, position: &SourceRange) -> Option<u32> {
        if position.filename != self.filename {
            return None;
        }
        let start = usize::try_from(position.start).ok()?;
        u32::try_from(self.newlines.partition_point(|&at| at < start) + 1).ok()
    }
}
