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

/// The pairs of the robot's bodies that may not touch, worked out once per robot.
#[derive(Clone, Debug)]
pub struct SelfPairs {
    /// How many bodies the robot has without a held piece.
    own: usize,
    /// For each pair (i, j) of those, whether it is tested: `own × own`, row-major.
    pairs: Vec<bool>,
    /// For each of them, whether it is tested against a held piece (which comes last).
    against_held: Vec<bool>,
}

impl SelfPairs {
    /// The pairs for `robot`, from its bodies at its home joints (where `config`'s base
    /// stands, the gripper open, holding nothing), the last joint turned through a full
    /// turn: a tool spins on its flange, so what touches it at some turn at home (the
    /// wrist's housing, modelled by the forearm's rounded end) is the robot's build.
    /// Neighbours in the chain are never tested; and the capsule model rounds the
    /// forearm off at the wrist's centre, where the real arm's wrist housing is, so the
    /// effector, which turns and bends about that centre, is kept two links from it (the
    /// held piece, which reaches farther, is not).
    pub fn new(robot: &Robot, config: &Configuration) -> Self {
        let home_joints = robot.description.arm.as_ref().map_or(config.joints, |arm| arm.home);
        let place = |turn: usize| {
            let mut joints = home_joints;
            joints[5] += std::f64::consts::TAU * turn as f64 / TURNS_AT_HOME as f64;
            let home = Configuration { joints, ..*config };
            collision::robot_outlines(robot, &home, None, false).into_iter().map(Body::from).collect::<Vec<Body>>()
        };
        let first = place(0);
        let own = first.len();
        let links: Vec<u8> = first.iter().map(|body| body.link).collect();
        let is_tool: Vec<bool> = first
            .iter()
            .map(|body| matches!(body.name, collision::BodyName::Plain(n) if collision::is_tool_part(n)))
            .collect();
        let mut pairs = vec![false; own * own];
        for i in 0..own {
            for j in i + 1..own {
                let apart = if is_tool[j] { 3 } else { 2 };
                pairs[i * own + j] = links[j].abs_diff(links[i]) >= apart;
            }
        }
        for turn in 0..TURNS_AT_HOME {
            let bodies = if turn == 0 { None } else { Some(place(turn)) };
            let bodies = bodies.as_deref().unwrap_or(&first);
            for i in 0..own {
                for j in i + 1..own {
                    if pairs[i * own + j] && bodies[i].touches(&bodies[j]) {
                        pairs[i * own + j] = false;
                    }
                }
            }
        }
        // The held piece hangs one link past the effector.
        let held_link = links.iter().copied().max().map_or(0, |link| link + 1);
        let against_held = links.iter().map(|&link| held_link.abs_diff(link) >= 2).collect();
        Self { own, pairs, against_held }
    }

    /// Whether bodies `i` and `j` of `bodies` (as the sweep places them, the held piece
    /// last) are tested against each other: each pair once (i < j).
    pub fn tested(&self, i: usize, j: usize) -> bool {
        if i >= j {
            false
        } else if j < self.own {
            self.pairs[i * self.own + j]
        } else {
            j == self.own && self.against_held[i]
        }
    }

    /// How far the robot's bodies are from each other, at least, over the tested pairs.
    pub fn clearance(&self, measure: &mut Clearance, bodies: &[Body]) -> f64 {
        measure.measure_pairs(bodies, bodies, |i, j| self.tested(i, j))
    }

    /// The first tested pair that overlaps, as a contact naming both bodies.
    pub fn first_contact(&self, bodies: &[Body]) -> Option<Contact> {
        let (i, j) = collision::first_touching(bodies, bodies, |i, j| self.tested(i, j))?;
        Some(Contact {
            part_index: j,
            part: bodies[j].name.to_string(),
            obstacle: format!("the robot's own {}", bodies[i].name),
            own_part_index: Some(i),
        })
    }
}
