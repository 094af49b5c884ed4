//! Motions are checked continuously: a 40 mm bar across the way of a held 6 m rod's tip,
//! between two of the points today's sampling would have checked (1° of tool turn for a
//! straight move, 1° of the largest joint for a joint move, both 52 mm at the tip), is
//! found, and the motion refused at the right fraction.

use std::path::PathBuf;

use mortar::action::{Action, ActionErrorKind};
use mortar::cell::Cell;
use mortar::cell::trace::CallSite;
use mortar::geometry::Pose;
use mortar::policy::collision;
use mortar::robot::Plan;
use mortar::task::Task;

/// The rod's tip is this far from the tool axis; the bar stands at this radius.
const TIP_M: f64 = 3.0;
/// The bar's angle about the tool axis: halfway between two 1° samples.
const BAR_DEG: f64 = 20.5;
/// The tool turns this far.
const TURN_DEG: f64 = 45.0;

/// A task with a 6 m rod of 10 mm section on two stands under the arm's home pose, lying
/// across the arm (clear of its column), and a 40 mm bar (0.6 m tall) at the rod
/// tip's radius, `BAR_DEG` round from where the tip starts. `name` keeps the file apart.
fn rod_and_bar(name: &str, plan_of: fn(&Cell, &Pose) -> Plan) -> Task {
    // The bar is set out halfway between the two points of today's samples (those of
    // the plan `plan_of` makes) round `BAR_DEG`, for the rod as it settled on its stands.
    let settled = task_with_bar_at(&format!("{name}-no-bar"), None);
    let (cell, lifted) = holding_the_rod(&settled);
    let plan = plan_of(&cell, &turned(lifted));
    let yaws: Vec<f64> = plan.waypoints.iter().map(|config| cell.robot.tool_pose_at(config).yaw).collect();
    let wanted = lifted.yaw + BAR_DEG.to_radians();
    let after = yaws.iter().position(|yaw| *yaw >= wanted).unwrap();
    task_with_bar_at(name, Some((yaws[after - 1] + yaws[after]) / 2.0))
}

fn straight(cell: &Cell, target: &Pose) -> Plan {
    cell.robot.plan_linear("move_to", target, None).unwrap()
}

fn joints(cell: &Cell, target: &Pose) -> Plan {
    cell.robot.plan_joints_to(target).unwrap()
}

/// The task, with the bar at `bar_yaw` round the tool axis (none: far away).
fn task_with_bar_at(name: &str, bar_yaw: Option<f64>) -> Task {
    let root = crate::common::root();
    let (x, y, z) = (1.5025, 0.0, 1.4);
    // The rod's tip reaches the bar pointing along +Y, so it crosses the (axis-aligned)
    // bar square on.
    let yaw = std::f64::consts::FRAC_PI_2 - BAR_DEG.to_radians();
    let stand = |side: f64| (x + side * yaw.cos(), y + side * yaw.sin());
    let ((left_x, left_y), (right_x, right_y)) = (stand(-1.0), stand(1.0));
    let (bar_x, bar_y) = match bar_yaw {
        Some(angle) => (x + (TIP_M - 0.01) * angle.cos(), y + (TIP_M - 0.01) * angle.sin()),
        None => (x + 10.0, y + 10.0),
    };
    let text = format!(
        r#"id = "rod-and-bar"
title = "A rod swung past a bar"
robot = "{robot}"
reference_program = "none.py"
description = "Swing the rod."
chain_of_action = ["Swing."]

[[areas]]
name = "stand_left"
center = [{left_x}, {left_y}, {table}]
size = [0.1, 0.1]

[[areas]]
name = "stand_right"
center = [{right_x}, {right_y}, {table}]
size = [0.1, 0.1]

[[obstacles]]
name = "bar"
center = [{bar_x}, {bar_y}, {bar_z}]
size = [0.04, 0.04, 0.6]

[[materials]]
kind = "rod"
size = [6.0, 0.01, 0.01]
mass_kg = 1.0
held_by = "gripper"

[[objects]]
name = "rod"
kind = "rod"
pose = [{x}, {y}, {z}, {yaw}, 0.0, 0.0]

[[targets]]
order = 1
object = "rod"
pose = [{x}, {y}, {z}, {yaw}, 0.0, 0.0]

[[conditions]]
id = "no-collision"
description = "No collision."
category = "action"
check = {{ kind = "no-collisions" }}
"#,
        robot = root.join("robots/abb-irb6700-235-265.toml").display(),
        bar_z = z + 0.2,
        table = z - 0.005,
    );
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("continuous-sweep");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    Task::load(&path).unwrap()
}

