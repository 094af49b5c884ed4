//! Builds a Rust program (the body of the guest template's `src/program.rs`) into a
//! component of the `program` world. The build runs in a separate `cargo` process,
//! offline, under a time limit, in a copy of guest-template/ embedded in mortar; its
//! result is cached by the content of the source and the template. A program that does
//! not compile is a `syntax` failure with the line of its first error.

mod diagnostics;
mod process;

use std::path::{Path, PathBuf};
use std::time::Duration;

use sha2::Digest;

use crate::atomic_write;
use crate::digest::sha256_hex;
use crate::sandbox::{FailureKind, ScriptFailure};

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

/// Macros and attributes that would read the building machine's files or environment
/// at compile time. The program is refused before the compiler sees it.
const HOST_READING: &[(&str, &str)] = &[
    ("include!", "includes a file of the building machine"),
    ("include_str!", "reads a file of the building machine"),
    ("include_bytes!", "reads a file of the building machine"),
    ("env!", "reads the building machine's environment"),
    ("option_env!", "reads the building machine's environment"),
    ("#[path", "loads a module from a file of the building machine"),
    ("extern crate", "links a crate the template does not grant"),
];

/// Builds Rust programs and caches their components.
#[derive(Clone, Debug)]
pub struct RustBuilder {
    /// Holds the template copy and the cached components.
    dir: PathBuf,
    /// Cargo's target directory: shared, so the template's dependencies compile once.
    target_dir: PathBuf,
    timeout: Duration,
}

/// A built program's component.
#[derive(Debug)]
pub struct Built {
    pub wasm: Vec<u8>,
    /// Whether this call ran the compiler (false: the cache had it).
    pub compiled: bool,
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

    /// A builder keeping its files under `dir`.
    pub fn new(dir: PathBuf) -> Self {
        Self { target_dir: dir.join("target"), dir, timeout: Self::DEFAULT_TIMEOUT }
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
        if let Some(failure) = refuse_host_access(source) {
            return Err(BuildError::Program(failure));
        }
        let cached = self.dir.join("components").join(format!("{}.wasm", content_key(source)));
        if let Ok(wasm) = std::fs::read(&cached) {
            return Ok(Built { wasm, compiled: false });
        }
        let setup =
            |what: &str, path: &Path, e: std::io::Error| BuildError::Setup(format!("{what} {}: {e}", path.display()));
        std::fs::create_dir_all(&self.target_dir).map_err(|e| setup("cannot create", &self.target_dir, e))?;
        // One build at a time per target directory: the artifact's path is shared.
        let lock_path = self.target_dir.join("mortar-build.lock");
        let lock = std::fs::File::create(&lock_path).map_err(|e| setup("cannot create", &lock_path, e))?;
        lock.lock().map_err(|e| setup("cannot lock", &lock_path, e))?;

        let crate_dir = self.dir.join("program");
        write_template(&crate_dir, source).map_err(|e| setup("cannot write the template to", &crate_dir, e))?;
        process::fetch_dependencies(&crate_dir, &self.target_dir).map_err(BuildError::Setup)?;
        let output = process::cargo_build(&crate_dir, &self.target_dir, self.timeout).map_err(BuildError::Setup)?;
        if output.timed_out {
            return Err(BuildError::Program(failure(
                format!("the build passed its time limit of {} s and was stopped", self.timeout.as_secs()),
                None,
                output.stderr,
            )));
        }
        if !output.success {
            let errors = diagnostics::errors(&output.stdout, PROGRAM_FILE);
            let rendered = errors.iter().map(|e| e.rendered.as_str()).collect::<Vec<_>>().join("\n");
            // An error of the program points into it; one that does not (no `core` for
            // the target, a broken toolchain) is the machine's.
            let Some(first) = errors.iter().find(|e| e.line.is_some()) else {
                return Err(BuildError::Setup(format!(
                    "cargo failed, not at a line of the program (is the {WASM_TARGET} target installed? \
                     `rustup target add {WASM_TARGET}`):\n{rendered}{}",
                    output.stderr.trim_end()
                )));
            };
            return Err(BuildError::Program(failure(first.message.clone(), first.line, rendered)));
        }
        let artifact = self.target_dir.join(ARTIFACT);
        let wasm = std::fs::read(&artifact).map_err(|e| setup("cannot read the built component", &artifact, e))?;
        drop(lock);
        atomic_write::write(&cached, &wasm).map_err(|e| setup("cannot cache the component at", &cached, e))?;
        Ok(Built { wasm, compiled: true })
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
        if path == PROGRAM_FILE || std::fs::read_to_string(&target).ok().as_deref() != Some(text) {
            std::fs::write(&target, text)?;
        }
    }
    Ok(())
}

/// A syntax failure for the first construct that reaches outside the sandbox at build time.
fn refuse_host_access(source: &str) -> Option<ScriptFailure> {
    source.lines().enumerate().find_map(|(index, line)| {
        let code = line.split("//").next().unwrap_or("");
        HOST_READING.iter().find(|(token, _)| has_token(code, token)).map(|(token, why)| {
            let line_number = u32::try_from(index + 1).unwrap_or(u32::MAX);
            let message = format!("`{token}` {why}; mortar programs may not use it");
            failure(message.clone(), Some(line_number), format!("{PROGRAM_FILE}:{line_number}: {message}"))
        })
    })
}

/// Whether `token` occurs in `code` not as the tail of a longer identifier
/// (`env!` is refused, `my_env!` is not).
fn has_token(code: &str, token: &str) -> bool {
    code.match_indices(token).any(|(at, _)| {
        let before = code[..at].chars().next_back();
        !before.is_some_and(|c| c.is_alphanumeric() || c == '_')
    })
}

fn failure(message: String, line: Option<u32>, traceback: String) -> ScriptFailure {
    ScriptFailure { kind: FailureKind::Syntax, message, line, traceback, action_error: None }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reading_the_build_machine_is_refused_with_its_line() {
        let source = "pub fn run() {}\n// include_str!(\"x\") in a comment is fine\nconst K: &str = include_str!(\"/etc/passwd\");\n";
        let failure = refuse_host_access(source).expect("refused");
        assert_eq!(failure.kind, FailureKind::Syntax);
        assert_eq!(failure.line, Some(3));
        assert!(failure.message.contains("include_str!"), "{}", failure.message);
        assert!(refuse_host_access("fn my_env() {}\nlet e = my_env!();").is_none());
        assert_eq!(refuse_host_access("let v = env!(\"HOME\");").and_then(|f| f.line), Some(1));
    }

    #[test]
    fn the_cache_key_follows_the_source() {
        assert_eq!(content_key("a"), content_key("a"));
        assert_ne!(content_key("a"), content_key("b"));
        assert_eq!(content_key("a").len(), 64);
    }
}
