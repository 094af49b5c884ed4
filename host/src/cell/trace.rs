//! The action trace: every call a program made, its outcome, the tool's pose before
//! and after, and its simulated time and energy.

use serde::Serialize;

use crate::action::{Action, ActionError};
use crate::geometry::Pose;
use crate::policy::collision::Contact;
use crate::robot::Configuration;
use crate::robot::RobotDescription;
use crate::sim::Held;

/// What an action changed in the world, for the condition checkers.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Effect {
    Grasped {
        object: String,
    },
    /// The piece was let go; `settled_mm` is how far it moved while the world settled
    /// (it fell, slid or tipped if that is more than a fraction of a millimetre), and
    /// `gap_mm` how far its underside was above what holds it up, the robot aside (a
    /// piece let go onto the cup under it rests there only until the cup moves away).
    Released {
        object: String,
        settled_mm: f64,
        gap_mm: f64,
    },
    Opened,
    /// The person did their step `step` (1-based), placing these pieces.
    Signalled {
        step: usize,
        placed: Vec<String>,
    },
    /// A primitive-level plan ran; a Cartesian one kept the tool on straight lines.
    Executed {
        cartesian: bool,
    },
}

/// Where a robot call came from: the program's line and, for a call a skill made on
/// the program's behalf, the skill.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CallSite {
    /// The program's source line of the call (for a skill's call: of the skill call).
    pub line: Option<u32>,
    /// The skill that made the call, if one did.
    pub skill: Option<String>,
}

/// One call in the trace.
#[derive(Clone, Debug)]
pub struct TraceEntry {
    pub action: Action,
    /// The program's source line of the call, where known.
    pub line: Option<u32>,
    /// The skill that made the call, if one did.
    pub skill: Option<String>,
    pub outcome: Result<(), ActionError>,
    pub effect: Option<Effect>,
    /// Tool pose before and after the action.
    pub tool_before: Pose,
    pub tool_after: Pose,
    /// Simulated start time, seconds.
    pub start_s: f64,
    /// Simulated duration, seconds.
    pub duration_s: f64,
    /// Energy drawn by the robot during the action, joules.
    pub energy_j: f64,
    /// The robot after the action (for the report's `joints_after` and the replay).
    pub robot_after: RobotState,
    /// The motion's way, start to end: the planner's configurations, which the policy
    /// swept; for a refused motion the policy stopped, the way up to where it stopped.
    /// Empty for an action that did not move the robot.
    pub path: Vec<Configuration>,
    /// For a motion refused on a collision: the two bodies that touched.
    pub contact: Option<Contact>,
    /// Every piece's pose after the action, where physics moved a piece the tool does
    /// not hold (a release, the person's step).
    pub pieces_after: Option<Vec<Pose>>,
}

/// The robot at one moment of the run, as the replay draws it: its configuration and
/// what its tool holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotState {
    pub config: Configuration,
    pub held: Option<Held>,
    pub gripper_closed: bool,
}

impl TraceEntry {
    /// Whether this is a motion of the robot that happened.
    pub fn is_motion(&self) -> bool {
        self.outcome.is_ok() && self.action.moves()
    }

    /// Whether the call asked the robot to move (or to plan a motion), refused or not.
    pub fn asks_to_move(&self) -> bool {
        self.action.moves_or_plans()
    }

    /// Whether this motion keeps the tool on a straight line.
    pub fn is_straight(&self) -> bool {
        matches!(self.action, Action::MoveTo(_) | Action::SlideTo(_) | Action::LiftTo(_) | Action::FlyTo(_))
            || matches!(self.effect, Some(Effect::Executed { cartesian: true }))
    }

    /// Whether this motion is one straight line between its ends (a Cartesian path run by
    /// `execute()` is straight segments, whose corners may lie anywhere).
    pub fn is_one_straight_line(&self) -> bool {
        self.is_straight() && !matches!(self.effect, Some(Effect::Executed { .. }))
    }
}

/// The trace entry as the report shows it.
#[derive(Serialize)]
pub struct TraceRecord<'a> {
    pub index: usize,
    pub action: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub line: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub skill: Option<&'a str>,
    pub arguments: serde_json::Value,
    pub outcome: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<&'a ActionError>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub effect: Option<&'a Effect>,
    pub tool_after: [f64; 6],
    /// After a motion: an arm's joint angles, radians.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joints_after: Option<[f64; 6]>,
    /// After a motion of a mobile manipulator: where the arm's mount on the deck stands.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub base_after: Option<[f64; 3]>,
    /// After a motion of a UAV: the airframe's centre (it flies level).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub airframe_after: Option<[f64; 3]>,
    pub start_s: f64,
    pub duration_s: f64,
    pub energy_j: f64,
    /// The entry itself, for what reads the report's trace beyond its keys (the replay).
    #[serde(skip)]
    pub entry: &'a TraceEntry,
}

/// Rounds to a micrometre / microradian so the report reads well and stays exact.
fn rounded<const N: usize>(values: [f64; N]) -> [f64; N] {
    values.map(|v| (v * 1e6).round() / 1e6)
}

impl TraceEntry {
    /// The entry as the report shows it; `robot` says which parts of the robot's
    /// configuration a motion reports.
    pub fn record(&self, index: usize, robot: &RobotDescription) -> TraceRecord<'_> {
        let config = self.is_motion().then_some(self.robot_after.config);
        let base = config.map(|c| rounded(c.base.to_array()));
        TraceRecord {
            index,
            action: self.action.name(),
            line: self.line,
            skill: self.skill.as_deref(),
            arguments: self.action.arguments(),
            outcome: if self.outcome.is_ok() { "ok" } else { "refused" },
            error: self.outcome.as_ref().err(),
            effect: self.effect.as_ref(),
            tool_after: rounded(self.tool_after.as_array()),
            joints_after: config.filter(|_| robot.arm.is_some()).map(|c| rounded(c.joints)),
            base_after: base.filter(|_| robot.base.is_some()),
            airframe_after: base.filter(|_| robot.flight.is_some()),
            start_s: self.start_s,
            duration_s: self.duration_s,
            energy_j: self.energy_j,
            entry: self,
        }
    }
}
