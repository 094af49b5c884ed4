//! Builds a Rust program (the body of the guest template's `src/program.rs`) into a
//! component of the `program` world. The program is untrusted code: its tokens are
//! checked first (refusals.rs), then `cargo` builds it offline in a jail (jail.rs) under
//! a time limit, in a copy of guest-template/ embedded in mortar with the template's
//! dependencies vendored. The result is cached, sealed under the user's key, by the
//! content of the source and the template. A program that does not compile is a
//! `syntax` failure with the line of its first error.

mod diagnostics;
pub mod jail;
mod process;
mod refusals;

use std::path::{Path, PathBuf};
use std::time::Duration;

use sha2::Digest;

use crate::atomic_write;
use crate::digest::sha256_hex;
use crate::sandbox::{CancelFlag, FailureKind, Sandbox, ScriptFailure};
use crate::sealed::Sealer;

/// The template's lock file: its dependencies, fetched once per version of it.
const TEMPLATE_LOCK: &str = include_str!("../../../guest-template/Cargo.lock");

/// The template's files, as a fresh build writes them out. The WIT is ours (CI checks
/// that guest-template/wit is the same).
const TEMPLATE_FILES: &[(&str, &str)] = &[
    ("Cargo.toml", include_str!("../../../guest-template/Cargo.toml")),
    ("Cargo.lock", TEMPLATE_LOCK),
    ("src/lib.rs", include_str!("../../../guest-template/src/lib.rs")),
    // Cargo.toml declares the example skill, so it must be there.
    ("examples/course_skill.rs", include_str!("../../../guest-template/examples/course_skill.rs")),
    ("wit/types.wit", include_str!("../../../wit/types.wit")),
    ("wit/perception.wit", include_str!("../../../wit/perception.wit")),
    ("wit/arm.wit", include_str!("../../../wit/arm.wit")),
    ("wit/effector.wit", include_str!("../../../wit/effector.wit")),
    ("wit/mobility.wit", include_str!("../../../wit/mobility.wit")),
    ("wit/collaboration.wit", include_str!("../../../wit/collaboration.wit")),
    ("wit/motion.wit", include_str!("../../../wit/motion.wit")),
    ("wit/console.wit", include_str!("../../../wit/console.wit")),
    ("wit/skills.wit", include_str!("../../../wit/skills.wit")),
    ("wit/worlds.wit", include_str!("../../../wit/worlds.wit")),
];

/// Where the program's source goes in the template.
const PROGRAM_FILE: &str = "src/program.rs";
/// The component cargo builds, under the target directory.
const ARTIFACT: &str = "wasm32-wasip2/release/mortar_program.wasm";
const WASM_TARGET: &str = "wasm32-wasip2";

/// What the seal of a built program's component is for.
const SEAL_PURPOSE: &str = "rust-build";

/// Builds Rust programs and caches their components.
#[derive(Clone, Debug)]
pub struct RustBuilder {
    /// Holds the template copy and the cached components.
    dir: PathBuf,
    /// Cargo's target directory: shared, so the template's dependencies compile once.
    target_dir: PathBuf,
    timeout: Duration,
    /// The key cached components are sealed with; none: nothing is kept between builds.
    sealer: Option<Sealer>,
}

/// A built program's component.
#[derive(Debug)]
pub struct Built {
    pub wasm: Vec<u8>,
    /// Whether this call ran the compiler (false: the cache had it).
    pub compiled: bool,
    /// Whether the cache held a copy that failed its seal (changed, cut short, not
    /// this user's), which was not used.
    pub rejected_cache: bool,
}

/// Where a built component came from, for the report's `timing`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BuildSource {
    /// The sealed cache had it.
    Cached,
    /// Built now.
    Built,
    /// Built now: the cache held a copy that failed its seal, which was not used.
    BuiltOverRejected,
}

impl Built {
    pub fn source(&self) -> BuildSource {
        match (self.compiled, self.rejected_cache) {
            (false, _) => BuildSource::Cached,
            (true, false) => BuildSource::Built,
            (true, true) => BuildSource::BuiltOverRejected,
        }
    }
}

/// Why a build gave no component.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    /// The program does not compile: a `syntax` failure of the program.
    #[error("{}", .0.message)]
    Program(ScriptFailure),
    /// The build could not be run at all (no cargo, no target, no dependencies).
    #[error("cannot build the Rust program: {0}")]
    Setup(String),
}

impl RustBuilder {
    /// Default build time limit: the first build also compiles the template's dependencies.
    pub const DEFAULT_TIMEOUT: Duration = Duration::from_secs(600);

    /// A builder keeping its files under `dir`, caching nothing (see [`with_sealer`](Self::with_sealer)).
    pub fn new(dir: PathBuf) -> Self {
        Self { target_dir: dir.join("target"), dir, timeout: Self::DEFAULT_TIMEOUT, sealer: None }
    }

