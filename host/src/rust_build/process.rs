//! The cargo processes of a build: vendoring the template's locked dependencies once
//! (the only step that may use the network, run outside the jail on the template's lock
//! file alone), and the offline build inside the jail, under a time limit.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use super::WASM_TARGET;
use super::jail::Jail;
use crate::sandbox::CancelFlag;

/// What a finished (or stopped) build printed.
pub struct BuildOutput {
    pub success: bool,
    pub timed_out: bool,
    /// Whoever started the build cancelled it, and it was stopped.
    pub cancelled: bool,
    /// cargo's JSON messages.
    pub stdout: String,
    pub stderr: String,
}

/// The toolchain's sysroot, as `rustc` answers for the caller's toolchain (rustup's
/// `RUSTUP_TOOLCHAIN` and the default apply here, outside the jail).
pub fn sysroot() -> Result<PathBuf, String> {
    let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
    let output = Command::new(&rustc)
        .args(["--print", "sysroot"])
        .stdin(Stdio::null())
        .output()
        .map_err(|e| format!("cannot start {}: {e}", rustc.to_string_lossy()))?;
    if !output.status.success() {
        return Err(format!("rustc --print sysroot failed: {}", String::from_utf8_lossy(&output.stderr).trim()));
    }
    let sysroot = PathBuf::from(String::from_utf8_lossy(&output.stdout).trim());
    if !sysroot.join("lib/rustlib").join(WASM_TARGET).is_dir() {
        return Err(format!(
            "the Rust target {WASM_TARGET} is not installed for the toolchain at {}; install it with \
             `rustup target add {WASM_TARGET}`",
            sysroot.display()
        ));
    }
    Ok(sysroot)
}

