//! `mortar check`: what a task file needs beyond parsing to be solvable: every piece
//! and every target within the robot's reach from above, the right effector for each
//! material, pieces that rest on a table inside their area, and no two pieces in the
//! same place.

use rapier3d_f64::parry::query::intersection_test;
use rapier3d_f64::parry::shape::Cuboid;

use crate::geometry::{Pose, Vec3};
use crate::robot::{Robot, RobotType};
use crate::sim::{Piece, World};
use crate::task::Task;

/// Height above a grasp pose the tool must also reach (the usual safe distance), metres.
const APPROACH_HEIGHT_M: f64 = 0.3;
/// How far a piece may float above or sink into its support and still rest on it, metres.
const REST_TOLERANCE_M: f64 = 0.002;

/// One problem of a task, naming the piece, target or material.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Finding {
    pub subject: String,
    pub problem: String,
}

/// Every problem found in `task`; none means the task can be solved as far as a static
/// check can tell.
pub fn check(task: &Task) -> Vec<Finding> {
    let robot = Robot::new(task.robot.clone());
    let world = World::from_task(&task.file);
    let mut findings = Vec::new();
    let mut add = |subject: String, problem: String| findings.push(Finding { subject, problem });

    for material in &task.file.materials {
        if material.held_by != robot.effector() {
            add(
                format!("material {}", material.kind),
                format!("is held by a {:?} but {} carries a {:?}", material.held_by, robot.name(), robot.effector()),
            );
        }
    }
    let stations: Vec<[f64; 2]> =
        task.file.areas.iter().filter(|a| !a.table).map(|a| [a.center[0], a.center[1]]).collect();
    if robot.robot_type() == RobotType::MobileManipulator && stations.is_empty() {
        add(
            "areas".into(),
            "a mobile manipulator's task needs floor areas (table = false) where its base can stand".into(),
        );
    }
    let unreachable = |pose: &Pose| unreachable(&robot, &stations, pose);
    for (index, object) in task.file.objects.iter().enumerate() {
        let grasp = world.grasp_pose(index);
        if let Some(problem) = unreachable(&grasp) {
            add(format!("object {}", object.name), format!("cannot be picked where it lies: {problem}"));
        }
        let original = Pose::from_array(object.pose);
        if world.pieces[index].pose.position().distance(&original.position()) > REST_TOLERANCE_M {
            add(
                format!("object {}", object.name),
                "does not rest where the file puts it: it falls or slides when the scene settles".into(),
            );
        }
    }
    for target in &task.file.targets {
        let Some(index) = task.file.objects.iter().position(|o| o.name == target.object) else { continue };
        let piece = &world.pieces[index];
        let goal = Pose::from_array(target.pose);
        let offset = piece.grasp_offset();
        let place = Pose { z: goal.z + offset.z, ..goal };
        if let Some(problem) = unreachable(&place) {
            add(format!("target {} ({})", target.order, target.object), format!("cannot be placed: {problem}"));
        }
    }
    for (i, a) in world.pieces.iter().enumerate() {
        for b in &world.pieces[i + 1..] {
            if overlap(a, b) {
                add(format!("objects {} and {}", a.name, b.name), "overlap in storage".into());
            }
        }
    }
    findings
}

/// Whether two pieces share more than a touching face (1 mm).
fn overlap(a: &Piece, b: &Piece) -> bool {
    let shrunk = |p: &Piece| Cuboid::new(p.half_extents() - Vec3::splat(0.001));
    intersection_test(&a.pose.transform(), &shrunk(a), &b.pose.transform(), &shrunk(b)).is_ok_and(|r| r.intersecting)
}

/// Why the tool cannot reach `pose` and the point straight above it, if it cannot: a
/// mobile manipulator may reach it from any of the `stations` its base can stand at.
fn unreachable(robot: &Robot, stations: &[[f64; 2]], pose: &Pose) -> Option<String> {
    [(*pose, ""), (pose.raised(APPROACH_HEIGHT_M), " (0.3 m above it)")].into_iter().find_map(|(point, where_)| {
        if robot.robot_type() != RobotType::MobileManipulator {
            return robot.can_reach(&point).err().map(|e| format!("{}{where_}", e.message));
        }
        let mut standing = robot.clone();
        let reached = stations.iter().any(|[x, y]| {
            standing.base.x = *x;
            standing.base.y = *y;
            standing.can_reach(&point).is_ok()
        });
        (!reached).then(|| format!("no floor area puts it within the arm's reach{where_}"))
    })
}
