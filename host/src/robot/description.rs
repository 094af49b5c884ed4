//! Robot description files (robots/*.toml): the robot type, the kinematic model, the
//! joint limits, the tool, the motion settings and the energy model, as data.

use std::path::Path;

use serde::Deserialize;

use crate::load::{self, LoadError};
use crate::robot::kinematics::OpwParameters;
use crate::robot::urdf::UrdfChain;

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

/// The tool at the end of the arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum EffectorKind {
    Gripper,
    Suction,
}

/// A robot file as written: the URDF it names holds the chain and the joint limits.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotFile {
    robot: RobotSection,
    kinematics: OpwParameters,
    links: LinkSection,
    motion: MotionSection,
    energy: EnergySection,
}

/// A robot: the robot file with the chain and joint limits of its URDF.
#[derive(Clone, Debug)]
pub struct RobotDescription {
    pub robot: RobotSection,
    pub kinematics: OpwParameters,
    pub chain: UrdfChain,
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
    /// The URDF with the kinematic chain and the joint limits, relative to this file.
    pub urdf: String,
    /// The URDF link at the flange (Z out of the tool mounting face).
    pub flange_link: String,
    /// The tool file fitted by default, relative to this file.
    pub tool: String,
    /// Base position in the world frame, metres (the base is not rotated).
    pub base: [f64; 3],
    /// Home joint values, degrees.
    pub home_joints_deg: [f64; 6],
    /// Heaviest payload, kilograms.
    pub payload_kg: f64,
    /// The robot's volumetric size Vr (its bounding box at home), m³, for construction efficiency.
    pub volume_m3: f64,
}

/// Limits of one joint: position and speed from the URDF, acceleration from the robot file.
#[derive(Clone, Debug)]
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
    /// Each joint's largest acceleration, degrees/s² (URDF does not hold it).
    pub joint_accel_deg_s2: [f64; 6],
    /// Tool speed of straight-line moves, m/s.
    pub linear_speed_m_s: f64,
    /// Tool acceleration of straight-line moves, m/s².
    pub linear_accel_m_s2: f64,
    /// Rotation speed of the tool on straight-line moves, rad/s.
    pub angular_speed_rad_s: f64,
    /// Largest step between checked points of a motion, metres of tool travel.
    pub check_step_m: f64,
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
}

impl ToolSection {
    /// Loads and checks a tool file.
    pub fn load(path: &Path) -> Result<Self, LoadError> {
        let tool: ToolSection = load::toml_file(path)?;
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
        Ok(())
    }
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
        let file: RobotFile = load::toml_file(path)?;
        let urdf_path = path.parent().unwrap_or(Path::new(".")).join(&file.robot.urdf);
        let chain = UrdfChain::load(&urdf_path, &file.robot.flange_link)?;
        let tool = ToolSection::load(&path.parent().unwrap_or(Path::new(".")).join(&file.robot.tool))?;
        let invalid =
            |(field, problem): (String, String)| LoadError::Invalid { path: path.to_path_buf(), field, problem };
        let joints = joint_limits(&chain, &file.motion.joint_accel_deg_s2)
            .map_err(|(field, problem)| LoadError::Invalid { path: urdf_path.clone(), field, problem })?;
        let description = RobotDescription {
            robot: file.robot,
            kinematics: file.kinematics,
            chain,
            joints,
            links: file.links,
            motion: file.motion,
            tool,
            energy: file.energy,
        };
        description.validate().map_err(invalid)?;
        description.check_kinematics_match_the_chain().map_err(invalid)?;
        Ok(description)
    }

    /// The OPW parameters must describe the same arm as the URDF chain: their flange
    /// poses are compared over a spread of joint values.
    fn check_kinematics_match_the_chain(&self) -> Result<(), (String, String)> {
        const SAMPLES: [[f64; 6]; 4] = [
            [0.0; 6],
            [0.4, -0.3, 0.5, 1.0, -0.8, 2.0],
            [-1.2, 0.6, -1.1, -2.5, 1.3, -0.7],
            [2.0, 0.2, 0.9, 0.3, 0.4, 5.0],
        ];
        for q in SAMPLES {
            let opw = self.kinematics.forward(&q);
            let urdf = self.chain.forward(&q);
            let apart = (opw.translation - urdf.translation).length();
            let turned = opw.rotation.angle_between(urdf.rotation);
            if apart > 1e-6 || turned > 1e-4 {
                return Err((
                    "kinematics".into(),
                    format!(
                        "the OPW parameters do not describe the URDF's chain: at joints {q:?} rad their flanges are {:.1} mm and {:.2}° apart",
                        apart * 1000.0,
                        turned.to_degrees()
                    ),
                ));
            }
        }
        Ok(())
    }

    fn validate(&self) -> Result<(), (String, String)> {
        for (i, joint) in self.joints.iter().enumerate() {
            positive(&format!("motion.joint_accel_deg_s2[{i}]"), joint.max_accel_deg_s2)?;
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
            ("energy.drive_efficiency", self.energy.drive_efficiency),
        ] {
            positive(field, value)?;
        }
        for (field, value) in [
            ("motion.speed_scaling", self.motion.speed_scaling),
            ("energy.drive_efficiency", self.energy.drive_efficiency),
        ] {
            if value > 1.0 {
                return Err((field.into(), format!("is a fraction and must be at most 1, got {value}")));
            }
        }
        non_negative("energy.idle_power_w", self.energy.idle_power_w)?;
        if !self.robot.base.iter().all(|v| v.is_finite()) {
            return Err(("robot.base".into(), "must be finite numbers".into()));
        }
        Ok(())
    }
}

fn non_negative(field: &str, value: f64) -> Result<(), (String, String)> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err((field.to_owned(), format!("must be zero or more, got {value}")))
    }
}

fn positive(field: &str, value: f64) -> Result<(), (String, String)> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err((field.to_owned(), format!("must be a positive number, got {value}")))
    }
}

/// The six revolute joints' limits from the URDF chain, with the robot file's accelerations.
fn joint_limits(chain: &UrdfChain, accelerations: &[f64; 6]) -> Result<Vec<JointLimits>, (String, String)> {
    let joints: Vec<JointLimits> = chain
        .revolute()
        .zip(accelerations)
        .filter_map(|(joint, accel)| {
            let (lower, upper, velocity) = joint.limits?;
            Some(JointLimits {
                name: joint.name.replace('_', " "),
                min_deg: lower.to_degrees(),
                max_deg: upper.to_degrees(),
                max_speed_deg_s: velocity.to_degrees(),
                max_accel_deg_s2: *accel,
            })
        })
        .collect();
    let revolute = chain.revolute().count();
    if revolute != 6 || joints.len() != 6 {
        return Err((
            "joint".into(),
            format!("a six-axis arm needs 6 revolute joints to the flange, the chain has {revolute}"),
        ));
    }
    Ok(joints)
}
