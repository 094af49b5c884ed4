//! The robot against itself: which pairs of its own bodies the sweep tests. A link is
//! joined to the one it hangs from, so neighbours in the kinematic chain (one link
//! apart, or parts of the same link) are never tested; nor are bodies that already
//! touch with the arm at its home joints (how the robot's description builds it, not a
//! collision). Every other pair is: the held piece, the effector and each link against
//! the links farther down the chain, and a mobile manipulator's arm and load against its
//! wheeled base (whose box covers its wheels).

use super::collision::{self, Body, Clearance, Contact};
use crate::robot::{Configuration, Robot};

/// How many turns of the last joint, evenly spread over a full turn, the home pose is
/// tried at (every 15°).
const TURNS_AT_HOME: usize = 24;

/// The pairs of the robot's bodies that may not touch, for one robot in one sweep.
pub struct SelfPairs {
    /// How many bodies the robot has without a held piece.
    own: usize,
    /// For each pair (i, j) of those, whether they touch at home: `own × own`, row-major.
    touching_at_home: Vec<bool>,
}

impl SelfPairs {
    /// The pairs for `robot`, from its bodies at its home joints (where `config`'s base
    /// stands, the gripper open, holding nothing), the last joint turned through a full
    /// turn: a tool spins on its flange, so what touches it at some turn at home (the
    /// wrist's housing, modelled by the forearm's rounded end) is the robot's build.
    pub fn new(robot: &Robot, config: &Configuration) -> Self {
        let home_joints = robot.description.arm.as_ref().map_or(config.joints, |arm| arm.home);
        let mut own = 0;
        let mut touching_at_home = Vec::new();
        for turn in 0..TURNS_AT_HOME {
            let mut joints = home_joints;
            joints[5] += std::f64::consts::TAU * turn as f64 / TURNS_AT_HOME as f64;
            let home = Configuration { joints, ..*config };
            let bodies: Vec<Body> =
                collision::robot_outlines(robot, &home, None, false).into_iter().map(Body::from).collect();
            own = bodies.len();
            touching_at_home.resize(own * own, false);
            for i in 0..own {
                for j in 0..own {
                    touching_at_home[i * own + j] |= i != j && bodies[i].touches(&bodies[j]);
                }
            }
        }
        Self { own, touching_at_home }
    }

    /// Whether bodies `i` and `j` of `bodies` (as the sweep places them, the held piece
    /// last) are tested against each other: each pair once (i < j), not neighbours in
    /// the chain, not touching at home.
    pub fn tested(&self, bodies: &[Body], i: usize, j: usize) -> bool {
        // The capsule model rounds the forearm off at the wrist's centre, where the real
        // arm's wrist housing is: the effector, which turns and bends about that centre,
        // is kept two links from it (the held piece, which reaches farther, is not).
        let apart = if matches!(bodies[j].name, collision::BodyName::Plain(name) if collision::is_tool_part(name)) {
            3
        } else {
            2
        };
        i < j
            && bodies[j].link.abs_diff(bodies[i].link) >= apart
            && !(j < self.own && self.touching_at_home[i * self.own + j])
    }

    /// How far the robot's bodies are from each other, at least, over the tested pairs.
    pub fn clearance(&self, measure: &mut Clearance, bodies: &[Body]) -> f64 {
        measure.measure_pairs(bodies, bodies, |i, j| self.tested(bodies, i, j))
    }

    /// The first tested pair that overlaps, as a contact naming both bodies.
    pub fn first_contact(&self, bodies: &[Body]) -> Option<Contact> {
        let (i, j) = collision::first_touching(bodies, bodies, |i, j| self.tested(bodies, i, j))?;
        Some(Contact {
            part_index: j,
            part: bodies[j].name.to_string(),
            obstacle: format!("the robot's own {}", bodies[i].name),
            own_part_index: Some(i),
        })
    }
}
