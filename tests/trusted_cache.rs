//! Nothing outside the sandbox can subvert it through what the host keeps or builds: a
//! cached component or Rust build that was changed is compiled anew and never executed,
//! a cache folder others may write is not used, and a Rust program finds nothing of the
//! building machine (its names are refused on tokens, and the build's jail has no file
//! of the machine to read).

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::Command;

use mortar::rust_build::{BuildError, BuildSource, RustBuilder};
use mortar::sandbox::{CacheSource, Sandbox};

use crate::common::components::{component_from_core_wat, rust_programs_target_dir};

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("trusted-cache").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700)).unwrap();
    dir
}

/// A component program that sends the arm home.
fn go_home_component() -> Vec<u8> {
    component_from_core_wat(
        "program",
        r#"(module
            (import "mortar:robot/arm@0.1.0" "go-home" (func $home (param i32)))
            (memory (export "memory") 1)
            (func (export "run") (result i32) (call $home (i32.const 16)) (i32.const 0))
            (func (export "cabi_realloc") (param i32 i32 i32 i32) (result i32) (i32.const 1024)))"#,
    )
}

/// Flips a run of bytes in the middle of every file of `dir` with `extension`.
fn flip_bytes_of(dir: &Path, extension: &str) -> usize {
    let mut flipped = 0;
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let path = entry.path();
        if path.extension().is_some_and(|e| e == extension) {
            let mut bytes = std::fs::read(&path).unwrap();
            let (middle, end) = (bytes.len() / 2, (bytes.len() / 2 + 4096).min(bytes.len()));
            for byte in &mut bytes[middle..end] {
                *byte ^= 0xa5;
            }
            std::fs::write(&path, bytes).unwrap();
            flipped += 1;
        }
    }
    flipped
}

#[test]
fn a_tampered_cached_component_is_compiled_anew_and_never_executed() {
    let dir = scratch("component");
    let wasm = go_home_component();
    let first = Sandbox::new(Some(dir.clone())).unwrap();
    assert_eq!(first.load_program("home.wasm", &wasm).map(|p| p.source()).unwrap(), CacheSource::Compiled);
    assert_eq!(
        Sandbox::new(Some(dir.clone())).unwrap().load_program("home.wasm", &wasm).unwrap().source(),
        CacheSource::Disk
    );
    assert_eq!(flip_bytes_of(&dir, "cwasm"), 1);
    let after = Sandbox::new(Some(dir.clone())).unwrap();
    let program = after.load_program("home.wasm", &wasm).unwrap();
    assert_eq!(program.source(), CacheSource::CompiledOverRejected);
    // Truncated, too.
    for entry in std::fs::read_dir(&dir).unwrap().flatten() {
        let bytes = std::fs::read(entry.path()).unwrap();
        std::fs::write(entry.path(), &bytes[..bytes.len() / 3]).unwrap();
    }
    let program = Sandbox::new(Some(dir.clone())).unwrap().load_program("home.wasm", &wasm).unwrap();
    assert_eq!(program.source(), CacheSource::CompiledOverRejected);
}

#[test]
fn a_cache_folder_others_may_write_is_not_used_and_the_run_goes_on_from_memory() {
    let dir = scratch("world-writable");
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o777)).unwrap();
    let sandbox = Sandbox::new(Some(dir.clone())).unwrap();
    assert!(sandbox.cache_refused().unwrap().contains("others may write"), "{:?}", sandbox.cache_refused());
    let program = sandbox.load_program("home.wasm", &go_home_component()).unwrap();
    assert_eq!(program.source(), CacheSource::Compiled);
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "nothing is written there");
    // Through the CLI: a warning, and the run succeeds.
    let output = Command::new(env!("CARGO_BIN_EXE_mortar"))
        .arg("run")
        .arg(crate::common::smoke_task_path())
        .arg("--cache-dir")
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(0));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("others may write to the cache folder"), "{stderr}");
}

fn builder(name: &str) -> RustBuilder {
    RustBuilder::new(scratch(name))
        .with_target_dir(rust_programs_target_dir())
        .with_sealer(Some(mortar::sealed::Sealer::with_key([9; 32])))
}

