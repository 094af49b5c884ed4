//! Reach and room: whether the tool reaches a pose and the point back along its axis
//! it approaches from, and whether the robot, standing there, or at home, is clear of
//! the tables and obstacles (before any program runs, a task whose approach is blocked
//! cannot be solved safely).

use crate::geometry::{Pose, Vec3};
use crate::policy::collision;
use crate::robot::{Configuration, Robot, RobotType};
use crate::sim::World;

/// How far apart the approach is checked, metres.
const APPROACH_STEP_M: f64 = 0.02;

/// The robot, the floor areas its base may stand on, and the fixed scene.
pub(super) struct Reach<'a> {
    robot: &'a Robot,
    stations: &'a [[f64; 2]],
    fixtures: Vec<collision::Body<'a>>,
    approach_m: f64,
}

impl<'a> Reach<'a> {
    pub fn new(robot: &'a Robot, stations: &'a [[f64; 2]], world: &'a World, approach_m: f64) -> Self {
        Self { robot, stations, fixtures: collision::fixtures(world), approach_m }
    }

    /// What the robot at its home pose, where the task puts it, would touch.
    pub fn home_in_collision(&self) -> Option<String> {
        self.in_collision(&self.robot.configuration(), None)
    }

    /// Why the tool cannot take `pose` from its approach point, if it cannot: either
    /// is out of reach (a mobile manipulator may reach it from any floor area), or the
    /// robot, with the piece it carries there (`carried`: the piece's name, size and
    /// pose, for a place), touches a table or an obstacle somewhere along the approach.
    pub fn problem(&self, pose: &Pose, carried: Option<(&str, [f64; 3], &Pose)>) -> Option<String> {
        let where_ = format!(" ({} m back from it along the tool)", self.approach_m);
        let at_pose = match self.configuration_at(pose) {
            Ok(config) => config,
            Err(problem) => return Some(problem),
        };
        // The approach lies back along the tool's axis: up from a piece held from above,
        // down from one held from below.
        let tool = self.robot.tool_transform_at(&at_pose);
        let axis = tool.rotation * Vec3::Z;
        let back = |distance: f64| Pose {
            x: pose.x - axis.x * distance,
            y: pose.y - axis.y * distance,
            z: pose.z - axis.z * distance,
            ..*pose
        };
        // A piece is set down from above or slid on from the side: where the tool points
        // up (a ceiling tile held from below), what lies back along it, below, is the
        // empty tool's retreat, not the way the piece came.
        let carried = carried.filter(|_| axis.z <= 0.5).map(|(name, size, piece)| collision::Carried {
            name,
            size,
            in_tool: tool.inv_mul(&piece.transform()),
        });
        let steps = (self.approach_m / APPROACH_STEP_M).ceil().max(1.0) as usize;
        for step in 1..=steps {
            let along = self.approach_m * step as f64 / steps as f64;
            let config = match self.configuration_at(&back(along)) {
                Ok(config) => config,
                Err(problem) if step == steps => return Some(format!("{problem}{where_}")),
                Err(_) => continue,
            };
            if let Some(problem) = self.in_collision(&config, carried) {
                return Some(format!("its approach{where_} is blocked {along:.2} m along it: {problem}"));
            }
        }
        None
    }

    /// A configuration that puts the tool at `pose`, or why there is none.
    fn configuration_at(&self, pose: &Pose) -> Result<Configuration, String> {
        let robot = self.robot;
        match robot.robot_type() {
            RobotType::MobileManipulator => {
                let mut standing = robot.clone();
                self.stations
                    .iter()
                    .find_map(|[x, y]| {
                        standing.base.x = *x;
                        standing.base.y = *y;
                        let joints = standing.joints_for(pose).ok()?;
                        Some(Configuration { base: standing.base, joints })
                    })
                    .ok_or_else(|| "no floor area puts it within the arm's reach".to_owned())
            }
            RobotType::Uav => robot
                .can_reach(pose)
                .map_err(|e| e.message)
                .map(|()| Configuration { base: robot.body_for_tool(pose.position().to_vec()), joints: robot.joints }),
            _ => robot.joints_for(pose).map_err(|e| e.message).map(|joints| Configuration { base: robot.base, joints }),
        }
    }

    /// What the robot's bodies in `config`, carrying `carried` (or nothing, the gripper
    /// open), touch among the tables and obstacles, if anything.
    fn in_collision(&self, config: &Configuration, carried: Option<collision::Carried>) -> Option<String> {
        let outlines = collision::robot_outlines(self.robot, config, carried, carried.is_some());
        let bodies: Vec<collision::Body> = outlines.into_iter().map(collision::Body::from).collect();
        collision::first_contact(&bodies, &self.fixtures).map(|contact| {
            match contact.part.strip_prefix(collision::HELD_PREFIX) {
                Some(piece) => format!("the held {piece} would be inside {}", contact.obstacle),
                None => format!("the robot's {} would be inside {}", contact.part, contact.obstacle),
            }
        })
    }
}
