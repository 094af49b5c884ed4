//! Reach and room: whether the tool reaches a pose and the point back along its axis
//! it approaches from, and whether the robot, standing there, or at home, is clear of
//! the tables and obstacles (before any program runs, a task whose approach is blocked
//! cannot be solved safely).

use crate::geometry::{Pose, Vec3};
use crate::policy::collision;
use crate::robot::{Configuration, Robot, RobotType};
use crate::sim::World;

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
        self.in_collision(&self.robot.configuration())
    }

    /// Why the tool cannot take `pose` from its approach point, if it cannot: either
    /// is out of reach (a mobile manipulator may reach it from any floor area), or the
    /// robot at the approach point touches a table or an obstacle.
    pub fn problem(&self, pose: &Pose) -> Option<String> {
        // The approach point lies back along the tool's axis: above a piece held from
        // above, below one held from below.
        let back = pose.transform() * Vec3::new(0.0, 0.0, self.approach_m);
        let approach = Pose { x: back.x, y: back.y, z: back.z, ..*pose };
        let where_ = format!(" ({} m back from it along the tool)", self.approach_m);
        if let Err(problem) = self.configuration_at(pose) {
            return Some(problem);
        }
        match self.configuration_at(&approach) {
            Err(problem) => Some(format!("{problem}{where_}")),
            Ok(config) => {
                self.in_collision(&config).map(|problem| format!("its approach{where_} is blocked: {problem}"))
            }
        }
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

    /// What the robot's bodies in `config` touch among the tables and obstacles, if
    /// anything (holding nothing, the gripper open).
    fn in_collision(&self, config: &Configuration) -> Option<String> {
        let outlines = collision::robot_outlines(self.robot, config, None, false);
        let bodies: Vec<collision::Body> = outlines.into_iter().map(collision::Body::from).collect();
        collision::first_contact(&bodies, &self.fixtures)
            .map(|contact| format!("the robot's {} would be inside {}", contact.part, contact.obstacle))
    }
}
