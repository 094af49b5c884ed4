//! The conditions a task states, as data: which checker each uses and its parameters
//! (the checkers themselves are in `crate::conditions`).

use serde::Deserialize;

/// The checker a condition uses, with its parameters.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ConditionCheck {
    /// Every piece of the target structure ends at its target pose.
    PiecesAtTargets {
        #[serde(default = "default_position_tolerance_mm")]
        tolerance_mm: f64,
        #[serde(default = "default_angle_tolerance_deg")]
        angle_tolerance_deg: f64,
    },
    /// Every piece of the target structure ends turned as its target (wherever it is).
    PiecesOrientedAsTargets {
        #[serde(default = "default_angle_tolerance_deg")]
        angle_tolerance_deg: f64,
    },
    /// The gripper is checked or opened before the first grasp.
    EffectorCheckedBeforeFirstGrasp,
    /// Pieces are released in the order of their assembly steps.
    PlacedInAssemblyOrder,
    /// The robot refused no action (no collision, limit or reach error).
    NoRefusedActions,
    /// No motion was refused for a collision of the robot, the held piece and the scene.
    NoCollisions,
    /// Every grasp and every release (or only those `at` names) is approached from
    /// (unless `approach` is false), and left to (unless `retreat` is false),
    /// `distance_m` straight above it (below it, where `below`), or straight
    /// up to the height `up_to_z_m` where that is higher. Small moves at a place before
    /// its release (a fit-in's drawing-out), within `fitting_m` of it, belong to the
    /// placement, not its approach.
    SafeApproachRetreat {
        distance_m: f64,
        #[serde(default = "default_waypoint_tolerance_m")]
        tolerance_m: f64,
        #[serde(default)]
        at: HandlingEvents,
        #[serde(default = "default_true")]
        approach: bool,
        #[serde(default = "default_true")]
        retreat: bool,
        /// The line goes down from the point, for work from below (a ceiling).
        #[serde(default)]
        below: bool,
        #[serde(default)]
        fitting_m: f64,
        #[serde(default)]
        up_to_z_m: Option<f64>,
    },
    /// The finished structure stands: no piece moves more than this while physics runs on.
    StructureStable {
        #[serde(default = "default_drift_mm")]
        max_displacement_mm: f64,
        #[serde(default = "default_drift_deg")]
        max_rotation_deg: f64,
    },
    /// Every piece is let go only at its target (the pump is switched off, or the gripper
    /// opened, with the piece within the tolerance of its place).
    ReleasedOnlyAtTargets {
        #[serde(default = "default_position_tolerance_mm")]
        tolerance_mm: f64,
    },
    /// Arriving at a piece in storage, the effector takes hold of it before moving on
    /// (suction on before lifting).
    GraspOnArrival,
    /// Before each fit-in, the piece is drawn out horizontally by `min_m` to `max_m` at
    /// its place and pushed back in (room for epoxy putty).
    DrawingOut { min_m: f64, max_m: f64 },
    /// Consecutive placements alternate between the targets' sides.
    AlternatingSides,
    /// Every piece's yaw matches its target's, up to the piece's symmetry (a box looks
    /// the same turned half a turn).
    TargetYaw {
        #[serde(default = "default_angle_tolerance_deg")]
        tolerance_deg: f64,
    },
    /// Neighbouring pieces of the structure are `gap_mm` apart, edge to edge.
    JointGaps {
        gap_mm: f64,
        #[serde(default = "default_gap_tolerance_mm")]
        tolerance_mm: f64,
    },
    /// The UAV takes off before its first flight and lands after its last, and, where
    /// `on_area` names an area of the task (its landing pad), lands within it.
    TakeOffFirstLandLast {
        #[serde(default)]
        on_area: Option<String>,
    },
    /// Carrying a piece sideways, its underside stays `clearance_m` above the finished
    /// structure's top.
    CarryAltitude { clearance_m: f64 },
    /// No piece heavier than the payload is lifted (no grasp refused for its mass).
    WithinPayload,
    /// The robot waits for the person's signal before each of its placements.
    SignalBeforePlacements,
    /// The robot is never in the person's zone while they work.
    ClearOfPersonZone,
    /// Each piece is held until it is supported: let go, it moves at most `max_settle_mm`.
    SupportedOnRelease {
        #[serde(default = "default_settle_mm")]
        max_settle_mm: f64,
    },
    /// Each piece is let go where it comes to rest, not dropped onto its place from
    /// above: between the release and rest it moves at most `max_gap_mm`.
    ReleaseHeight {
        #[serde(default = "default_release_gap_mm")]
        max_gap_mm: f64,
    },
    /// Each piece goes up through the plane at `plane_z_m` tilted by at least
    /// `min_tilt_deg`, and is let go level.
    TiltedInsertion { plane_z_m: f64, min_tilt_deg: f64 },
    /// The motions right before each placement use these modes, in order ("move",
    /// "slide", "lift", "move_joints", "navigate", "fly").
    PlacementMotions { modes: Vec<String> },
    /// Before the base drives with a piece, the grasp is checked with is_holding().
    GraspCheckedBeforeDriving,
    /// Each call of these robot functions (navigate_to, wait_for_signal) starts with
    /// the arm at its home joints: retracted, before the base drives or the person works.
    ArmHomeBefore { actions: Vec<String> },
    /// Each call of these robot functions made holding a piece starts with the tool
    /// `ahead_m` ahead of the base's centre, `z_m` high, pointing along +X (a carrying
    /// pose).
    CarryingPoseBefore { actions: Vec<String>, ahead_m: f64, z_m: f64 },
    /// Each grasp is made with the base's centre inside a floor area whose name starts
    /// with `grasps_at`, each release inside one whose name starts with `places_at`.
    HandledFromAreas { grasps_at: String, places_at: String },
    /// The motions right after each grasp (`after` = "grasps") or right before each
    /// release (`after` = "places") make these steps, in order.
    MotionSteps {
        after: HandlingEvents,
        steps: Vec<MotionStep>,
        #[serde(default = "default_waypoint_tolerance_m")]
        tolerance_m: f64,
    },
}

