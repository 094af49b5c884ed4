//! `mortar:robot/motion`, the primitive level.

use super::{ApiHost, pose_from_wit, pose_to_wit};
use crate::action::{Action, ActionValue};
use crate::sandbox::bindings::mortar::robot::motion::Host;
use crate::sandbox::bindings::mortar::robot::types::{ActionError, Pose};

/// The number a planning call returns.
fn number(value: ActionValue) -> Result<f64, ActionError> {
    match value {
        ActionValue::Number(number) => Ok(number),
        other => Err(ActionError::InvalidArgument(format!("internal: planning returned {other:?}"))),
    }
}

impl Host for ApiHost {
    fn get_current_pose(&mut self) -> wasmtime::Result<Pose> {
        Ok(match self.perform(Action::GetCurrentPose)? {
            Ok(ActionValue::Pose(pose)) => pose_to_wit(pose),
            _ => pose_to_wit(self.session.lock().cell.robot.tool_pose()),
        })
    }

    fn get_current_joints(&mut self) -> wasmtime::Result<Result<Vec<f64>, ActionError>> {
        Ok(self.perform(Action::GetCurrentJoints)?.and_then(|value| match value {
            ActionValue::Numbers(joints) => Ok(joints),
            other => Err(ActionError::InvalidArgument(format!("internal: joints returned {other:?}"))),
        }))
    }

    fn set_max_velocity_scaling_factor(&mut self, factor: f64) -> wasmtime::Result<Result<(), ActionError>> {
        self.perform_unit(Action::SetVelocityScaling(factor))
    }

    fn plan_to_pose(&mut self, target: Pose) -> wasmtime::Result<Result<f64, ActionError>> {
        Ok(self.perform(Action::PlanToPose(pose_from_wit(target)))?.and_then(number))
    }

    fn plan_to_joints(&mut self, joints: Vec<f64>) -> wasmtime::Result<Result<f64, ActionError>> {
        Ok(self.perform(Action::PlanToJoints(joints))?.and_then(number))
    }

    fn compute_cartesian_path(&mut self, waypoints: Vec<Pose>) -> wasmtime::Result<Result<f64, ActionError>> {
        let waypoints = waypoints.into_iter().map(pose_from_wit).collect();
        Ok(self.perform(Action::ComputeCartesianPath(waypoints))?.and_then(number))
    }

    fn execute(&mut self) -> wasmtime::Result<Result<(), ActionError>> {
        self.perform_unit(Action::Execute)
    }
}
