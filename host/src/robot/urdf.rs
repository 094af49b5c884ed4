//! The part of URDF a serial arm needs: the chain of joints from the base link to the
//! flange, with each joint's origin, axis and limits. Robot files name a URDF for the
//! chain; the OPW parameters used for inverse kinematics are checked against it.

use std::path::Path;

use crate::geometry::{EulerRot, Quat, Transform, Vec3};
use crate::load::{self, LoadError};

/// One joint of the chain.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfJoint {
    pub name: String,
    /// Transform from the parent link's frame to the joint frame at zero.
    pub origin: Transform,
    /// Rotation axis in the joint frame (unit); `None` for a fixed joint.
    pub axis: Option<Vec3>,
    /// Lower and upper position limits, radians, and top speed, rad/s (revolute only).
    pub limits: Option<(f64, f64, f64)>,
}

/// The joints from the root link to `tip`, in order.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfChain {
    pub joints: Vec<UrdfJoint>,
}

impl UrdfChain {
    /// Reads the chain that ends at link `tip` from a URDF file.
    pub fn load(path: &Path, tip: &str) -> Result<Self, LoadError> {
        let text = load::text_file(path)?;
        parse(&text, tip).map_err(|(field, problem)| LoadError::Invalid { path: path.to_path_buf(), field, problem })
    }

    /// The revolute joints, in chain order.
    pub fn revolute(&self) -> impl Iterator<Item = &UrdfJoint> {
        self.joints.iter().filter(|j| j.axis.is_some())
    }

    /// The tip link's pose for the revolute joints' values `q`, relative to the root.
    pub fn forward(&self, q: &[f64]) -> Transform {
        self.frames(q).1
    }

    /// Each revolute joint's origin and unit axis, and the tip link's pose, for the
    /// joints' values `q`, relative to the root (what a Jacobian needs).
    pub fn frames(&self, q: &[f64]) -> (Vec<(Vec3, Vec3)>, Transform) {
        let mut values = q.iter();
        let mut axes = Vec::with_capacity(q.len());
        let tip = self.joints.iter().fold(Transform::IDENTITY, |pose, joint| {
            let at = pose * joint.origin;
            let turn = match joint.axis {
                Some(axis) => {
                    axes.push((at.translation, at.rotation * axis));
                    Quat::from_axis_angle(axis, values.next().copied().unwrap_or(0.0))
                }
                None => Quat::IDENTITY,
            };
            at * Transform::from_rotation(turn)
        });
        (axes, tip)
    }
}

type Problem = (String, String);

fn parse(text: &str, tip: &str) -> Result<UrdfChain, Problem> {
    let document = roxmltree::Document::parse(text).map_err(|e| ("xml".to_owned(), e.to_string()))?;
    let joints: Vec<roxmltree::Node> = document.root_element().children().filter(|n| n.has_tag_name("joint")).collect();
    // Walk from the tip to the root: each link has at most one parent joint.
    let mut chain = Vec::new();
    let mut link = tip.to_owned();
    while let Some(node) = joints.iter().find(|j| child_link(j).as_deref() == Some(link.as_str())) {
        if chain.len() > joints.len() {
            return Err(("joint".into(), "the joints form a loop".into()));
        }
        chain.push(parse_joint(node)?);
        link = node
            .children()
            .find(|n| n.has_tag_name("parent"))
            .and_then(|p| p.attribute("link"))
            .map(str::to_owned)
            .ok_or_else(|| (joint_field(node, "parent"), "is missing".to_owned()))?;
    }
    if chain.is_empty() {
        return Err(("link".into(), format!("no joint leads to the link `{tip}`")));
    }
    chain.reverse();
    Ok(UrdfChain { joints: chain })
}

fn child_link(joint: &roxmltree::Node) -> Option<String> {
    joint.children().find(|n| n.has_tag_name("child")).and_then(|c| c.attribute("link")).map(str::to_owned)
}

fn joint_field(joint: &roxmltree::Node, what: &str) -> String {
    format!("joint `{}` {what}", joint.attribute("name").unwrap_or("?"))
}

