//! The robot API as the guest sees it: one file per WIT interface. Each Host impl only
//! translates WIT values to [`Action`]s and back and delegates to the work cell.

mod arm;
mod collaboration;
mod console;
mod effector;
mod mobility;
mod motion;
mod perception;

pub use console::CapturedOutput;

use crate::action::{Action, ActionError, ActionErrorKind, ActionValue};
use crate::cell::Cell;
use crate::geometry::{Pose, Position};
use crate::sandbox::bindings::mortar::robot::{script, types as wit};
use crate::sandbox::trap::HostCallLimitExceeded;
use crate::sandbox::wasi::SimulationClock;

/// The state behind the robot API for one run.
pub struct ApiHost {
    pub cell: Cell,
    pub output: CapturedOutput,
    /// The source line the guest announced for its next robot call.
    next_line: Option<u32>,
    host_calls: u64,
    max_host_calls: u64,
    clock: SimulationClock,
}

impl ApiHost {
    pub fn new(cell: Cell, max_host_calls: u64, max_output_bytes: usize) -> Self {
        Self {
            cell,
            output: CapturedOutput::new(max_output_bytes),
            next_line: None,
            host_calls: 0,
            max_host_calls,
            clock: SimulationClock::default(),
        }
    }

    /// The simulated clock the guest's WASI clocks read.
    pub fn clock(&self) -> &SimulationClock {
        &self.clock
    }

    /// Robot API calls made so far.
    pub fn host_calls(&self) -> u64 {
        self.host_calls
    }

    /// Counts the call (stopping the run past the cap), performs it, advances the clock.
    fn perform(&mut self, action: Action) -> wasmtime::Result<Result<ActionValue, wit::ActionError>> {
        self.host_calls += 1;
        if self.host_calls > self.max_host_calls {
            return Err(wasmtime::Error::new(HostCallLimitExceeded(self.max_host_calls)));
        }
        let result = self.cell.perform(action, self.next_line.take());
        self.clock.set_seconds(self.cell.clock_s());
        Ok(result.map_err(to_wit_error))
    }

    /// [`perform`](Self::perform) for actions that return nothing.
    fn perform_unit(&mut self, action: Action) -> wasmtime::Result<Result<(), wit::ActionError>> {
        Ok(self.perform(action)?.map(|_| ()))
    }
}

impl wit::Host for ApiHost {}
impl script::Host for ApiHost {}

pub(crate) fn to_wit_error(error: ActionError) -> wit::ActionError {
    let ActionError { kind, message } = error;
    match kind {
        ActionErrorKind::UnknownObject => wit::ActionError::UnknownObject(message),
        ActionErrorKind::Unreachable => wit::ActionError::Unreachable(message),
        ActionErrorKind::Collision => wit::ActionError::Collision(message),
        ActionErrorKind::LimitExceeded => wit::ActionError::LimitExceeded(message),
        ActionErrorKind::InvalidArgument => wit::ActionError::InvalidArgument(message),
        ActionErrorKind::NotSupported => wit::ActionError::NotSupported(message),
        ActionErrorKind::GraspFailed => wit::ActionError::GraspFailed(message),
    }
}

pub(crate) fn from_wit_error(error: wit::ActionError) -> ActionError {
    let (kind, message) = match error {
        wit::ActionError::UnknownObject(m) => (ActionErrorKind::UnknownObject, m),
        wit::ActionError::Unreachable(m) => (ActionErrorKind::Unreachable, m),
        wit::ActionError::Collision(m) => (ActionErrorKind::Collision, m),
        wit::ActionError::LimitExceeded(m) => (ActionErrorKind::LimitExceeded, m),
        wit::ActionError::InvalidArgument(m) => (ActionErrorKind::InvalidArgument, m),
        wit::ActionError::NotSupported(m) => (ActionErrorKind::NotSupported, m),
        wit::ActionError::GraspFailed(m) => (ActionErrorKind::GraspFailed, m),
    };
    ActionError { kind, message }
}

fn pose_from_wit(pose: wit::Pose) -> Pose {
    Pose { x: pose.x, y: pose.y, z: pose.z, yaw: pose.yaw, pitch: pose.pitch, roll: pose.roll }
}

fn pose_to_wit(pose: Pose) -> wit::Pose {
    wit::Pose { x: pose.x, y: pose.y, z: pose.z, yaw: pose.yaw, pitch: pose.pitch, roll: pose.roll }
}

fn position_from_wit(position: wit::Position) -> Position {
    Position { x: position.x, y: position.y, z: position.z }
}

fn position_to_wit(position: Position) -> wit::Position {
    wit::Position { x: position.x, y: position.y, z: position.z }
}
