//! Precompiling a component for the run-time engine (same settings, from
//! engine_config.rs), cached in the build folder by the SHA-256 of the component and
//! the engine's compatibility hash: a rebuild of the host does not recompile it.

use std::hash::{Hash, Hasher};
use std::path::Path;

use wasmtime::Engine;

use crate::engine_config;
use mortar_interpreters::support::{digest, fail, write_atomically};

pub fn engine() -> Engine {
    Engine::new(&engine_config::config()).unwrap_or_else(|error| fail(&format!("cannot set up wasmtime: {error}")))
}

/// The precompiled form of `wasm`, from `cache_dir` or compiled now (and kept there).
pub fn cached(engine: &Engine, wasm: &[u8], cache_dir: &Path) -> Result<Vec<u8>, String> {
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    engine.precompile_compatibility_hash().hash(&mut hasher);
    let engine_key = hasher.finish().to_le_bytes();
    let key = digest([wasm, engine_key.as_slice()]);
    let file = cache_dir.join(format!("{key}.cwasm"));
    // The build folder is the builder's own: what it holds is what this step wrote.
    if let Ok(bytes) = std::fs::read(&file) {
        return Ok(bytes);
    }
    let bytes = engine.precompile_component(wasm).map_err(|error| format!("{error:#}"))?;
    write_atomically(&file, &bytes).map_err(|error| format!("{}: {error}", file.display()))?;
    Ok(bytes)
}
