//! `mortar:robot/effector`.

use super::ApiHost;
use crate::action::Action;
use crate::sandbox::bindings::mortar::robot::effector::Host;
use crate::sandbox::bindings::mortar::robot::types::ActionError;

impl Host for ApiHost {
    fn close_gripper(&mut self) -> wasmtime::Result<Result<(), ActionError>> {
        self.perform_unit(Action::CloseGripper)
    }

    fn open_gripper(&mut self) -> wasmtime::Result<Result<(), ActionError>> {
        self.perform_unit(Action::OpenGripper)
    }

    fn turn_on_suction_pump(&mut self) -> wasmtime::Result<Result<(), ActionError>> {
        self.perform_unit(Action::TurnOnSuctionPump)
    }

    fn turn_off_suction_pump(&mut self) -> wasmtime::Result<Result<(), ActionError>> {
        self.perform_unit(Action::TurnOffSuctionPump)
    }

    fn check_gripper(&mut self) -> wasmtime::Result<Result<(), ActionError>> {
        self.perform_unit(Action::CheckGripper)
    }
}
