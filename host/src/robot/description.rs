//! Robot description files (robots/*.toml): the robot type, the arm (its URDF chain,
//! limits, collision links and motion settings), the wheeled base or the flight model,
//! the tool and the energy model, as data.

use std::path::Path;

use serde::Deserialize;

use crate::load::{self, LoadError};
use crate::robot::arm::{Arm, ArmFile};
use crate::robot::base::BaseSection;
use crate::robot::controller::ControllerSection;
use crate::robot::flight::FlightSection;

/// The three robot types of the task set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RobotType {
    FixedArm,
    MobileManipulator,
    Uav,
}

impl RobotType {
    /// The type's name, as in tables.
    pub fn label(self) -> &'static str {
        match self {
            RobotType::FixedArm => "fixed arm",
            RobotType::MobileManipulator => "mobile manipulator",
            RobotType::Uav => "UAV",
        }
    }

    /// The type as messages name it: "a fixed arm".
    pub fn describe(self) -> String {
        format!("a {}", self.label())
    }
}

/// The tool at the end of the arm (or under the drone).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum EffectorKind {
    Gripper,
    Suction,
}

/// A robot file as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotFile {
    robot: RobotSection,
    arm: Option<ArmFile>,
    base: Option<BaseSection>,
    flight: Option<FlightSection>,
    energy: EnergySection,
    controller: Option<ControllerSection>,
}

/// A robot, loaded and checked: which parts it has follows from its type (an arm for
/// the fixed arm, an arm and a base for the mobile manipulator, flight for the UAV).
#[derive(Clone, Debug)]
pub struct RobotDescription {
    pub robot: RobotSection,
    pub arm: Option<Arm>,
    pub base: Option<BaseSection>,
    pub flight: Option<FlightSection>,
    pub tool: ToolSection,
    pub energy: EnergySection,
    /// The real controller's I/O and frames, for `mortar export` (none: nothing to say).
    pub controller: ControllerSection,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSection {
    pub name: String,
    #[serde(rename = "type")]
    pub robot_type: RobotType,
    /// The tool file fitted by default, relative to this file.
    pub tool: String,
    /// Where the robot starts, metres, world frame: the arm's base for a fixed arm, the
    /// arm's mount on the deck for a mobile manipulator (the base's centre below it),
    /// the landing spot on the floor for a UAV. Bases are not rotated.
    pub base: [f64; 3],
    /// Heaviest payload including the tool, kilograms.
    pub payload_kg: f64,
    /// The robot's volumetric size Vr (its bounding box at home), m³, for construction efficiency.
    pub volume_m3: f64,
}

/// The tool on the flange: a file of its own in robots/tools/, so that one arm can carry
/// a gripper in one task and a suction cup in another.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToolSection {
    pub kind: EffectorKind,
    /// Flange to tool centre point along the flange's Z axis, metres.
    pub length_m: f64,
    /// Jaw distance when open (gripper), metres.
    pub opening_width_m: f64,
    /// Length of the jaws below the palm, metres.
    pub finger_length_m: f64,
    pub finger_thickness_m: f64,
    /// Time to close or open the gripper, or to switch the pump, seconds.
    pub actuation_time_s: f64,
    /// How far the tool centre may be from a piece's grasp point and still grasp it, metres.
    pub grasp_tolerance_m: f64,
    /// Largest yaw difference between tool and piece that still grasps, degrees.
    pub grasp_angle_tolerance_deg: f64,
    pub mass_kg: f64,
    /// The tool's centre of gravity in the flange frame, metres (an exported program
    /// declares it to the controller); halfway to the tool centre point if not given.
    #[serde(default)]
    pub centre_of_gravity_m: Option<[f64; 3]>,
}

impl ToolSection {
    /// Loads and checks a tool file.
    pub fn load(path: &Path) -> Result<Self, LoadError> {
        let tool: ToolSection = load::referenced_toml_file(path)?;
        tool.validate().map_err(|(field, problem)| LoadError::Invalid { path: path.to_path_buf(), field, problem })?;
        Ok(tool)
    }

    fn validate(&self) -> Result<(), (String, String)> {
        for (field, value) in [
            ("length_m", self.length_m),
            ("grasp_tolerance_m", self.grasp_tolerance_m),
            ("grasp_angle_tolerance_deg", self.grasp_angle_tolerance_deg),
        ] {
            positive(field, value)?;
        }
        for (field, value) in [
            ("actuation_time_s", self.actuation_time_s),
            ("opening_width_m", self.opening_width_m),
            ("finger_length_m", self.finger_length_m),
            ("finger_thickness_m", self.finger_thickness_m),
            ("mass_kg", self.mass_kg),
        ] {
            non_negative(field, value)?;
        }
        if let Some(centre) = self.centre_of_gravity_m
            && !centre.iter().all(|v| v.is_finite() && v.abs() <= 10.0)
        {
            return Err(("centre_of_gravity_m".into(), "must be three finite numbers within ±10 m".into()));
        }
        Ok(())
    }

