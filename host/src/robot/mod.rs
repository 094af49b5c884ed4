//! Robot models: the description from robots/, the arm's kinematics and joint state,
//! and the planning and timing of motions.

mod description;
pub mod energy;
pub mod kinematics;
pub mod motion;
pub mod urdf;

pub use description::{EffectorKind, JointLimits, RobotDescription, RobotType, ToolSection};

use crate::action::{ActionError, ActionErrorKind};
use crate::geometry::{Pose, Quat, Transform, Vec3, wrap_angle};
use kinematics::{ArmFrames, Joints};
use motion::trapezoid_duration;

/// How the tool travels to a target.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MotionKind {
    /// Straight line of the tool centre point.
    Linear,
    /// Joint-interpolated: fastest, the path is not a line.
    Joint,
}

/// A planned motion: the joint values at every checked point, start to end, and how
/// long the arm needs for it.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    pub waypoints: Vec<Joints>,
    pub duration_s: f64,
}

impl Plan {
    pub fn end(&self) -> Joints {
        self.waypoints.last().copied().unwrap_or([0.0; 6])
    }
}

/// Largest joint step between two checked points of a straight-line motion before it
/// counts as a jump through a singularity, radians.
const MAX_JOINT_STEP_RAD: f64 = 0.1;

/// Joint-space step between checked points of a joint motion, radians.
const JOINT_CHECK_STEP_RAD: f64 = 1.0_f64 * std::f64::consts::PI / 180.0;

/// The grasp frame's Z points up out of the piece; the tool points down into it.
fn tool_flip() -> Quat {
    Quat::from_rotation_y(std::f64::consts::PI)
}

/// The robot as it stands now.
#[derive(Clone, Debug)]
pub struct Robot {
    pub description: RobotDescription,
    pub joints: Joints,
    /// Whether the gripper is closed (a suction robot reports it open).
    pub gripper_closed: bool,
    pub suction_on: bool,
}

impl Robot {
    /// The robot at its home joints with the gripper open. Checking the gripper before
    /// the first grasp is a condition of the tasks, not something the simulation forces.
    pub fn new(description: RobotDescription) -> Self {
        let joints = home_joints(&description);
        Self { description, joints, gripper_closed: false, suction_on: false }
    }

    pub fn robot_type(&self) -> RobotType {
        self.description.robot.robot_type
    }

    pub fn effector(&self) -> EffectorKind {
        self.description.tool.kind
    }

    pub fn name(&self) -> &str {
        &self.description.robot.name
    }

    pub fn home_joints(&self) -> Joints {
        home_joints(&self.description)
    }

    fn base(&self) -> Vec3 {
        let [x, y, z] = self.description.robot.base;
        Vec3::new(x, y, z)
    }

    /// The arm's frames in the world for joints `q`.
    pub fn frames(&self, q: &Joints) -> ArmFrames {
        let mut frames = self.description.kinematics.frames(q);
        let base = self.base();
        for origin in &mut frames.joint_origins {
            *origin += base;
        }
        frames.forearm_start += base;
        frames.wrist_centre += base;
        frames.flange.translation += base;
        frames
    }

    /// The tool centre point's transform (Z pointing out of the tool) for joints `q`.
    pub fn tool_transform(&self, q: &Joints) -> Transform {
        self.tool_at(&self.frames(q))
    }

    /// The tool centre point's transform for frames already computed (saves a second
    /// forward kinematics where both are needed).
    pub fn tool_at(&self, frames: &ArmFrames) -> Transform {
        let flange = frames.flange;
        let tip = flange.translation + flange.rotation * Vec3::new(0.0, 0.0, self.description.tool.length_m);
        Transform::from_parts(tip, flange.rotation)
    }

    /// The grasp pose [X, Y, Z, Yaw, Pitch, Roll] the tool is at for joints `q`.
    pub fn tool_pose_at(&self, q: &Joints) -> Pose {
        let tool = self.tool_transform(q);
        Pose::from_transform(&Transform::from_parts(tool.translation, tool.rotation * tool_flip().inverse()))
    }

