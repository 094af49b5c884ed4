//! Turning an exception that escaped the script into the WIT `failure` record.

use monty_types::{ExcType, MontyException};

use crate::mortar::robot::script::{Failure, FailureKind};
use crate::runner::Remembered;

/// Where the exception came from.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Parsing and compiling, before any of the script ran (`MontyRun::new`).
    Compile,
    /// Running the script.
    Run,
}

/// The CPython minor version whose builtins a script may expect (Monty follows 3.14).
const CPYTHON_MINOR: u8 = 14;

/// Builds the failure for an uncaught exception. An exception that is the one a refused
/// robot action raised counts as that action's error rather than as a generic runtime
/// error; one that says the interpreter lacks what the script uses is `unsupported`.
pub fn from_exception(exception: &MontyException, stage: Stage, filename: &str, remembered: Remembered) -> Failure {
    let summary = exception.summary();
    let refusal = remembered.last_refusal.filter(|refusal| stage == Stage::Run && refusal.summary == summary);
    let kind = if refusal.is_some() {
        FailureKind::Action
    } else if is_unsupported(exception, stage, &remembered.missing_modules) {
        match stage {
            Stage::Compile => FailureKind::UnsupportedSyntax,
            Stage::Run => FailureKind::UnsupportedFeature,
        }
    } else if exception.exc_type() == ExcType::SyntaxError {
        FailureKind::Syntax
    } else {
        FailureKind::Runtime
    };
    Failure {
        kind,
        message: explain(exception),
        line: refusal.as_ref().and_then(|refusal| refusal.line).or_else(|| innermost_line(exception, filename)),
        traceback: exception.to_string(),
        action_error: refusal.map(|refusal| refusal.error),
    }
}

/// Whether the exception says Monty lacks what the script uses, where CPython has it:
/// - compiling: Monty's `NotImplementedError` for syntax it refuses ("The monty syntax
///   parser does not yet support class inheritance and metaclasses"), and the one
///   `SyntaxError` it raises for syntax it lacks (`@=`, "... is not yet supported");
/// - running: `ModuleNotFoundError` for a module Monty does not provide (every import
///   of one asked the guest, which answered "not found"), `NameError` for a CPython
///   builtin Monty lacks (`input`, `super`, `callable`, ...), `AttributeError` for a
///   function Monty's own module or one of its types lacks ("module 'functools' has no
///   attribute 'wraps'", "type object 'datetime.datetime' has no attribute
///   'fromtimestamp'"), and `ImportError` for a name Monty's own module lacks
///   (`from typing import NamedTuple`: "cannot import name 'NamedTuple' from 'typing'"),
///   Monty's `NotImplementedError` for an option it lacks ("dataclass() does not yet
///   support the slots option") or for a robot call from inside a builtin's callback
///   (`map(get_pick_position, names)`, a `sorted` key: "cannot suspend in this
///   synchronous context"), and the `TypeError` of subscripting a `typing` alias it
///   does not implement (`List[float]`: "'typing._SpecialForm' object is not
///   subscriptable").
fn is_unsupported(exception: &MontyException, stage: Stage, missing_modules: &[String]) -> bool {
    let message = exception.message().unwrap_or_default();
    match (stage, exception.exc_type()) {
        (Stage::Compile, ExcType::NotImplementedError) => true,
        (Stage::Compile, ExcType::SyntaxError) => message.contains("not yet supported"),
        (Stage::Run, ExcType::ModuleNotFoundError) => {
            quoted_after(message, "No module named ").is_some_and(|module| missing_modules.iter().any(|m| m == module))
        }
        (Stage::Run, ExcType::NameError) => quoted_after(message, "name ")
            .is_some_and(|name| ruff_python_stdlib::builtins::is_python_builtin(name, CPYTHON_MINOR, false)),
        (Stage::Run, ExcType::AttributeError) => {
            let of_monty_module = |quoted: Option<&str>| {
                quoted
                    .and_then(|name| name.split('.').next())
                    .is_some_and(|module| monty::builtin_module_names().contains(&module))
            };
            (of_monty_module(quoted_after(message, "module "))
                || of_monty_module(quoted_after(message, "type object ")))
                && message.contains("' has no attribute '")
        }
        (Stage::Run, ExcType::ImportError) => message
            .strip_prefix("cannot import name '")
            .and_then(|rest| rest.split_once("' from "))
            .and_then(|(_, rest)| quoted_after(rest, ""))
            .and_then(|module| module.split('.').next())
            .is_some_and(|module| monty::builtin_module_names().contains(&module)),
        (Stage::Run, ExcType::NotImplementedError) => {
            message.contains("does not yet support")
                || message.contains("is not yet supported")
                || message.contains("cannot suspend in this synchronous context")
        }
        (Stage::Run, ExcType::TypeError) => message.starts_with("'typing.") && message.contains("not subscriptable"),
        _ => false,
    }
}

/// The text between single quotes right after `prefix` at the start of `message`:
/// `quoted_after("name 'x' is not defined", "name ")` is `x`.
fn quoted_after<'m>(message: &'m str, prefix: &str) -> Option<&'m str> {
    let rest = message.strip_prefix(prefix)?.strip_prefix('\'')?;
    rest.split_once('\'').map(|(quoted, _)| quoted)
}

/// The line of the innermost frame in the script that has one; failing that, of any
/// frame (one in `eval()` or `exec()` text).
fn innermost_line(exception: &MontyException, filename: &str) -> Option<u32> {
    let frames = exception.traceback();
    let line_in = |in_script: bool| {
        frames
            .iter()
            .rev()
            .filter(|frame| !in_script || frame.filename == filename)
            .map(|frame| frame.start.line)
            .find(|line| *line > 0)
    };
    line_in(true).or_else(|| line_in(false))
}

/// The exception's summary as CPython writes it, `str()` of the exception after its
/// type. They differ for a KeyError: CPython's `str()` of one is the repr of its key
/// (`KeyError: 'brick_14'`), Monty keeps the key as text, written without its quotes.
/// A key that reads as a number, a tuple, None, True or False stays as it is (one of
/// those is what it was, far more likely than a string that looks like one).
fn summary(exception: &MontyException) -> String {
    match (exception.exc_type(), exception.message()) {
        (ExcType::KeyError, Some(key)) if !reads_as_other_than_text(key) => {
            format!("KeyError: {}", monty_types::StringRepr(key))
        }
        _ => exception.summary(),
    }
}

/// Whether `text` is how Python writes a number, a tuple, None, True or False.
fn reads_as_other_than_text(text: &str) -> bool {
    let number = text.parse::<f64>().is_ok() && text.chars().any(|c| c.is_ascii_digit());
    number || matches!(text, "None" | "True" | "False") || (text.starts_with('(') && text.ends_with(')'))
}

/// The exception's summary, with a note where wasm32's limits explain it: a size
/// that does not fit a 32-bit index is beyond what the sandbox's memory can hold.
fn explain(exception: &MontyException) -> String {
    let summary = summary(exception);
    let oversized = exception.exc_type() == ExcType::OverflowError
        && exception.message().is_some_and(|m| m.contains("index-sized integer"));
    if oversized { format!("{summary} (the size asked for is beyond the sandbox's memory)") } else { summary }
}