    /// The centre of gravity in the flange frame, metres.
    pub fn centre_of_gravity(&self) -> [f64; 3] {
        self.centre_of_gravity_m.unwrap_or([0.0, 0.0, self.length_m / 2.0])
    }
}

/// The documented energy model (see [`crate::robot::energy`]).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnergySection {
    /// Controller and electronics (and for an arm, the drives holding it): watts, all
    /// the time the robot works.
    pub idle_power_w: f64,
    /// Fraction of electrical power that becomes mechanical work (joint and wheel
    /// drives, or the UAV's motors and propellers).
    pub drive_efficiency: f64,
}

impl RobotDescription {
    /// Loads and validates a robot file.
    pub fn load(path: &Path) -> Result<Self, LoadError> {
        let file: RobotFile = load::referenced_toml_file(path)?;
        let invalid =
            |(field, problem): (String, String)| LoadError::Invalid { path: path.to_path_buf(), field, problem };
        load::check_extension("robot.tool", &file.robot.tool, "toml").map_err(invalid)?;
        let folder = path.parent().unwrap_or(Path::new("."));
        let tool = ToolSection::load(&folder.join(&file.robot.tool))?;
        let arm = match file.arm {
            Some(arm) => Some(Arm::load(arm, path)?),
            None => None,
        };
        let description = RobotDescription {
            robot: file.robot,
            arm,
            base: file.base,
            flight: file.flight,
            tool,
            energy: file.energy,
            controller: file.controller.unwrap_or_default(),
        };
        description.validate().map_err(invalid)?;
        Ok(description)
    }

    fn validate(&self) -> Result<(), (String, String)> {
        crate::names::check("robot.name", &self.robot.name)?;
        let robot_type = self.robot.robot_type;
        let parts = [("arm", self.arm.is_some()), ("base", self.base.is_some()), ("flight", self.flight.is_some())];
        let needed: &[&str] = match robot_type {
            RobotType::FixedArm => &["arm"],
            RobotType::MobileManipulator => &["arm", "base"],
            RobotType::Uav => &["flight"],
        };
        for (part, present) in parts {
            match (needed.contains(&part), present) {
                (true, false) => return Err((part.into(), format!("is missing: {} needs it", robot_type.describe()))),
                (false, true) => return Err((part.into(), format!("does not belong to {}", robot_type.describe()))),
                _ => {}
            }
        }
        for (field, value) in [
            ("robot.payload_kg", self.robot.payload_kg),
            ("robot.volume_m3", self.robot.volume_m3),
            ("energy.drive_efficiency", self.energy.drive_efficiency),
        ] {
            positive(field, value)?;
        }
        fraction("energy.drive_efficiency", self.energy.drive_efficiency)?;
        non_negative("energy.idle_power_w", self.energy.idle_power_w)?;
        let max = crate::geometry::MAX_COORDINATE_M;
        if !self.robot.base.iter().all(|v| v.abs() <= max) {
            return Err(("robot.base".into(), format!("must be finite numbers within ±{max} m")));
        }
        self.controller.validate()?;
        if let Some(base) = &self.base {
            base.validate()?;
        }
        if let Some(flight) = &self.flight {
            flight.validate()?;
            let lift = flight.payload_limit_kg();
            if self.robot.payload_kg > lift + 1e-9 {
                return Err((
                    "robot.payload_kg".into(),
                    format!(
                        "{} kg is more than the thrust can lift with its control margin: {lift:.3} kg",
                        self.robot.payload_kg
                    ),
                ));
            }
        }
        Ok(())
    }
}

pub(crate) fn non_negative(field: &str, value: f64) -> Result<(), (String, String)> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err((field.to_owned(), format!("must be zero or more, got {value}")))
    }
}

pub(crate) fn positive(field: &str, value: f64) -> Result<(), (String, String)> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err((field.to_owned(), format!("must be a positive number, got {value}")))
    }
}

pub(crate) fn fraction(field: &str, value: f64) -> Result<(), (String, String)> {
    if value > 1.0 {
        return Err((field.into(), format!("is a fraction and must be at most 1, got {value}")));
    }
    Ok(())
}
