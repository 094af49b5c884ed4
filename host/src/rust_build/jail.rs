//! The walls around a Rust build, which is untrusted code (rustc expands the program's
//! macros and evaluates its constants): bubblewrap gives cargo and rustc a filesystem
//! of only the system's programs and libraries (`/usr`, read-only), the toolchain and
//! the template's vendored dependencies (read-only) and the build's own folders; no
//! network, no other process, an environment of a few named variables; and prlimit
//! bounds its memory and CPU time. Without bubblewrap or prlimit, Rust programs are not
//! built at all.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;

/// The most address space the build's processes may use, bytes.
pub const MEMORY_LIMIT_BYTES: u64 = 6 << 30;
/// The most CPU time each of the build's processes may use, seconds.
pub const CPU_LIMIT_S: u64 = 600;

/// Read-only system folders the toolchain's programs need (the dynamic loader, libc,
/// `cc` for build scripts and proc macros), where they exist.
const SYSTEM: &[&str] = &["/usr", "/lib", "/lib64", "/bin", "/sbin", "/etc/ld.so.cache", "/etc/alternatives"];

/// Where setsid, prlimit and bwrap are looked up; the only variable the jail's first
/// process has.
const SYSTEM_PATH: &str = "/usr/local/bin:/usr/bin:/bin:/usr/sbin:/sbin";

/// What a build may see.
#[derive(Clone, Debug)]
pub struct Jail {
    /// The toolchain's sysroot: `bin/cargo`, `bin/rustc`, the wasm target's std.
    pub sysroot: PathBuf,
    /// Read-only folders besides the system's and the toolchain (the vendored dependencies).
    pub read_only: Vec<PathBuf>,
    /// The folders the build writes (the crate and the target folder).
    pub writable: Vec<PathBuf>,
}

impl Jail {
    /// `program` (a path inside the sysroot, or a system program) with `args`, run in
    /// the jail in `dir`, with exactly the variables `env` besides PATH and HOME.
    ///
    /// The jail starts in a session of its own (setsid, util-linux, as prlimit): no
    /// terminal to write into, and every process of the jail in one process group, led
    /// by the command's own process, which a stop kills at once (process.rs). bwrap's
    /// `--new-session` would call setsid inside, leaving the jailed processes out of
    /// that group and alive until bwrap's death reached them.
    pub fn command(&self, dir: &Path, program: &Path, args: &[&str], env: &[(&str, &str)]) -> Command {
        let mut command = Command::new("setsid");
        // setsid, prlimit and bwrap start from a cleared environment too: bwrap stays the
        // jail's first process, and its /proc/1/environ is readable inside (`--clearenv`
        // clears only what the jailed command gets). PATH is the system's, to find them.
        command
            .env_clear()
            .env("PATH", SYSTEM_PATH)
            .arg("prlimit")
            .arg(format!("--as={MEMORY_LIMIT_BYTES}"))
            .arg(format!("--cpu={CPU_LIMIT_S}"))
            .arg("--")
            .arg("bwrap")
            .args(["--unshare-all", "--die-with-parent", "--clearenv"]);
        for system in SYSTEM {
            command.arg("--ro-bind-try").arg(system).arg(system);
        }
        command.args(["--proc", "/proc", "--dev", "/dev", "--tmpfs", "/tmp"]);
        command.arg("--ro-bind").arg(&self.sysroot).arg(&self.sysroot);
        for path in &self.writable {
            command.arg("--bind").arg(path).arg(path);
        }
        // After the writable folders, so that a read-only one inside them stays read-only.
        for path in &self.read_only {
            command.arg("--ro-bind").arg(path).arg(path);
        }
        let bin = self.sysroot.join("bin");
        command.arg("--setenv").arg("PATH").arg(format!("{}:/usr/bin:/bin", bin.display()));
        command.args(["--setenv", "HOME", "/tmp"]);
        for (name, value) in env {
            command.args(["--setenv", name, value]);
        }
        command.arg("--chdir").arg(dir).arg("--").arg(program).args(args);
        command.stdin(Stdio::null());
        command
    }
}

