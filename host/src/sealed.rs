//! Files that mortar keeps in a cache and must trust when it reads them back: compiled
//! components (native code) and built Rust programs. Each is sealed with HMAC-SHA-256
//! under a key of the user's own, kept outside the cache folder (mode 0600), and bound
//! to its name and purpose, so that a file someone else wrote, changed, cut short or
//! moved under another name is never used: it fails to open, and the caller rebuilds.
//!
//! A cache folder is only used if it belongs to the user and no one else may write it.

use std::io::{Read, Write};
use std::os::unix::fs::{DirBuilderExt, MetadataExt, OpenOptionsExt, PermissionsExt};
use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

/// The first bytes of a sealed file, so that an old or foreign file is told apart at once.
const MAGIC: &[u8; 8] = b"MORTARS1";
const MAC_LEN: usize = 32;
const BLOCK: usize = 64;

/// Seals and opens cache files with the user's key.
#[derive(Clone)]
pub struct Sealer {
    key: [u8; 32],
}

impl std::fmt::Debug for Sealer {
    /// The key is never printed.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Sealer { key: <redacted> }")
    }
}

impl Sealer {
    /// A sealer with `key` (tests; mortar reads the user's with [`Sealer::for_user`]).
    pub fn with_key(key: [u8; 32]) -> Self {
        Self { key }
    }

    /// The user's key, from `$MORTAR_KEY_FILE`, else `$XDG_CONFIG_HOME/mortar/cache.key`,
    /// else `~/.config/mortar/cache.key`; made from the system's random source on
    /// first use. A key file others may read or that is not the user's is refused.
    pub fn for_user() -> Result<Self, String> {
        let path = key_file().ok_or("no HOME or XDG_CONFIG_HOME to keep the cache key in")?;
        Self::from_file(&path)
    }

    /// The key in `path`, made there first if there is none.
    pub fn from_file(path: &Path) -> Result<Self, String> {
        // Opened without following a symlink, then checked on the open descriptor: the
        // file read is the file checked, whatever happens to the path meanwhile.
        let opened = std::fs::OpenOptions::new().read(true).custom_flags(crate::load::no_follow_no_wait()).open(path);
        match opened {
            Ok(mut file) => {
                let metadata = file.metadata().map_err(|e| format!("{}: {e}", path.display()))?;
                if !metadata.is_file() || metadata.uid() != current_uid() || metadata.mode() & 0o077 != 0 {
                    return Err(format!(
                        "{}: the cache key must be a file of yours that no one else can read (mode 0600)",
                        path.display()
                    ));
                }
                let mut bytes = Vec::new();
                (&mut file).take(33).read_to_end(&mut bytes).map_err(|e| format!("{}: {e}", path.display()))?;
                let key: [u8; 32] =
                    bytes.try_into().map_err(|_| format!("{}: the cache key is not 32 bytes", path.display()))?;
                Ok(Self { key })
            }
            Err(error) if error.kind() != std::io::ErrorKind::NotFound => Err(format!(
                "{}: the cache key must be a file of yours that no one else can read (mode 0600): {error}",
                path.display()
            )),
            Err(_) => {
                let key = random_key()?;
                if let Some(parent) = path.parent() {
                    std::fs::DirBuilder::new()
                        .recursive(true)
                        .mode(0o700)
                        .create(parent)
                        .map_err(|e| format!("{}: {e}", parent.display()))?;
                }
                let mut file = std::fs::OpenOptions::new()
                    .write(true)
                    .create_new(true)
                    .mode(0o600)
                    .open(path)
                    .map_err(|e| format!("{}: {e}", path.display()))?;
                file.write_all(&key).map_err(|e| format!("{}: {e}", path.display()))?;
                Ok(Self { key })
            }
        }
    }

