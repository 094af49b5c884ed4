//! The energy model of an arm, documented here because the report's `energy_j` comes
//! from it:
//!
//!   E = P_idle · T  +  Σ_motions Σ_steps Σ_joints |τ_j · Δq_j| / η
//!
//! P_idle (the controller, the drives holding the arm) is drawn the whole working time
//! T. The second term is the mechanical work of the joint drives against gravity:
//! τ_j is the gravity torque about joint j from the link masses beyond it (each at the
//! middle of its link), the tool and the payload (at the tool centre point), evaluated
//! at the middle of each checked step of the motion, and Δq_j is the joint's travel in
//! that step. Work done and work absorbed both cost energy (no regeneration); η is
//! the drives' efficiency. Inertial and friction losses are not modelled.

use crate::geometry::Vec3;
use crate::robot::Robot;
use crate::robot::kinematics::Joints;

const GRAVITY_M_S2: f64 = 9.81;

/// Electrical energy of the mechanical work along `waypoints`, joules, carrying
/// `payload_kg` at the tool.
pub fn motion_work_j(robot: &Robot, waypoints: &[Joints], payload_kg: f64) -> f64 {
    let efficiency = robot.description.energy.drive_efficiency;
    let work: f64 = waypoints
        .windows(2)
        .map(|step| {
            let middle: Joints = std::array::from_fn(|j| (step[0][j] + step[1][j]) / 2.0);
            let torques = gravity_torques(robot, &middle, payload_kg);
            (0..6).map(|j| (torques[j] * (step[1][j] - step[0][j])).abs()).sum::<f64>()
        })
        .sum();
    work / efficiency
}

/// Idle energy over `seconds`, joules.
pub fn idle_energy_j(robot: &Robot, seconds: f64) -> f64 {
    robot.description.energy.idle_power_w * seconds
}

/// Gravity torque about each joint at joints `q`, newton-metres.
pub fn gravity_torques(robot: &Robot, q: &Joints, payload_kg: f64) -> [f64; 6] {
    let frames = robot.frames(q);
    let [column, upper_arm, forearm, wrist] = robot.description.links.masses_kg;
    let [base, shoulder, elbow, ..] = frames.joint_origins;
    let tool = robot.tool_at(&frames).translation;
    // (mass, position, first joint it does not hang beyond): a mass moves with joints 1..=n.
    let masses = [
        (column, (base + shoulder) / 2.0, 1),
        (upper_arm, (shoulder + elbow) / 2.0, 2),
        (forearm, (elbow + frames.wrist_centre) / 2.0, 3),
        (wrist, frames.wrist_centre, 5),
        (robot.description.tool.mass_kg + payload_kg, tool, 6),
    ];
    std::array::from_fn(|j| {
        let origin = frames.joint_origins[j];
        let axis = frames.joint_axes[j];
        masses
            .iter()
            .filter(|(_, _, moved_by)| j < *moved_by)
            .map(|(mass, position, _)| (*position - origin).cross(Vec3::new(0.0, 0.0, -mass * GRAVITY_M_S2)).dot(axis))
            .sum()
    })
}
