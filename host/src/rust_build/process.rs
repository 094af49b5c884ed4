//! The cargo processes of a build: fetching the template's locked dependencies once
//! (the only step that may use the network), and the offline build under a time limit.

use std::io::Read;
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use super::WASM_TARGET;

/// What a finished (or stopped) build printed.
pub struct BuildOutput {
    pub success: bool,
    pub timed_out: bool,
    /// cargo's JSON messages.
    pub stdout: String,
    pub stderr: String,
}

/// A cargo command for the template in `crate_dir`, with nothing of the caller's cargo
/// configuration leaking in (flags meant for mortar's own build, wrappers).
fn cargo(crate_dir: &Path, target_dir: &Path) -> Command {
    let mut command = Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    command
        .current_dir(crate_dir)
        .env("CARGO_TARGET_DIR", target_dir)
        .env_remove("RUSTFLAGS")
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .env_remove("RUSTC_WRAPPER")
        .env_remove("RUSTC_WORKSPACE_WRAPPER")
        .env_remove("CARGO_BUILD_TARGET")
        .stdin(Stdio::null());
    command
}

/// Downloads the template's dependencies, at the versions of its lock file, unless an
/// earlier fetch for the same lock file succeeded.
pub fn fetch_dependencies(crate_dir: &Path, target_dir: &Path) -> Result<(), String> {
    let marker = target_dir.join(format!("mortar-fetched-{}", super::content_key("Cargo.lock")));
    if marker.exists() {
        return Ok(());
    }
    let output = cargo(crate_dir, target_dir)
        .args(["fetch", "--locked", "--target", WASM_TARGET])
        .output()
        .map_err(|e| format!("cannot start cargo: {e}"))?;
    if !output.status.success() {
        return Err(format!(
            "fetching the template's dependencies failed:\n{}",
            String::from_utf8_lossy(&output.stderr).trim_end()
        ));
    }
    std::fs::write(&marker, b"").map_err(|e| format!("cannot write {}: {e}", marker.display()))
}

/// Builds the template offline; stops the whole process group past `timeout`.
pub fn cargo_build(crate_dir: &Path, target_dir: &Path, timeout: Duration) -> Result<BuildOutput, String> {
    let mut child = cargo(crate_dir, target_dir)
        .args(["build", "--offline", "--locked", "--release", "--target", WASM_TARGET, "--message-format=json"])
        .env("CARGO_NET_OFFLINE", "true")
        .env("CARGO_TERM_COLOR", "never")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        // Its own process group, so that a stop takes rustc and the linker with it.
        .process_group(0)
        .spawn()
        .map_err(|e| format!("cannot start cargo: {e}"))?;
    let stdout = drain(child.stdout.take());
    let stderr = drain(child.stderr.take());
    let started = Instant::now();
    let (success, timed_out) = loop {
        match child.try_wait() {
            Ok(Some(status)) => break (status.success(), false),
            Ok(None) if started.elapsed() > timeout => {
                stop_group(&mut child);
                break (false, true);
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(50)),
            Err(e) => return Err(format!("cannot wait for cargo: {e}")),
        }
    };
    let text = |reader: std::thread::JoinHandle<String>| reader.join().unwrap_or_default();
    Ok(BuildOutput { success, timed_out, stdout: text(stdout), stderr: text(stderr) })
}

/// Reads a pipe to its end on a thread of its own, so that neither pipe fills and stalls cargo.
fn drain(pipe: Option<impl Read + Send + 'static>) -> std::thread::JoinHandle<String> {
    std::thread::spawn(move || {
        let mut text = String::new();
        if let Some(mut pipe) = pipe {
            let mut bytes = Vec::new();
            let _ = pipe.read_to_end(&mut bytes);
            text = String::from_utf8_lossy(&bytes).into_owned();
        }
        text
    })
}

/// Kills the build's process group (cargo, rustc, the linker), then reaps cargo.
fn stop_group(child: &mut Child) {
    let group = format!("-{}", child.id());
    let killed = Command::new("kill").args(["-KILL", "--", &group]).status().is_ok_and(|s| s.success());
    if !killed {
        let _ = child.kill();
    }
    let _ = child.wait();
}
