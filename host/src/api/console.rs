//! `mortar:robot/console`: the program's `print` output, kept up to a limit.

use super::ApiHost;
use crate::action::Action;
use crate::sandbox::bindings::mortar::robot::console::Host;
use crate::sandbox::bindings::mortar::robot::types::ActionError;

/// Captured output: the first `limit` bytes, and how many more were dropped.
#[derive(Clone, Debug, Default)]
pub struct CapturedOutput {
    pub text: String,
    pub dropped_bytes: u64,
    limit: usize,
}

impl CapturedOutput {
    pub fn new(limit: usize) -> Self {
        Self { text: String::new(), dropped_bytes: 0, limit }
    }

    fn append(&mut self, text: &str) {
        let room = self.limit.saturating_sub(self.text.len());
        // Cut on a character boundary at or below the room left.
        let mut cut = room.min(text.len());
        while !text.is_char_boundary(cut) {
            cut -= 1;
        }
        self.text.push_str(&text[..cut]);
        self.dropped_bytes += (text.len() - cut) as u64;
    }
}

impl Host for ApiHost {
    fn print(&mut self, text: String) -> wasmtime::Result<()> {
        let mut session = self.session.lock();
        session.charge_input(text.len())?;
        session.output.append(&text);
        Ok(())
    }

    fn sleep(&mut self, seconds: f64) -> wasmtime::Result<Result<(), ActionError>> {
        self.perform_unit(Action::Sleep(seconds))
    }

    /// Counted like a refusal of the host's; a limit this call passes still ends the run.
    fn refused_arguments(&mut self, function: String, message: String) -> wasmtime::Result<()> {
        let function = crate::action::robot_function(&function);
        let message = crate::bounded::cut_to(&message, super::admission::MAX_NAME_BYTES);
        self.perform_unit(Action::MalformedCall { function, message }).map(|_refused| ())
    }

    /// A skill's own lines mean nothing in the program's report: its calls keep the
    /// line of the program's call into it.
    fn source_line(&mut self, line: u32) -> wasmtime::Result<()> {
        if self.skill.is_none() {
            self.next_line = (line > 0).then_some(line);
        }
        Ok(())
    }
}
