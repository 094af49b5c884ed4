//! The six-axis arm of a fixed or mobile robot: its URDF chain and joint limits, its
//! collision links and motion settings, and inverse kinematics: closed form (OPW) for a
//! spherical wrist, damped least squares on the chain for any other wrist.

use std::path::Path;

use serde::Deserialize;

use crate::action::{ActionError, ActionErrorKind};
use crate::geometry::{Transform, Vec3, wrap_angle};
use crate::load::LoadError;
use crate::robot::description::{fraction, positive};
use crate::robot::kinematics::{ArmFrames, Joints, OpwParameters};
use crate::robot::motion::{Interval, path_duration, slope_turn_rate};
use crate::robot::numeric_ik;
use crate::robot::urdf::UrdfChain;

/// The `[arm]` section of a robot file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmFile {
    /// The URDF with the kinematic chain and the joint limits, relative to the robot file.
    urdf: String,
    /// The URDF link at the flange (Z out of the tool mounting face).
    flange_link: String,
    /// Home joint values, degrees.
    home_joints_deg: [f64; 6],
    /// The arm in the OPW parameterisation, for a closed-form inverse; checked against
    /// the URDF. Without it the inverse is numeric.
    opw: Option<OpwParameters>,
    links: LinkSection,
    motion: MotionSection,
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

/// The collision model of the arm: a capsule per link and a cylinder for the column.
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
    /// Tool speed of the contact modes (slide and lift), m/s.
    #[serde(default = "default_contact_speed")]
    pub contact_speed_m_s: f64,
    /// Largest step between checked points of a motion, metres of tool travel.
    pub check_step_m: f64,
}

fn default_contact_speed() -> f64 {
    0.1
}

/// How the inverse kinematics is solved.
#[derive(Clone, Debug)]
pub enum Solver {
    ClosedForm(OpwParameters),
    Numeric {
        /// An upper bound of the distance from joint 2's axis to the flange, metres:
        /// a target beyond it is out of reach without iterating.
        reach_m: f64,
        /// Joint 2's origin at home: it turns on a circle of this radius and height about
        /// joint 1's axis (found once here, not on every solve).
        shoulder_radius_m: f64,
        shoulder_height_m: f64,
    },
}

/// An arm, loaded and checked.
#[derive(Clone, Debug)]
pub struct Arm {
    pub chain: UrdfChain,
    pub solver: Solver,
    pub joints: Vec<JointLimits>,
    pub links: LinkSection,
    pub motion: MotionSection,
    pub home: Joints,
}

impl Arm {
    /// The arm of a robot file, with the URDF it names (relative to `robot_file`).
    pub fn load(file: ArmFile, robot_file: &Path) -> Result<Self, LoadError> {
        let invalid = |(field, problem): (String, String)| LoadError::Invalid {
            path: robot_file.to_path_buf(),
            field: format!("arm.{field}"),
            problem,
        };
        crate::load::check_extension("urdf", &file.urdf, "urdf").map_err(invalid)?;
        let urdf_path = robot_file.parent().unwrap_or(Path::new(".")).join(&file.urdf);
        let chain = UrdfChain::load(&urdf_path, &file.flange_link)?;
        let joints = joint_limits(&chain, &file.motion.joint_accel_deg_s2)
            .map_err(|(field, problem)| LoadError::Invalid { path: urdf_path.clone(), field, problem })?;
        let solver = match file.opw {
            Some(opw) => {
                check_opw_matches_the_chain(&opw, &chain).map_err(invalid)?;
                Solver::ClosedForm(opw)
            }
            None => {
                let home = file.home_joints_deg.map(f64::to_radians);
                let shoulder = chain.frames(&home).0.get(1).map_or(Vec3::ZERO, |(origin, _)| *origin);
                Solver::Numeric {
                    reach_m: reach_bound(&chain),
                    shoulder_radius_m: shoulder.x.hypot(shoulder.y),
                    shoulder_height_m: shoulder.z,
                }
            }
        };
        let arm = Arm {
            chain,
            solver,
            joints,
            links: file.links,
            motion: file.motion,
            home: file.home_joints_deg.map(f64::to_radians),
        };
        arm.validate(&file.home_joints_deg).map_err(invalid)?;
        Ok(arm)
    }

