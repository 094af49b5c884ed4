//! Where a guest's values enter the host, bounded: every string and list of an action is
//! capped (a name of 10 MB, a path of a million waypoints is refused as an invalid
//! argument before any work is done), and what entered is charged to the run's work by
//! its size. A refused action is recorded with its oversized values cut, so that the
//! report stays small.

use crate::action::{Action, ActionError};
use crate::bounded::start_of as cut;
use crate::geometry::Pose;

/// Longest object or area name, bytes.
pub const MAX_NAME_BYTES: usize = 256;
/// Most waypoints of one Cartesian path.
pub const MAX_WAYPOINTS: usize = 10_000;
/// Most joint values of one joint target.
pub const MAX_JOINTS: usize = 32;

/// Bytes of a pose as it crosses the component boundary.
const POSE_BYTES: usize = 48;

/// The bytes `action` brought into the host.
pub fn size(action: &Action) -> usize {
    match action {
        Action::GetAreaPosition { area: name } | Action::GetPickPosition { object: name } => name.len(),
        Action::GetPlacePosition { object, .. } => object.len() + 8,
        Action::PlanToJoints(joints) => joints.len() * 8,
        Action::ComputeCartesianPath(waypoints) => waypoints.len() * POSE_BYTES,
        Action::MalformedCall { message, .. } => message.len(),
        _ => POSE_BYTES,
    }
}

/// The action if its values are within the caps; else the action as the trace keeps
/// it (values cut) and the refusal.
pub fn admit(action: Action) -> Result<Action, (Action, ActionError)> {
    match action {
        Action::GetAreaPosition { area } if area.len() > MAX_NAME_BYTES => {
            let error = name_too_long("area_name", &area);
            Err((Action::GetAreaPosition { area: cut(&area) }, error))
        }
        Action::GetPickPosition { object } if object.len() > MAX_NAME_BYTES => {
            let error = name_too_long("object_name", &object);
            Err((Action::GetPickPosition { object: cut(&object) }, error))
        }
        Action::GetPlacePosition { order, object } if object.len() > MAX_NAME_BYTES => {
            let error = name_too_long("object_name", &object);
            Err((Action::GetPlacePosition { order, object: cut(&object) }, error))
        }
        Action::ComputeCartesianPath(waypoints) if waypoints.len() > MAX_WAYPOINTS => {
            let error = ActionError::invalid_argument(format!(
                "compute_cartesian_path(): {} waypoints; a path has at most {MAX_WAYPOINTS}",
                waypoints.len()
            ));
            let kept: Vec<Pose> = waypoints.into_iter().take(3).collect();
            Err((Action::ComputeCartesianPath(kept), error))
        }
        Action::PlanToJoints(joints) if joints.len() > MAX_JOINTS => {
            let error = ActionError::invalid_argument(format!(
                "plan_to_joints(): {} joint values; an arm has at most {MAX_JOINTS}",
                joints.len()
            ));
            Err((Action::PlanToJoints(joints.into_iter().take(MAX_JOINTS).collect()), error))
        }
        action => Ok(action),
    }
}

fn name_too_long(argument: &str, name: &str) -> ActionError {
    ActionError::invalid_argument(format!(
        "{argument} is {} bytes long (it starts {:?}); names are at most {MAX_NAME_BYTES} bytes",
        name.len(),
        cut(name)
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn oversized_values_are_refused_and_kept_small_for_the_trace() {
        let name = "x".repeat(10 << 20);
        let (kept, error) = admit(Action::GetPickPosition { object: name.clone() }).expect_err("too long");
        assert!(error.message.contains("10485760 bytes long"), "{}", error.message);
        assert!(error.message.len() < 300, "{}", error.message.len());
        assert_eq!(kept, Action::GetPickPosition { object: format!("{}…", "x".repeat(64)) });
        assert_eq!(size(&Action::GetPickPosition { object: name }), 10 << 20);
        let path = vec![Pose::from_array([0.0; 6]); MAX_WAYPOINTS + 1];
        let (kept, _) = admit(Action::ComputeCartesianPath(path)).expect_err("too many waypoints");
        assert!(matches!(kept, Action::ComputeCartesianPath(w) if w.len() == 3));
        assert!(admit(Action::GetPickPosition { object: "brick_1".into() }).is_ok());
    }
}