/// One motion a task states: where it ends, from the grasp or release point (world
/// axes; `end_z_m`, where given, is the height instead), whether it is one straight
/// line, and how the tool ends turned from its handling pose.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionStep {
    #[serde(default)]
    pub end_offset_m: [f64; 3],
    #[serde(default)]
    pub end_z_m: Option<f64>,
    #[serde(default)]
    pub straight: bool,
    #[serde(default)]
    pub level: bool,
    #[serde(default)]
    pub min_tilt_deg: Option<f64>,
}

/// Which handling events a condition looks at.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq)]
#[serde(rename_all = "kebab-case")]
pub enum HandlingEvents {
    /// Grasps and releases.
    #[default]
    Both,
    Grasps,
    Places,
}

impl HandlingEvents {
    /// Whether an event of this kind ("grasp" or "release") is looked at.
    pub fn includes(self, what: &str) -> bool {
        match self {
            HandlingEvents::Both => true,
            HandlingEvents::Grasps => what == "grasp",
            HandlingEvents::Places => what == "release",
        }
    }
}

fn default_true() -> bool {
    true
}

fn default_settle_mm() -> f64 {
    1.0
}

/// A few millimetres: what a piece set down at rest may still settle (the reference
/// programs' pieces move at most 0.15 mm), far below a drop from a hand's width.
fn default_release_gap_mm() -> f64 {
    3.0
}

fn default_gap_tolerance_mm() -> f64 {
    2.0
}

/// The motion modes a `placement-motions` condition may name (the checker's names of
/// the motions, see `conditions::motions::mode_of`).
pub const MOTION_MODES: [&str; 6] = ["move", "slide", "lift", "move_joints", "navigate", "fly"];

/// The range a condition's number must be in.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Bound {
    /// Zero or more: a tolerance, a clearance, a gap.
    NonNegative,
    /// More than zero: a distance that must be travelled.
    Positive,
    /// An angle from 0 to this many degrees.
    Degrees(f64),
    /// A height in the world, within ±`MAX_COORDINATE_M`.
    Coordinate,
}

