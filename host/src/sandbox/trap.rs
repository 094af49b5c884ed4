//! Why a guest stopped abnormally, in words a user understands.

use serde::Serialize;
use wasmtime::Trap;

use crate::sandbox::limits::Limits;

/// The host refused a robot call because the run made too many.
#[derive(Debug, thiserror::Error)]
#[error("the program made more than {0} robot API calls")]
pub struct HostCallLimitExceeded(pub u64);

/// The host's work for the run was stopped: its budget or the run's deadline ran out
/// while it planned, swept or simulated (see work.rs).
#[derive(Debug, thiserror::Error)]
#[error("{message}")]
pub struct HostWorkStopped {
    pub stop: crate::work::Stop,
    pub message: String,
}

/// The classes of abnormal ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TrapKind {
    OutOfFuel,
    OutOfMemory,
    StackOverflow,
    Deadline,
    HostCallLimit,
    /// The host's work for the program (planning, sweeps, physics) passed its budget.
    HostWorkLimit,
    /// Whoever started the run cancelled it (an MCP client, say).
    Cancelled,
    GuestPanic,
    Other,
}

/// A classified trap.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct TrapReport {
    pub kind: TrapKind,
    pub message: String,
}

/// Classifies the error a guest call returned. `subject` names the guest in the message
/// ("the program", "the skill 'courses'"); `memory_refused_at` is the size of a memory
/// growth the limiter refused during the run, if any.
pub fn classify(
    error: &wasmtime::Error,
    subject: &str,
    limits: &Limits,
    memory_refused_at: Option<usize>,
) -> TrapReport {
    if let Some(limit) = error.downcast_ref::<HostCallLimitExceeded>() {
        return report(TrapKind::HostCallLimit, format!("{limit}; the run was stopped"));
    }
    if let Some(stopped) = error.downcast_ref::<HostWorkStopped>() {
        let kind = match stopped.stop {
            crate::work::Stop::Budget(_) => TrapKind::HostWorkLimit,
            crate::work::Stop::Deadline => TrapKind::Deadline,
        };
        return report(kind, format!("{}; the run was stopped", stopped.message));
    }
    if let Some(refused) = error.downcast_ref::<crate::sandbox::simulated_waits::WaitRefused>() {
        return report(TrapKind::Other, format!("{subject} {refused}; the run was stopped"));
    }
    if error.downcast_ref::<crate::sandbox::cancel::Cancelled>().is_some() {
        return report(TrapKind::Cancelled, format!("{subject} was cancelled before it ended; the run was stopped"));
    }
    let trap = error.downcast_ref::<Trap>().copied();
    let mib = |bytes: usize| bytes as f64 / f64::from(1 << 20);
    match (trap, memory_refused_at) {
        (Some(Trap::OutOfFuel), _) => report(
            TrapKind::OutOfFuel,
            format!(
                "{subject} ran out of fuel: it used up its budget of {} instructions (an endless loop, or far too much computation)",
                limits.fuel
            ),
        ),
        (Some(Trap::Interrupt), _) => {
            report(TrapKind::Deadline, format!("{subject} passed the wall-clock deadline of {} ms", limits.deadline_ms))
        }
        (Some(Trap::StackOverflow), _) => {
            report(TrapKind::StackOverflow, format!("{subject} overflowed its stack (recursion or nesting too deep)"))
        }
        (_, Some(requested)) => report(
            TrapKind::OutOfMemory,
            format!(
                "{subject} ran out of memory: the limit is {:.0} MiB and a growth to {:.1} MiB was refused",
                mib(limits.memory_bytes),
                mib(requested)
            ),
        ),
        (Some(Trap::UnreachableCodeReached), None) => report(
            TrapKind::GuestPanic,
            format!("{subject} aborted: a panic, an abort or an unreachable instruction in the guest"),
        ),
        (Some(other), None) => report(TrapKind::Other, format!("{subject} trapped: {other}")),
        (None, None) => report(TrapKind::Other, format!("{subject} failed: {error:#}")),
    }
}

fn report(kind: TrapKind, message: String) -> TrapReport {
    TrapReport { kind, message }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasmtime::{Config, Engine, Instance, Module, Store};

    /// Runs the export `run` of a core module under the sandbox's engine settings.
    fn trap_of(wat: &str, fuel: u64) -> wasmtime::Error {
        let mut config = Config::new();
        config.consume_fuel(true).max_wasm_stack(crate::sandbox::limits::WASM_STACK_BYTES);
        let engine = Engine::new(&config).expect("engine");
        let module = Module::new(&engine, wat::parse_str(wat).expect("wat")).expect("module");
        let mut store = Store::new(&engine, ());
        store.set_fuel(fuel).expect("fuel");
        let instance = Instance::new(&mut store, &module, &[]).expect("instance");
        let run = instance.get_typed_func::<(), ()>(&mut store, "run").expect("run");
        run.call(&mut store, ()).expect_err("traps")
    }

    #[test]
    fn endless_recursion_is_a_stack_overflow() {
        let error = trap_of(r#"(module (func $run (export "run") call $run))"#, u64::MAX);
        let report = classify(&error, "the program", &Limits::default(), None);
        assert_eq!(report.kind, TrapKind::StackOverflow);
        assert!(report.message.contains("overflowed"), "{}", report.message);
    }

    #[test]
    fn an_endless_loop_is_out_of_fuel() {
        let error = trap_of(r#"(module (func (export "run") (loop br 0)))"#, 1_000_000);
        assert_eq!(classify(&error, "the program", &Limits::default(), None).kind, TrapKind::OutOfFuel);
    }

    #[test]
    fn an_abort_after_a_refused_growth_is_out_of_memory_and_otherwise_a_guest_panic() {
        let error = trap_of(r#"(module (func (export "run") unreachable))"#, u64::MAX);
        assert_eq!(classify(&error, "the program", &Limits::default(), None).kind, TrapKind::GuestPanic);
        let report = classify(&error, "the program", &Limits::default(), Some(300 << 20));
        assert_eq!(report.kind, TrapKind::OutOfMemory);
        assert!(
            report.message.contains("the limit is 256 MiB and a growth to 300.0 MiB was refused"),
            "{}",
            report.message
        );
    }
}
