//! Robot models: the description from robots/, the state of the arm and effector, and
//! the planning and timing of motions.

mod description;
pub mod motion;

pub use description::{EffectorKind, RobotDescription, RobotType};

use crate::action::{ActionError, ActionErrorKind};
use crate::geometry::{Pose, Position};

/// How the tool travels to a target.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MotionKind {
    /// Straight line of the tool centre point.
    Linear,
    /// Joint-interpolated: fastest, the path is not a line.
    Joint,
}

/// A planned motion, ready to execute.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlannedMotion {
    pub target: Pose,
    pub duration_s: f64,
}

/// The robot as it stands now.
#[derive(Clone, Debug)]
pub struct Robot {
    pub description: RobotDescription,
    /// Pose of the tool centre point.
    pub tool: Pose,
    /// Whether the gripper is closed (a suction robot reports it open).
    pub gripper_closed: bool,
    pub suction_on: bool,
}

impl Robot {
    /// The robot at its home pose with the gripper closed, as robots are often parked:
    /// a program must check or open it before the first grasp.
    pub fn new(description: RobotDescription) -> Self {
        let tool = Pose::from_array(description.robot.home);
        Self {
            description,
            tool,
            gripper_closed: true,
            suction_on: false,
        }
    }

    pub fn robot_type(&self) -> RobotType {
        self.description.robot.robot_type
    }

    pub fn effector(&self) -> EffectorKind {
        self.description.effector.kind
    }

    pub fn home(&self) -> Pose {
        Pose::from_array(self.description.robot.home)
    }

    fn shoulder(&self) -> Position {
        let [x, y, z] = self.description.robot.base;
        Position::new(x, y, z + self.description.robot.shoulder_height_m)
    }

    /// Plans a motion of the tool to `target`: checks reach and times it.
    pub fn plan(&self, target: Pose, kind: MotionKind) -> Result<PlannedMotion, ActionError> {
        let reach = self.description.robot.reach_m;
        let distance_from_shoulder = target.position().distance(&self.shoulder());
        if distance_from_shoulder > reach {
            return Err(ActionError::new(
                ActionErrorKind::Unreachable,
                format!(
                    "[{:.3}, {:.3}, {:.3}] is {distance_from_shoulder:.3} m from the shoulder of {}; it reaches {reach:.3} m",
                    target.x, target.y, target.z, self.description.robot.name
                ),
            ));
        }
        let motion = &self.description.motion;
        let (speed, accel) = match kind {
            MotionKind::Linear => (motion.linear_speed_m_s, motion.linear_accel_m_s2),
            MotionKind::Joint => (motion.joint_speed_m_s, motion.joint_accel_m_s2),
        };
        let travel = motion::trapezoid_duration(
            self.tool.position().distance(&target.position()),
            speed,
            accel,
        );
        let turn = self.tool.max_angle_difference(&target) / motion.angular_speed_rad_s;
        Ok(PlannedMotion {
            target,
            duration_s: travel.max(turn),
        })
    }
}