impl Bound {
    /// Whether `value` is in the range (NaN never is).
    fn admits(self, value: f64) -> bool {
        match self {
            Bound::NonNegative => value.is_finite() && value >= 0.0,
            Bound::Positive => value.is_finite() && value > 0.0,
            Bound::Degrees(max) => (0.0..=max).contains(&value),
            Bound::Coordinate => value.abs() <= crate::geometry::MAX_COORDINATE_M,
        }
    }

    fn describe(self) -> String {
        match self {
            Bound::NonNegative => "must be a finite number, zero or more".into(),
            Bound::Positive => "must be a finite number above zero".into(),
            Bound::Degrees(max) => format!("must be an angle from 0 to {max} degrees"),
            Bound::Coordinate => format!("must be a finite number within ±{} m", crate::geometry::MAX_COORDINATE_M),
        }
    }
}

impl ConditionCheck {
    /// Checks the parameters serde cannot: each number in its range (a NaN tolerance
    /// would meet every comparison, a negative one none), the drawing-out's range in
    /// order, the placement motions' modes known. The error is (parameter, problem).
    pub fn validate(&self) -> Result<(), (String, String)> {
        for (name, value, bound) in self.numbers() {
            if !bound.admits(value) {
                return Err((name.to_owned(), format!("{}, got {value}", bound.describe())));
            }
        }
        match self {
            ConditionCheck::DrawingOut { min_m, max_m } if min_m > max_m => {
                Err(("max_m".into(), format!("must be at least min_m ({min_m}), got {max_m}")))
            }
            ConditionCheck::ArmHomeBefore { actions } | ConditionCheck::CarryingPoseBefore { actions, .. } => {
                match actions.iter().position(|a| !crate::action::ROBOT_FUNCTIONS.contains(&a.as_str())) {
                    Some(i) => Err((format!("actions[{i}]"), format!("`{}` is no robot function", actions[i]))),
                    None => Ok(()),
                }
            }
            ConditionCheck::PlacementMotions { modes } => {
                match modes.iter().position(|m| !MOTION_MODES.contains(&m.as_str())) {
                    Some(i) => Err((
                        format!("modes[{i}]"),
                        format!("`{}` is not a mode; the modes are {}", modes[i], MOTION_MODES.join(", ")),
                    )),
                    None => Ok(()),
                }
            }
            _ => Ok(()),
        }
    }

