//! The CPython interpreter component: the glue in guests/cpython packaged with CPython
//! for WASI by componentize-py (PyPI), which the build installs once into a virtual
//! environment of the guest folder. The result is cached by the SHA-256 of the glue,
//! the WIT and the tool's version.
//!
//! componentize-py runs the glue's top level once at build time and snapshots the
//! interpreter; CPython's hash secret is drawn then. A small shim preloaded into the tool
//! (guests/cpython/build/fixed_random.c) makes that draw return zeros, so every build
//! hashes strings alike and a program's set order does not depend on the build.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::support::{digest, fail, files_under, say, write_atomically};

/// Set to build mortar without the CPython tier (no Python needed; `--python cpython`
/// then says so and `auto` runs Monty only).
pub const OPT_OUT: &str = "MORTAR_WITHOUT_CPYTHON";

const COMPONENTIZE_PY: &str = "componentize-py==0.25.1";
const WORLD: &str = "python-interpreter";

/// Builds (or takes from the cache) the CPython component; none when opted out.
pub fn build(root: &Path, guest_dir: &Path) -> Option<Vec<u8>> {
    if std::env::var_os(OPT_OUT).is_some_and(|v| !v.is_empty()) {
        say(&format!("{OPT_OUT} is set: building without the CPython interpreter"));
        return None;
    }
    let glue = root.join("guests/cpython");
    let wit = root.join("wit");
    let glue_files = files_under(&glue);
    let inputs: Vec<(String, Vec<u8>)> = glue_files
        .iter()
        .map(|(path, bytes)| (format!("glue/{path}"), bytes.clone()))
        .chain(files_under(&wit).into_iter().map(|(path, bytes)| (format!("wit/{path}"), bytes)))
        .collect();
    let key = digest(
        std::iter::once(COMPONENTIZE_PY.as_bytes())
            .chain(inputs.iter().flat_map(|(path, bytes)| [path.as_bytes(), bytes.as_slice()])),
    );
    let work = guest_dir.join("cpython");
    let component = work.join(format!("{key}.wasm"));
    if let Ok(bytes) = std::fs::read(&component) {
        return Some(bytes);
    }
    let tool = install_tool(guest_dir);
    let shim = build_shim(&glue.join("build/fixed_random.c"), &work);
    let glue_copy = copy_glue(&glue_files, &work.join(format!("glue-{key}")));
    say("packaging CPython with the guest glue (componentize-py, about 15 s)");
    let temporary = work.join(format!("building-{}.wasm", std::process::id()));
    let status = Command::new(&tool)
        .env("LD_PRELOAD", &shim)
        .arg("--quiet")
        .arg("-d")
        .arg(&wit)
        .args(["-w", WORLD, "componentize", "app", "-p"])
        .arg(&glue_copy)
        .arg("-o")
        .arg(&temporary)
        .status();
    match status {
        Ok(status) if status.success() => {}
        Ok(status) => fail(&format!("componentize-py failed ({status}) building the CPython guest; see above")),
        Err(error) => fail(&format!("cannot start {}: {error}", tool.display())),
    }
    let bytes = std::fs::read(&temporary)
        .unwrap_or_else(|error| fail(&format!("cannot read {}: {error}", temporary.display())));
    let _ = std::fs::remove_file(&temporary);
    let _ = std::fs::remove_dir_all(&glue_copy);
    if let Err(error) = write_atomically(&component, &bytes) {
        fail(&format!("cannot write {}: {error}", component.display()));
    }
    Some(bytes)
}

/// Writes the glue's files (without `__pycache__`) to `copy`, which componentize-py then
/// packages: the interpreter it runs writes bytecode beside the modules it imports, and
/// in guests/cpython that would change the files this build reruns on, so that the next
/// cargo would run it again and compile the host anew.
fn copy_glue(files: &[(String, Vec<u8>)], copy: &Path) -> PathBuf {
    let _ = std::fs::remove_dir_all(copy);
    for (relative, bytes) in files {
        let path = copy.join(relative);
        let written = path.parent().map_or(Ok(()), std::fs::create_dir_all).and_then(|()| std::fs::write(&path, bytes));
        if let Err(error) = written {
            fail(&format!("cannot write {}: {error}", path.display()));
        }
    }
    copy.to_path_buf()
}

/// componentize-py in a virtual environment of its own, installed from PyPI once.
fn install_tool(guest_dir: &Path) -> PathBuf {
    let venv = guest_dir.join("componentize-py-0.25.1");
    let tool = venv.join("bin/componentize-py");
    if tool.is_file() {
        return tool;
    }
    let python = std::env::var_os("PYTHON").unwrap_or_else(|| "python3".into());
    say(&format!("installing {COMPONENTIZE_PY} from PyPI into {} (once)", venv.display()));
    let created = Command::new(&python).arg("-m").arg("venv").arg(&venv).status();
    if !created.is_ok_and(|status| status.success()) {
        fail(&format!(
            "the CPython tier needs Python 3 with venv to install componentize-py ({} -m venv failed); \
             install python3 and python3-venv, or set {OPT_OUT}=1 to build without CPython",
            python.to_string_lossy()
        ));
    }
    let installed = Command::new(venv.join("bin/pip"))
        .args(["install", "--quiet", "--disable-pip-version-check", COMPONENTIZE_PY])
        .status();
    if !installed.is_ok_and(|status| status.success()) || !tool.is_file() {
        let _ = std::fs::remove_dir_all(&venv);
        fail(&format!(
            "cannot install {COMPONENTIZE_PY} from PyPI (see pip's output above); \
             set {OPT_OUT}=1 to build without CPython"
        ));
    }
    tool
}

/// Compiles the build-time getrandom shim with the system's C compiler.
fn build_shim(source: &Path, work: &Path) -> PathBuf {
    let shim = work.join("libfixed_random.so");
    if let Err(error) = std::fs::create_dir_all(work) {
        fail(&format!("cannot create {}: {error}", work.display()));
    }
    let compiler = std::env::var_os("CC").unwrap_or_else(|| "cc".into());
    let status = Command::new(&compiler).args(["-shared", "-fPIC", "-O2", "-o"]).arg(&shim).arg(source).status();
    if !status.is_ok_and(|status| status.success()) {
        fail(&format!(
            "cannot compile {} with {} (a C compiler is needed to build the CPython tier reproducibly); \
             set {OPT_OUT}=1 to build without CPython",
            source.display(),
            compiler.to_string_lossy()
        ));
    }
    shim
}
