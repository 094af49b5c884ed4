//! Builds the built-in Python interpreters as components, into this crate's OUT_DIR:
//!
//! - Monty (guests/python), a Rust crate compiled for wasm32-wasip2;
//! - CPython (guests/cpython), the glue packaged with CPython by componentize-py.
//!
//! Nothing here needs wasmtime, so cargo runs it while wasmtime is still compiling; the
//! host's build script (host/build) precompiles what this writes.

mod cpython;
mod monty;
#[path = "../src/support.rs"]
mod support;

use std::path::{Path, PathBuf};

use support::{env, fail};

fn main() {
    let manifest_dir = PathBuf::from(env("CARGO_MANIFEST_DIR"));
    let root = manifest_dir.ancestors().nth(2).map(Path::to_path_buf).unwrap_or(manifest_dir);
    for path in [
        "guests/python/src",
        "guests/python/Cargo.toml",
        "guests/cpython",
        "guests/interpreters/build",
        "guests/interpreters/src/support.rs",
        "wit",
        "Cargo.lock",
        "Cargo.toml",
    ] {
        println!("cargo:rerun-if-changed={}", root.join(path).display());
    }
    println!("cargo:rerun-if-env-changed=CARGO_TARGET_DIR");
    println!("cargo:rerun-if-env-changed={}", cpython::OPT_OUT);

    // One guest build shared by every host profile: target/guest.
    let guest_dir =
        std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root.join("target")).join("guest");
    println!("cargo:rustc-env=MORTAR_GUEST_DIR={}", guest_dir.display());
    let out_dir = PathBuf::from(env("OUT_DIR"));

    let monty = monty::build(&root, &guest_dir);
    let cpython = cpython::build(&root, &guest_dir).unwrap_or_default();
    for (name, wasm) in [("monty", monty), ("cpython", cpython)] {
        let path = out_dir.join(format!("{name}.wasm"));
        if let Err(error) = support::write_atomically(&path, &wasm) {
            fail(&format!("cannot write {}: {error}", path.display()));
        }
    }
}
