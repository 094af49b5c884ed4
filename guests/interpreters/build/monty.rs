//! The Monty interpreter component: guests/python, built for wasm32-wasip2 by a cargo
//! of its own (the guest profile), into the shared guest folder.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::support::{fail, say};

const GUEST_PACKAGE: &str = "mortar-python-guest";
const GUEST_FILE: &str = "mortar_python_guest.wasm";
const WASM_TARGET: &str = "wasm32-wasip2";

/// Builds the guest and returns the component's bytes.
pub fn build(root: &Path, guest_dir: &Path) -> Vec<u8> {
    ensure_wasm_target();
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .current_dir(root)
        .args(["build", "--package", GUEST_PACKAGE, "--target", WASM_TARGET, "--profile", "guest"])
        .arg("--target-dir")
        .arg(guest_dir)
        // Flags meant for the host must not leak into the guest build.
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .env_remove("RUSTFLAGS")
        .env_remove("RUSTC_WORKSPACE_WRAPPER")
        .env_remove("CARGO_BUILD_TARGET")
        .status();
    match status {
        Ok(status) if status.success() => {}
        Ok(status) => fail(&format!("building the Monty guest failed ({status}); see the output above")),
        Err(error) => fail(&format!("cannot start cargo to build the Monty guest: {error}")),
    }
    let built: PathBuf = guest_dir.join(WASM_TARGET).join("guest").join(GUEST_FILE);
    std::fs::read(&built).unwrap_or_else(|error| fail(&format!("cannot read {}: {error}", built.display())))
}

/// Installs the wasm target through rustup if it is missing, or stops with the
/// command that installs it.
fn ensure_wasm_target() {
    if target_installed() {
        return;
    }
    say(&format!("installing the Rust target {WASM_TARGET} with rustup (once)"));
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
