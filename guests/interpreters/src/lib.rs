//! The built-in Python interpreters as WebAssembly components, built from source by this
//! crate's build script (build/main.rs), and what the build steps share. The host's build
//! script reads the components and precompiles them for the engine that runs them.

pub mod support;

/// The Monty interpreter's component.
pub const MONTY_WASM: &str = concat!(env!("OUT_DIR"), "/monty.wasm");

/// The CPython interpreter's component; an empty file when built without CPython.
pub const CPYTHON_WASM: &str = concat!(env!("OUT_DIR"), "/cpython.wasm");

/// The folder of the guests' builds and caches, shared by every host profile
/// (`target/guest`, or under `CARGO_TARGET_DIR`).
pub const GUEST_DIR: &str = env!("MORTAR_GUEST_DIR");
