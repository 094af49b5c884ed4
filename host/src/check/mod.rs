//! `mortar check`: what a task file needs beyond parsing to be solvable, before any
//! program runs: every piece and every target within the robot's reach, with its
//! approach, and that approach and the home pose clear of the scene (reach.rs); the
//! right effector for each material, and a gripper that opens wide enough; pieces that
//! rest where the file puts them, and no two in the same place; targets that neither
//! overlap, nor lie inside a table or an obstacle, nor float (targets.rs).

mod reach;
mod targets;

use std::collections::HashSet;

use crate::geometry::Pose;
use crate::robot::{EffectorKind, Robot, RobotType};
use crate::sim::{Piece, World, boxes_overlap};
use crate::task::{ConditionCheck, Task};
use reach::Reach;

/// How far back from a grasp pose the tool must also reach when the task sets no safe
/// distance of its own (a short approach), metres.
const DEFAULT_APPROACH_M: f64 = 0.1;
/// How much wider than a piece a gripper must open to close on it, metres: the jaws'
/// skin on each side.
const JAW_ROOM_M: f64 = 2.0 * crate::policy::collision::SKIN_M;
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

    let tool = &robot.description.tool;
    for material in &task.file.materials {
        if material.held_by != robot.effector() {
            add(
                format!("material {}", material.kind),
                format!("is held by a {:?} but {} carries a {:?}", material.held_by, robot.name(), robot.effector()),
            );
        } else if tool.kind == EffectorKind::Gripper && material.size[1] + JAW_ROOM_M > tool.opening_width_m {
            add(
                format!("material {}", material.kind),
                format!(
                    "is {} m wide between the jaws (its size's Y), but the gripper opens only {} m",
                    material.size[1], tool.opening_width_m
                ),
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
    let approach_m = task
        .file
        .conditions
        .iter()
        .find_map(|c| match c.check {
            ConditionCheck::SafeApproachRetreat { distance_m, .. } => Some(distance_m),
            _ => None,
        })
        .unwrap_or(DEFAULT_APPROACH_M);
    let reach = Reach::new(&robot, &stations, &world, approach_m);
    if let Some(problem) = reach.home_in_collision() {
        add("robot".into(), format!("at home, {problem}"));
    }

    // The person of a collaborative task places some pieces; the robot never handles them.
    let by_person: HashSet<&str> = task
        .file
        .collaboration
        .iter()
        .flat_map(|c| c.steps.iter().flat_map(|s| s.places.iter().map(String::as_str)))
        .collect();
    for (index, object) in task.file.objects.iter().enumerate() {
        let grasp = world.grasp_pose(index);
        if !by_person.contains(object.name.as_str())
            && let Some(problem) = reach.problem(&grasp, None)
        {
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
    for target in task.file.targets.iter().filter(|t| !by_person.contains(t.object.as_str())) {
        let Some(index) = task.file.objects.iter().position(|o| o.name == target.object) else { continue };
        let target_pose = Pose::from_array(target.pose);
        let place = world.grasp_pose_at(index, &target_pose);
        let piece = &world.pieces[index];
        if let Some(problem) = reach.problem(&place, Some((&piece.name, piece.size, &target_pose))) {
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
    for (id, z) in tool_heights(task) {
        if let Some(workspace) = &task.file.workspace
            && !(workspace.min[2]..=workspace.max[2]).contains(&z)
        {
            add(
                format!("condition {id}"),
                format!(
                    "asks for the tool at {z} m high, outside the workspace's {} to {} m: no program can meet it",
                    workspace.min[2], workspace.max[2]
                ),
            );
        }
    }
    for finding in targets::problems(task, &world) {
        add(finding.subject, finding.problem);
    }
    findings
}

/// The heights a condition asks the tool to reach, by the condition's id: a climb's
/// top, a motion step's end, a carrying pose.
fn tool_heights(task: &Task) -> Vec<(&str, f64)> {
    let mut heights = Vec::new();
    for condition in &task.file.conditions {
        let id = condition.id.as_str();
        match &condition.check {
            ConditionCheck::SafeApproachRetreat { up_to_z_m: Some(z), .. } => heights.push((id, *z)),
            ConditionCheck::CarryingPoseBefore { z_m, .. } => heights.push((id, *z_m)),
            ConditionCheck::MotionSteps { steps, .. } => {
                heights.extend(steps.iter().filter_map(|s| s.end_z_m).map(|z| (id, z)))
            }
            _ => {}
        }
    }
    heights
}

/// Whether two pieces share more than a touching face (1 mm).
fn overlap(a: &Piece, b: &Piece) -> bool {
    boxes_overlap(&a.pose.transform(), a.half_extents(), &b.pose.transform(), b.half_extents())
}