    /// The builder of `sandbox`'s runs: in its Rust folder, caching sealed components
    /// where its disk cache is trusted.
    pub fn for_sandbox(sandbox: &Sandbox) -> Self {
        Self::new(sandbox.rust_dir()).with_sealer(sandbox.sealer())
    }

    /// Caches built components sealed with `sealer` (none: no cache).
    pub fn with_sealer(mut self, sealer: Option<Sealer>) -> Self {
        self.sealer = sealer;
        self
    }

    /// Shares another target directory (tests share one across builders).
    pub fn with_target_dir(mut self, target_dir: PathBuf) -> Self {
        self.target_dir = target_dir;
        self
    }

    pub fn with_timeout(mut self, timeout: Duration) -> Self {
        self.timeout = timeout;
        self
    }

    /// The component for `source`, from the cache or built now.
    pub fn build(&self, source: &str) -> Result<Built, BuildError> {
        self.build_cancellable(source, &CancelFlag::new())
    }

    /// [`build`](Self::build), stopped (with the whole jail) once `cancel` is set.
    pub fn build_cancellable(&self, source: &str, cancel: &CancelFlag) -> Result<Built, BuildError> {
        if let Some(refusal) = refusals::first_refusal(source) {
            let traceback = format!("{PROGRAM_FILE}:{}: {}", refusal.line, refusal.message);
            return Err(BuildError::Program(failure(refusal.message, Some(refusal.line), traceback)));
        }
        let key = content_key(source);
        let cached = self.dir.join("components").join(format!("{key}.wasm"));
        let mut rejected_cache = false;
        let sealed = crate::load::own_file_bytes(&cached, crate::load::MAX_OWN_FILE_BYTES);
        if let (Some(sealer), Ok(sealed)) = (&self.sealer, sealed) {
            match sealer.open(SEAL_PURPOSE, &key, &sealed) {
                Some(wasm) => return Ok(Built { wasm: wasm.to_vec(), compiled: false, rejected_cache: false }),
                None => rejected_cache = true,
            }
        }
        if let Some(why) = jail::unavailable() {
            return Err(BuildError::Setup(why.to_owned()));
        }
        let setup =
            |what: &str, path: &Path, e: std::io::Error| BuildError::Setup(format!("{what} {}: {e}", path.display()));
        std::fs::create_dir_all(&self.target_dir).map_err(|e| setup("cannot create", &self.target_dir, e))?;
        // One build at a time per target directory: the artifact's path is shared.
        let lock_path = self.target_dir.join("mortar-build.lock");
        let lock = open_lock(&lock_path).map_err(|e| setup("cannot create", &lock_path, e))?;
        lock.lock().map_err(|e| setup("cannot lock", &lock_path, e))?;

        let crate_dir = self.dir.join("program");
        let sysroot = process::sysroot().map_err(BuildError::Setup)?;
        // Shared by the builders of one target folder, as the compiled dependencies are.
        let vendor = self.target_dir.join(format!("vendor-{}", dependencies_key()));
        write_template(&crate_dir, source).map_err(|e| setup("cannot write the template to", &crate_dir, e))?;
        let config = crate_dir.join(".cargo/config.toml");
        if !vendor.join(".mortar-complete").exists() {
            let _ = std::fs::remove_file(&config);
            process::vendor_dependencies(&sysroot, &crate_dir, &vendor).map_err(BuildError::Setup)?;
        }
        atomic_write::write(&config, process::vendored_config(&vendor).as_bytes())
            .map_err(|e| setup("cannot write", &config, e))?;
        let jail =
            jail::Jail { sysroot, read_only: vec![vendor], writable: vec![crate_dir.clone(), self.target_dir.clone()] };
        let output = process::cargo_build(&jail, &crate_dir, &self.target_dir, self.timeout, cancel)
            .map_err(BuildError::Setup)?;
        if output.cancelled {
            return Err(BuildError::Program(failure(
                "the build was cancelled before it ended".to_owned(),
                None,
                String::new(),
            )));
        }
        if output.timed_out {
            return Err(BuildError::Program(failure(
                format!("the build passed its time limit of {} s and was stopped", self.timeout.as_secs()),
                None,
                self.without_host_paths(&output.stderr, &jail.sysroot),
            )));
        }
        if !output.success {
            let scrub = |text: &str| self.without_host_paths(text, &jail.sysroot);
            let errors = diagnostics::errors(&output.stdout, PROGRAM_FILE);
            let rendered = scrub(&errors.iter().map(|e| e.rendered.as_str()).collect::<Vec<_>>().join("\n"));
            let stderr = scrub(output.stderr.trim_end());
            if let Some(limit) = stopped_by_a_limit(&output.stderr) {
                return Err(BuildError::Program(failure(
                    format!(
                        "the build was stopped by its limits ({limit}): the program makes the compiler use too much"
                    ),
                    None,
                    format!("{rendered}{stderr}"),
                )));
            }
            // The toolchain, its target and the vendored dependencies were there (checked
            // above), so what fails now is the program's doing, even where no error points
            // at one of its lines (a link step, a build script it triggered).
            return Err(BuildError::Program(match errors.iter().find(|e| e.line.is_some()) {
                Some(first) => failure(scrub(&first.message), first.line, rendered),
                None => failure(
                    "the program does not build (the error is not at one of its lines)".to_owned(),
                    None,
                    format!("{rendered}{stderr}"),
                ),
            }));
        }
        let artifact = self.target_dir.join(ARTIFACT);
        let wasm = std::fs::read(&artifact).map_err(|e| setup("cannot read the built component", &artifact, e))?;
        drop(lock);
        if let Some(sealer) = &self.sealer {
            // A cache that cannot be written only costs a build next time.
            let _ = atomic_write::write(&cached, &sealer.seal(SEAL_PURPOSE, &key, &wasm));
        }
        Ok(Built { wasm, compiled: true, rejected_cache })
    }