#[test]
fn a_tampered_cached_rust_build_is_built_anew_and_the_program_still_runs() {
    let source = std::fs::read_to_string(crate::common::root().join("guest-template/src/program.rs")).unwrap();
    let name = "tampered-build";
    let first = builder(name).build(&source).unwrap();
    assert_eq!(first.source(), BuildSource::Built);
    let builder = RustBuilder::new(PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("trusted-cache").join(name))
        .with_target_dir(rust_programs_target_dir())
        .with_sealer(Some(mortar::sealed::Sealer::with_key([9; 32])));
    assert_eq!(builder.build(&source).unwrap().source(), BuildSource::Cached);
    let components = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("trusted-cache").join(name).join("components");
    assert_eq!(flip_bytes_of(&components, "wasm"), 1);
    let rebuilt = builder.build(&source).unwrap();
    assert_eq!(rebuilt.source(), BuildSource::BuiltOverRejected);
    assert_eq!(rebuilt.wasm, first.wasm, "the component built anew is the one the source makes");
    // And it lays the wall.
    let setup = mortar::run::RunSetup {
        sandbox: crate::common::sandbox(),
        skills: &[],
        rust: &builder,
        limits: mortar::sandbox::Limits::default(),
        python: mortar::run::PythonChoice::Auto,
    };
    let task = mortar::task::Task::load(&crate::common::root().join("tasks/01-brick-wall.toml")).unwrap();
    let program = mortar::run::Program { path: "program.rs".into(), code: mortar::run::Code::Rust(source) };
    let report = crate::common::report_json(&mortar::run::run_with(&setup, task, program).unwrap());
    assert_eq!(report["condition_recall"], 1.0);
    assert_eq!(report["timing"]["rust_build"], "cached");
}

/// A file outside every build folder whose text must never come back from a build.
fn canary() -> (PathBuf, String) {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("trusted-cache-canary");
    std::fs::create_dir_all(&dir).unwrap();
    let text = "CANARY-7f3a-the-building-machine-s-secret".to_owned();
    let path = dir.join("secret.txt");
    std::fs::write(&path, &text).unwrap();
    (path, text)
}

#[test]
fn rust_programs_that_read_the_building_machine_are_refused_and_find_nothing() {
    let (path, secret) = canary();
    let file = path.display();
    let programs = [
        format!("use crate::{{Failure, print}};\nconst S: &str = include_str /* */ !(\"{file}\");\npub fn run() -> Result<(), Failure> {{ print(S); Ok(()) }}\n"),
        format!("use crate::{{Failure, print}};\nconst S: &str = include_str ! (\"{file}\");\npub fn run() -> Result<(), Failure> {{ print(S); Ok(()) }}\n"),
        format!("use crate::{{Failure, print}};\nmacro_rules! read {{\n    ($m:ident) => {{ $m!(\"{file}\") }};\n}}\nconst S: &str = read!(include_str);\npub fn run() -> Result<(), Failure> {{ print(S); Ok(()) }}\n"),
        format!("use crate::{{Failure}};\n#[doc = include_str!(\"{file}\")]\npub fn run() -> Result<(), Failure> {{ Ok(()) }}\n"),
        format!("use crate::{{Failure}};\n#[path = \"{file}\"]\nmod secret;\npub fn run() -> Result<(), Failure> {{ Ok(()) }}\n"),
        "use crate::{Failure, print};\nconst K: &str = env ! (\"HOME\");\npub fn run() -> Result<(), Failure> { print(K); Ok(()) }\n".to_owned(),
        "use crate::{Failure, print};\npub fn run() -> Result<(), Failure> { print(option_env!(\"PATH\").unwrap_or(\"\")); Ok(()) }\n".to_owned(),
    ];
    let builder = builder("canary");
    for source in &programs {
        match builder.build(source) {
            Err(BuildError::Program(failure)) => {
                assert_eq!(failure.kind, mortar::sandbox::FailureKind::Syntax);
                assert!(failure.line.is_some(), "{source}: {failure:?}");
                assert!(failure.message.contains("mortar programs may not"), "{source}: {}", failure.message);
                let shown = format!("{}{}", failure.message, failure.traceback);
                assert!(!shown.contains(&secret), "{source}: the canary leaked: {shown}");
            }
            other => panic!("{source}: not refused: {other:?}"),
        }
    }
}