    fn validate(&self, home_deg: &[f64; 6]) -> Result<(), (String, String)> {
        for (i, joint) in self.joints.iter().enumerate() {
            positive(&format!("motion.joint_accel_deg_s2[{i}]"), joint.max_accel_deg_s2)?;
            if !(joint.min_deg..=joint.max_deg).contains(&home_deg[i]) {
                return Err((
                    format!("home_joints_deg[{i}]"),
                    format!("{}° is outside the joint's limits", home_deg[i]),
                ));
            }
        }
        let motion = &self.motion;
        for (field, value) in [
            ("motion.speed_scaling", motion.speed_scaling),
            ("motion.linear_speed_m_s", motion.linear_speed_m_s),
            ("motion.linear_accel_m_s2", motion.linear_accel_m_s2),
            ("motion.angular_speed_rad_s", motion.angular_speed_rad_s),
            ("motion.contact_speed_m_s", motion.contact_speed_m_s),
            ("motion.check_step_m", motion.check_step_m),
        ] {
            positive(field, value)?;
        }
        fraction("motion.speed_scaling", motion.speed_scaling)
    }

    /// The arm's frames for joints `q`, with its base at `base` (not rotated).
    pub fn frames(&self, q: &Joints, base: Vec3) -> ArmFrames {
        let mut frames = match &self.solver {
            Solver::ClosedForm(opw) => opw.frames(q),
            Solver::Numeric { .. } => chain_frames(&self.chain, q),
        };
        for origin in &mut frames.joint_origins {
            *origin += base;
        }
        frames.forearm_start += base;
        frames.wrist_centre += base;
        frames.flange.translation += base;
        frames
    }

    /// The joints within limits that put the flange at `flange` (relative to the arm's
    /// base), nearest to `near`.
    pub fn solve(&self, flange: &Transform, near: &Joints) -> Result<Joints, ActionError> {
        let mut nearest = Nearest { arm: self, near, within: None, outside: None };
        match &self.solver {
            Solver::ClosedForm(opw) => {
                let arms = opw.arm_solutions(flange);
                for arm in arms.each() {
                    // A wrist changes joints 4–6 only: an arm solution whose first three
                    // joints are already no nearer than the best so far has nothing to offer.
                    let first_three: [f64; 3] =
                        std::array::from_fn(|i| unwrap_one(opw.joint_value(i, arm[i]), near[i]));
                    if nearest.cannot_improve(&first_three) {
                        continue;
                    }
                    for candidate in opw.wrist_solutions(&arms, arm, near).into_iter().flatten() {
                        nearest.offer(unwrap_near(&candidate, near));
                    }
                }
            }
            Solver::Numeric { reach_m, shoulder_radius_m, shoulder_height_m } => {
                let t = flange.translation;
                let from_circle = (t.x.hypot(t.y) - shoulder_radius_m).hypot(t.z - shoulder_height_m);
                if from_circle <= *reach_m {
                    for candidate in
                        numeric_ik::solutions(&self.chain, flange, near, &self.home, |q| self.within_limits(q))
                    {
                        nearest.offer(candidate);
                    }
                }
            }
        }
        nearest.chosen()
    }

    /// The first joint outside its limits.
    fn violating_joint(&self, q: &Joints) -> Option<(usize, f64)> {
        self.joints.iter().zip(q).enumerate().find_map(|(i, (limits, value))| {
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
            let limits = &self.joints[i];
            format!(
                "{} would be at {degrees:.1}°, its range is {:.1}° to {:.1}°",
                limits.name, limits.min_deg, limits.max_deg
            )
        })
    }

