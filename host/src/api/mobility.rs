//! `mortar:robot/mobility`.

use super::{ApiHost, position_from_wit};
use crate::action::Action;
use crate::sandbox::bindings::mortar::robot::mobility::Host;
use crate::sandbox::bindings::mortar::robot::types::{ActionError, Position};

impl Host for ApiHost {
    fn navigate_to(&mut self, area_position: Position) -> wasmtime::Result<Result<(), ActionError>> {
        self.perform_unit(Action::NavigateTo(position_from_wit(area_position)))
    }

    fn fly_to(&mut self, area_position: Position) -> wasmtime::Result<Result<(), ActionError>> {
        self.perform_unit(Action::FlyTo(position_from_wit(area_position)))
    }

    fn take_off(&mut self) -> wasmtime::Result<Result<(), ActionError>> {
        self.perform_unit(Action::TakeOff)
    }

    fn land(&mut self) -> wasmtime::Result<Result<(), ActionError>> {
        self.perform_unit(Action::Land)
    }
}
