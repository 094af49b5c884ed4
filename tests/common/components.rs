//! Components for the plugin tests: the guest template built as a plugin author builds
//! it, variants of its example skill, and components made without Rust's toolchain
//! (core WAT and our WIT, through the wasm-tools crates).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;

use super::root;

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root().join("target"), PathBuf::from)
}

/// Cargo's target directory for template builds, shared with CI's build of the template.
/// Cargo takes two crates of the same name at different paths for the same unit, so
/// every crate built here has a name of its own.
pub fn template_target_dir() -> PathBuf {
    target_dir().join("guest-template")
}

/// Cargo's target directory for the Rust builders of the tests (whose crates are all
/// named as the template's), apart from the template's.
pub fn rust_programs_target_dir() -> PathBuf {
    target_dir().join("rust-programs")
}

/// Builds the template crate in `crate_dir` (`example`: the example skill, else the
/// program) and returns the component. Builds share a target directory, so they take
/// the Rust builder's lock on it.
fn build_in(crate_dir: &Path, example: Option<&str>) -> Vec<u8> {
    static IN_PROCESS: Mutex<()> = Mutex::new(());
    let _one_at_a_time = IN_PROCESS.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    let target = template_target_dir();
    std::fs::create_dir_all(&target).expect("the target directory can be made");
    let lock = std::fs::File::create(target.join("mortar-build.lock")).expect("the lock file opens");
    lock.lock().expect("the lock is taken");
    let mut command = Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    command
        .current_dir(crate_dir)
        .args(["build", "--release", "--target", "wasm32-wasip2", "--quiet"])
        .env("CARGO_TARGET_DIR", &target)
        // As a plugin author builds it: no flags or lints meant for mortar's own crates
        // (CI compiles those through clippy's driver).
        .env_remove("RUSTFLAGS")
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .env_remove("RUSTC_WORKSPACE_WRAPPER")
        .env_remove("CLIPPY_ARGS");
    if let Some(example) = example {
        command.args(["--example", example]);
    }
    let status = command.status().expect("cargo starts");
    assert!(status.success(), "the template in {} builds", crate_dir.display());
    let artifact = match example {
        Some(example) => target.join(format!("wasm32-wasip2/release/examples/{example}.wasm")),
        None => target.join("wasm32-wasip2/release/mortar_program.wasm"),
    };
    std::fs::read(&artifact).expect("the component was built")
}

/// guest-template/ built as it is: its program (task 1).
pub fn template_program() -> Vec<u8> {
    build_in(&root().join("guest-template"), None)
}

/// guest-template/'s example skill, written to `dir` as `course_skill.wasm`.
pub fn course_skill(dir: &Path) -> PathBuf {
    let wasm = build_in(&root().join("guest-template"), Some("course_skill"));
    let path = dir.join("course_skill.wasm");
    std::fs::write(&path, wasm).expect("the skill is written");
    path
}

/// A skill built from `source` in a copy of the template, written to `dir/<name>.wasm`.
/// The copy's package and example are named after the skill (see [`template_target_dir`]).
pub fn skill_from_source(dir: &Path, name: &str, source: &str) -> PathBuf {
    let copy = dir.join(format!("{name}-crate"));
    let template = root().join("guest-template");
    for file in ["Cargo.lock", "src/lib.rs", "src/program.rs"] {
        copy_file(&template.join(file), &copy.join(file));
    }
    let manifest = std::fs::read_to_string(template.join("Cargo.toml")).expect("the template has a manifest");
    assert!(manifest.contains("name = \"mortar-program\"") && manifest.contains("name = \"course_skill\""));
    let manifest = manifest
        .replace("name = \"mortar-program\"", &format!("name = \"mortar-skill-{name}\""))
        .replace("name = \"course_skill\"", &format!("name = \"{name}\""));
    std::fs::write(copy.join("Cargo.toml"), manifest).expect("the manifest is written");
    for entry in std::fs::read_dir(template.join("wit")).expect("the template has its WIT") {
        let entry = entry.expect("a WIT file");
        copy_file(&entry.path(), &copy.join("wit").join(entry.file_name()));
    }
    let example = copy.join(format!("examples/{name}.rs"));
    std::fs::create_dir_all(example.parent().expect("a parent")).expect("examples/ can be made");
    std::fs::write(&example, source).expect("the skill source is written");
    let wasm = build_in(&copy, Some(name));
    let path = dir.join(format!("{name}.wasm"));
    std::fs::write(&path, wasm).expect("the skill is written");
    path
}

fn copy_file(from: &Path, to: &Path) {
    std::fs::create_dir_all(to.parent().expect("a parent")).expect("the folder can be made");
    std::fs::copy(from, to).expect("the template file copies");
}

/// A component of `world` in our WIT from a core module in WAT: the module's imports
/// and exports follow the canonical ABI, and wit-component adds the component around it.
pub fn component_from_core_wat(world: &str, core_wat: &str) -> Vec<u8> {
    component_from_core_wat_and_wit(&[], world, core_wat)
}

/// [`component_from_core_wat`] with more WIT packages beside ours (`(file name, text)`,
/// in dependency order); `world` is then looked up in the last of them.
pub fn component_from_core_wat_and_wit(packages: &[(&str, &str)], world: &str, core_wat: &str) -> Vec<u8> {
    let mut resolve = wit_parser::Resolve::default();
    let (mut package, _) = resolve.push_dir(root().join("wit")).expect("our WIT parses");
    for (name, text) in packages {
        package = resolve.push_str(name, text).expect("the extra WIT parses");
    }
    let world = resolve.select_world(&[package], Some(world)).expect("the world exists");
    let mut module = wat::parse_str(core_wat).expect("the core module parses");
    wit_component::embed_component_metadata(&mut module, &resolve, world, wit_component::StringEncoding::UTF8)
        .expect("the WIT is embedded");
    wit_component::ComponentEncoder::default()
        .module(&module)
        .expect("the module is a component's core")
        .validate(true)
        .encode()
        .expect("the component encodes")
}
