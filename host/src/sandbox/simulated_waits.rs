//! WASI's monotonic clock as the guest's one way to wait, in simulated time only.
//!
//! wasmtime-wasi's own `subscribe-duration` and `subscribe-instant` make pollables
//! that a blocking `wasi:io/poll` waits on in real time, inside a host call where
//! neither the epoch deadline nor cancellation can reach. Here a subscription is a
//! robot standing still (the same action as `console.sleep`, counted in the trace and
//! the working time), and its pollable is ready at once: once it is made, the
//! simulated clock already reads the instant it waits for. A wait the cell refuses
//! (longer than an hour, say) ends the run with the cell's reason.

use std::future::Future;
use std::pin::Pin;

use wasmtime::component::{HasData, Linker, Resource, ResourceTable};
use wasmtime_wasi::p2::bindings::clocks::monotonic_clock::{self, Duration, Instant};
use wasmtime_wasi::p2::{DynPollable, Pollable, subscribe};

use super::SessionState;
use crate::api::ApiHost;
use crate::sandbox::bindings::mortar::robot::console::Host as _;
use crate::sandbox::bindings::mortar::robot::types::ActionError;

/// A guest's wait on the monotonic clock was refused by the work cell.
#[derive(Debug, thiserror::Error)]
#[error("waited {seconds} s on WASI's monotonic clock, which the cell refused: {reason}")]
pub struct WaitRefused {
    pub seconds: f64,
    pub reason: String,
}

/// Links the simulated monotonic clock over the one wasmtime-wasi linked, which it
/// shadows name for name (so components importing any 0.2 version get it).
pub fn link(linker: &mut Linker<SessionState>) -> wasmtime::Result<()> {
    linker.allow_shadowing(true);
    let linked = monotonic_clock::add_to_linker::<SessionState, SimulatedClock>(linker, |state| SimulatedClockView {
        table: &mut state.table,
        api: &mut state.api,
    });
    linker.allow_shadowing(false);
    linked
}

struct SimulatedClock;

impl HasData for SimulatedClock {
    type Data<'a> = SimulatedClockView<'a>;
}

/// What the clock's functions reach of a guest's state.
pub struct SimulatedClockView<'a> {
    table: &'a mut ResourceTable,
    api: &'a mut ApiHost,
}

impl SimulatedClockView<'_> {
    fn now_nanos(&self) -> u64 {
        self.api.session().lock().clock().nanos()
    }

    /// Stands the robot still for `nanos` of simulated time, then hands out a pollable
    /// that is already ready.
    fn wait(&mut self, nanos: u64) -> wasmtime::Result<Resource<DynPollable>> {
        if nanos > 0 {
            let seconds = nanos as f64 / 1e9;
            if let Err(error) = self.api.sleep(seconds)? {
                let reason = match error {
                    ActionError::InvalidArgument(message) | ActionError::LimitExceeded(message) => message,
                    other => format!("{other:?}"),
                };
                return Err(wasmtime::Error::new(WaitRefused { seconds, reason }));
            }
        }
        let ready = self.table.push(Elapsed)?;
        subscribe(self.table, ready)
    }
}

impl monotonic_clock::Host for SimulatedClockView<'_> {
    fn now(&mut self) -> wasmtime::Result<Instant> {
        Ok(self.now_nanos())
    }

    fn resolution(&mut self) -> wasmtime::Result<Duration> {
        Ok(1)
    }

    fn subscribe_instant(&mut self, when: Instant) -> wasmtime::Result<Resource<DynPollable>> {
        let nanos = when.saturating_sub(self.now_nanos());
        self.wait(nanos)
    }

    fn subscribe_duration(&mut self, duration: Duration) -> wasmtime::Result<Resource<DynPollable>> {
        self.wait(duration)
    }
}

/// A wait whose time has come: the simulated clock was advanced when it was made.
struct Elapsed;

impl Pollable for Elapsed {
    fn ready<'a, 'f>(&'a mut self) -> Pin<Box<dyn Future<Output = ()> + Send + 'f>>
    where
        'a: 'f,
        Self: 'f,
    {
        Box::pin(std::future::ready(()))
    }
}
