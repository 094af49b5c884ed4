//! `print()` output, forwarded to the host line by line so that it survives a trap.

use std::borrow::Cow;

use monty_types::{MontyException, PrintWriterCallback};

use crate::mortar::robot::console;

/// Above this many buffered bytes the text is sent even without a newline.
const FLUSH_AT_BYTES: usize = 4096;

/// Buffers `print()` fragments and sends whole lines to the host's console.
#[derive(Default)]
pub struct HostPrinter {
    pending: String,
}

impl HostPrinter {
    /// Sends whatever is buffered.
    pub fn flush(&mut self) {
        if !self.pending.is_empty() {
            console::print(&self.pending);
            self.pending.clear();
        }
    }

    fn flush_if_due(&mut self) {
        if self.pending.ends_with('\n') || self.pending.len() >= FLUSH_AT_BYTES {
            self.flush();
        }
    }
}

impl PrintWriterCallback for HostPrinter {
    fn stdout_write(&mut self, output: Cow<'_, str>) -> Result<(), MontyException> {
        self.pending.push_str(&output);
        self.flush_if_due();
        Ok(())
    }

    fn stdout_push(&mut self, end: char) -> Result<(), MontyException> {
        self.pending.push(end);
        self.flush_if_due();
        Ok(())
    }
}