    /// `payload` sealed for `purpose` under `name`.
    pub fn seal(&self, purpose: &str, name: &str, payload: &[u8]) -> Vec<u8> {
        let mac = self.mac(purpose, name, payload);
        let mut sealed = Vec::with_capacity(MAGIC.len() + MAC_LEN + payload.len());
        sealed.extend_from_slice(MAGIC);
        sealed.extend_from_slice(&mac);
        sealed.extend_from_slice(payload);
        sealed
    }

    /// The payload of a file sealed for `purpose` under `name` with this key; none if
    /// it was not, or was changed since.
    pub fn open<'a>(&self, purpose: &str, name: &str, sealed: &'a [u8]) -> Option<&'a [u8]> {
        let rest = sealed.strip_prefix(MAGIC.as_slice())?;
        let (mac, payload) = rest.split_at_checked(MAC_LEN)?;
        let expected = self.mac(purpose, name, payload);
        // Compare in constant time, so the check tells nothing about where they differ.
        let differs = mac.iter().zip(expected).fold(0u8, |acc, (a, b)| acc | (a ^ b));
        (differs == 0).then_some(payload)
    }

    /// HMAC-SHA-256 (RFC 2104) of the purpose, the name and the payload, each
    /// length-prefixed.
    fn mac(&self, purpose: &str, name: &str, payload: &[u8]) -> [u8; MAC_LEN] {
        let mut key_block = [0u8; BLOCK];
        key_block[..self.key.len()].copy_from_slice(&self.key);
        let pad = |byte: u8| key_block.map(|k| k ^ byte);
        let mut inner = Sha256::new();
        inner.update(pad(0x36));
        for part in [purpose.as_bytes(), name.as_bytes(), payload] {
            inner.update((part.len() as u64).to_le_bytes());
            inner.update(part);
        }
        let mut outer = Sha256::new();
        outer.update(pad(0x5c));
        outer.update(inner.finalize());
        outer.finalize().into()
    }
}