    /// The time each joint needs to travel its share of the path at its scaled speed and
    /// acceleration; the slowest joint sets the pace for all.
    pub fn joint_path_duration<'a>(&self, path: impl Iterator<Item = &'a Joints> + Clone) -> f64 {
        let scaling = self.motion.speed_scaling;
        (0..6)
            .map(|j| {
                let values = path.clone().map(|q| q[j]);
                let travel: f64 = values.clone().zip(values.skip(1)).map(|(a, b)| (b - a).abs()).sum();
                let limits = &self.joints[j];
                crate::robot::motion::trapezoid_duration(
                    travel,
                    limits.max_speed_deg_s.to_radians() * scaling,
                    limits.max_accel_deg_s2.to_radians() * scaling,
                )
            })
            .fold(0.0, f64::max)
    }
}

impl Arm {
    /// Duration of a straight line sampled at `path` (uniform steps of `length` metres of
    /// tool travel and `angle` radians of its turn), at `speed` m/s: each step no faster
    /// than the tool's speed and acceleration, nor than what any joint can follow, and
    /// each sample no faster than every joint's turn of slope there allows (near a
    /// wrist flip a joint stops and reverses between two samples).
    pub fn straight_line_duration(&self, path: &[Joints], length: f64, angle: f64, speed: f64) -> f64 {
        let steps = path.len().saturating_sub(1);
        if steps == 0 {
            return 0.0;
        }
        let motion = &self.motion;
        let du = 1.0 / steps as f64;
        // The tool's own limits, as rates and accelerations of the path parameter u ∈ [0, 1].
        let mut tool_rate = f64::INFINITY;
        let mut tool_accel = f64::INFINITY;
        if length > 0.0 {
            tool_rate = tool_rate.min(speed / length);
            tool_accel = tool_accel.min(motion.linear_accel_m_s2 / length);
        }
        if angle > 0.0 {
            tool_rate = tool_rate.min(motion.angular_speed_rad_s / angle);
            tool_accel = tool_accel.min(2.0 * motion.angular_speed_rad_s / angle);
        }
        let scaling = motion.speed_scaling;
        // Each step's joint slopes (radians per unit of u); a step where neither the
        // tool nor any joint moves takes no time and is left out.
        let slopes: Vec<Joints> = path
            .windows(2)
            .map(|pair| std::array::from_fn(|j| (pair[1][j] - pair[0][j]) / du))
            .filter(|slope: &Joints| tool_rate.is_finite() || slope.iter().any(|s| *s != 0.0))
            .collect();
        let intervals: Vec<Interval> = slopes
            .iter()
            .enumerate()
            .map(|(k, slope)| {
                let (mut rate, mut accel) = (tool_rate, tool_accel);
                let mut at_start = f64::INFINITY;
                for (j, limits) in self.joints.iter().enumerate() {
                    let joint_accel = limits.max_accel_deg_s2.to_radians() * scaling;
                    let steepness = slope[j].abs();
                    if steepness > 0.0 {
                        rate = rate.min(limits.max_speed_deg_s.to_radians() * scaling / steepness);
                        accel = accel.min(joint_accel / steepness);
                    }
                    if let Some(before) = k.checked_sub(1).map(|i| slopes[i][j]) {
                        at_start = at_start.min(slope_turn_rate(before, slope[j], 2.0 * du, joint_accel));
                    }
                }
                Interval { length: du, max_rate: rate, max_accel: accel, max_rate_at_start: at_start }
            })
            .collect();
        path_duration(&intervals)
    }
}

/// Each angle moved by whole turns to lie nearest `near` (joints with more than a turn
/// of range can reach the same pose several ways).
fn unwrap_near(q: &Joints, near: &Joints) -> Joints {
    std::array::from_fn(|i| unwrap_one(q[i], near[i]))
}

/// One angle moved by whole turns to lie nearest `near`.
fn unwrap_one(angle: f64, near: f64) -> f64 {
    near + wrap_angle(angle - near)
}

