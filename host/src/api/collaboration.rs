//! `mortar:robot/collaboration`.

use super::ApiHost;
use crate::action::Action;
use crate::sandbox::bindings::mortar::robot::collaboration::Host;
use crate::sandbox::bindings::mortar::robot::types::ActionError;

impl Host for ApiHost {
    fn wait_for_signal(&mut self) -> wasmtime::Result<Result<(), ActionError>> {
        self.perform_unit(Action::WaitForSignal)
    }
}