fn parse_joint(node: &roxmltree::Node) -> Result<UrdfJoint, Problem> {
    let name = node.attribute("name").unwrap_or("?").to_owned();
    let kind = node.attribute("type").unwrap_or("");
    let element = |tag: &str| node.children().find(|n| n.has_tag_name(tag));
    let origin = element("origin");
    let xyz = vector(node, origin.and_then(|o| o.attribute("xyz")), "origin xyz")?.unwrap_or(Vec3::ZERO);
    let rpy = vector(node, origin.and_then(|o| o.attribute("rpy")), "origin rpy")?.unwrap_or(Vec3::ZERO);
    // URDF's rpy: roll about X, then pitch about Y, then yaw about Z, in fixed axes.
    let rotation = Quat::from_euler(EulerRot::ZYX, rpy.z, rpy.y, rpy.x);
    let (axis, limits) = match kind {
        "fixed" => (None, None),
        "revolute" => {
            let axis = vector(node, element("axis").and_then(|a| a.attribute("xyz")), "axis xyz")?.unwrap_or(Vec3::X);
            if axis.length() < 1e-9 {
                return Err((joint_field(node, "axis"), "must not be zero".into()));
            }
            let limit = element("limit").ok_or_else(|| (joint_field(node, "limit"), "is missing".to_owned()))?;
            let number = |attribute: &str| {
                limit
                    .attribute(attribute)
                    .and_then(|v| v.trim().parse::<f64>().ok())
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| (joint_field(node, &format!("limit {attribute}")), "must be a number".to_owned()))
            };
            let (lower, upper, velocity) = (number("lower")?, number("upper")?, number("velocity")?);
            if lower >= upper || velocity <= 0.0 {
                return Err((joint_field(node, "limit"), "needs lower < upper and a positive velocity".into()));
            }
            (Some(axis.normalize()), Some((lower, upper, velocity)))
        }
        other => return Err((joint_field(node, "type"), format!("`{other}` is not supported (revolute or fixed)"))),
    };
    Ok(UrdfJoint { name, origin: Transform::from_parts(xyz, rotation), axis, limits })
}

/// Three numbers separated by spaces.
fn vector(node: &roxmltree::Node, text: Option<&str>, what: &str) -> Result<Option<Vec3>, Problem> {
    let Some(text) = text else { return Ok(None) };
    let numbers: Vec<f64> = text.split_whitespace().filter_map(|v| v.parse().ok()).collect();
    match numbers[..] {
        [x, y, z] if numbers.iter().all(|v| v.is_finite()) => Ok(Some(Vec3::new(x, y, z))),
        _ => Err((joint_field(node, what), format!("must be three numbers, got {text:?}"))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::RobotDescription;

    #[test]
    fn the_irb6700_urdf_and_its_opw_parameters_are_the_same_arm_everywhere() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots/abb-irb6700-235-265.toml");
        let robot = RobotDescription::load(&path).expect("the IRB6700 loads");
        let arm = robot.arm.expect("an arm");
        let opw = match &arm.solver {
            crate::robot::arm::Solver::ClosedForm(opw) => Some(opw),
            crate::robot::arm::Solver::Numeric { .. } => None,
        }
        .expect("the IRB6700 has OPW parameters");
        for i in 0..500 {
            let q: [f64; 6] = std::array::from_fn(|j| ((i * 7 + j * 13) % 97) as f64 / 97.0 * 6.0 - 3.0);
            let (opw, urdf) = (opw.forward(&q), arm.chain.forward(&q));
            assert!((opw.translation - urdf.translation).length() < 1e-9, "{q:?}");
            let (a, b) =
                (crate::geometry::Mat3::from_quat(opw.rotation), crate::geometry::Mat3::from_quat(urdf.rotation));
            assert!((a - b).to_cols_array().iter().all(|v| v.abs() < 1e-9), "{q:?}");
        }
    }

    #[test]
    fn a_tip_link_that_no_joint_reaches_is_an_error() {
        let error = parse("<robot><link name=\"a\"/></robot>", "tool0").expect_err("no chain");
        assert_eq!(error, ("link".to_owned(), "no joint leads to the link `tool0`".to_owned()));
    }
}