/// A cell whose arm holds the rod 0.2 m above where it lay, tool turned `0`.
fn holding_the_rod(task: &Task) -> (Cell, Pose) {
    let mut cell = Cell::new(task);
    let mut act = |action: Action| cell.perform(action, CallSite::default()).unwrap();
    act(Action::CheckGripper);
    let mortar::action::ActionValue::Pose(pick) = act(Action::GetPickPosition { object: "rod".into() }) else {
        panic!("a pose")
    };
    act(Action::MoveTo(pick.raised(0.2)));
    act(Action::MoveTo(pick));
    act(Action::CloseGripper);
    let lifted = pick.raised(0.2);
    act(Action::MoveTo(lifted));
    (cell, lifted)
}

/// Whether any of the plan's own points (today's samples) touches the scene.
fn a_sample_touches(cell: &Cell, plan: &Plan) -> bool {
    let scene = collision::scene(&cell.world);
    plan.waypoints.iter().any(|config| {
        collision::first_contact(&collision::robot_bodies(&cell.robot, config, &cell.world), &scene).is_some()
    })
}

/// The fraction a collision refusal names.
fn refused_at(message: &str) -> f64 {
    let before = message.split("% of the motion").next().unwrap();
    before.rsplit(' ').next().unwrap().parse().unwrap()
}

fn turned(pose: Pose) -> Pose {
    Pose { yaw: pose.yaw + TURN_DEG.to_radians(), ..pose }
}

#[test]
fn a_bar_between_two_samples_of_a_straight_move_is_found() {
    let task = rod_and_bar("straight", straight);
    let (mut cell, lifted) = holding_the_rod(&task);
    let target = turned(lifted);
    let plan = straight(&cell, &target);
    assert!(plan.waypoints.len() >= 45, "sampled per degree of turn: {}", plan.waypoints.len());
    assert!(!a_sample_touches(&cell, &plan), "the bar must lie between today's samples");
    let error = cell.perform(Action::MoveTo(target), CallSite::default()).expect_err("the rod sweeps the bar");
    assert_eq!(error.kind, ActionErrorKind::Collision, "{}", error.message);
    assert!(error.message.contains("held rod would hit bar"), "{}", error.message);
    let expected = BAR_DEG / TURN_DEG * 100.0;
    assert!((refused_at(&error.message) - expected).abs() < 3.0, "{} (expected about {expected:.0}%)", error.message);
}

#[test]
fn a_bar_between_two_samples_of_a_joint_move_is_found() {
    let task = rod_and_bar("joint", joints);
    let (mut cell, lifted) = holding_the_rod(&task);
    let target = turned(lifted);
    let plan = joints(&cell, &target);
    assert!(!a_sample_touches(&cell, &plan), "the bar must lie between today's samples");
    let error = cell.perform(Action::MoveJoints(target), CallSite::default()).expect_err("the rod sweeps the bar");
    assert_eq!(error.kind, ActionErrorKind::Collision, "{}", error.message);
    assert!(error.message.contains("held rod would hit bar"), "{}", error.message);
    let expected = BAR_DEG / TURN_DEG * 100.0;
    assert!((refused_at(&error.message) - expected).abs() < 3.0, "{} (expected about {expected:.0}%)", error.message);
}

#[test]
fn without_the_bar_in_the_way_both_moves_are_free() {
    let task = rod_and_bar("free", straight);
    let (mut cell, lifted) = holding_the_rod(&task);
    // Turning the other way, the tip never comes near the bar.
    let away = Pose { yaw: lifted.yaw - TURN_DEG.to_radians(), ..lifted };
    cell.perform(Action::MoveTo(away), CallSite::default()).unwrap();
    cell.perform(Action::MoveJoints(lifted), CallSite::default()).unwrap();
}

#[test]
fn far_from_everything_a_move_is_checked_at_fewer_points_than_the_planner_made() {
    let task = task_with_bar_at("sparse", None);
    let (cell, lifted) = holding_the_rod(&task);
    let plan = straight(&cell, &lifted.raised(0.4));
    let mut work = mortar::work::WorkMeter::unlimited();
    let own_pairs = mortar::policy::self_collision::SelfPairs::new(&cell.robot, &cell.robot.configuration());
    mortar::policy::sweep_plan(&cell.robot, &plan, &cell.world, &own_pairs, &mut work).unwrap();
    let (checks, points) = (work.used() as usize, plan.waypoints.len());
    // The rod lies across the arm, near its own upper arm and forearm, whose clearance
    // the sweep keeps too: still fewer checks than the planner's points.
    assert!(checks > 0 && checks < points, "{checks} checks for {points} planner points");
}
