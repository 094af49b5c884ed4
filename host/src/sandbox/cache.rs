//! Compiled components are expensive (seconds): keep them in memory for the process
//! and on disk between processes, so a second run does not recompile. The disk copy is
//! native code, so it is only read back sealed under the user's key (see
//! [`crate::sealed`]) from a folder no one else may write; anything else is compiled
//! anew and never executed.

use std::collections::HashMap;
use std::hash::{Hash, Hasher};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::Serialize;
use sha2::Digest;
use wasmtime::Engine;
use wasmtime::component::Component;

use crate::digest::sha256_hex;
use crate::sealed::{self, Sealer};

/// What the seal of a compiled component is for.
const PURPOSE: &str = "compiled-component";

/// Where a component came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CacheSource {
    /// Already compiled in this process.
    Memory,
    /// Precompiled code built into mortar (the built-in interpreters).
    Embedded,
    /// Precompiled code read from the disk cache, its seal checked.
    Disk,
    /// Compiled now (and stored for next time).
    Compiled,
    /// The disk cache held a copy that failed its check (changed, cut short, not
    /// sealed by this user): compiled anew, the copy never used.
    CompiledOverRejected,
}

/// The on-disk and in-memory cache of compiled components for one engine.
pub struct ComponentCache {
    disk: Option<DiskCache>,
    /// Why there is no disk cache although a folder was given.
    refused: Option<String>,
    loaded: Mutex<HashMap<String, Component>>,
}

/// A trusted cache folder and the key its files are sealed with.
struct DiskCache {
    dir: PathBuf,
    sealer: Sealer,
}

impl ComponentCache {
    /// A cache in `directory` (none: memory only). A folder that cannot be trusted, or a
    /// key that cannot be read, leaves the cache in memory; [`refused`](Self::refused)
    /// says why.
    pub fn new(directory: Option<PathBuf>) -> Self {
        let Some(dir) = directory else {
            return Self { disk: None, refused: None, loaded: Mutex::new(HashMap::new()) };
        };
        // Absolute, so that the Rust builds in it (run from other folders) find it too.
        let dir = std::path::absolute(&dir).unwrap_or(dir);
        match sealed::check_folder(&dir).and_then(|()| Sealer::for_user()) {
            Ok(sealer) => {
                Self { disk: Some(DiskCache { dir, sealer }), refused: None, loaded: Mutex::new(HashMap::new()) }
            }
            Err(why) => Self { disk: None, refused: Some(why), loaded: Mutex::new(HashMap::new()) },
        }
    }

    /// The folder of the disk cache, if there is a trusted one.
    pub fn directory(&self) -> Option<&Path> {
        self.disk.as_ref().map(|disk| disk.dir.as_path())
    }

    /// The key files are sealed with, where there is a disk cache.
    pub fn sealer(&self) -> Option<&Sealer> {
        self.disk.as_ref().map(|disk| &disk.sealer)
    }

    /// Why the folder given was not used, if it was not.
    pub fn refused(&self) -> Option<&str> {
        self.refused.as_deref()
    }

    /// The default location: `$MORTAR_CACHE_DIR`, else `$XDG_CACHE_HOME/mortar`, else
    /// `$HOME/.cache/mortar`.
    pub fn default_directory() -> Option<PathBuf> {
        let env = |name| std::env::var_os(name).filter(|v| !v.is_empty()).map(PathBuf::from);
        env("MORTAR_CACHE_DIR")
            .or_else(|| env("XDG_CACHE_HOME").map(|d| d.join("mortar")))
            .or_else(|| env("HOME").map(|d| d.join(".cache").join("mortar")))
    }

    /// The compiled form of `wasm`, from memory, disk, or the compiler.
    pub fn load(&self, engine: &Engine, wasm: &[u8]) -> wasmtime::Result<(Component, CacheSource)> {
        let key = cache_key(engine, wasm);
        if let Some(component) = self.lock().get(&key) {
            return Ok((component.clone(), CacheSource::Memory));
        }
        let (component, source) = match &self.disk {
            None => (Component::new(engine, wasm)?, CacheSource::Compiled),
            Some(disk) => {
                let file = disk.dir.join(format!("{key}.cwasm"));
                match read_precompiled(engine, &disk.sealer, &key, &file) {
                    Read::Trusted(component) => (component, CacheSource::Disk),
                    found => {
                        let component = Component::new(engine, wasm)?;
                        // A cache that cannot be written only costs time next run.
                        let _ = write_precompiled(&disk.sealer, &key, &component, &file);
                        let source = match found {
                            Read::Rejected => CacheSource::CompiledOverRejected,
                            _ => CacheSource::Compiled,
                        };
                        (component, source)
                    }
                }
            }
        };
        self.lock().insert(key, component.clone());
        Ok((component, source))
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, HashMap<String, Component>> {
        // A panic while holding the lock leaves a usable map; recover it.
        self.loaded.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

/// What the disk cache held for a key.
enum Read {
    Missing,
    /// A file that failed its seal or that wasmtime refused.
    Rejected,
    Trusted(Component),
}

/// The key of a component: SHA-256 of mortar's version, the engine's settings and the
/// component's bytes.
fn cache_key(engine: &Engine, wasm: &[u8]) -> String {
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    engine.precompile_compatibility_hash().hash(&mut hasher);
    let engine_settings = hasher.finish();
    sha256_hex(|sha| {
        sha.update(env!("CARGO_PKG_VERSION").as_bytes());
        sha.update(engine_settings.to_le_bytes());
        sha.update(wasm);
    })
}

#[allow(unsafe_code)]
fn read_precompiled(engine: &Engine, sealer: &Sealer, key: &str, file: &Path) -> Read {
    // A link, a FIFO or an endless file planted here is missing, and compiled anew.
    let Ok(bytes) = crate::load::own_file_bytes(file, crate::load::MAX_OWN_FILE_BYTES) else {
        return Read::Missing;
    };
    let Some(payload) = sealer.open(PURPOSE, key, &bytes) else {
        return Read::Rejected;
    };
    // SAFETY: wasmtime requires a trusted artifact of `Component::serialize` for this
    // engine. These bytes are in memory (read once, so the file cannot change under
    // us), and their seal proves this user's mortar wrote them under this key, which
    // covers mortar's version and the engine's settings; wasmtime also checks its
    // version and settings and refuses a file that does not fit.
    match unsafe { Component::deserialize(engine, payload) } {
        Ok(component) => Read::Trusted(component),
        Err(_) => Read::Rejected,
    }
}

/// Writes the precompiled component sealed, atomically: a temporary file, then a rename.
fn write_precompiled(sealer: &Sealer, key: &str, component: &Component, file: &Path) -> std::io::Result<()> {
    let bytes = component.serialize().map_err(|e| std::io::Error::other(e.to_string()))?;
    crate::atomic_write::write(file, &sealer.seal(PURPOSE, key, &bytes))
}
