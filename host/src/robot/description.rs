//! Robot description files (robots/*.toml): what kind of robot, where it stands, how
//! fast it moves, which effector it carries.

use std::path::Path;

use serde::Deserialize;

use crate::load::{self, LoadError};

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
    pub motion: MotionSection,
    pub effector: EffectorSection,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSection {
    pub name: String,
    #[serde(rename = "type")]
    pub robot_type: RobotType,
    /// Base position in the world frame, metres.
    pub base: [f64; 3],
    /// Height of the shoulder (first joint axis) above the base, metres.
    pub shoulder_height_m: f64,
    /// Largest distance from the shoulder the tool centre point can reach, metres.
    pub reach_m: f64,
    /// Home pose of the tool centre point [X, Y, Z, Yaw, Pitch, Roll].
    pub home: [f64; 6],
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionSection {
    /// Tool speed of straight-line moves, m/s.
    pub linear_speed_m_s: f64,
    /// Tool acceleration of straight-line moves, m/s².
    pub linear_accel_m_s2: f64,
    /// Tool speed of joint-interpolated moves, m/s (faster: no straight-line constraint).
    pub joint_speed_m_s: f64,
    /// Tool acceleration of joint-interpolated moves, m/s².
    pub joint_accel_m_s2: f64,
    /// Rotation speed of the tool, rad/s.
    pub angular_speed_rad_s: f64,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EffectorSection {
    pub kind: EffectorKind,
    /// Time to close or open the gripper, or to switch the pump, seconds.
    pub actuation_time_s: f64,
    /// How far the tool centre may be from an object's grasp point and still grasp it, metres.
    pub grasp_tolerance_m: f64,
}

impl RobotDescription {
    /// Loads and validates a robot file.
    pub fn load(path: &Path) -> Result<Self, LoadError> {
        let description: RobotDescription = load::toml_file(path)?;
        description
            .validate()
            .map_err(|(field, problem)| LoadError::Invalid {
                path: path.to_path_buf(),
                field,
                problem,
            })?;
        Ok(description)
    }

    fn validate(&self) -> Result<(), (String, String)> {
        let positive = [
            ("robot.reach_m", self.robot.reach_m),
            ("motion.linear_speed_m_s", self.motion.linear_speed_m_s),
            ("motion.linear_accel_m_s2", self.motion.linear_accel_m_s2),
            ("motion.joint_speed_m_s", self.motion.joint_speed_m_s),
            ("motion.joint_accel_m_s2", self.motion.joint_accel_m_s2),
            (
                "motion.angular_speed_rad_s",
                self.motion.angular_speed_rad_s,
            ),
            (
                "effector.grasp_tolerance_m",
                self.effector.grasp_tolerance_m,
            ),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err((
                    field.to_owned(),
                    format!("must be a positive number, got {value}"),
                ));
            }
        }
        let non_negative = [
            ("robot.shoulder_height_m", self.robot.shoulder_height_m),
            ("effector.actuation_time_s", self.effector.actuation_time_s),
        ];
        for (field, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err((
                    field.to_owned(),
                    format!("must be zero or more, got {value}"),
                ));
            }
        }
        let finite = self
            .robot
            .base
            .iter()
            .chain(&self.robot.home)
            .all(|v| v.is_finite());
        if !finite {
            return Err((
                "robot.base / robot.home".to_owned(),
                "must be finite numbers".to_owned(),
            ));
        }
        Ok(())
    }
}