    pub fn tool_pose(&self) -> Pose {
        self.tool_pose_at(&self.joints)
    }

    /// The tool transform that puts the tool at grasp pose `pose`.
    fn tool_target(pose: &Pose) -> Transform {
        Transform::from_parts(pose.position().to_vec(), pose.rotation() * tool_flip())
    }

    /// The joint solution for tool transform `tool` nearest to `near`, within limits.
    fn solve(&self, tool: &Transform, near: &Joints) -> Result<Joints, ActionError> {
        let back = tool.rotation * Vec3::new(0.0, 0.0, -self.description.tool.length_m);
        let flange = Transform::from_parts(tool.translation + back - self.base(), tool.rotation);
        let solutions = self.description.kinematics.inverse(&flange, near);
        if solutions.is_empty() {
            return Err(ActionError::new(
                ActionErrorKind::Unreachable,
                format!(
                    "{} cannot reach [{:.3}, {:.3}, {:.3}] in that orientation",
                    self.name(),
                    tool.translation.x,
                    tool.translation.y,
                    tool.translation.z
                ),
            ));
        }
        let mut best: Option<(f64, Joints)> = None;
        let mut nearest_violation: Option<(f64, Joints)> = None;
        for solution in solutions {
            let candidate = self.unwrap_near(&solution, near);
            let distance: f64 = candidate.iter().zip(near).map(|(a, b)| (a - b).powi(2)).sum();
            let slot = if self.within_limits(&candidate) { &mut best } else { &mut nearest_violation };
            if slot.as_ref().is_none_or(|(d, _)| distance < *d) {
                *slot = Some((distance, candidate));
            }
        }
        match (best, nearest_violation) {
            (Some((_, joints)), _) => Ok(joints),
            (None, violation) => Err(ActionError::new(
                ActionErrorKind::LimitExceeded,
                format!(
                    "every arm configuration that reaches [{:.3}, {:.3}, {:.3}] breaks a joint limit: {}",
                    tool.translation.x,
                    tool.translation.y,
                    tool.translation.z,
                    violation.and_then(|(_, q)| self.limit_violation(&q)).unwrap_or_default()
                ),
            )),
        }
    }

    /// Each angle moved by whole turns to lie nearest `near` (joints with more than a turn
    /// of range can reach the same pose several ways).
    fn unwrap_near(&self, q: &Joints, near: &Joints) -> Joints {
        std::array::from_fn(|i| near[i] + wrap_angle(q[i] - near[i]))
    }

    /// The first joint outside its limits.
    fn violating_joint(&self, q: &Joints) -> Option<(usize, f64)> {
        self.description.joints.iter().zip(q).enumerate().find_map(|(i, (limits, value))| {
            let degrees = value.to_degrees();
            (degrees < limits.min_deg - 1e-9 || degrees > limits.max_deg + 1e-9).then_some((i, degrees))
        })
    }

    /// Whether every joint is within its limits.
    pub fn within_limits(&self, q: &Joints) -> bool {
        self.violating_joint(q).is_none()
    }

    /// The first joint outside its limits, in words (for error messages).
    pub fn limit_violation(&self, q: &Joints) -> Option<String> {
        self.violating_joint(q).map(|(i, degrees)| {
            let limits = &self.description.joints[i];
            format!(
                "{} would be at {degrees:.1}°, its range is {:.1}° to {:.1}°",
                limits.name, limits.min_deg, limits.max_deg
            )
        })
    }