/// Why builds cannot be walled in on this machine, if they cannot: bubblewrap, setsid
/// or prlimit missing, or the OS refusing the namespaces. Probed once per process.
pub fn unavailable() -> Option<&'static str> {
    static PROBE: OnceLock<Option<String>> = OnceLock::new();
    PROBE
        .get_or_init(|| {
            let jail = Jail { sysroot: PathBuf::from("/usr"), read_only: Vec::new(), writable: Vec::new() };
            let status = jail
                .command(Path::new("/"), Path::new("/bin/true"), &[], &[])
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .status();
            match status {
                Ok(status) if status.success() => None,
                _ => Some(
                    "Rust programs are built in a sandbox of bubblewrap and prlimit, which this machine cannot \
                     start; install them (Debian: apt-get install bubblewrap util-linux) and allow unprivileged \
                     user namespaces"
                        .to_owned(),
                ),
            }
        })
        .as_deref()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A jail with nothing besides the system, as builds get it.
    fn bare() -> Jail {
        Jail { sysroot: PathBuf::from("/usr"), read_only: Vec::new(), writable: Vec::new() }
    }

    fn run(jail: &Jail, script: &str) -> (bool, String) {
        let output = jail.command(Path::new("/"), Path::new("/bin/sh"), &["-c", script], &[]).output().expect("runs");
        (output.status.success(), String::from_utf8_lossy(&output.stdout).into_owned())
    }

    #[test]
    fn a_build_sees_only_loopback_no_home_and_no_files_of_the_machine() {
        // This must hold where mortar builds Rust programs: no fallback, no skip.
        assert_eq!(unavailable(), None, "bubblewrap and prlimit are needed");
        let jail = bare();
        let (ok, seen) = run(&jail, "tail -n +3 /proc/net/dev | cut -d: -f1 | tr -d ' '");
        assert!(ok);
        assert_eq!(seen.split_whitespace().collect::<Vec<_>>(), ["lo"]);
        let (ok, _) = run(&jail, "cat /etc/hostname");
        assert!(!ok, "/etc/hostname is not in the jail");
        let home = std::env::var("HOME").unwrap_or_else(|_| "/root".into());
        let (ok, _) = run(&jail, &format!("ls {home}/.cargo"));
        assert!(!ok, "the user's home is not in the jail");
        let (_, environment) = run(&jail, "env | cut -d= -f1 | sort | tr '\\n' ' '");
        assert_eq!(environment.trim(), "HOME PATH PWD");
    }

    #[test]
    fn no_process_of_the_jail_holds_a_variable_of_mortar_s_environment() {
        // cargo gives every test process CARGO_* variables, HOME and more: none of them
        // may be in any jailed process's environment, bwrap's own (pid 1) included.
        let (ok, seen) = run(
            &bare(),
            "for f in /proc/[0-9]*/environ; do tr '\\0' '\\n' < $f; 2>/dev/null; done | cut -d= -f1 | sort -u",
        );
        assert!(ok);
        let names: Vec<&str> = seen.split_whitespace().collect();
        assert!(names.contains(&"PATH"), "{names:?}");
        for (name, _) in std::env::vars() {
            // The jail's own (PATH, HOME) and those the shell sets itself.
            if !["PATH", "HOME", "PWD", "OLDPWD", "SHLVL", "_"].contains(&name.as_str()) {
                assert!(!names.contains(&name.as_str()), "{name} of mortar's environment is in the jail: {names:?}");
            }
        }
        assert!(std::env::vars().any(|(name, _)| name.starts_with("CARGO")), "the test runs with cargo's variables");
    }

    #[test]
    fn a_build_s_memory_is_bounded() {
        let (ok, _) = run(&bare(), "head -c 8000000000 /dev/zero | tail > /dev/null");
        assert!(!ok, "allocating past the limit fails");
    }
}
