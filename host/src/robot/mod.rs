//! Robot models: the description from robots/, the robot's state (where its base or
//! airframe is, its arm's joints, its effector), and the planning and timing of its
//! motions. One model serves the three types: a fixed arm (an arm), a mobile
//! manipulator (an arm on a base that drives) and a UAV (an airframe with a tool under it).

pub mod arm;
pub mod base;
pub mod controller;
mod description;
pub mod energy;
pub mod flight;
pub mod kinematics;
pub mod motion;
mod numeric_ik;
pub mod urdf;

pub use arm::{Arm, JointLimits, LinkSection, MotionSection};
pub use description::{EffectorKind, EnergySection, RobotDescription, RobotSection, RobotType, ToolSection};

use crate::action::{ActionError, ActionErrorKind};
use crate::geometry::{Pose, Quat, Transform, Vec3};
use kinematics::{ArmFrames, Joints};

/// Where every moving part of the robot is: the base (the arm's mount, or the
/// airframe's centre for a UAV) and the arm's joints.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Configuration {
    pub base: Vec3,
    pub joints: Joints,
}

/// A planned motion: the configuration at every checked point, start to end, and how
/// long the robot needs for it.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    pub waypoints: Vec<Configuration>,
    pub duration_s: f64,
}

impl Plan {
    pub fn end(&self) -> Option<Configuration> {
        self.waypoints.last().copied()
    }
}

/// The constrained straight motions of task 9: a slide keeps the tool's height and
/// orientation (it moves along a surface), a lift keeps its X, Y and orientation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactMode {
    Slide,
    Lift,
}

/// Largest joint step between two checked points of a straight-line motion before it
/// counts as a jump through a singularity, radians.
const MAX_JOINT_STEP_RAD: f64 = 0.1;

/// Joint-space step between checked points of a joint motion, radians.
const JOINT_CHECK_STEP_RAD: f64 = 1.0_f64 * std::f64::consts::PI / 180.0;

/// How far a slide may change the height, or a lift the X and Y, metres.
const CONTACT_TOLERANCE_M: f64 = 1e-4;

/// The most checked points one planned motion may have. Planners size their plans from
/// a distance over a step, and both come from input (a robot far away, a tiny check
/// step): past this a motion is refused before anything is allocated or solved. It is
/// far above any motion of a cell (a 5 m straight line in 5 mm steps has 1,000), and
/// bounds a plan to some 70 MB and the host work before its charge.
pub const MAX_PLAN_POINTS: usize = 1_000_000;

/// How many steps of at most `step` cover `distance` (at least one), or `None` when
/// that is more than [`MAX_PLAN_POINTS`] (or not a number).
fn steps_for(distance: f64, step: f64) -> Option<usize> {
    let steps = (distance / step).ceil();
    // NaN compares false: only a count within the cap is taken.
    (steps <= MAX_PLAN_POINTS as f64).then(|| (steps as usize).max(1))
}

/// The refusal of a motion that needs more than [`MAX_PLAN_POINTS`] checked points.
fn too_long(kind: ActionErrorKind, what: &str, distance: f64, unit: &str) -> ActionError {
    ActionError::new(
        kind,
        format!(
            "{what} of {distance:.3e} {unit} needs more than {MAX_PLAN_POINTS} checked points; no motion of a cell is that long"
        ),
    )
}

/// The grasp frame's Z points up out of the piece; the tool points down into it.
fn tool_flip() -> Quat {
    Quat::from_rotation_y(std::f64::consts::PI)
}

/// The robot as it stands now.
#[derive(Clone, Debug)]
pub struct Robot {
    pub description: RobotDescription,
    pub joints: Joints,
    /// The arm's base (on a mobile manipulator, its mount on the deck) or the UAV's
    /// airframe centre, world frame.
    pub base: Vec3,
    /// Whether the UAV is in the air.
    pub airborne: bool,
    /// Whether the gripper is closed (a suction robot reports it open).
    pub gripper_closed: bool,
    pub suction_on: bool,
}