    /// Plans a straight-line motion of the tool to `target`, checking reach, limits and
    /// jumps at every step.
    pub fn plan_linear(&self, target: &Pose) -> Result<Plan, ActionError> {
        let start = self.tool_transform(&self.joints);
        let end = Self::tool_target(target);
        let length = (end.translation - start.translation).length();
        let angle = start.rotation.angle_between(end.rotation);
        let step = self.description.motion.check_step_m;
        let steps = ((length / step).ceil().max((angle / JOINT_CHECK_STEP_RAD).ceil()).max(1.0)) as usize;
        let mut waypoints = Vec::with_capacity(steps + 1);
        waypoints.push(self.joints);
        let mut previous = self.joints;
        for i in 1..=steps {
            let s = i as f64 / steps as f64;
            let point = Transform::from_parts(
                start.translation.lerp(end.translation, s),
                start.rotation.slerp(end.rotation, s),
            );
            let q = self.solve(&point, &previous).map_err(|error| ActionError {
                message: format!("the straight line stops at {:.0}% of the way: {}", s * 100.0, error.message),
                ..error
            })?;
            if let Some((joint, jump)) = largest_step(&previous, &q).filter(|(_, jump)| *jump > MAX_JOINT_STEP_RAD) {
                return Err(ActionError::new(
                    ActionErrorKind::Unreachable,
                    format!(
                        "the straight line passes a singularity at {:.0}% of the way ({} would turn {:.0}° in one step); use move_joints or another path",
                        s * 100.0,
                        self.description.joints[joint].name,
                        jump.to_degrees()
                    ),
                ));
            }
            waypoints.push(q);
            previous = q;
        }
        let motion = &self.description.motion;
        let cartesian = trapezoid_duration(length, motion.linear_speed_m_s, motion.linear_accel_m_s2)
            .max(trapezoid_duration(angle, motion.angular_speed_rad_s, 2.0 * motion.angular_speed_rad_s));
        let duration_s = cartesian.max(self.joint_path_duration(&waypoints));
        Ok(Plan { waypoints, duration_s })
    }

    /// Plans a joint-interpolated motion to joints `target`.
    pub fn plan_joints(&self, target: Joints) -> Result<Plan, ActionError> {
        if let Some(violation) = self.limit_violation(&target) {
            return Err(ActionError::new(ActionErrorKind::LimitExceeded, violation));
        }
        let largest = largest_step(&self.joints, &target).map_or(0.0, |(_, d)| d);
        let steps = ((largest / JOINT_CHECK_STEP_RAD).ceil() as usize).max(1);
        let waypoints = (0..=steps)
            .map(|i| {
                let s = i as f64 / steps as f64;
                std::array::from_fn(|j| self.joints[j] + (target[j] - self.joints[j]) * s)
            })
            .collect::<Vec<Joints>>();
        let duration_s = self.joint_path_duration(&waypoints);
        Ok(Plan { waypoints, duration_s })
    }

    /// Plans a joint-interpolated motion that ends with the tool at `target`.
    pub fn plan_joints_to(&self, target: &Pose) -> Result<Plan, ActionError> {
        self.plan_joints(self.joints_for(target)?)
    }

    /// The joints (within limits, nearest the current ones) that put the tool at grasp
    /// pose `target`.
    pub fn joints_for(&self, target: &Pose) -> Result<Joints, ActionError> {
        self.solve(&Self::tool_target(target), &self.joints)
    }

    /// The time each joint needs to travel its share of the path at its scaled speed and
    /// acceleration; the slowest joint sets the pace for all.
    fn joint_path_duration(&self, waypoints: &[Joints]) -> f64 {
        let scaling = self.description.motion.speed_scaling;
        (0..6)
            .map(|j| {
                let travel: f64 = waypoints.windows(2).map(|w| (w[1][j] - w[0][j]).abs()).sum();
                let limits = &self.description.joints[j];
                trapezoid_duration(
                    travel,
                    limits.max_speed_deg_s.to_radians() * scaling,
                    limits.max_accel_deg_s2.to_radians() * scaling,
                )
            })
            .fold(0.0, f64::max)
    }
}