/// Why a cache folder cannot be trusted, if it cannot: it is not the user's, or others
/// may write to it. A missing folder is made, private.
pub fn check_folder(dir: &Path) -> Result<(), String> {
    if !dir.exists() {
        std::fs::DirBuilder::new()
            .recursive(true)
            .mode(0o700)
            .create(dir)
            .map_err(|e| format!("{}: cannot create the cache folder: {e}", dir.display()))?;
    }
    let metadata = std::fs::metadata(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    if !metadata.is_dir() {
        return Err(format!("{}: the cache folder is not a folder", dir.display()));
    }
    if metadata.uid() != current_uid() {
        return Err(format!("{}: the cache folder belongs to another user", dir.display()));
    }
    let mode = metadata.permissions().mode();
    if mode & 0o022 != 0 {
        return Err(format!(
            "{}: others may write to the cache folder (mode {:o}); mortar keeps nothing there",
            dir.display(),
            mode & 0o777
        ));
    }
    Ok(())
}

/// A private folder for this process's files when there is no cache folder: under the
/// system's temporary folder, made anew, mode 0700, never a path another user chose.
pub fn private_temporary_folder(what: &str) -> Result<PathBuf, String> {
    let base = std::env::temp_dir();
    for attempt in 0..16u32 {
        let nonce = u32::from_le_bytes(random_key()?[..4].try_into().unwrap_or_default());
        let dir = base.join(format!("mortar-{what}-{}-{nonce:08x}-{attempt}", std::process::id()));
        // `create`, not `recursive`: an existing path (someone else's) is an error.
        match std::fs::DirBuilder::new().mode(0o700).create(&dir) {
            Ok(()) => return Ok(dir),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(format!("{}: {e}", dir.display())),
        }
    }
    Err(format!("cannot make a private folder under {}", base.display()))
}

fn key_file() -> Option<PathBuf> {
    let env = |name| std::env::var_os(name).filter(|v| !v.is_empty()).map(PathBuf::from);
    env("MORTAR_KEY_FILE").or_else(|| {
        env("XDG_CONFIG_HOME")
            .or_else(|| env("HOME").map(|home| home.join(".config")))
            .map(|d| d.join("mortar/cache.key"))
    })
}

fn current_uid() -> u32 {
    rustix::process::geteuid().as_raw()
}

/// 32 bytes from the system's random source.
fn random_key() -> Result<[u8; 32], String> {
    let mut key = [0u8; 32];
    let mut source = std::fs::File::open("/dev/urandom").map_err(|e| format!("/dev/urandom: {e}"))?;
    std::io::Read::read_exact(&mut source, &mut key).map_err(|e| format!("/dev/urandom: {e}"))?;
    Ok(key)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sealed_file_opens_only_unchanged_under_its_name_and_key() {
        let sealer = Sealer::with_key([7; 32]);
        let sealed = sealer.seal("component", "abc", b"native code");
        assert_eq!(sealer.open("component", "abc", &sealed), Some(&b"native code"[..]));
        let mut flipped = sealed.clone();
        let last = flipped.len() - 1;
        flipped[last] ^= 1;
        assert_eq!(sealer.open("component", "abc", &flipped), None, "a changed byte");
        assert_eq!(sealer.open("component", "abc", &sealed[..sealed.len() - 1]), None, "cut short");
        assert_eq!(sealer.open("component", "xyz", &sealed), None, "another name");
        assert_eq!(sealer.open("rust-build", "abc", &sealed), None, "another purpose");
        assert_eq!(Sealer::with_key([8; 32]).open("component", "abc", &sealed), None, "another key");
        assert_eq!(sealer.open("component", "abc", b"MORTARS1"), None, "no room for a MAC");
    }

    #[test]
    fn the_mac_is_hmac_sha256() {
        // RFC 4231 test case 2 does not apply (our input is length-prefixed), so check the
        // construction against a direct computation of HMAC over the same message.
        let sealer = Sealer::with_key([0x0b; 32]);
        let mac = sealer.mac("p", "n", b"x");
        let mut message = Vec::new();
        for part in [&b"p"[..], b"n", b"x"] {
            message.extend_from_slice(&(part.len() as u64).to_le_bytes());
            message.extend_from_slice(part);
        }
        let mut key = [0u8; 64];
        key[..32].copy_from_slice(&[0x0b; 32]);
        let inner: Vec<u8> = key.iter().map(|k| k ^ 0x36).chain(message).collect();
        let outer: Vec<u8> = key.iter().map(|k| k ^ 0x5c).chain(Sha256::digest(&inner)).collect();
        assert_eq!(mac.as_slice(), Sha256::digest(&outer).as_slice());
    }

    #[test]
    fn a_world_writable_folder_and_a_readable_key_are_refused() {
        let dir = private_temporary_folder("sealed-test").expect("works in a test");
        assert!(check_folder(&dir).is_ok());
        std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o777)).expect("works in a test");
        assert!(check_folder(&dir).expect_err("it is refused").contains("others may write"));
        std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700)).expect("works in a test");
        let key = dir.join("cache.key");
        let made = Sealer::from_file(&key).expect("works in a test");
        assert_eq!(Sealer::from_file(&key).expect("works in a test").key, made.key, "the key is kept");
        std::fs::set_permissions(&key, std::fs::Permissions::from_mode(0o644)).expect("works in a test");
        assert!(Sealer::from_file(&key).expect_err("it is refused").contains("no one else can read"));
        assert_eq!(format!("{made:?}"), "Sealer { key: <redacted> }");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_key_path_that_is_a_symlink_or_a_fifo_is_refused_at_once() {
        let dir = private_temporary_folder("sealed-link").expect("works in a test");
        let real = dir.join("real.key");
        Sealer::from_file(&real).expect("a key is made");
        let link = dir.join("link.key");
        std::os::unix::fs::symlink(&real, &link).expect("works in a test");
        assert!(Sealer::from_file(&link).expect_err("a symlink is refused").contains("no one else can read"));
        let fifo = dir.join("fifo.key");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status().expect("mkfifo runs");
        assert!(made.success());
        assert!(Sealer::from_file(&fifo).expect_err("a FIFO is refused").contains("no one else can read"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