/// Copies the template's locked dependencies into `vendor` (the `cargo vendor` of the
/// template's lock file), unless an earlier run did. The copy is what the jail reads.
pub fn vendor_dependencies(sysroot: &Path, crate_dir: &Path, vendor: &Path) -> Result<(), String> {
    let done = vendor.join(".mortar-complete");
    if done.exists() {
        return Ok(());
    }
    let partial = vendor.with_extension(format!("partial-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&partial);
    let output = Command::new(sysroot.join("bin/cargo"))
        .current_dir(crate_dir)
        .args(["vendor", "--locked", "--versioned-dirs", "--quiet"])
        .arg(&partial)
        .env_remove("RUSTFLAGS")
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .env_remove("CARGO_TARGET_DIR")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .output()
        .map_err(|e| format!("cannot start cargo: {e}"))?;
    if !output.status.success() {
        let _ = std::fs::remove_dir_all(&partial);
        return Err(format!(
            "vendoring the template's dependencies failed:\n{}",
            String::from_utf8_lossy(&output.stderr).trim_end()
        ));
    }
    let _ = std::fs::remove_dir_all(vendor);
    std::fs::rename(&partial, vendor).map_err(|e| format!("cannot move {} into place: {e}", partial.display()))?;
    std::fs::write(&done, b"").map_err(|e| format!("cannot write {}: {e}", done.display()))
}

/// The cargo configuration that points the template at its vendored dependencies.
pub fn vendored_config(vendor: &Path) -> String {
    format!(
        "[source.crates-io]\nreplace-with = \"vendored-sources\"\n\n[source.vendored-sources]\ndirectory = {:?}\n",
        vendor.display().to_string()
    )
}

/// Builds the template in the jail, offline; stops the whole process group past
/// `timeout` or once `cancel` is set (checked every 50 ms).
pub fn cargo_build(
    jail: &Jail,
    crate_dir: &Path,
    target_dir: &Path,
    timeout: Duration,
    cancel: &CancelFlag,
) -> Result<BuildOutput, String> {
    let cargo = jail.sysroot.join("bin/cargo");
    let rustc = jail.sysroot.join("bin/rustc");
    let target = target_dir.display().to_string();
    let rustc = rustc.display().to_string();
    let args = ["build", "--offline", "--locked", "--release", "--target", WASM_TARGET, "--message-format=json"];
    let env = [
        ("CARGO_HOME", "/tmp/cargo-home"),
        ("RUSTC", rustc.as_str()),
        ("CARGO_TARGET_DIR", target.as_str()),
        ("CARGO_NET_OFFLINE", "true"),
        ("CARGO_TERM_COLOR", "never"),
    ];
    let mut child = jail
        .command(crate_dir, &cargo, &args, &env)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start the build's sandbox (setsid, prlimit, bwrap): {e}"))?;
    let stdout = drain(child.stdout.take());
    let stderr = drain(child.stderr.take());
    let started = Instant::now();
    let (success, timed_out, cancelled) = loop {
        match child.try_wait() {
            Ok(Some(status)) => break (status.success(), false, false),
            Ok(None) if started.elapsed() > timeout || cancel.is_cancelled() => {
                stop_group(&mut child);
                break (false, !cancel.is_cancelled(), cancel.is_cancelled());
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(50)),
            Err(e) => return Err(format!("cannot wait for cargo: {e}")),
        }
    };
    let text = |reader: std::thread::JoinHandle<String>| reader.join().unwrap_or_default();
    Ok(BuildOutput { success, timed_out, cancelled, stdout: text(stdout), stderr: text(stderr) })
}

/// Most bytes kept of what a build prints on one stream: rustc's output reaches reports
/// and prompts, and a program can make it as long as it likes.
const MAX_OUTPUT_BYTES: usize = 4 << 20;

/// Reads a pipe to its end on a thread of its own, so that neither pipe fills and stalls
/// cargo; keeps the first [`MAX_OUTPUT_BYTES`].
fn drain(pipe: Option<impl Read + Send + 'static>) -> std::thread::JoinHandle<String> {
    std::thread::spawn(move || {
        let mut kept = Vec::new();
        if let Some(mut pipe) = pipe {
            let mut buffer = [0u8; 8192];
            while let Ok(read) = pipe.read(&mut buffer) {
                if read == 0 {
                    break;
                }
                let room = MAX_OUTPUT_BYTES.saturating_sub(kept.len());
                kept.extend_from_slice(&buffer[..read.min(room)]);
            }
        }
        String::from_utf8_lossy(&kept).into_owned()
    })
}

/// Kills the build's process group (the jail, cargo, rustc, the linker: the jail's
/// session, which `child` leads), then reaps it. Before the jail's setsid there is no
/// such group yet, and killing `child` alone stops it before anything started.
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
    use super::*;

    /// The host's process ids of the processes whose command line is `words`.
    fn processes_running(words: &[&str]) -> Vec<u32> {
        let wanted: Vec<u8> = words.iter().flat_map(|w| w.bytes().chain([0])).collect();
        std::fs::read_dir("/proc")
            .into_iter()
            .flatten()
            .flatten()
            .filter_map(|entry| entry.file_name().to_str()?.parse::<u32>().ok())
            .filter(|pid| std::fs::read(format!("/proc/{pid}/cmdline")).is_ok_and(|line| line == wanted))
            .collect()
    }

    /// A process's group, from the fifth field of /proc/PID/stat (after the command's
    /// parenthesised name).
    fn process_group(pid: u32) -> Option<u32> {
        let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
        stat.rsplit_once(')')?.1.split_whitespace().nth(2)?.parse().ok()
    }

    #[test]
    fn a_stop_kills_every_process_of_the_jail_at_once() {
        assert_eq!(super::super::jail::unavailable(), None, "bubblewrap, setsid and prlimit are needed");
        let jail = Jail { sysroot: PathBuf::from("/usr"), read_only: Vec::new(), writable: Vec::new() };
        // A grandchild inside the jail: the shell forks it and waits.
        let marker = ["sleep", "1000.4242"];
        let mut child = jail
            .command(Path::new("/"), Path::new("/bin/sh"), &["-c", "sleep 1000.4242; true"], &[])
            .stdout(Stdio::null())
            .spawn()
            .expect("the jail starts");
        let started = Instant::now();
        let sleeper = loop {
            if let Some(&pid) = processes_running(&marker).first() {
                break pid;
            }
            assert!(started.elapsed() < Duration::from_secs(10), "the jailed sleep never started");
            std::thread::sleep(Duration::from_millis(10));
        };
        assert_eq!(process_group(sleeper), Some(child.id()), "the jailed process is in the group the command leads");
        stop_group(&mut child);
        let stopped = Instant::now();
        while std::path::Path::new(&format!("/proc/{sleeper}")).exists()
            && std::fs::read_to_string(format!("/proc/{sleeper}/stat")).is_ok_and(|s| !s.contains(") Z "))
        {
            assert!(stopped.elapsed() < Duration::from_secs(5), "the jailed sleep outlived the stop");
            std::thread::sleep(Duration::from_millis(10));
        }
    }
}
