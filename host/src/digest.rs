//! SHA-256 content keys, for the caches kept by what they hold (LLM replies, built
//! components).

use sha2::{Digest, Sha256};

/// The SHA-256 of what `feed` writes into the hasher, in lowercase hex.
pub fn sha256_hex(feed: impl FnOnce(&mut Sha256)) -> String {
    let mut hasher = Sha256::new();
    feed(&mut hasher);
    hasher.finalize().iter().map(|byte| format!("{byte:02x}")).collect()
}
