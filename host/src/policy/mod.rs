//! The safety policy: the one place that may refuse a motion before it happens.
//! This first version guards the floor.

use crate::action::{ActionError, ActionErrorKind};
use crate::geometry::Pose;
use crate::task::Task;

/// Limits every motion must respect.
#[derive(Clone, Debug)]
pub struct SafetyPolicy {
    /// Lowest height the tool centre may go, metres.
    floor_z: f64,
}

impl SafetyPolicy {
    pub fn for_task(_task: &Task) -> Self {
        Self { floor_z: 0.0 }
    }

    /// Refuses a motion from `from` to `to` that leaves the allowed space.
    pub fn check_motion(&self, _from: &Pose, to: &Pose) -> Result<(), ActionError> {
        if to.z < self.floor_z {
            return Err(ActionError::new(
                ActionErrorKind::LimitExceeded,
                format!(
                    "Z = {:.3} m is below the floor (Z = {:.3} m); the motion was not started",
                    to.z, self.floor_z
                ),
            ));
        }
        Ok(())
    }
}
