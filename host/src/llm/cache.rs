//! The on-disk cache of completions, keyed by the request's content (provider, base URL,
//! model, prompts): `<dir>/<sha256>.json` holds the request and the reply.

use std::path::Path;

use serde_json::{Value, json};
use sha2::Digest;

use crate::digest::sha256_hex;

/// The content key of a request.
pub fn key(provider: &str, base_url: &str, body: &Value) -> String {
    sha256_hex(|hasher| {
        hasher.update(provider.as_bytes());
        hasher.update([0]);
        hasher.update(base_url.as_bytes());
        hasher.update([0]);
        hasher.update(body.to_string().as_bytes());
    })
}

/// The cached reply for `key`, if any (an unreadable entry counts as none).
pub fn load(dir: &Path, key: &str) -> Option<String> {
    let text = std::fs::read_to_string(dir.join(format!("{key}.json"))).ok()?;
    let value: Value = serde_json::from_str(&text).ok()?;
    value.get("reply").and_then(Value::as_str).map(str::to_owned)
}

/// Stores a reply, atomically.
pub fn store(dir: &Path, key: &str, request: &Value, reply: &str) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let entry = json!({"request": request, "reply": reply});
    crate::atomic_write::write(&dir.join(format!("{key}.json")), entry.to_string().as_bytes())
}
