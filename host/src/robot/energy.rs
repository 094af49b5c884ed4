//! The energy model of each robot type, documented here because the report's
//! `energy_j` comes from it. Every action costs its standing power for its duration
//! plus the mechanical work of its motion:
//!
//!   E = P_stand · T  +  W / η
//!
//! - Arm: P_stand is the controller with the drives holding the arm (`idle_power_w`);
//!   W = Σ_steps Σ_joints |τ_j · Δq_j|, τ_j the gravity torque about joint j from the link
//!   masses beyond it (each at the middle of its link), the tool and the payload (at the
//!   tool centre point), at the middle of each checked step. Work done and work absorbed
//!   both cost (no regeneration). Inertial and friction losses are not modelled.
//! - Wheeled base: W = c_rr · m · g · d (rolling) + Σ_legs ½ · m · v_peak² (speeding up;
//!   braking is not regenerated), m the base with arm, tool and payload.
//! - UAV: P_stand in the air is the avionics plus the hover power of
//!   [`FlightSection::hover_power_w`](crate::robot::flight::FlightSection::hover_power_w),
//!   which grows with the carried mass; W = m · g · Δz for every climb. On the ground only
//!   the avionics draw.

use crate::geometry::Vec3;
use crate::robot::flight::GRAVITY_M_S2;
use crate::robot::kinematics::Joints;
use crate::robot::{Configuration, Robot};

/// Electrical energy of the mechanical work along `waypoints`, joules, carrying
/// `payload_kg`; the base's legs are given as corner points when it drove.
pub fn motion_work_j(robot: &Robot, waypoints: &[Configuration], payload_kg: f64, legs: &[[f64; 2]]) -> f64 {
    let description = &robot.description;
    let carried = description.tool.mass_kg + payload_kg;
    let mut work = 0.0;
    if description.arm.is_some() {
        work += waypoints
            .windows(2)
            .map(|step| {
                let joints: Joints = std::array::from_fn(|j| (step[0].joints[j] + step[1].joints[j]) / 2.0);
                let middle = Configuration { base: step[0].base, joints };
                let torques = gravity_torques(robot, &middle, payload_kg);
                (0..6).map(|j| (torques[j] * (step[1].joints[j] - step[0].joints[j])).abs()).sum::<f64>()
            })
            .sum::<f64>();
    }
    if let Some(base) = &description.base
        && legs.len() > 1
    {
        let mass = base.mass_kg + carried;
        let distance: f64 = legs.windows(2).map(|w| crate::robot::base::distance(w[0], w[1])).sum();
        let speeding_up: f64 = base.peak_speeds(legs, payload_kg > 0.0).iter().map(|v| 0.5 * mass * v * v).sum();
        work += base.rolling_resistance * mass * GRAVITY_M_S2 * distance + speeding_up;
    }
    if let Some(flight) = &description.flight {
        let mass = flight.mass_kg + carried;
        let climb: f64 = waypoints.windows(2).map(|w| (w[1].base.z - w[0].base.z).max(0.0)).sum();
        work += mass * GRAVITY_M_S2 * climb;
    }
    work / description.energy.drive_efficiency
}

/// What the robot draws standing (or hovering) while carrying `payload_kg`, watts.
pub fn standing_power_w(robot: &Robot, payload_kg: f64) -> f64 {
    let energy = &robot.description.energy;
    match &robot.description.flight {
        Some(flight) if robot.airborne => {
            energy.idle_power_w
                + flight.hover_power_w(robot.description.tool.mass_kg + payload_kg, energy.drive_efficiency)
        }
        _ => energy.idle_power_w,
    }
}

/// Gravity torque about each joint of the arm in `config`, newton-metres (zero
/// without an arm).
pub fn gravity_torques(robot: &Robot, config: &Configuration, payload_kg: f64) -> [f64; 6] {
    let (Some(frames), Some(arm)) = (robot.frames(config), robot.description.arm.as_ref()) else {
        return [0.0; 6];
    };
    let [column, upper_arm, forearm, wrist] = arm.links.masses_kg;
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
