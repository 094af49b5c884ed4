//! Robot description files (robots/*.toml): the robot type, the kinematic model, the
//! joint limits, the tool, the motion settings and the energy model, as data.

use std::path::Path;

use serde::Deserialize;

use crate::load::{self, LoadError};
use crate::robot::kinematics::OpwParameters;

/// The three robot types of the task set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RobotType {
    FixedArm,
    MobileManipulator,
    Uav,
}

impl RobotType {
    /// How the type is named in messages.
    pub fn describe(self) -> &'static str {
        match self {
            RobotType::FixedArm => "a fixed arm",
            RobotType::MobileManipulator => "a mobile manipulator",
            RobotType::Uav => "a UAV",
        }
    }
}

/// The tool at the end of the arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum EffectorKind {
    Gripper,
    Suction,
}

/// A robot file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotDescription {
    pub robot: RobotSection,
    pub kinematics: OpwParameters,
    pub joints: Vec<JointLimits>,
    pub links: LinkSection,
    pub motion: MotionSection,
    pub tool: ToolSection,
    pub energy: EnergySection,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSection {
    pub name: String,
    #[serde(rename = "type")]
    pub robot_type: RobotType,
    /// Base position in the world frame, metres (the base is not rotated).
    pub base: [f64; 3],
    /// Home joint values, degrees.
    pub home_joints_deg: [f64; 6],
    /// Heaviest payload, kilograms.
    pub payload_kg: f64,
    /// The robot's volumetric size Vr (its bounding box at home), m³, for construction efficiency.
    pub volume_m3: f64,
}

/// Limits of one joint.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointLimits {
    pub name: String,
    pub min_deg: f64,
    pub max_deg: f64,
    pub max_speed_deg_s: f64,
    pub max_accel_deg_s2: f64,
}

/// The collision model of the arm: a capsule per link and a cylinder for the base.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkSection {
    pub base_radius_m: f64,
    pub upper_arm_radius_m: f64,
    pub forearm_radius_m: f64,
    pub wrist_radius_m: f64,
    /// Masses of the base-turning column, upper arm, forearm and wrist, kg (for gravity torques).
    pub masses_kg: [f64; 4],
}

/// How fast programs move the arm.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionSection {
    /// Fraction of each joint's maximum speed and acceleration used (like MoveIt's scaling).
    pub speed_scaling: f64,
    /// Tool speed of straight-line moves, m/s.
    pub linear_speed_m_s: f64,
    /// Tool acceleration of straight-line moves, m/s².
    pub linear_accel_m_s2: f64,
    /// Rotation speed of the tool on straight-line moves, rad/s.
    pub angular_speed_rad_s: f64,
    /// Largest step between checked points of a motion, metres of tool travel.
    pub check_step_m: f64,
}

/// The tool on the flange.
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
}

/// The documented energy model: idle power plus gravity-load mechanical work through
/// the drives' efficiency (see [`crate::metrics::energy`]).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnergySection {
    /// Controller, brakes released, drives holding: watts, all the time the robot works.
    pub idle_power_w: f64,
    /// Fraction of electrical power that becomes mechanical work.
    pub drive_efficiency: f64,
}

impl RobotDescription {
    /// Loads and validates a robot file.
    pub fn load(path: &Path) -> Result<Self, LoadError> {
        let description: RobotDescription = load::toml_file(path)?;
        description.validate().map_err(|(field, problem)| LoadError::Invalid {
            path: path.to_path_buf(),
            field,
            problem,
        })?;
        Ok(description)
    }

    fn validate(&self) -> Result<(), (String, String)> {
        if self.joints.len() != 6 {
            return Err(("joints".into(), format!("must list 6 joints, lists {}", self.joints.len())));
        }
        for (i, joint) in self.joints.iter().enumerate() {
            let field = |name: &str| format!("joints[{i}].{name}");
            if !(joint.min_deg.is_finite() && joint.max_deg.is_finite() && joint.min_deg < joint.max_deg) {
                return Err((field("min_deg"), "must be finite and below max_deg".into()));
            }
            positive(&field("max_speed_deg_s"), joint.max_speed_deg_s)?;
            positive(&field("max_accel_deg_s2"), joint.max_accel_deg_s2)?;
            let home = self.robot.home_joints_deg[i];
            if !(joint.min_deg..=joint.max_deg).contains(&home) {
                return Err((format!("robot.home_joints_deg[{i}]"), format!("{home}° is outside the joint's limits")));
            }
        }
        for (field, value) in [
            ("robot.payload_kg", self.robot.payload_kg),
            ("robot.volume_m3", self.robot.volume_m3),
            ("motion.speed_scaling", self.motion.speed_scaling),
            ("motion.linear_speed_m_s", self.motion.linear_speed_m_s),
            ("motion.linear_accel_m_s2", self.motion.linear_accel_m_s2),
            ("motion.angular_speed_rad_s", self.motion.angular_speed_rad_s),
            ("motion.check_step_m", self.motion.check_step_m),
            ("tool.length_m", self.tool.length_m),
            ("tool.grasp_tolerance_m", self.tool.grasp_tolerance_m),
            ("tool.grasp_angle_tolerance_deg", self.tool.grasp_angle_tolerance_deg),
            ("energy.drive_efficiency", self.energy.drive_efficiency),
        ] {
            positive(field, value)?;
        }
        if self.motion.speed_scaling > 1.0 || self.energy.drive_efficiency > 1.0 {
            return Err(("motion.speed_scaling / energy.drive_efficiency".into(), "must be at most 1".into()));
        }
        let non_negative = [
            ("tool.actuation_time_s", self.tool.actuation_time_s),
            ("tool.opening_width_m", self.tool.opening_width_m),
            ("tool.finger_length_m", self.tool.finger_length_m),
            ("tool.finger_thickness_m", self.tool.finger_thickness_m),
            ("tool.mass_kg", self.tool.mass_kg),
            ("energy.idle_power_w", self.energy.idle_power_w),
        ];
        for (field, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err((field.into(), format!("must be zero or more, got {value}")));
            }
        }
        if !self.robot.base.iter().all(|v| v.is_finite()) {
            return Err(("robot.base".into(), "must be finite numbers".into()));
        }
        Ok(())
    }
}

fn positive(field: &str, value: f64) -> Result<(), (String, String)> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err((field.to_owned(), format!("must be a positive number, got {value}")))
    }
}