    /// The check's numeric parameters: name, value and range.
    fn numbers(&self) -> Vec<(&'static str, f64, Bound)> {
        use Bound::{Coordinate, Degrees, NonNegative, Positive};
        match *self {
            ConditionCheck::PiecesAtTargets { tolerance_mm, angle_tolerance_deg } => vec![
                ("tolerance_mm", tolerance_mm, NonNegative),
                ("angle_tolerance_deg", angle_tolerance_deg, Degrees(180.0)),
            ],
            ConditionCheck::PiecesOrientedAsTargets { angle_tolerance_deg } => {
                vec![("angle_tolerance_deg", angle_tolerance_deg, Degrees(180.0))]
            }
            ConditionCheck::SafeApproachRetreat { distance_m, tolerance_m, fitting_m, up_to_z_m, .. } => {
                let mut numbers = vec![
                    ("distance_m", distance_m, Positive),
                    ("tolerance_m", tolerance_m, NonNegative),
                    ("fitting_m", fitting_m, NonNegative),
                ];
                numbers.extend(up_to_z_m.map(|z| ("up_to_z_m", z, Coordinate)));
                numbers
            }
            ConditionCheck::StructureStable { max_displacement_mm, max_rotation_deg } => vec![
                ("max_displacement_mm", max_displacement_mm, NonNegative),
                ("max_rotation_deg", max_rotation_deg, Degrees(180.0)),
            ],
            ConditionCheck::ReleasedOnlyAtTargets { tolerance_mm } => vec![("tolerance_mm", tolerance_mm, NonNegative)],
            ConditionCheck::DrawingOut { min_m, max_m } => {
                vec![("min_m", min_m, NonNegative), ("max_m", max_m, Positive)]
            }
            ConditionCheck::TargetYaw { tolerance_deg } => vec![("tolerance_deg", tolerance_deg, Degrees(180.0))],
            ConditionCheck::JointGaps { gap_mm, tolerance_mm } => {
                vec![("gap_mm", gap_mm, NonNegative), ("tolerance_mm", tolerance_mm, NonNegative)]
            }
            ConditionCheck::CarryAltitude { clearance_m } => vec![("clearance_m", clearance_m, NonNegative)],
            ConditionCheck::SupportedOnRelease { max_settle_mm } => vec![("max_settle_mm", max_settle_mm, NonNegative)],
            ConditionCheck::ReleaseHeight { max_gap_mm } => vec![("max_gap_mm", max_gap_mm, NonNegative)],
            ConditionCheck::CarryingPoseBefore { ahead_m, z_m, .. } => {
                vec![("ahead_m", ahead_m, Coordinate), ("z_m", z_m, Coordinate)]
            }
            ConditionCheck::MotionSteps { ref steps, tolerance_m, .. } => {
                let mut numbers = vec![("tolerance_m", tolerance_m, NonNegative)];
                for step in steps {
                    numbers.extend(step.end_offset_m.map(|v| ("steps.end_offset_m", v, Coordinate)));
                    numbers.extend(step.end_z_m.map(|z| ("steps.end_z_m", z, Coordinate)));
                    numbers.extend(step.min_tilt_deg.map(|d| ("steps.min_tilt_deg", d, Degrees(180.0))));
                }
                numbers
            }
            ConditionCheck::TiltedInsertion { plane_z_m, min_tilt_deg } => {
                vec![("plane_z_m", plane_z_m, Coordinate), ("min_tilt_deg", min_tilt_deg, Degrees(90.0))]
            }
            _ => Vec::new(),
        }
    }

    /// Whether a failure of this check repeats errors the trace already reports (the
    /// refused actions), so that it must not be counted a second time.
    pub fn mirrors_refusals(&self) -> bool {
        matches!(
            self,
            ConditionCheck::NoRefusedActions
                | ConditionCheck::NoCollisions
                | ConditionCheck::ClearOfPersonZone
                | ConditionCheck::WithinPayload
        )
    }
}

fn default_waypoint_tolerance_m() -> f64 {
    0.01
}

fn default_drift_mm() -> f64 {
    1.0
}

fn default_drift_deg() -> f64 {
    1.0
}

fn default_position_tolerance_mm() -> f64 {
    5.0
}

fn default_angle_tolerance_deg() -> f64 {
    2.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(text: &str) -> ConditionCheck {
        toml::from_str(text).expect("a condition check")
    }

    #[test]
    fn a_nan_or_negative_tolerance_is_refused_naming_it() {
        for value in ["nan", "-5.0", "inf"] {
            let bad = check(&format!("kind = \"pieces-at-targets\"\ntolerance_mm = {value}"));
            let (field, problem) = bad.validate().expect_err(value);
            assert_eq!(field, "tolerance_mm", "{value}");
            assert!(problem.contains("zero or more"), "{problem}");
        }
        assert!(check("kind = \"pieces-at-targets\"\ntolerance_mm = 0.0").validate().is_ok());
    }

    #[test]
    fn angles_ranges_and_modes_are_checked() {
        let (field, _) = check("kind = \"tilted-insertion\"\nplane_z_m = 1.2\nmin_tilt_deg = 95.0")
            .validate()
            .expect_err("past upright");
        assert_eq!(field, "min_tilt_deg");
        let (field, _) =
            check("kind = \"drawing-out\"\nmin_m = 0.05\nmax_m = 0.02").validate().expect_err("min above max");
        assert_eq!(field, "max_m");
        let (field, problem) = check("kind = \"placement-motions\"\nmodes = [\"move\", \"teleport\"]")
            .validate()
            .expect_err("no such mode");
        assert_eq!(field, "modes[1]");
        assert!(problem.contains("`teleport` is not a mode"), "{problem}");
        assert!(check("kind = \"placement-motions\"\nmodes = [\"move\", \"lift\", \"slide\"]").validate().is_ok());
    }
}