impl Robot {
    /// The robot where its file puts it, at its home joints, landed, with the gripper
    /// open. Checking the gripper before the first grasp is a condition of the tasks,
    /// not something the simulation forces.
    pub fn new(description: RobotDescription) -> Self {
        let joints = description.arm.as_ref().map_or([0.0; 6], |arm| arm.home);
        let mut base = Vec3::from(description.robot.base);
        if let Some(flight) = &description.flight {
            base.z += flight.landed_centre_height_m();
        }
        Self { description, joints, base, airborne: false, gripper_closed: false, suction_on: false }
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

    pub fn configuration(&self) -> Configuration {
        Configuration { base: self.base, joints: self.joints }
    }

    /// Moves the robot to the end of a plan it was allowed to carry out.
    pub fn apply(&mut self, plan: &Plan) {
        if let Some(end) = plan.end() {
            self.base = end.base;
            self.joints = end.joints;
        }
    }

    /// The arm, or a refusal naming the robot type for `function`.
    pub fn arm_for(&self, function: &str) -> Result<&Arm, ActionError> {
        self.description.arm.as_ref().ok_or_else(|| {
            ActionError::new(
                ActionErrorKind::NotSupported,
                format!(
                    "{function}() moves an arm; this task's robot {} is {} without one (use fly_to)",
                    self.name(),
                    self.robot_type().describe()
                ),
            )
        })
    }

    /// The arm's frames in `config`, if the robot has an arm.
    pub fn frames(&self, config: &Configuration) -> Option<ArmFrames> {
        self.description.arm.as_ref().map(|arm| arm.frames(&config.joints, config.base))
    }

    /// The tool centre point's transform (Z pointing out of the tool) in `config`.
    pub fn tool_transform_at(&self, config: &Configuration) -> Transform {
        match self.frames(config) {
            Some(frames) => self.tool_at(&frames),
            None => {
                let below = self.description.flight.as_ref().map_or(0.0, |f| f.body_size_m[2] / 2.0);
                let tip = config.base - Vec3::new(0.0, 0.0, below + self.description.tool.length_m);
                Transform::from_parts(tip, tool_flip())
            }
        }
    }

    /// The tool centre point's transform for arm frames already computed.
    pub fn tool_at(&self, frames: &ArmFrames) -> Transform {
        let flange = frames.flange;
        let tip = flange.translation + flange.rotation * Vec3::new(0.0, 0.0, self.description.tool.length_m);
        Transform::from_parts(tip, flange.rotation)
    }

    pub fn tool_transform(&self) -> Transform {
        self.tool_transform_at(&self.configuration())
    }

    /// The grasp pose [X, Y, Z, Yaw, Pitch, Roll] the tool is at in `config`.
    pub fn tool_pose_at(&self, config: &Configuration) -> Pose {
        let tool = self.tool_transform_at(config);
        Pose::from_transform(&Transform::from_parts(tool.translation, tool.rotation * tool_flip().inverse()))
    }

    pub fn tool_pose(&self) -> Pose {
        self.tool_pose_at(&self.configuration())
    }

    /// The tool transform that puts the tool at grasp pose `pose`.
    fn tool_target(pose: &Pose) -> Transform {
        Transform::from_parts(pose.position().to_vec(), pose.rotation() * tool_flip())
    }

    /// The arm's joints for tool transform `tool`, nearest to `near`, with the arm's
    /// base where it stands now.
    fn solve(&self, arm: &Arm, tool: &Transform, near: &Joints) -> Result<Joints, ActionError> {
        let back = tool.rotation * Vec3::new(0.0, 0.0, -self.description.tool.length_m);
        let flange = Transform::from_parts(tool.translation + back - self.base, tool.rotation);
        let t = tool.translation;
        arm.solve(&flange, near).map_err(|error| ActionError {
            message: format!("{} cannot reach [{:.3}, {:.3}, {:.3}]: {}", self.name(), t.x, t.y, t.z, error.message),
            ..error
        })
    }

    /// The joints (within limits, nearest the current ones) that put the tool at grasp
    /// pose `target` from where the base stands now.
    pub fn joints_for(&self, target: &Pose) -> Result<Joints, ActionError> {
        let arm = self.arm_for("move_joints")?;
        self.solve(arm, &Self::tool_target(target), &self.joints)
    }

    fn arm_plan(&self, waypoints: Vec<Joints>, duration_s: f64) -> Plan {
        let waypoints = waypoints.into_iter().map(|joints| Configuration { base: self.base, joints }).collect();
        Plan { waypoints, duration_s }
    }

    /// Plans a straight-line motion of the tool to `target` at the arm's linear speed,
    /// or at `speed_m_s` if given, checking reach, limits and jumps at every step.
    pub fn plan_linear(&self, function: &str, target: &Pose, speed_m_s: Option<f64>) -> Result<Plan, ActionError> {
        let arm = self.arm_for(function)?;
        let start = self.tool_transform();
        let end = Self::tool_target(target);
        let length = (end.translation - start.translation).length();
        let angle = start.rotation.angle_between(end.rotation);
        // A line that fails on the way may fail because its end is out of reach: say so.
        let end_unreachable = || {
            self.solve(arm, &end, &self.joints).err().map(|error| ActionError {
                message: format!("the end of the straight line is out of reach: {}", error.message),
                ..error
            })
        };
        let steps = steps_for(length, arm.motion.check_step_m)
            .zip(steps_for(angle, JOINT_CHECK_STEP_RAD))
            .map(|(along, turning)| along.max(turning))
            .ok_or_else(|| {
                end_unreachable()
                    .unwrap_or_else(|| too_long(ActionErrorKind::Unreachable, "a straight line", length, "m"))
            })?;
        let mut waypoints = Vec::with_capacity(steps + 1);
        waypoints.push(self.joints);
        let mut previous = self.joints;
        for i in 1..=steps {
            let s = i as f64 / steps as f64;
            let point = Transform::from_parts(
                start.translation.lerp(end.translation, s),
                start.rotation.slerp(end.rotation, s),
            );
            let q = self.solve(arm, &point, &previous).map_err(|error| {
                end_unreachable().unwrap_or(ActionError {
                    message: format!("the straight line stops at {:.0}% of the way: {}", s * 100.0, error.message),
                    ..error
                })
            })?;
            if let Some((joint, jump)) = largest_step(&previous, &q).filter(|(_, jump)| *jump > MAX_JOINT_STEP_RAD) {
                if let Some(error) = end_unreachable() {
                    return Err(error);
                }
                return Err(ActionError::new(
                    ActionErrorKind::Unreachable,
                    format!(
                        "the straight line passes a singularity at {:.0}% of the way ({} would turn {:.0}° in one step); use move_joints or another path",
                        s * 100.0,
                        arm.joints[joint].name,
                        jump.to_degrees()
                    ),
                ));
            }
            waypoints.push(q);
            previous = q;
        }
        let speed = speed_m_s.unwrap_or(arm.motion.linear_speed_m_s);
        let duration_s = arm.straight_line_duration(&waypoints, length, angle, speed);
        Ok(self.arm_plan(waypoints, duration_s))
    }

    /// Plans a slide or a lift to `target`: a straight line at the contact speed that
    /// keeps what the mode keeps, or an invalid-argument refusal saying what changed.
    pub fn plan_contact(&self, mode: ContactMode, target: &Pose) -> Result<Plan, ActionError> {
        let function = match mode {
            ContactMode::Slide => "slide_to",
            ContactMode::Lift => "lift_to",
        };
        let arm = self.arm_for(function)?;
        let now = self.tool_pose();
        let turned = now.rotation_angle_to(target);
        if turned > 1e-3 {
            return Err(ActionError::invalid_argument(format!(
                "{function}() keeps the tool's orientation; the target turns it {:.1}°",
                turned.to_degrees()
            )));
        }
        match mode {
            ContactMode::Slide if (target.z - now.z).abs() > CONTACT_TOLERANCE_M => {
                return Err(ActionError::invalid_argument(format!(
                    "slide_to() keeps the tool's height; the target changes Z by {:+.3} m (use lift_to for that)",
                    target.z - now.z
                )));
            }
            ContactMode::Lift if (target.x - now.x).hypot(target.y - now.y) > CONTACT_TOLERANCE_M => {
                return Err(ActionError::invalid_argument(format!(
                    "lift_to() moves the tool only vertically; the target is {:.3} m away sideways (use slide_to or move_to)",
                    (target.x - now.x).hypot(target.y - now.y)
                )));
            }
            _ => {}
        }
        self.plan_linear(function, target, Some(arm.motion.contact_speed_m_s))
    }

    /// Plans a joint-interpolated motion to joints `target`.
    pub fn plan_joints(&self, function: &str, target: Joints) -> Result<Plan, ActionError> {
        let arm = self.arm_for(function)?;
        if let Some(violation) = arm.limit_violation(&target) {
            return Err(ActionError::new(ActionErrorKind::LimitExceeded, violation));
        }
        let largest = largest_step(&self.joints, &target).map_or(0.0, |(_, d)| d);
        let steps = steps_for(largest, JOINT_CHECK_STEP_RAD)
            .ok_or_else(|| too_long(ActionErrorKind::LimitExceeded, "a joint motion", largest, "rad"))?;
        let waypoints = (0..=steps)
            .map(|i| {
                let s = i as f64 / steps as f64;
                std::array::from_fn(|j| self.joints[j] + (target[j] - self.joints[j]) * s)
            })
            .collect::<Vec<Joints>>();
        let duration_s = arm.joint_path_duration(waypoints.iter());
        Ok(self.arm_plan(waypoints, duration_s))
    }

    /// Plans a joint-interpolated motion that ends with the tool at `target`.
    pub fn plan_joints_to(&self, target: &Pose) -> Result<Plan, ActionError> {
        self.plan_joints("move_joints", self.joints_for(target)?)
    }

    /// Plans the way home for the arm.
    pub fn plan_home(&self) -> Result<Plan, ActionError> {
        let home = self.arm_for("go_home")?.home;
        self.plan_joints("go_home", home)
    }

    /// The base driving along `legs` (corner points, start to end) with the arm as it
    /// is, checked every half grid cell; none without a base, or for a way of more than
    /// [`MAX_PLAN_POINTS`] checked points (coordinates within ±1000 m and a grid of at
    /// least 1 cm, both checked at load, keep every way of a cell below it).
    pub fn plan_drive(&self, legs: &[[f64; 2]], loaded: bool) -> Option<Plan> {
        let base = self.description.base.as_ref()?;
        let step = base.grid_m / 2.0;
        let length: f64 = legs.windows(2).map(|leg| base::distance(leg[0], leg[1])).sum();
        steps_for(length, step)?;
        let mut waypoints = vec![self.configuration()];
        for leg in legs.windows(2) {
            let steps = steps_for(base::distance(leg[0], leg[1]), step)?;
            for i in 1..=steps {
                let s = i as f64 / steps as f64;
                let at = Vec3::new(
                    leg[0][0] + (leg[1][0] - leg[0][0]) * s,
                    leg[0][1] + (leg[1][1] - leg[0][1]) * s,
                    self.base.z,
                );
                waypoints.push(Configuration { base: at, joints: self.joints });
            }
        }
        Some(Plan { waypoints, duration_s: base.path_duration_s(legs, loaded) })
    }

    /// The airframe centre that puts the UAV's tool centre point at `tool`.
    pub fn body_for_tool(&self, tool: Vec3) -> Vec3 {
        let below = self.description.flight.as_ref().map_or(0.0, |f| f.body_size_m[2] / 2.0);
        tool + Vec3::new(0.0, 0.0, below + self.description.tool.length_m)
    }

    /// Plans a straight flight of the airframe to `body`, checking the altitude limits.
    pub fn plan_flight(&self, function: &str, body: Vec3) -> Result<Plan, ActionError> {
        let Some(flight) = self.description.flight.as_ref() else {
            return Err(self.not_a("UAV", function));
        };
        let half = flight.body_size_m[2] / 2.0;
        let underside = body.z - half;
        if underside > flight.max_altitude_m {
            return Err(ActionError::new(
                ActionErrorKind::LimitExceeded,
                format!(
                    "{function}() would take the airframe's underside to {underside:.3} m, above the {} m ceiling",
                    flight.max_altitude_m
                ),
            ));
        }
        if self.airborne && underside < flight.min_altitude_m - 1e-9 {
            return Err(ActionError::new(
                ActionErrorKind::LimitExceeded,
                format!(
                    "{function}() would take the airframe's underside down to {underside:.3} m, below the {} m minimum flight altitude (use land() to land)",
                    flight.min_altitude_m
                ),
            ));
        }
        let travel = body - self.base;
        let steps = steps_for(travel.length(), flight.check_step_m)
            .ok_or_else(|| too_long(ActionErrorKind::LimitExceeded, "a flight", travel.length(), "m"))?;
        let waypoints = (0..=steps)
            .map(|i| Configuration { base: self.base + travel * (i as f64 / steps as f64), joints: self.joints })
            .collect();
        let duration_s = flight.flight_duration_s(travel.x.hypot(travel.y), travel.z);
        Ok(Plan { waypoints, duration_s })
    }

    /// A refusal: `function` needs a robot of another type.
    pub fn not_a(&self, needed: &str, function: &str) -> ActionError {
        ActionError::new(
            ActionErrorKind::NotSupported,
            format!(
                "{function}() needs a {needed}; this task's robot {} is {}",
                self.name(),
                self.robot_type().describe()
            ),
        )
    }

    /// Heaviest tool and payload together, kilograms.
    pub fn payload_limit_kg(&self) -> f64 {
        self.description.robot.payload_kg
    }

    /// Whether a point of the world is where the tool can be: reachable by the arm from
    /// where its base stands, or within the UAV's flight envelope.
    pub fn can_reach(&self, target: &Pose) -> Result<(), ActionError> {
        match &self.description.flight {
            Some(flight) => {
                let underside = self.body_for_tool(target.position().to_vec()).z - flight.body_size_m[2] / 2.0;
                if underside < flight.min_altitude_m || underside > flight.max_altitude_m {
                    Err(ActionError::new(
                        ActionErrorKind::LimitExceeded,
                        format!(
                            "the airframe's underside would be at {underside:.3} m, outside the flight altitudes {} to {} m",
                            flight.min_altitude_m, flight.max_altitude_m
                        ),
                    ))
                } else {
                    Ok(())
                }
            }
            None => self.joints_for(target).map(|_| ()),
        }
    }
}

/// The joint that moves most between `a` and `b`, and by how much.
fn largest_step(a: &Joints, b: &Joints) -> Option<(usize, f64)> {
    (0..6).map(|j| (j, (b[j] - a[j]).abs())).max_by(|x, y| x.1.total_cmp(&y.1))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(file: &str) -> Robot {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots").join(file);
        Robot::new(RobotDescription::load(&path).map_err(|e| e.to_string()).expect("the robot file loads"))
    }

    fn irb6700() -> Robot {
        load("abb-irb6700-235-265.toml")
    }

    #[test]
    fn a_single_joint_move_takes_its_hand_computed_time() {
        let robot = irb6700();
        let mut target = robot.joints;
        target[0] += 90f64.to_radians();
        // Joint 1 at half its 100 °/s and 250 °/s²: 50 °/s, 125 °/s². Ramping to speed
        // takes 0.4 s and 20°, so 90° take 90/50 + 50/125 = 2.2 s.
        let plan = robot.plan_joints("move_joints", target).expect("within limits");
        assert!((plan.duration_s - 2.2).abs() < 1e-9, "{}", plan.duration_s);
    }

    #[test]
    fn a_straight_move_down_is_timed_by_the_tool_speed() {
        let robot = irb6700();
        let start = robot.tool_pose();
        // 0.3 m at 0.5 m/s with 1 m/s²: 0.5 s of ramps, 0.05 m of them each way, 1.1 s
        // (the speed profile over the 5 mm samples is within a millisecond of it).
        let plan = robot.plan_linear("move_to", &start.raised(-0.3), None).expect("reachable");
        assert!((plan.duration_s - 1.1).abs() < 1e-3, "{}", plan.duration_s);
        let end = robot.tool_pose_at(&plan.end().expect("a plan has points"));
        assert!((end.z - (start.z - 0.3)).abs() < 1e-9);
    }

    #[test]
    fn a_straight_line_whose_wrist_turns_fast_takes_as_long_as_the_wrist_needs() {
        let robot = irb6700();
        let arm = robot.description.arm.as_ref().expect("an arm");
        // 0.1 m of tool travel in 20 steps, during which joint 4 turns 0.09 rad a step,
        // as near a wrist singularity: 1.8 rad in all.
        let path: Vec<Joints> = (0..=20)
            .map(|i| {
                let mut q = robot.joints;
                q[3] += 0.09 * i as f64;
                q
            })
            .collect();
        let duration = arm.straight_line_duration(&path, 0.1, 0.0, arm.motion.linear_speed_m_s);
        let joint_4 = &arm.joints[3];
        let fastest = joint_4.max_speed_deg_s.to_radians() * arm.motion.speed_scaling;
        assert!(duration >= 1.8 / fastest, "{duration} s; joint 4 needs at least {} s", 1.8 / fastest);
        // The tool alone would need well under a second.
        assert!(trapezoid(0.1, arm.motion.linear_speed_m_s, arm.motion.linear_accel_m_s2) < 0.7);
    }

    #[test]
    fn a_straight_line_whose_wrist_reverses_midway_stops_the_wrist_first() {
        let robot = irb6700();
        let arm = robot.description.arm.as_ref().expect("an arm");
        // 0.1 m of tool travel in 200 steps, during which joint 4 turns 0.9 rad one way
        // and 0.9 rad back, as through a wrist flip.
        let path: Vec<Joints> = (0..=200_i32)
            .map(|i| {
                let mut q = robot.joints;
                q[3] += 0.009 * f64::from(100 - (100 - i).abs());
                q
            })
            .collect();
        let duration = arm.straight_line_duration(&path, 0.1, 0.0, arm.motion.linear_speed_m_s);
        let joint_4 = &arm.joints[3];
        let scaling = arm.motion.speed_scaling;
        let (speed, accel) =
            (joint_4.max_speed_deg_s.to_radians() * scaling, joint_4.max_accel_deg_s2.to_radians() * scaling);
        // Out and back as two rest-to-rest moves of 0.9 rad, less what passing the turn
        // (within one step) at the speed it allows saves: at most v_c/a each side.
        // Turning at full speed would save the v/a of stopping and starting again (one
        // move of 1.8 rad).
        let passing = 1.8 * super::motion::slope_turn_rate(1.8, -1.8, 0.01, accel);
        let stop_and_go = 2.0 * trapezoid(0.9, speed, accel) - 2.0 * passing / accel;
        assert!(duration > stop_and_go - 0.01, "{duration} s; stopping to reverse takes {stop_and_go} s");
        assert!(duration > trapezoid(1.8, speed, accel) + 0.8 * speed / accel, "{duration} s");
    }

    fn trapezoid(distance: f64, speed: f64, accel: f64) -> f64 {
        super::motion::trapezoid_duration(distance, speed, accel)
    }

    #[test]
    fn the_inverse_picks_the_nearest_solution_within_limits_of_all_eight() {
        let robot = irb6700();
        let arm = robot.description.arm.as_ref().expect("an arm");
        let opw = match &arm.solver {
            arm::Solver::ClosedForm(opw) => Some(opw),
            arm::Solver::Numeric { .. } => None,
        }
        .expect("the IRB6700 has a closed-form inverse");
        // Deterministic spread of poses and of the joints they are solved near, some
        // beyond the limits (so that the nearest can be outside them).
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut unit = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..3000 {
            let q: Joints = std::array::from_fn(|_| (unit() - 0.5) * 6.0);
            let near: Joints = std::array::from_fn(|i| q[i] + (unit() - 0.5) * 2.0);
            let flange = opw.forward(&q);
            let exhaustive = opw
                .inverse(&flange, &near)
                .into_iter()
                .map(|s| std::array::from_fn(|i| near[i] + crate::geometry::wrap_angle(s[i] - near[i])))
                .filter(|s| arm.within_limits(s))
                .map(|s: Joints| (s.iter().zip(&near).map(|(a, b)| (a - b).powi(2)).sum::<f64>(), s))
                .fold(None, |best: Option<(f64, Joints)>, (d, s)| match best {
                    Some((bd, _)) if bd <= d => best,
                    _ => Some((d, s)),
                });
            let nearest = exhaustive.map(|(_, s)| s);
            assert_eq!(arm.solve(&flange, &near).ok(), nearest, "{q:?} near {near:?}");
        }
    }

    #[test]
    fn a_joint_target_beyond_its_limit_is_refused_naming_the_joint() {
        let robot = irb6700();
        let mut target = robot.joints;
        target[1] = 90f64.to_radians();
        let error = robot.plan_joints("move_joints", target).expect_err("joint 2 stops at 85°");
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
        let error = robot.plan_linear("move_to", &far, None).expect_err("the line leaves the reach");
        assert_eq!(error.kind, ActionErrorKind::Unreachable);
        assert!(error.message.starts_with("the end of the straight line is out of reach"), "{}", error.message);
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
        let down = robot.tool_transform().rotation * Vec3::Z;
        assert!((down - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-9);
    }

    #[test]
    fn the_ur5_reaches_poses_by_damped_least_squares_within_a_nanometre() {
        let robot = load("ur5-mobile.toml");
        let arm = robot.description.arm.as_ref().expect("an arm");
        let mut checked = 0;
        for i in 0..200 {
            let q: Joints = std::array::from_fn(|j| robot.joints[j] + (((i * 7 + j * 13) % 23) as f64 / 23.0 - 0.5));
            let flange = arm.chain.forward(&q);
            let solved = arm.solve(&flange, &robot.joints).expect("a pose the arm was at is reachable");
            let back = arm.chain.forward(&solved);
            assert!((back.translation - flange.translation).length() < 1e-9, "{q:?}");
            let (a, b) =
                (crate::geometry::Mat3::from_quat(back.rotation), crate::geometry::Mat3::from_quat(flange.rotation));
            assert!(a.abs_diff_eq(b, 1e-9), "{q:?}: {a:?} vs {b:?}");
            checked += 1;
        }
        assert_eq!(checked, 200);
    }

    #[test]
    fn the_ur5_cannot_reach_past_its_arm_length() {
        let robot = load("ur5-mobile.toml");
        let far = Pose { x: robot.base.x + 1.2, y: robot.base.y, z: robot.base.z, yaw: 0.0, pitch: 0.0, roll: 0.0 };
        let error = robot.joints_for(&far).expect_err("1.2 m is beyond a 0.85 m arm");
        assert_eq!(error.kind, ActionErrorKind::Unreachable, "{}", error.message);
    }

    #[test]
    fn a_straight_line_from_a_robot_far_away_is_refused_before_it_is_planned() {
        let near = Pose { x: 1.3, y: -0.4, z: 1.2, yaw: 0.0, pitch: 0.0, roll: 0.0 };
        // 10,000 km asked for a plan of 96 GB; 1e300 m overflowed the step count.
        for x in [1e7, 1e300, f64::MAX] {
            let mut robot = irb6700();
            robot.base = Vec3::new(x, 0.0, 0.0);
            let error = robot.plan_linear("move_to", &near, None).expect_err("far out of reach");
            assert_eq!(error.kind, ActionErrorKind::Unreachable, "{x}: {}", error.message);
        }
    }

    #[test]
    fn motions_of_more_checked_points_than_the_cap_are_refused() {
        assert_eq!(steps_for(0.0, 0.005), Some(1));
        assert_eq!(steps_for(1.0, 0.005), Some(200));
        assert_eq!(steps_for(1e7, 0.005), None);
        assert_eq!(steps_for(f64::NAN, 0.005), None);
        assert_eq!(steps_for(1.0, 0.0), None);

        let mut drone = load("quadrotor-1kg.toml");
        drone.description.flight.as_mut().expect("a UAV").check_step_m = 1e-9;
        let body = drone.base + Vec3::new(0.0, 0.0, 1.0);
        let error = drone.plan_flight("take_off", body).expect_err("a billion points");
        assert_eq!(error.kind, ActionErrorKind::LimitExceeded);
        assert!(error.message.contains("more than 1000000 checked points"), "{}", error.message);

        let mut mobile = load("ur5-mobile.toml");
        mobile.description.base.as_mut().expect("a base").grid_m = 1e-9;
        assert!(mobile.plan_drive(&[[0.0, 0.0], [1.0, 0.0]], false).is_none());

        let mut arm = irb6700();
        arm.joints[0] = -1e9;
        let error = arm.plan_joints("go_home", arm.description.arm.as_ref().expect("an arm").home);
        assert_eq!(error.expect_err("a billion radians").kind, ActionErrorKind::LimitExceeded);
    }

    #[test]
    fn a_uav_refuses_arm_motions_naming_its_type() {
        let robot = load("quadrotor-1kg.toml");
        let error = robot.plan_linear("move_to", &robot.tool_pose(), None).expect_err("no arm");
        assert_eq!(error.kind, ActionErrorKind::NotSupported);
        assert!(error.message.contains("is a UAV"), "{}", error.message);
    }
}
