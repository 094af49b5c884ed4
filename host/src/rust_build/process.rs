//! The cargo processes of a build: fetching the template's locked dependencies once
//! (the only step that may use the network), and the offline build under a time limit,
//! in a network namespace of its own where the OS allows it.

use std::ffi::{OsStr, OsString};
use std::io::Read;
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::OnceLock;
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

/// `unshare` as an unprivileged user: a user namespace mapping us to root (which the
/// network namespace needs) and a network namespace with nothing but a loopback link.
const NO_NETWORK: &[&str] = &["--user", "--map-root-user", "--net", "--"];

/// Whether this machine lets an unprivileged process make a network namespace
/// (`unshare` installed, user namespaces enabled). Probed once per process.
pub fn network_isolation_available() -> bool {
    static AVAILABLE: OnceLock<bool> = OnceLock::new();
    *AVAILABLE.get_or_init(|| {
        Command::new("unshare")
            .args(NO_NETWORK)
            .arg("true")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|status| status.success())
    })
}

/// `program` run without a network where the machine allows it (see
/// [`network_isolation_available`]), else run as it is.
pub fn without_network(program: impl AsRef<OsStr>) -> Command {
    if !network_isolation_available() {
        return Command::new(program);
    }
    let mut command = Command::new("unshare");
    command.args(NO_NETWORK).arg(program);
    command
}

fn cargo_program() -> OsString {
    std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into())
}

/// `command` (cargo) set up for the template in `crate_dir`, with nothing of the caller's
/// cargo configuration leaking in (flags meant for mortar's own build, wrappers).
fn for_template(mut command: Command, crate_dir: &Path, target_dir: &Path) -> Command {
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
    let marker = target_dir.join(format!("mortar-fetched-{}", super::dependencies_key()));
    if marker.exists() {
        return Ok(());
    }
    let output = for_template(Command::new(cargo_program()), crate_dir, target_dir)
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

/// Builds the template offline and without a network; stops the whole process group
/// past `timeout`.
pub fn cargo_build(crate_dir: &Path, target_dir: &Path, timeout: Duration) -> Result<BuildOutput, String> {
    let mut child = for_template(without_network(cargo_program()), crate_dir, target_dir)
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

#[cfg(test)]
mod tests {
    use super::{network_isolation_available, without_network};

    /// The network interfaces a command run through [`without_network`] sees.
    fn interfaces_seen() -> Vec<String> {
        let output = without_network("cat").arg("/proc/net/dev").output().expect("cat runs");
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
        String::from_utf8_lossy(&output.stdout)
            .lines()
            .skip(2)
            .filter_map(|line| line.split(':').next())
            .map(|name| name.trim().to_owned())
            .collect()
    }

    #[test]
    fn a_build_sees_only_loopback_where_the_machine_allows_a_network_namespace() {
        let seen = interfaces_seen();
        if network_isolation_available() {
            assert_eq!(seen, ["lo"]);
        } else {
            assert!(seen.contains(&"lo".to_owned()), "without a namespace the command runs as it is: {seen:?}");
        }
    }
}
