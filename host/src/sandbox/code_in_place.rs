//! Machine code run where it lies: the interpreters' precompiled code is part of the
//! mortar binary (mapped read-only from the file), and wasmtime runs it there instead
//! of copying it (tens of megabytes, each page faulted in and written) into memory of
//! its own. wasmtime then leaves it to this hook to make a text section executable;
//! for the code it compiles or loads itself it does the same as wasmtime's own. Code in
//! the binary stays executable once published: every engine of the process (tests, the
//! MCP server, `eval --jobs`) runs the same pages, and one dropping its component must
//! not take them from another.

use std::sync::Arc;

use rustix::mm::{MprotectFlags, mprotect};
use wasmtime::CustomCodeMemory;

/// Bytes placed at a 64 KiB boundary (`include_bytes!` gives no alignment): a multiple
/// of every page size wasmtime lays text sections out for (4 KiB on x86-64, up to
/// 64 KiB elsewhere), so that the text inside starts on a page.
#[repr(C, align(65536))]
pub struct Aligned<Bytes: ?Sized>(pub Bytes);

/// Makes text sections executable (and, but for those in the binary, writable again
/// when wasmtime lets them go).
struct Protect {
    page_size: usize,
    in_binary: &'static [&'static [u8]],
}

/// The hook for an engine's settings; `in_binary` is the code that lies in the binary.
pub fn hook(in_binary: &'static [&'static [u8]]) -> Arc<dyn CustomCodeMemory> {
    Arc::new(Protect { page_size: rustix::param::page_size(), in_binary })
}

impl CustomCodeMemory for Protect {
    fn required_alignment(&self) -> usize {
        self.page_size
    }

    fn publish_executable(&self, ptr: *const u8, len: usize) -> wasmtime::Result<()> {
        // SAFETY: wasmtime passes a page-aligned text section it owns or was given
        // (which lives as long as the code): no Rust reference writes to it once
        // published, and W^X holds as it does with wasmtime's own publish.
        #[allow(unsafe_code)]
        unsafe { mprotect(ptr.cast_mut().cast(), len, MprotectFlags::READ | MprotectFlags::EXEC) }
            .map_err(|error| wasmtime::Error::msg(format!("cannot make code executable: {error}")))
    }

    fn unpublish_executable(&self, ptr: *const u8, len: usize) -> wasmtime::Result<()> {
        if self.in_binary.iter().any(|bytes| bytes.as_ptr_range().contains(&ptr)) {
            return Ok(());
        }
        // SAFETY: as above; wasmtime guarantees no code runs from it any more.
        #[allow(unsafe_code)]
        unsafe { mprotect(ptr.cast_mut().cast(), len, MprotectFlags::READ | MprotectFlags::WRITE) }
            .map_err(|error| wasmtime::Error::msg(format!("cannot release code memory: {error}")))
    }
}
