//! What the build's steps share: the environment, stopping with a message, digests.

use std::path::Path;

use sha2::{Digest, Sha256};

/// A variable cargo sets for build scripts.
pub fn env(name: &str) -> String {
    std::env::var(name).unwrap_or_else(|_| fail(&format!("cargo did not set {name}")))
}

/// Stops the build with `message`.
pub fn fail(message: &str) -> ! {
    eprintln!("error: {message}");
    std::process::exit(1);
}

/// Says what the build is doing (cargo shows it as a warning line).
pub fn say(message: &str) {
    println!("cargo:warning={message}");
}

/// SHA-256 of `parts`, each length-prefixed so that no two lists hash alike, as hex.
pub fn digest<'a>(parts: impl IntoIterator<Item = &'a [u8]>) -> String {
    let mut hasher = Sha256::new();
    for part in parts {
        hasher.update((part.len() as u64).to_le_bytes());
        hasher.update(part);
    }
    hasher.finalize().iter().map(|byte| format!("{byte:02x}")).collect()
}

/// Every file under `dir` (recursively, skipping caches), as (path relative to `dir`,
/// contents), in path order.
pub fn files_under(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut found = Vec::new();
    collect(dir, dir, &mut found);
    found.sort();
    found
}

fn collect(base: &Path, dir: &Path, found: &mut Vec<(String, Vec<u8>)>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        let name = entry.file_name();
        if name == "__pycache__" {
            continue;
        }
        if path.is_dir() {
            collect(base, &path, found);
        } else if let Ok(bytes) = std::fs::read(&path) {
            let relative = path.strip_prefix(base).unwrap_or(&path).to_string_lossy().into_owned();
            found.push((relative, bytes));
        }
    }
}

/// Writes `bytes` to `path` through a temporary file and a rename, so that a build
/// stopped halfway leaves no half-written file behind.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent)?;
    }
    let temporary = path.with_extension(format!("tmp{}", std::process::id()));
    std::fs::write(&temporary, bytes)?;
    std::fs::rename(&temporary, path)
}
