//! The actions a program can ask of the robot and the typed refusals, independent of
//! WIT: api/ translates both ways.

use serde::Serialize;

use crate::geometry::{Pose, Position};

/// The most waypoints of a Cartesian path the trace keeps.
pub const TRACE_WAYPOINTS: usize = 20;

/// One request from a program, named as Python names it.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    GetAreaPosition {
        area: String,
    },
    GetPickPosition {
        object: String,
    },
    GetPlacePosition {
        order: i64,
        object: String,
    },
    MoveTo(Pose),
    MoveJoints(Pose),
    GoHome,
    SlideTo(Pose),
    LiftTo(Pose),
    CloseGripper,
    OpenGripper,
    TurnOnSuctionPump,
    TurnOffSuctionPump,
    CheckGripper,
    IsHolding,
    GetCurrentPose,
    GetCurrentJoints,
    SetVelocityScaling(f64),
    PlanToPose(Pose),
    PlanToJoints(Vec<f64>),
    ComputeCartesianPath(Vec<Pose>),
    Execute,
    NavigateTo(Position),
    FlyTo(Position),
    TakeOff,
    Land,
    WaitForSignal,
    /// Simulated time passes with the robot standing still (the program's `time.sleep`).
    Sleep(f64),
    /// A call the guest refused before making it, its arguments not of the types the
    /// function takes (a pose that is not six numbers): counted as the host's refusals
    /// are, a wrong parameter at its line. `function` is the robot function's name.
    MalformedCall {
        function: &'static str,
        message: String,
    },
}

/// The robot functions a program may call, by their Python names: what a
/// [`Action::MalformedCall`] may name (any other name is kept as `unknown_function`).
pub const ROBOT_FUNCTIONS: &[&str] = &[
    "get_area_position",
    "get_pick_position",
    "get_place_position",
    "move_to",
    "move_joints",
    "go_home",
    "slide_to",
    "lift_to",
    "close_gripper",
    "open_gripper",
    "turn_on_suction_pump",
    "turn_off_suction_pump",
    "check_gripper",
    "navigate_to",
    "fly_to",
    "is_holding",
    "get_current_pose",
    "get_current_joints",
    "set_max_velocity_scaling_factor",
    "plan_to_pose",
    "plan_to_joints",
    "compute_cartesian_path",
    "execute",
    "take_off",
    "land",
    "wait_for_signal",
    "sleep",
];

/// The static name of the robot function `name`, or `unknown_function`.
pub fn robot_function(name: &str) -> &'static str {
    ROBOT_FUNCTIONS.iter().copied().find(|known| *known == name).unwrap_or("unknown_function")
}

/// The longest wait one `sleep` may ask for, or a person's step may take, seconds: an
/// hour, far beyond any pause of a cell, and far from the 1e308 s that leaves the
/// working time finite but the energy infinite.
pub const MAX_WAIT_S: f64 = 3600.0;

/// The slowest velocity scaling a program may set: slower makes a motion's time
/// infinite (5e-324 divides a second into 2e323 s and then overflows).
pub const MIN_VELOCITY_SCALING: f64 = 0.001;

/// A number as a message shows it: as written where that is short, in exponent form
/// where it would be hundreds of digits (`5e-324`, not `0.000…005`).
pub fn shown(value: f64) -> String {
    let plain = value.to_string();
    if plain.len() > 24 { format!("{value:e}") } else { plain }
}

impl Action {
    /// The paper's (Python) name of the function.
    pub fn name(&self) -> &'static str {
        match self {
            Action::GetAreaPosition { .. } => "get_area_position",
            Action::GetPickPosition { .. } => "get_pick_position",
            Action::GetPlacePosition { .. } => "get_place_position",
            Action::MoveTo(_) => "move_to",
            Action::MoveJoints(_) => "move_joints",
            Action::GoHome => "go_home",
            Action::SlideTo(_) => "slide_to",
            Action::LiftTo(_) => "lift_to",
            Action::CloseGripper => "close_gripper",
            Action::OpenGripper => "open_gripper",
            Action::TurnOnSuctionPump => "turn_on_suction_pump",
            Action::TurnOffSuctionPump => "turn_off_suction_pump",
            Action::CheckGripper => "check_gripper",
            Action::NavigateTo(_) => "navigate_to",
            Action::FlyTo(_) => "fly_to",
            Action::IsHolding => "is_holding",
            Action::GetCurrentPose => "get_current_pose",
            Action::GetCurrentJoints => "get_current_joints",
            Action::SetVelocityScaling(_) => "set_max_velocity_scaling_factor",
            Action::PlanToPose(_) => "plan_to_pose",
            Action::PlanToJoints(_) => "plan_to_joints",
            Action::ComputeCartesianPath(_) => "compute_cartesian_path",
            Action::Execute => "execute",
            Action::TakeOff => "take_off",
            Action::Land => "land",
            Action::WaitForSignal => "wait_for_signal",
            Action::Sleep(_) => "sleep",
            Action::MalformedCall { function, .. } => function,
        }
    }

    /// Whether the action moves the robot (when it is not refused).
    pub fn moves(&self) -> bool {
        matches!(
            self,
            Action::MoveTo(_)
                | Action::MoveJoints(_)
                | Action::GoHome
                | Action::SlideTo(_)
                | Action::LiftTo(_)
                | Action::NavigateTo(_)
                | Action::FlyTo(_)
                | Action::TakeOff
                | Action::Land
                | Action::Execute
        )
    }

    /// Whether the action moves the robot or plans a motion for it.
    pub fn moves_or_plans(&self) -> bool {
        self.moves()
            || matches!(self, Action::PlanToPose(_) | Action::PlanToJoints(_) | Action::ComputeCartesianPath(_))
    }

    /// The action as the trace keeps it: a Cartesian path's first
    /// [`TRACE_WAYPOINTS`] waypoints (a program may send thousands, thousands of times).
    pub fn for_trace(self) -> Self {
        match self {
            Action::ComputeCartesianPath(mut waypoints) if waypoints.len() > TRACE_WAYPOINTS => {
                waypoints.truncate(TRACE_WAYPOINTS);
                Action::ComputeCartesianPath(waypoints)
            }
            action => action,
        }
    }

    /// The arguments as JSON, for the trace.
    pub fn arguments(&self) -> serde_json::Value {
        use serde_json::json;
        match self {
            Action::GetAreaPosition { area } => json!({ "area_name": area }),
            Action::GetPickPosition { object } => json!({ "object_name": object }),
            Action::GetPlacePosition { order, object } => {
                json!({ "assembly_order": order, "object_name": object })
            }
            Action::MoveTo(pose) | Action::MoveJoints(pose) => {
                json!({ "object_position": pose.as_array() })
            }
            Action::SlideTo(pose) | Action::LiftTo(pose) | Action::PlanToPose(pose) => {
                json!({ "target": pose.as_array() })
            }
            Action::SetVelocityScaling(factor) => json!({ "factor": factor }),
            Action::Sleep(seconds) => json!({ "seconds": seconds }),
            Action::MalformedCall { message, .. } => json!({ "refused_by_the_guest": message }),
            Action::PlanToJoints(joints) => json!({ "joints": joints }),
            Action::ComputeCartesianPath(waypoints) => {
                json!({ "waypoints": waypoints.iter().map(Pose::as_array).collect::<Vec<_>>() })
            }
            Action::NavigateTo(p) | Action::FlyTo(p) => json!({ "area_position": p.as_array() }),
            _ => json!({}),
        }
    }
}