/// The sum of squared differences of the joints `a` and `b` have (the shorter's count):
/// on a prefix of two solutions' joints it never exceeds their whole sum, as every
/// term is non-negative and added in the same order.
fn squared_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| (a - b).powi(2)).sum()
}

/// The inverse kinematics' choice: the candidate nearest `near` within the joint limits,
/// and, for the error when there is none, the nearest outside them. Ties keep the
/// candidate offered first.
struct Nearest<'a> {
    arm: &'a Arm,
    near: &'a Joints,
    within: Option<(f64, Joints)>,
    outside: Option<(f64, Joints)>,
}

impl Nearest<'_> {
    fn offer(&mut self, candidate: Joints) {
        let distance = squared_distance(&candidate, self.near);
        let slot = if self.arm.within_limits(&candidate) { &mut self.within } else { &mut self.outside };
        if slot.as_ref().is_none_or(|(d, _)| distance < *d) {
            *slot = Some((distance, candidate));
        }
    }

    /// Whether no candidate that starts with the joint values `prefix` can be chosen:
    /// one within limits is already at least that near (and the nearest outside the
    /// limits only matters when none is within them).
    fn cannot_improve(&self, prefix: &[f64]) -> bool {
        self.within.as_ref().is_some_and(|(d, _)| squared_distance(prefix, self.near) >= *d)
    }

    fn chosen(self) -> Result<Joints, ActionError> {
        match (self.within, self.outside) {
            (Some((_, joints)), _) => Ok(joints),
            (None, None) => {
                Err(ActionError::new(ActionErrorKind::Unreachable, "out of the arm's reach in that orientation"))
            }
            (None, Some((_, violation))) => Err(ActionError::new(
                ActionErrorKind::LimitExceeded,
                format!(
                    "every arm configuration that reaches it breaks a joint limit: {}",
                    self.arm.limit_violation(&violation).unwrap_or_default()
                ),
            )),
        }
    }
}

/// The frames of a chain arm: its joints' origins, the elbow's end at joint 4 and the
/// wrist at joint 5.
fn chain_frames(chain: &UrdfChain, q: &Joints) -> ArmFrames {
    let (axes, flange) = chain.frames(q);
    let origin = |i: usize| axes.get(i).map_or(flange.translation, |(o, _)| *o);
    let axis = |i: usize| axes.get(i).map_or(Vec3::Z, |(_, a)| *a);
    ArmFrames {
        joint_origins: std::array::from_fn(origin),
        joint_axes: std::array::from_fn(axis),
        forearm_start: origin(3),
        wrist_centre: origin(4),
        flange,
    }
}

/// The sum of the chain's link lengths beyond joint 2: no pose farther from joint 2's
/// axis can be reached.
fn reach_bound(chain: &UrdfChain) -> f64 {
    let (axes, flange) = chain.frames(&[0.0; 6]);
    let mut points: Vec<Vec3> = axes.iter().skip(1).map(|(o, _)| *o).collect();
    points.push(flange.translation);
    points.windows(2).map(|w| (w[1] - w[0]).length()).sum()
}

/// The OPW parameters must describe the same arm as the URDF chain: their flange
/// poses are compared over a spread of joint values.
fn check_opw_matches_the_chain(opw: &OpwParameters, chain: &UrdfChain) -> Result<(), (String, String)> {
    const SAMPLES: [[f64; 6]; 4] = [
        [0.0; 6],
        [0.4, -0.3, 0.5, 1.0, -0.8, 2.0],
        [-1.2, 0.6, -1.1, -2.5, 1.3, -0.7],
        [2.0, 0.2, 0.9, 0.3, 0.4, 5.0],
    ];
    for q in SAMPLES {
        let closed = opw.forward(&q);
        let urdf = chain.forward(&q);
        let apart = (closed.translation - urdf.translation).length();
        let turned = closed.rotation.angle_between(urdf.rotation);
        if apart > 1e-6 || turned > 1e-4 {
            return Err((
                "opw".into(),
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
