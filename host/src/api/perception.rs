//! `mortar:robot/perception`.

use super::{ApiHost, pose_to_wit, position_to_wit};
use crate::action::{Action, ActionValue};
use crate::sandbox::bindings::mortar::robot::perception::Host;
use crate::sandbox::bindings::mortar::robot::types::{ActionError, Pose, Position};

/// The host answers a perception call with the value type the WIT promises.
fn unexpected(value: &ActionValue) -> ActionError {
    ActionError::InvalidArgument(format!("internal: perception returned {value:?}"))
}

impl Host for ApiHost {
    fn get_area_position(&mut self, area_name: String) -> wasmtime::Result<Result<Position, ActionError>> {
        Ok(self.perform(Action::GetAreaPosition { area: area_name })?.and_then(|value| match value {
            ActionValue::Position(position) => Ok(position_to_wit(position)),
            other => Err(unexpected(&other)),
        }))
    }

    fn get_pick_position(&mut self, object_name: String) -> wasmtime::Result<Result<Pose, ActionError>> {
        let result = self.perform(Action::GetPickPosition { object: object_name })?;
        Ok(result.and_then(as_pose))
    }

    fn get_place_position(
        &mut self,
        assembly_order: i64,
        object_name: String,
    ) -> wasmtime::Result<Result<Pose, ActionError>> {
        let result = self.perform(Action::GetPlacePosition { order: assembly_order, object: object_name })?;
        Ok(result.and_then(as_pose))
    }

    fn is_holding(&mut self) -> wasmtime::Result<bool> {
        Ok(matches!(self.perform(Action::IsHolding)?, Ok(ActionValue::Flag(true))))
    }
}

fn as_pose(value: ActionValue) -> Result<Pose, ActionError> {
    match value {
        ActionValue::Pose(pose) => Ok(pose_to_wit(pose)),
        other => Err(unexpected(&other)),
    }
}
