//! The wasmtime settings of every engine that runs guests, in one place. The host's
//! sandbox uses them at run time and the build script (which includes this file)
//! uses them to precompile the built-in interpreters, so precompiled code always fits
//! the engine that loads it.

/// Largest wasm stack, bytes; an engine setting, the same for every run.
pub const WASM_STACK_BYTES: usize = 1 << 20;

/// Component model on; fuel and epoch interruption, which bound every run; the stack limit.
pub fn config() -> wasmtime::Config {
    config_with_fuel(true)
}

/// [`config`], or without fuel (`fuel` false): epoch interruption alone, which only
/// `mortar bench --compare` uses, to measure what counting fuel costs.
pub fn config_with_fuel(fuel: bool) -> wasmtime::Config {
    let mut config = wasmtime::Config::new();
    config.wasm_component_model(true).consume_fuel(fuel).epoch_interruption(true).max_wasm_stack(WASM_STACK_BYTES);
    config
}