    /// `text` (the compiler's and linker's output) with the machine's paths put as
    /// placeholders: the build folders, the toolchain and the home folder, so that a
    /// message fed back to an LLM or an MCP client tells nothing of the host.
    fn without_host_paths(&self, text: &str, sysroot: &Path) -> String {
        let home = std::env::var("HOME").ok().filter(|home| home.len() > 1);
        let mut replacements = vec![
            (self.target_dir.display().to_string(), "<target>"),
            (self.dir.display().to_string(), "<build>"),
            (sysroot.display().to_string(), "<toolchain>"),
        ];
        replacements.extend(home.map(|home| (home, "~")));
        // Longest first, so that a folder inside another is replaced as itself.
        replacements.sort_by_key(|(path, _)| std::cmp::Reverse(path.len()));
        replacements
            .into_iter()
            .filter(|(path, _)| path.len() > 1)
            .fold(text.to_owned(), |text, (path, placeholder)| text.replace(&path, placeholder))
    }
}

/// The cache key: the source and every template file, so a new template rebuilds.
fn content_key(source: &str) -> String {
    sha256_hex(|hasher| {
        for (path, text) in TEMPLATE_FILES {
            hasher.update(path.as_bytes());
            hasher.update((text.len() as u64).to_le_bytes());
            hasher.update(text.as_bytes());
        }
        hasher.update(source.as_bytes());
    })
}

/// The key of the template's dependencies: its lock file.
fn dependencies_key() -> String {
    sha256_hex(|hasher| hasher.update(TEMPLATE_LOCK.as_bytes()))
}

/// Writes the template with `source` as its program. The template's own files keep
/// their times when unchanged; the program is always written anew, so that cargo
/// rebuilds it even if a crate elsewhere with the same name built into the same
/// target directory since.
fn write_template(dir: &Path, source: &str) -> std::io::Result<()> {
    for (path, text) in TEMPLATE_FILES.iter().copied().chain([(PROGRAM_FILE, source)]) {
        let target = dir.join(path);
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent)?;
        }
        let unchanged = || {
            crate::load::own_file_bytes(&target, crate::load::MAX_OWN_FILE_BYTES).ok().as_deref()
                == Some(text.as_bytes())
        };
        if path == PROGRAM_FILE || !unchanged() {
            // A symlink planted in the build folder is replaced, not written through.
            atomic_write::write(&target, text.as_bytes())?;
        }
    }
    Ok(())
}

/// The build folder's lock file, opened without following a symlink planted at its name
/// (nor waiting on a FIFO there).
fn open_lock(path: &Path) -> std::io::Result<std::fs::File> {
    use std::os::unix::fs::OpenOptionsExt;
    std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .custom_flags(crate::load::no_follow_no_wait())
        .open(path)
}

/// Which of the jail's limits stopped the compiler, if one did (rustc aborts when an
/// allocation fails; the kernel stops it past its CPU time).
fn stopped_by_a_limit(stderr: &str) -> Option<String> {
    let memory = format!("memory, {} GiB", jail::MEMORY_LIMIT_BYTES >> 30);
    let cpu = format!("CPU time, {} s", jail::CPU_LIMIT_S);
    if stderr.contains("memory allocation of") || stderr.contains("SIGABRT") || stderr.contains("out of memory") {
        Some(memory)
    } else if stderr.contains("SIGXCPU") || stderr.contains("SIGKILL") {
        Some(cpu)
    } else {
        None
    }
}

fn failure(message: String, line: Option<u32>, traceback: String) -> ScriptFailure {
    ScriptFailure { kind: FailureKind::Syntax, message, line, traceback, action_error: None }.bounded()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cache_key_follows_the_source() {
        assert_eq!(content_key("a"), content_key("a"));
        assert_ne!(content_key("a"), content_key("b"));
        assert_eq!(content_key("a").len(), 64);
    }
}