/// What an action returns to the program.
#[derive(Clone, Debug, PartialEq)]
pub enum ActionValue {
    Nothing,
    Flag(bool),
    Number(f64),
    Numbers(Vec<f64>),
    Position(Position),
    Pose(Pose),
}

/// The cases of the WIT `action-error` variant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ActionErrorKind {
    UnknownObject,
    Unreachable,
    Collision,
    LimitExceeded,
    InvalidArgument,
    NotSupported,
    GraspFailed,
    /// Not a refusal: the host's work budget for the run, or its deadline, ran out while
    /// planning or simulating this action (see `work.rs`). The run ends; the guest never
    /// sees it.
    HostLimit,
}

impl ActionErrorKind {
    /// Whether the refusal is a wrong action (the call should not have been made at all,
    /// or not now) rather than a wrong parameter (the call was right, a value was wrong).
    pub fn is_wrong_action(self) -> bool {
        matches!(self, ActionErrorKind::NotSupported | ActionErrorKind::GraspFailed)
    }

    pub fn describe(self) -> &'static str {
        match self {
            ActionErrorKind::UnknownObject => "unknown object",
            ActionErrorKind::Unreachable => "unreachable",
            ActionErrorKind::Collision => "collision",
            ActionErrorKind::LimitExceeded => "limit exceeded",
            ActionErrorKind::InvalidArgument => "invalid argument",
            ActionErrorKind::NotSupported => "not supported",
            ActionErrorKind::GraspFailed => "grasp failed",
            ActionErrorKind::HostLimit => "host limit",
        }
    }
}

/// A refused or failed action, with a message for a person and for the LLM.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, thiserror::Error)]
#[error("{}: {message}", .kind.describe())]
pub struct ActionError {
    pub kind: ActionErrorKind,
    pub message: String,
}

impl ActionError {
    pub fn new(kind: ActionErrorKind, message: impl Into<String>) -> Self {
        Self { kind, message: message.into() }
    }

    pub fn invalid_argument(message: impl Into<String>) -> Self {
        Self::new(ActionErrorKind::InvalidArgument, message)
    }
}

#[cfg(test)]
mod tests {
    use super::shown;

    #[test]
    fn long_numbers_are_shown_in_exponent_form() {
        assert_eq!(shown(5e-324), "5e-324");
        assert_eq!(shown(1e308), "1e308");
        assert_eq!(shown(5000.0), "5000");
        assert_eq!(shown(-5.0), "-5");
        assert_eq!(shown(0.25), "0.25");
        assert_eq!(shown(f64::INFINITY), "inf");
    }
}

#[cfg(test)]
mod robot_function_tests {
    use super::{ROBOT_FUNCTIONS, robot_function};

    #[test]
    fn every_function_of_the_robot_api_s_wit_is_a_robot_function_by_its_python_name() {
        let wit = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../wit");
        for interface in ["arm", "perception", "effector", "mobility", "motion", "collaboration"] {
            let text = std::fs::read_to_string(wit.join(format!("{interface}.wit"))).expect("the WIT file");
            for line in text.lines() {
                let Some((name, _)) = line.trim().split_once(": func") else { continue };
                let python = name.replace('-', "_");
                assert!(ROBOT_FUNCTIONS.contains(&python.as_str()), "{interface}: {python}");
            }
        }
        assert_eq!(robot_function("move_to"), "move_to");
        assert_eq!(robot_function("rm -rf /"), "unknown_function");
    }
}