fn home_joints(description: &RobotDescription) -> Joints {
    description.robot.home_joints_deg.map(f64::to_radians)
}

/// The joint that moves most between `a` and `b`, and by how much.
fn largest_step(a: &Joints, b: &Joints) -> Option<(usize, f64)> {
    (0..6).map(|j| (j, (b[j] - a[j]).abs())).max_by(|x, y| x.1.total_cmp(&y.1))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn irb6700() -> Robot {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots/abb-irb6700-235-265.toml");
        Robot::new(RobotDescription::load(&path).expect("the IRB6700 file loads"))
    }

    #[test]
    fn a_single_joint_move_takes_its_hand_computed_time() {
        let robot = irb6700();
        let mut target = robot.joints;
        target[0] += 90f64.to_radians();
        // Joint 1 at half its 100 °/s and 250 °/s²: 50 °/s, 125 °/s². Ramping to speed
        // takes 0.4 s and 20°, so 90° take 90/50 + 50/125 = 2.2 s.
        let plan = robot.plan_joints(target).expect("within limits");
        assert!((plan.duration_s - 2.2).abs() < 1e-9, "{}", plan.duration_s);
    }

    #[test]
    fn a_straight_move_down_is_timed_by_the_tool_speed() {
        let robot = irb6700();
        let start = robot.tool_pose();
        // 0.3 m at 0.5 m/s with 1 m/s²: 0.5 s of ramps, 0.05 m of them each way, 1.1 s.
        let plan = robot.plan_linear(&start.raised(-0.3)).expect("reachable");
        assert!((plan.duration_s - 1.1).abs() < 1e-9, "{}", plan.duration_s);
        let end = robot.tool_pose_at(&plan.end());
        assert!((end.z - (start.z - 0.3)).abs() < 1e-9);
    }

    #[test]
    fn a_joint_target_beyond_its_limit_is_refused_naming_the_joint() {
        let robot = irb6700();
        let mut target = robot.joints;
        target[1] = 90f64.to_radians();
        let error = robot.plan_joints(target).expect_err("joint 2 stops at 85°");
        assert_eq!(error.kind, ActionErrorKind::LimitExceeded);
        assert!(
            error.message.starts_with("joint 2 would be at 90.0°, its range is -65.0° to 85.0°"),
            "{}",
            error.message
        );
    }

    #[test]
    fn a_pose_out_of_reach_is_unreachable() {
        let robot = irb6700();
        let far = Pose { x: 4.0, y: 0.0, z: 1.0, yaw: 0.0, pitch: 0.0, roll: 0.0 };
        let error = robot.plan_joints_to(&far).expect_err("4 m is beyond a 2.65 m arm");
        assert_eq!(error.kind, ActionErrorKind::Unreachable);
        let error = robot.plan_linear(&far).expect_err("the line leaves the reach");
        assert_eq!(error.kind, ActionErrorKind::Unreachable);
        assert!(error.message.starts_with("the straight line stops at"), "{}", error.message);
    }

    #[test]
    fn a_pose_that_needs_joint_1_past_170_degrees_breaks_a_limit() {
        let robot = irb6700();
        // Straight behind the robot: joint 1 would have to turn 180°.
        let behind = Pose { x: -2.0, y: 0.0, z: 0.5, yaw: 0.0, pitch: 0.0, roll: 0.0 };
        let error = robot.plan_joints_to(&behind).expect_err("behind the robot");
        assert_eq!(error.kind, ActionErrorKind::LimitExceeded, "{}", error.message);
    }

    #[test]
    fn the_home_pose_points_the_tool_straight_down() {
        let robot = irb6700();
        let home = robot.tool_pose();
        assert!((home.x - 1.5025).abs() < 1e-9 && home.y.abs() < 1e-9 && (home.z - 1.665).abs() < 1e-9, "{home:?}");
        let down = robot.tool_transform(&robot.joints).rotation * Vec3::Z;
        assert!((down - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-9);
    }
}
