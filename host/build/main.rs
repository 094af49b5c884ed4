//! Precompiles the built-in Python interpreters for the engine that runs them, so that
//! the binary carries them ready to run and never reads executable code back from a
//! folder someone else could write. The components come from the mortar-interpreters
//! crate (guests/interpreters), whose build script builds them from source.
//!
//! Each component is embedded twice: precompiled for this machine (loaded at start) and
//! as wasm (compiled only where the precompiled code does not fit the CPU it runs on).

#[path = "../src/sandbox/engine_config.rs"]
mod engine_config;
mod precompile;

use std::path::{Path, PathBuf};

use mortar_interpreters::support::{env, fail};

fn main() {
    let manifest_dir = PathBuf::from(env("CARGO_MANIFEST_DIR"));
    for path in ["build", "src/sandbox/engine_config.rs"] {
        println!("cargo:rerun-if-changed={}", manifest_dir.join(path).display());
    }
    let out_dir = PathBuf::from(env("OUT_DIR"));
    let engine = precompile::engine();
    let cache = Path::new(mortar_interpreters::GUEST_DIR).join("precompiled");
    for (name, source) in [("monty", mortar_interpreters::MONTY_WASM), ("cpython", mortar_interpreters::CPYTHON_WASM)] {
        println!("cargo:rerun-if-changed={source}");
        let wasm = std::fs::read(source).unwrap_or_else(|error| fail(&format!("cannot read {source}: {error}")));
        let precompiled = if wasm.is_empty() {
            Vec::new()
        } else {
            precompile::cached(&engine, &wasm, &cache)
                .unwrap_or_else(|error| fail(&format!("cannot precompile the {name} interpreter: {error}")))
        };
        for (extension, bytes) in [("wasm", &wasm), ("cwasm", &precompiled)] {
            let path = out_dir.join(format!("{name}.{extension}"));
            if let Err(error) = std::fs::write(&path, bytes) {
                fail(&format!("cannot write {}: {error}", path.display()));
            }
        }
    }
}