#[test]
fn the_build_jail_holds_neither_the_canary_nor_the_user_s_environment() {
    // The second wall, tried directly: a command run as builds are run.
    let (path, secret) = canary();
    let jail = mortar::rust_build::jail::Jail {
        sysroot: PathBuf::from("/usr"),
        read_only: Vec::new(),
        writable: vec![scratch("jail-writable")],
    };
    let output = jail
        .command(Path::new("/"), Path::new("/bin/sh"), &["-c", &format!("cat {}; env", path.display())], &[])
        .env("OPENAI_API_KEY", "sk-should-not-leak")
        .output()
        .unwrap();
    let seen = String::from_utf8_lossy(&output.stdout);
    assert!(!seen.contains(&secret), "{seen}");
    assert!(!seen.contains("sk-should-not-leak"), "{seen}");
}

#[test]
fn a_build_that_loops_in_const_evaluation_is_stopped_and_reported_as_the_build_s_error() {
    let source = "use crate::Failure;\nconst SPIN: u64 = { let mut i = 0u64; loop { i = i.wrapping_add(1); if i == 0 { break i; } } };\npub fn run() -> Result<(), Failure> { let _ = SPIN; Ok(()) }\n";
    let builder = builder("const-loop").with_timeout(std::time::Duration::from_secs(120));
    match builder.build(source) {
        Err(BuildError::Program(failure)) => {
            assert_eq!(failure.kind, mortar::sandbox::FailureKind::Syntax);
            assert!(failure.traceback.contains("const") || failure.message.contains("time limit"), "{failure:?}");
        }
        other => panic!("an endless const evaluation built: {other:?}"),
    }
}

#[test]
fn a_cancelled_build_stops_with_its_jail_and_says_so() {
    // As `mortar mcp` cancels a call: the flag is set (here before the jail starts, so
    // that the outcome cannot depend on how fast rustc reaches its own const-evaluation
    // limit); the build's whole process group is stopped at the first look at the flag.
    let source = "use crate::Failure;\nconst SPIN: u64 = { let mut i = 1u64; loop { i = i.wrapping_mul(3); if i == 0 { break i; } } };\npub fn run() -> Result<(), Failure> { let _ = SPIN; Ok(()) }\n";
    let builder = builder("cancelled").with_timeout(std::time::Duration::from_secs(300));
    let cancel = mortar::sandbox::CancelFlag::new();
    cancel.cancel();
    match builder.build_cancellable(source, &cancel) {
        Err(BuildError::Program(failure)) => {
            assert_eq!(failure.kind, mortar::sandbox::FailureKind::Syntax);
            assert_eq!(failure.message, "the build was cancelled before it ended", "{failure:?}");
        }
        other => panic!("the cancelled build did not stop as cancelled: {other:?}"),
    }
}

#[test]
fn a_build_that_takes_memory_without_end_is_stopped_by_its_limit_and_reported_as_the_build_s_error() {
    let source = "use crate::Failure;\nmacro_rules! grow {\n    ($($t:tt)*) => { grow!($($t)* $($t)*); };\n}\ngrow!(x);\npub fn run() -> Result<(), Failure> { Ok(()) }\n";
    match builder("memory-bomb").build(source) {
        Err(BuildError::Program(failure)) => {
            assert_eq!(failure.kind, mortar::sandbox::FailureKind::Syntax);
            // rustc stops at its recursion limit, or the jail's memory limit stops rustc.
            let shown = format!("{} {}", failure.message, failure.traceback);
            assert!(shown.contains("recursion limit") || shown.contains("stopped by its limits"), "{shown}");
        }
        other => panic!("an exploding macro built: {other:?}"),
    }
}
