//! Builds the Python guest (guests/python) for wasm32-wasip2 and hands its path to
//! the host crate, so that `cargo build` builds everything from source.

use std::path::{Path, PathBuf};
use std::process::Command;

const GUEST_PACKAGE: &str = "mortar-python-guest";
const GUEST_FILE: &str = "mortar_python_guest.wasm";
const WASM_TARGET: &str = "wasm32-wasip2";

fn main() {
    let manifest_dir = PathBuf::from(env("CARGO_MANIFEST_DIR"));
    let root = manifest_dir.parent().map(Path::to_path_buf).unwrap_or(manifest_dir);
    for path in ["guests/python/src", "guests/python/Cargo.toml", "wit", "Cargo.lock", "Cargo.toml"] {
        println!("cargo:rerun-if-changed={}", root.join(path).display());
    }
    println!("cargo:rerun-if-env-changed=CARGO_TARGET_DIR");

    ensure_wasm_target();

    // One guest build shared by every host profile: target/guest.
    let target_dir =
        std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root.join("target")).join("guest");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .current_dir(&root)
        .args(["build", "--package", GUEST_PACKAGE, "--target", WASM_TARGET, "--profile", "guest"])
        .arg("--target-dir")
        .arg(&target_dir)
        // Flags meant for the host must not leak into the guest build.
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .env_remove("RUSTFLAGS")
        .env_remove("RUSTC_WORKSPACE_WRAPPER")
        .env_remove("CARGO_BUILD_TARGET")
        .status();
    match status {
        Ok(status) if status.success() => {}
        Ok(status) => fail(&format!("building the Python guest failed ({status}); see the output above")),
        Err(error) => fail(&format!("cannot start cargo to build the Python guest: {error}")),
    }
    let built = target_dir.join(WASM_TARGET).join("guest").join(GUEST_FILE);
    let out = PathBuf::from(env("OUT_DIR")).join(GUEST_FILE);
    if let Err(error) = std::fs::copy(&built, &out) {
        fail(&format!("cannot copy {} to {}: {error}", built.display(), out.display()));
    }
}

/// Installs the wasm target through rustup if it is missing, or stops with the
/// command that installs it.
fn ensure_wasm_target() {
    if target_installed() {
        return;
    }
    let installed =
        Command::new("rustup").args(["target", "add", WASM_TARGET]).status().is_ok_and(|status| status.success());
    if !(installed && target_installed()) {
        fail(&format!(
            "the Rust target {WASM_TARGET} is not installed; install it with:\n    rustup target add {WASM_TARGET}"
        ));
    }
}

fn target_installed() -> bool {
    let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
    let Ok(output) = Command::new(rustc).args(["--print", "sysroot"]).output() else {
        return false;
    };
    let sysroot = String::from_utf8_lossy(&output.stdout).trim().to_owned();
    Path::new(&sysroot).join("lib/rustlib").join(WASM_TARGET).is_dir()
}

fn env(name: &str) -> String {
    std::env::var(name).unwrap_or_else(|_| fail(&format!("cargo did not set {name}")))
}

fn fail(message: &str) -> ! {
    eprintln!("error: {message}");
    std::process::exit(1);
}
