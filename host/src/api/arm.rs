//! `mortar:robot/arm`.

use super::{ApiHost, pose_from_wit};
use crate::action::Action;
use crate::sandbox::bindings::mortar::robot::arm::Host;
use crate::sandbox::bindings::mortar::robot::types::{ActionError, Pose};

impl Host for ApiHost {
    fn move_to(&mut self, target: Pose) -> wasmtime::Result<Result<(), ActionError>> {
        self.perform_unit(Action::MoveTo(pose_from_wit(target)))
    }

    fn move_joints(&mut self, target: Pose) -> wasmtime::Result<Result<(), ActionError>> {
        self.perform_unit(Action::MoveJoints(pose_from_wit(target)))
    }

    fn go_home(&mut self) -> wasmtime::Result<Result<(), ActionError>> {
        self.perform_unit(Action::GoHome)
    }

    fn slide_to(&mut self, target: Pose) -> wasmtime::Result<Result<(), ActionError>> {
        self.perform_unit(Action::SlideTo(pose_from_wit(target)))
    }

    fn lift_to(&mut self, target: Pose) -> wasmtime::Result<Result<(), ActionError>> {
        self.perform_unit(Action::LiftTo(pose_from_wit(target)))
    }
}
