//! The WASI context every guest gets: no files, environment, arguments or sockets; a
//! seeded random source; clocks that read simulation time. With these, a run's fuel
//! use is the same every time.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

use rand::SeedableRng;
use rand::rngs::StdRng;
use wasmtime_wasi::{HostMonotonicClock, HostWallClock, WasiCtx, WasiCtxBuilder};

/// The seed of every random source a guest can read.
const RANDOM_SEED: u64 = 0x6d6f_7274_6172; // "mortar"

/// Wall-clock time at simulation start: 2000-01-01T00:00:00Z, seconds since the Unix epoch.
const SIMULATION_EPOCH_S: u64 = 946_684_800;

/// Simulated time in nanoseconds, shared between the work cell and the guest's clocks.
#[derive(Clone, Default)]
pub struct SimulationClock(Arc<AtomicU64>);

impl SimulationClock {
    /// Sets the simulated time since the start of the run.
    pub fn set_seconds(&self, seconds: f64) {
        // Saturating float-to-int conversion: negative or NaN becomes 0.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let nanos = (seconds * 1e9) as u64;
        self.0.store(nanos, Ordering::Relaxed);
    }

    /// The simulated time since the start of the run.
    pub(crate) fn nanos(&self) -> u64 {
        self.0.load(Ordering::Relaxed)
    }
}

impl HostMonotonicClock for SimulationClock {
    fn resolution(&self) -> u64 {
        1
    }

    fn now(&self) -> u64 {
        self.nanos()
    }
}

impl HostWallClock for SimulationClock {
    fn resolution(&self) -> Duration {
        Duration::from_nanos(1)
    }

    fn now(&self) -> Duration {
        Duration::from_secs(SIMULATION_EPOCH_S) + Duration::from_nanos(self.nanos())
    }
}

/// Builds the empty, deterministic WASI context.
pub fn empty_context(clock: &SimulationClock) -> WasiCtx {
    WasiCtxBuilder::new()
        .secure_random(StdRng::seed_from_u64(RANDOM_SEED))
        .insecure_random(StdRng::seed_from_u64(RANDOM_SEED.rotate_left(17)))
        .insecure_random_seed(u128::from(RANDOM_SEED))
        .wall_clock(clock.clone())
        .monotonic_clock(clock.clone())
        // No preopened folder is given, and no network use is permitted.
        .allow_tcp(false)
        .allow_udp(false)
        .allow_ip_name_lookup(false)
        .build()
}
