//! `mortar export`, judged by tools nobody on this project wrote (tests/python, in the
//! virtual environment of tests/common/python_env.rs): pymavlink and pymap3d for the
//! `QGC WPL 110` file, MAVSDK's mission importer for the `.plan`, rosbags and, on their
//! own, mcap + mcap-ros2-support for the rosbag2 folder, RoboDK's pose conversions for
//! RAPID's quaternions and URScript's rotation vectors. Every expected value comes from
//! the sandbox's own run of the same program (its trace, at full precision), never from
//! the exporter. Then the round trip: the bag played back through the primitive level
//! builds the same structure.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use mortar::cell::trace::TraceEntry;
use mortar::geometry::{Mat3, Quat, Vec3};
use mortar::robot::{Configuration, Robot};
use mortar::run::{self, Program, Run};
use mortar::sandbox::Limits;
use mortar::task::Task;
use serde_json::{Value, json};

use crate::common::{self, python_env};

mod syntax;

/// Where the UAV tasks are placed on the globe (a field near Zürich, 488 m).
const HOME: [f64; 3] = [47.397742, 8.545594, 488.0];

fn home_arg() -> String {
    format!("{},{},{}", HOME[0], HOME[1], HOME[2])
}

/// A fresh folder for one test's files.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("export").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn task_path(task: &str) -> PathBuf {
    common::root().join(format!("tasks/{task}.toml"))
}

/// `mortar export tasks/TASK.toml --to FORMAT --out OUT EXTRA…`.
fn export(task: &str, format: &str, out: &Path, extra: &[&OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mortar"))
        .arg("export")
        .arg(task_path(task))
        .args(["--to", format, "--out"])
        .arg(out)
        .args(extra)
        .arg("--cache-dir")
        .arg(common::cache_dir())
        .output()
        .unwrap()
}

/// An export that must succeed.
fn exported(task: &str, format: &str, out: &Path, extra: &[&OsStr]) {
    let output = export(task, format, out, extra);
    assert_eq!(
        output.status.code(),
        Some(0),
        "mortar export {task} --to {format}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
}

/// The sandbox's own run of the task's reference program, in this process: the trace
/// every expected value is read from.
fn sandbox_run(task: &str) -> Run {
    let task = Task::load(&task_path(task)).unwrap();
    let source = std::fs::read_to_string(task.reference_program()).unwrap();
    let program = Program::python(task.reference_program(), source);
    let run = run::run(common::sandbox(), task, program, Limits::default()).unwrap();
    assert!(run.report().task_met(), "the reference program meets its task");
    run
}

/// Runs a checker script and parses the one JSON object it prints (its last line).
fn checker(script: &str, args: &[&OsStr]) -> Value {
    let output = python_env::run_script(script, args);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{script} failed: {}\n{stdout}", String::from_utf8_lossy(&output.stderr));
    let line = stdout.lines().rev().find(|l| l.starts_with('{')).unwrap_or_else(|| panic!("{script} printed {stdout}"));
    serde_json::from_str(line).unwrap()
}

fn f(value: &Value) -> f64 {
    value.as_f64().unwrap_or_else(|| panic!("not a number: {value}"))
}

/// The trace's entries that happened (refused calls move nothing).
fn happened(run: &Run) -> Vec<&TraceEntry> {
    run.outcome.session.cell.trace().iter().filter(|e| e.outcome.is_ok()).collect()
}

/// The arm's motions: every motion but the base's drives and the UAV's flights.
fn arm_motions(run: &Run) -> Vec<&TraceEntry> {
    happened(run)
        .into_iter()
        .filter(|e| e.is_motion() && !matches!(e.action.name(), "navigate_to" | "take_off" | "fly_to" | "land"))
        .collect()
}

/// The configurations a motion went through (its end alone if it planned none).
fn path_of(entry: &TraceEntry) -> Vec<Configuration> {
    if entry.path.is_empty() { vec![entry.robot_after.config] } else { entry.path.clone() }
}

/// The sandbox's tool centre point at the end of `entry`, in the arm's base frame (the
/// robot's own forward kinematics, as the policy checked it).
fn tool_in_base(robot: &Robot, entry: &TraceEntry) -> (Vec3, Quat) {
    let config = entry.robot_after.config;
    let tool = robot.tool_transform_at(&config);
    (tool.translation - config.base, tool.rotation)
}

fn matrix_of(rotation: Quat) -> [[f64; 3]; 3] {
    let m = Mat3::from_quat(rotation);
    [0, 1, 2].map(|r| [0, 1, 2].map(|c| m.col(c)[r]))
}

/// The largest difference between a checker's 3×3 matrix and `expected`.
fn matrix_gap(got: &Value, expected: &[[f64; 3]; 3]) -> f64 {
    let mut gap: f64 = 0.0;
    for (r, row) in expected.iter().enumerate() {
        for (c, value) in row.iter().enumerate() {
            gap = gap.max((f(&got[r][c]) - value).abs());
        }
    }
    gap
}

// ---- UAV: QGC WPL 110 and the .plan ----------------------------------------------

const MAV_CMD_NAV_WAYPOINT: u64 = 16;
const MAV_CMD_NAV_LAND: u64 = 21;
const MAV_CMD_NAV_TAKEOFF: u64 = 22;
const MAV_CMD_DO_GRIPPER: u64 = 211;
const MAV_FRAME_GLOBAL_RELATIVE_ALT: u64 = 3;

/// What the sandbox's trace says the mission must fly: each flight's kind and its end,
/// east-north-up from where the UAV started, and how many effector actions it made.
struct Flights {
    kinds: Vec<&'static str>,
    enu: Vec<[f64; 3]>,
    effector_actions: usize,
}

fn flights(run: &Run) -> Flights {
    let start = run.report().start.robot.config.base;
    let mut flights = Flights { kinds: Vec::new(), enu: Vec::new(), effector_actions: 0 };
    for entry in happened(run) {
        let name = entry.action.name();
        if matches!(name, "take_off" | "fly_to" | "land") {
            let at = entry.robot_after.config.base - start;
            flights.kinds.push(name);
            flights.enu.push(at.to_array());
        } else if matches!(
            name,
            "close_gripper" | "open_gripper" | "check_gripper" | "turn_on_suction_pump" | "turn_off_suction_pump"
        ) {
            flights.effector_actions += 1;
        }
    }
    flights
}

/// The .waypoints file of `task`, loaded by pymavlink, at the positions pymap3d gives.
fn check_waypoints(task: &str) {
    let dir = scratch(&format!("wpl-{task}"));
    let file = dir.join("mission.waypoints");
    exported(task, "mavlink-wpl", &file, &["--home".as_ref(), home_arg().as_ref()]);
    let run = sandbox_run(task);
    let flights = flights(&run);
    assert!(flights.kinds.len() > 2, "{task} flies");
    let expected = dir.join("expected.json");
    std::fs::write(&expected, json!({"home": HOME, "enu": flights.enu}).to_string()).unwrap();
    let result = checker("check_wpl.py", &[file.as_ref(), expected.as_ref()]);
    let items = result["items"].as_array().unwrap();
    assert_eq!(result["loaded"].as_u64(), Some(items.len() as u64), "pymavlink loaded every line");
    // Item 0 is the home, absolute.
    assert_eq!((f(&items[0]["x"]), f(&items[0]["y"]), f(&items[0]["z"])), (HOME[0], HOME[1], HOME[2]));
    let navigation: Vec<&Value> =
        items.iter().skip(1).filter(|i| i["frame"].as_u64() == Some(MAV_FRAME_GLOBAL_RELATIVE_ALT)).collect();
    let commands: Vec<u64> = navigation.iter().map(|i| i["command"].as_u64().unwrap()).collect();
    assert_eq!(commands.first(), Some(&MAV_CMD_NAV_TAKEOFF), "take-off first");
    assert_eq!(commands.last(), Some(&MAV_CMD_NAV_LAND), "land last");
    let fly_tos = flights.kinds.iter().filter(|k| **k == "fly_to").count();
    assert_eq!(commands.iter().filter(|c| **c == MAV_CMD_NAV_WAYPOINT).count(), fly_tos, "one waypoint per fly_to");
    let expected_kinds: Vec<u64> = flights
        .kinds
        .iter()
        .map(|k| match *k {
            "take_off" => MAV_CMD_NAV_TAKEOFF,
            "land" => MAV_CMD_NAV_LAND,
            _ => MAV_CMD_NAV_WAYPOINT,
        })
        .collect();
    assert_eq!(commands, expected_kinds, "the flights in the trace's order");
    let geodetic = result["expected"].as_array().unwrap();
    for (k, (item, expected)) in navigation.iter().zip(geodetic).enumerate() {
        let (lat, lon) = (f(&item["x"]), f(&item["y"]));
        assert!((lat - f(&expected[0])).abs() <= 1e-7, "{task} item {k}: latitude {lat} vs pymap3d {}", expected[0]);
        assert!((lon - f(&expected[1])).abs() <= 1e-7, "{task} item {k}: longitude {lon} vs pymap3d {}", expected[1]);
        // Frame 3: the altitude is relative to home, the trace's height above the start.
        let up = flights.enu[k][2];
        assert!((f(&item["z"]) - up).abs() <= 1e-6, "{task} item {k}: altitude {} vs {up}", item["z"]);
    }
    let grippers = items.iter().filter(|i| i["command"].as_u64() == Some(MAV_CMD_DO_GRIPPER)).count();
    assert_eq!(grippers, flights.effector_actions, "one MAV_CMD_DO_GRIPPER per effector action");
}

#[test]
fn pymavlink_loads_the_waypoints_of_task_3_at_the_positions_pymap3d_gives() {
    check_waypoints("03-foam-tower");
}

#[test]
fn pymavlink_loads_the_waypoints_of_task_10_at_the_positions_pymap3d_gives() {
    check_waypoints("10-drone-floor-tiles");
}

/// MAVSDK imports the plan of `task` with the mission the trace flew.
fn check_plan(task: &str) {
    let dir = scratch(&format!("plan-{task}"));
    let file = dir.join("mission.plan");
    exported(task, "qgc-plan", &file, &["--home".as_ref(), home_arg().as_ref()]);
    let run = sandbox_run(task);
    let flights = flights(&run);
    let result = checker("check_plan.py", &[file.as_ref()]);
    assert_eq!(result["accepted"], true, "MAVSDK refused the plan: {}", result["error"]);
    let items = result["items"].as_array().unwrap();
    let navigation: Vec<&Value> =
        items.iter().filter(|i| i["frame"].as_u64() == Some(MAV_FRAME_GLOBAL_RELATIVE_ALT)).collect();
    assert_eq!(navigation.len(), flights.kinds.len(), "every flight is a mission item");
    assert_eq!(navigation.first().and_then(|i| i["command"].as_u64()), Some(MAV_CMD_NAV_TAKEOFF));
    assert_eq!(navigation.last().and_then(|i| i["command"].as_u64()), Some(MAV_CMD_NAV_LAND));
    // MAVSDK gives degrees × 10⁷ as integers: within one unit of pymap3d's position.
    let expected = dir.join("expected.json");
    std::fs::write(&expected, json!({"home": HOME, "enu": flights.enu}).to_string()).unwrap();
    let wpl = dir.join("mission.waypoints");
    exported(task, "mavlink-wpl", &wpl, &["--home".as_ref(), home_arg().as_ref()]);
    let geodetic = checker("check_wpl.py", &[wpl.as_ref(), expected.as_ref()])["expected"].clone();
    for (k, item) in navigation.iter().enumerate() {
        let lat = item["x"].as_i64().unwrap() as f64 / 1e7;
        let lon = item["y"].as_i64().unwrap() as f64 / 1e7;
        assert!((lat - f(&geodetic[k][0])).abs() <= 1.01e-7, "{task} item {k}: {lat} vs {}", geodetic[k][0]);
        assert!((lon - f(&geodetic[k][1])).abs() <= 1.01e-7, "{task} item {k}: {lon} vs {}", geodetic[k][1]);
    }
    let grippers = items.iter().filter(|i| i["command"].as_u64() == Some(MAV_CMD_DO_GRIPPER)).count();
    assert_eq!(grippers, flights.effector_actions);
    assert_eq!((result["geofence_items"].as_u64(), result["rally_items"].as_u64()), (Some(0), Some(0)));
}

#[test]
fn mavsdk_imports_the_plan_of_task_3() {
    check_plan("03-foam-tower");
}

#[test]
fn mavsdk_imports_the_plan_of_task_10() {
    check_plan("10-drone-floor-tiles");
}

#[test]
fn mavsdk_refuses_a_plan_without_its_geofence_so_its_yes_means_something() {
    let dir = scratch("plan-refused");
    let file = dir.join("mission.plan");
    exported("03-foam-tower", "qgc-plan", &file, &["--home".as_ref(), home_arg().as_ref()]);
    let mut plan: Value = serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    plan.as_object_mut().unwrap().remove("geoFence");
    let broken = dir.join("broken.plan");
    std::fs::write(&broken, plan.to_string()).unwrap();
    let result = checker("check_plan.py", &[broken.as_ref()]);
    assert_eq!(result["accepted"], false, "{result}");
}

// ---- ros2: the bag, read by two independent readers --------------------------------

/// The bag of `task`, read by `reader`, against the sandbox's trace.
fn check_bag(task: &str, dir: &Path, run: &Run, reader: &str) {
    let result = checker("check_bag.py", &[dir.as_ref(), reader.as_ref()]);
    let messages = result["messages"].as_array().unwrap();
    assert_eq!(result["message_count"].as_u64(), Some(messages.len() as u64));
    let of = |topic: &str| messages.iter().filter(move |m| m["topic"] == topic).collect::<Vec<_>>();
    let trajectories = of("/joint_trajectory");
    let motions = arm_motions(run);
    assert_eq!(trajectories.len(), motions.len(), "{task}/{reader}: one JointTrajectory per arm motion");
    let names: Vec<String> = run.task.robot.arm.as_ref().unwrap().chain.revolute().map(|j| j.name.clone()).collect();
    let mut worst: f64 = 0.0;
    for (message, motion) in trajectories.iter().zip(&motions) {
        assert_eq!(message["type"], "trajectory_msgs/msg/JointTrajectory");
        assert_eq!(message["joint_names"], json!(names), "the URDF's joint names");
        assert_eq!(message["log_time"].as_u64(), Some((motion.start_s * 1e9).round() as u64));
        let points = message["points"].as_array().unwrap();
        let path = path_of(motion);
        assert_eq!(points.len(), path.len(), "{task}/{reader}: every planned configuration");
        for (point, config) in points.iter().zip(&path) {
            let positions = point["positions"].as_array().unwrap();
            assert_eq!(positions.len(), 6);
            for (got, want) in positions.iter().zip(config.joints) {
                worst = worst.max((f(got) - want).abs());
            }
        }
        let last = &points.last().unwrap()["time_from_start"];
        let seconds = f(&last[0]) + f(&last[1]) * 1e-9;
        assert!((seconds - motion.duration_s).abs() < 1e-6, "the last point at the motion's end: {seconds}");
    }
    assert!(worst <= 1e-9, "{task}/{reader}: joint values off by {worst}");
    // The effector: one Bool per action, closed (true) or opened, in order.
    let wanted: Vec<bool> = happened(run)
        .iter()
        .filter(|e| matches!(e.action.name(), "close_gripper" | "open_gripper" | "check_gripper"))
        .map(|e| e.action.name() == "close_gripper")
        .collect();
    let got: Vec<bool> = of("/gripper_closed").iter().map(|m| m["data"].as_bool().unwrap()).collect();
    assert_eq!(got, wanted, "{task}/{reader}: the gripper's actions");
    // The base: one Path per drive, through the planned way.
    let drives: Vec<&TraceEntry> = happened(run).into_iter().filter(|e| e.action.name() == "navigate_to").collect();
    let paths = of("/base_path");
    assert_eq!(paths.len(), drives.len(), "{task}/{reader}: one Path per drive");
    for (message, drive) in paths.iter().zip(&drives) {
        assert_eq!(message["frame_id"], "world");
        let poses = message["poses"].as_array().unwrap();
        assert_eq!(poses.len(), drive.path.len());
        for (pose, config) in poses.iter().zip(&drive.path) {
            let p = &pose["position"];
            assert!((f(&p[0]) - config.base.x).abs() <= 1e-9 && (f(&p[1]) - config.base.y).abs() <= 1e-9);
        }
    }
}

fn check_bag_of(task: &str) {
    let dir = scratch(&format!("bag-{task}"));
    let bag = dir.join("bag");
    exported(task, "ros2", &bag, &[]);
    let run = sandbox_run(task);
    check_bag(task, &bag, &run, "rosbags");
    check_bag(task, &bag, &run, "mcap");
}

#[test]
fn rosbags_and_mcap_each_read_the_joints_of_task_1_from_the_bag() {
    check_bag_of("01-brick-wall");
}

#[test]
fn rosbags_and_mcap_each_read_the_joints_and_the_base_of_task_2_from_the_bag() {
    check_bag_of("02-timber-frame");
}

// ---- RAPID of task 1 -------------------------------------------------------------

/// The numbers of a RAPID aggregate, in order: `[[1,2],[3]]` → 1, 2, 3.
fn numbers(aggregate: &str) -> Vec<f64> {
    aggregate
        .split(['[', ']', ','])
        .filter(|s| !s.trim().is_empty())
        .map(|s| s.trim().parse::<f64>().unwrap_or_else(|_| panic!("not a number: {s:?}")))
        .collect()
}

/// `CONST robtarget NAME := [...];` declarations, by name.
fn declarations(module: &str, kind: &str) -> std::collections::HashMap<String, Vec<f64>> {
    let prefix = format!("CONST {kind} ");
    module
        .lines()
        .filter_map(|line| line.trim().strip_prefix(prefix.as_str()))
        .map(|rest| {
            let (name, value) = rest.split_once(" := ").unwrap();
            (name.to_owned(), numbers(value.trim_end_matches(';')))
        })
        .collect()
}

/// The instructions of `PROC main()` of the given kind, their first argument.
fn moves<'a>(module: &'a str, instruction: &str) -> Vec<&'a str> {
    let prefix = format!("{instruction} ");
    module
        .lines()
        .skip_while(|l| l.trim() != "PROC main()")
        .filter_map(|l| l.trim().strip_prefix(prefix.as_str()))
        .map(|rest| rest.split(',').next().unwrap())
        .collect()
}

/// ABB's confdata of joints `q`, from its definition, on the frames of the sandbox's
/// arm model: the quadrants of axes 1, 4 and 6, and cfx = 4·(wrist centre behind axis
/// 1) + 2·(wrist centre behind the lower arm) + (axis 5 negative).
fn expected_confdata(run: &Run, q: &[f64; 6]) -> [f64; 4] {
    let quadrant = |v: f64| (v.to_degrees() / 90.0).floor();
    let arm = run.task.robot.arm.as_ref().unwrap();
    let frames = arm.frames(q, Vec3::ZERO);
    let (axis_1, axis_2, axis_3) = (frames.joint_origins[0], frames.joint_origins[1], frames.joint_origins[2]);
    let wrist = frames.wrist_centre;
    let forward = Vec3::new(q[0].cos(), q[0].sin(), 0.0);
    let behind_axis_1 = (wrist - axis_1).dot(forward) < 0.0;
    let side = Vec3::Z.cross(forward);
    let behind_lower_arm = (axis_3 - axis_2).cross(wrist - axis_2).dot(side) < 0.0;
    let cfx = 4 * i32::from(behind_axis_1) + 2 * i32::from(behind_lower_arm) + i32::from(q[4] < 0.0);
    [quadrant(q[0]), quadrant(q[3]), quadrant(q[5]), f64::from(cfx)]
}

#[test]
fn rapid_of_task_1_moves_straight_to_the_sandbox_poses_with_their_configurations() {
    let dir = scratch("rapid");
    let file = dir.join("brick_wall.mod");
    exported("01-brick-wall", "rapid", &file, &[]);
    let module = std::fs::read_to_string(&file).unwrap();
    syntax::rapid(&module).unwrap_or_else(|e| panic!("RAPID rule broken: {e}"));
    let run = sandbox_run("01-brick-wall");
    let robot = Robot::new(run.task.robot.clone());
    let motions = arm_motions(&run);
    let straight: Vec<&&TraceEntry> = motions.iter().filter(|e| e.is_straight()).collect();
    let targets = declarations(&module, "robtarget");
    let move_l = moves(&module, "MoveL");
    assert_eq!(move_l.len(), straight.len(), "one MoveL per straight move");
    let joint_moves = motions.len() - straight.len();
    // The move to the start comes first, then one MoveAbsJ per joint move.
    assert_eq!(moves(&module, "MoveAbsJ").len(), joint_moves + 1);
    let mut quaternions = Vec::new();
    let mut rotations = Vec::new();
    for (name, entry) in move_l.iter().zip(&straight) {
        let target = &targets[*name];
        assert_eq!(target.len(), 3 + 4 + 4 + 6, "{name}: [[x,y,z],[q1..q4],[cf1,cf4,cf6,cfx],[6 axes]]");
        let (position, rotation) = tool_in_base(&robot, entry);
        for (k, (got, want)) in target.iter().zip(position.to_array()).enumerate() {
            let mm = want * 1000.0;
            assert!((got - mm).abs() <= 1e-3, "{name}: coordinate {k} {got} mm vs the sandbox's {mm}");
        }
        let q = &target[3..7];
        assert!((q.iter().map(|v| v * v).sum::<f64>() - 1.0).abs() < 1e-8, "{name}: a unit quaternion");
        quaternions.push(q.to_vec());
        rotations.push(matrix_of(rotation));
        let joints = entry.robot_after.config.joints;
        assert_eq!(target[7..11], expected_confdata(&run, &joints), "{name}: confdata of joints {joints:?}");
        assert!(target[11..].iter().all(|v| *v == 9e9), "{name}: no external axes");
    }
    // RoboDK turns every quaternion into the sandbox's rotation (a quaternion and its
    // negative give one matrix: equal up to sign).
    let input = dir.join("poses.json");
    std::fs::write(&input, json!({"quaternions": quaternions}).to_string()).unwrap();
    let result = checker("check_poses.py", &[input.as_ref()]);
    let got = result["quaternions"].as_array().unwrap();
    assert_eq!(got.len(), rotations.len());
    for (k, (matrix, expected)) in got.iter().zip(&rotations).enumerate() {
        let gap = matrix_gap(matrix, expected);
        assert!(gap < 1e-8, "robtarget {}: RoboDK's rotation is {gap} off the sandbox's", move_l[k]);
    }
    // The tool, from the tool file: TCP along the flange's Z, mass and centre of gravity.
    let tool = &run.task.robot.tool;
    let tooldata = module.lines().find(|l| l.contains("PERS tooldata")).unwrap();
    let values = numbers(tooldata.split(":=").nth(1).unwrap().trim_end_matches(';').replace("TRUE", "1").as_str());
    assert!((values[3] - tool.length_m * 1000.0).abs() < 1e-3, "the TCP: {tooldata}");
    assert!((values[8] - tool.mass_kg).abs() < 1e-3, "the mass: {tooldata}");
}

// ---- URScript of task 2 ----------------------------------------------------------

/// The `p[...]` of each `movel` and the joints of each `movej`, in a script's order.
fn ur_moves(script: &str) -> Vec<(bool, Vec<f64>)> {
    script
        .lines()
        .map(str::trim)
        .filter_map(|line| {
            let (linear, rest) = if let Some(rest) = line.strip_prefix("movel(p[") {
                (true, rest)
            } else {
                (false, line.strip_prefix("movej([")?)
            };
            let values = rest.split(']').next().unwrap();
            Some((linear, values.split(',').map(|v| v.trim().parse::<f64>().unwrap()).collect()))
        })
        .collect()
}

#[test]
fn urscript_of_task_2_reaches_the_sandbox_poses_one_script_per_base_stop() {
    let dir = scratch("urscript");
    let out = dir.join("timber_frame");
    exported("02-timber-frame", "urscript", &out, &[]);
    let run = sandbox_run("02-timber-frame");
    let robot = Robot::new(run.task.robot.clone());
    let drives: Vec<&TraceEntry> = happened(&run).into_iter().filter(|e| e.action.name() == "navigate_to").collect();
    let base_path: Value = serde_json::from_str(&std::fs::read_to_string(out.join("base_path.json")).unwrap()).unwrap();
    let stops = base_path["stops"].as_array().unwrap();
    assert_eq!(stops.len(), drives.len() + 1, "a script before the first drive and after each");
    for (stop, drive) in stops.iter().skip(1).zip(&drives) {
        let base = drive.robot_after.config.base;
        assert!((f(&stop["goal"][0]) - base.x).abs() < 1e-9 && (f(&stop["goal"][1]) - base.y).abs() < 1e-9);
    }
    // Every script in stop order: together, the arm's motions in the trace's order.
    let mut all = Vec::new();
    for stop in stops {
        let script = std::fs::read_to_string(out.join(stop["script"].as_str().unwrap())).unwrap();
        syntax::urscript(&script).unwrap_or_else(|e| panic!("URScript rule broken in {}: {e}", stop["script"]));
        all.extend(ur_moves(&script));
    }
    // The first script starts with the (slow) move to the start.
    assert!(!all.is_empty() && !all[0].0);
    let start = all.remove(0).1;
    let start_joints = run.report().start.robot.config.joints;
    assert!(start.iter().zip(start_joints).all(|(a, b)| (a - b).abs() <= 1e-6));
    let motions = arm_motions(&run);
    assert_eq!(all.len(), motions.len(), "one movel or movej per arm motion");
    // The controller's base frame is turned by controller.base_frame_yaw_deg from the URDF's.
    let turn = Quat::from_rotation_z(run.task.robot.controller.base_frame_yaw_deg.to_radians());
    let (mut poses, mut rotations) = (Vec::new(), Vec::new());
    for ((linear, values), entry) in all.iter().zip(&motions) {
        assert_eq!(*linear, entry.is_straight(), "movel for a straight move, movej for a joint move");
        if *linear {
            let (position, rotation) = tool_in_base(&robot, entry);
            let position = turn * position;
            for k in 0..3 {
                assert!((values[k] - position.to_array()[k]).abs() <= 1e-6, "coordinate {k}: {values:?} vs {position}");
            }
            poses.push(values.clone());
            rotations.push(matrix_of(turn * rotation));
        } else {
            let joints = entry.robot_after.config.joints;
            assert!(values.iter().zip(joints).all(|(a, b)| (a - b).abs() <= 1e-6), "{values:?} vs {joints:?}");
        }
    }
    assert!(!poses.is_empty());
    let input = dir.join("poses.json");
    std::fs::write(&input, json!({"ur_poses": poses}).to_string()).unwrap();
    let result = checker("check_poses.py", &[input.as_ref()]);
    let got = result["ur_poses"].as_array().unwrap();
    assert_eq!(got.len(), rotations.len());
    for (k, (pose, expected)) in got.iter().zip(&rotations).enumerate() {
        // Six decimals of a rotation vector: a few micro-radians.
        let gap = matrix_gap(&pose["rotation"], expected);
        assert!(gap < 1e-5, "movel {k}: RoboDK's rotation is {gap} off the sandbox's");
        for c in 0..3 {
            assert!((f(&pose["position_mm"][c]) - poses[k][c] * 1000.0).abs() < 1e-6);
        }
    }
}

// ---- Refusals, --force, bad input, determinism -----------------------------------

#[test]
fn a_failing_program_is_refused_naming_the_condition_and_force_marks_the_file() {
    let dir = scratch("refused");
    let program = dir.join("no_check.py");
    let source = common::variant_of("tasks/01-brick-wall.toml", "    check_gripper()\n", "");
    std::fs::write(&program, source).unwrap();
    let file = dir.join("refused.mod");
    let output = export("01-brick-wall", "rapid", &file, &["--program".as_ref(), program.as_ref()]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("gripper-checked") && stderr.contains("not exported"), "{stderr}");
    assert!(!file.exists(), "nothing is written for a refused run");

    let output = export("01-brick-wall", "rapid", &file, &["--program".as_ref(), program.as_ref(), "--force".as_ref()]);
    assert_eq!(output.status.code(), Some(0), "{}", String::from_utf8_lossy(&output.stderr));
    let module = std::fs::read_to_string(&file).unwrap();
    assert!(module.contains("! WARNING: NOT VALIDATED"), "{module}");
    assert!(module.lines().any(|l| l.starts_with("    ! WARNING:") && l.contains("gripper-checked")));
    syntax::rapid(&module).unwrap();

    // The other formats say it too, each in its own comment.
    let bag = dir.join("bag");
    let output = export("01-brick-wall", "ros2", &bag, &["--program".as_ref(), program.as_ref(), "--force".as_ref()]);
    assert_eq!(output.status.code(), Some(0));
    assert!(std::fs::read_to_string(bag.join("metadata.yaml")).unwrap().contains("# WARNING: NOT VALIDATED"));
}

#[test]
fn a_format_the_robot_cannot_take_or_a_bad_home_is_bad_input() {
    let dir = scratch("bad-input");
    let cases: [(&str, &str, Vec<&str>, &str); 5] = [
        ("03-foam-tower", "rapid", vec![], "fixed arms"),
        ("01-brick-wall", "qgc-plan", vec!["--home", "47,8,400"], "a mission flies a UAV"),
        ("03-foam-tower", "mavlink-wpl", vec![], "--home"),
        ("03-foam-tower", "qgc-plan", vec!["--home", "95,8,400"], "latitude"),
        ("03-foam-tower", "ros2", vec![], "qgc-plan"),
    ];
    for (task, format, extra, says) in cases {
        let out = dir.join(format!("{task}.{format}"));
        let extra: Vec<&OsStr> = extra.iter().map(OsStr::new).collect();
        let output = export(task, format, &out, &extra);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{task} --to {format}: {stderr}");
        assert!(stderr.contains(says), "{task} --to {format}: {stderr}");
        assert!(!out.exists());
    }
}

#[test]
fn the_same_run_exports_the_same_bytes() {
    let home = home_arg();
    let cases: [(&str, &str, Vec<&OsStr>); 4] = [
        ("01-brick-wall", "rapid", vec![]),
        ("02-timber-frame", "ros2", vec![]),
        ("02-timber-frame", "urscript", vec![]),
        ("10-drone-floor-tiles", "qgc-plan", vec!["--home".as_ref(), home.as_ref()]),
    ];
    for (task, format, extra) in cases {
        let dir = scratch(&format!("same-{task}-{format}"));
        let (a, b) = (dir.join("a"), dir.join("b"));
        exported(task, format, &a, &extra);
        exported(task, format, &b, &extra);
        assert_eq!(files_of(&a), files_of(&b), "{task} --to {format}: two exports differ");
    }
    let dir = scratch("same-wpl");
    let (a, b) = (dir.join("a"), dir.join("b"));
    exported("03-foam-tower", "mavlink-wpl", &a, &["--home".as_ref(), home.as_ref()]);
    exported("03-foam-tower", "mavlink-wpl", &b, &["--home".as_ref(), home.as_ref()]);
    assert_eq!(files_of(&a), files_of(&b));
}

/// A file's bytes, or a folder's files and their bytes, sorted by name.
fn files_of(path: &Path) -> Vec<(String, Vec<u8>)> {
    if path.is_file() {
        return vec![(String::new(), std::fs::read(path).unwrap())];
    }
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(path)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (e.file_name().to_string_lossy().into_owned(), std::fs::read(e.path()).unwrap())
        })
        .collect();
    files.sort();
    files
}

// ---- The round trip --------------------------------------------------------------

/// A Python program for the primitive level that plays the bag back: for every point of
/// every JointTrajectory `plan_to_joints` + `execute`, the gripper's actions where the
/// bag has them (in log-time order). A Bool false opens the gripper if the playback
/// closed it, else checks it (as the program did).
fn playback_program(messages: &[Value]) -> String {
    let mut source = String::from(
        "# Generated by tests/export.rs: the exported bag played back at the primitive level.\n\
         def play(points):\n    for point in points:\n        plan_to_joints(point)\n        execute()\n\n",
    );
    let mut closed = false;
    for message in messages {
        match message["topic"].as_str() {
            Some("/joint_trajectory") => {
                let points: Vec<String> = message["points"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|p| {
                        let values: Vec<String> =
                            p["positions"].as_array().unwrap().iter().map(|v| format!("{:?}", f(v))).collect();
                        format!("[{}]", values.join(", "))
                    })
                    .collect();
                source.push_str(&format!("play([{}])\n", points.join(", ")));
            }
            Some("/gripper_closed") => {
                let close = message["data"].as_bool().unwrap();
                source.push_str(match (close, closed) {
                    (true, _) => "close_gripper()\n",
                    (false, true) => "open_gripper()\n",
                    (false, false) => "check_gripper()\n",
                });
                closed = close;
            }
            _ => {}
        }
    }
    source
}

#[test]
fn the_bag_of_task_1_played_back_through_the_primitive_level_builds_the_same_structure() {
    let dir = scratch("round-trip");
    let bag = dir.join("bag");
    exported("01-brick-wall", "ros2", &bag, &[]);
    let read = checker("check_bag.py", &[bag.as_ref(), "rosbags".as_ref()]);
    let source = playback_program(read["messages"].as_array().unwrap());
    std::fs::write(dir.join("playback.py"), &source).unwrap();
    let original = sandbox_run("01-brick-wall");
    // As a user runs it. Every point is two robot API calls: more than the default
    // limit of 10,000 allows.
    let report_path = dir.join("playback.json");
    let output = Command::new(env!("CARGO_BIN_EXE_mortar"))
        .arg("run")
        .arg(task_path("01-brick-wall"))
        .arg("--program")
        .arg(dir.join("playback.py"))
        .args(["--max-host-calls", "100000", "--report"])
        .arg(&report_path)
        .arg("--cache-dir")
        .arg(common::cache_dir())
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", String::from_utf8_lossy(&output.stdout));
    let report: Value = serde_json::from_str(&std::fs::read_to_string(&report_path).unwrap()).unwrap();
    let before = common::report_json(&original);
    assert_eq!(report["executable"], true, "{}", report["errors"]);
    // The structure: every condition on what was built is met, and every piece lies
    // where the original run left it.
    for id in ["bricks-at-targets", "bottom-up", "stable", "no-collision", "gripper-checked"] {
        assert_eq!(common::condition(&report, id)["met"], true, "{id}: {}", common::detail(&report, id));
    }
    let pieces = |r: &Value| r["pieces"].as_array().unwrap().clone();
    let (built, wanted) = (pieces(&report), pieces(&before));
    assert_eq!(built.len(), wanted.len());
    let placed = built.iter().filter(|p| p["at_target"] == true).count();
    assert_eq!(placed as f64 / built.len() as f64, 1.0, "structure recall");
    for (a, b) in built.iter().zip(&wanted) {
        assert_eq!(a["name"], b["name"]);
        for k in 0..3 {
            let gap = (f(&a["pose"][k]) - f(&b["pose"][k])).abs();
            assert!(gap <= 1e-3, "{} coordinate {k}: {gap} m from the original run", a["name"]);
        }
    }
    // Every condition, the safe approaches included: the played-back points keep the
    // tool on the vertical lines above each grasp and release, as the straight moves did.
    assert_eq!(report["condition_recall"], 1.0, "{}", common::detail(&report, "safe-distance"));
    assert_eq!(report["met"], true);
}

/// The statements of an exported controller program: every line that is not a comment
/// (RAPID's `!`, URScript's `#`) or blank.
fn statements(text: &str) -> Vec<String> {
    text.lines()
        .map(str::trim)
        .filter(|line| !line.is_empty() && !line.starts_with('!') && !line.starts_with('#'))
        .map(str::to_owned)
        .collect()
}

/// The controller programs of an export, as text (a folder's JSON index, whose strings
/// serde escapes, is data and left out).
fn export_texts(output: &mortar::export::Output) -> Vec<String> {
    match output {
        mortar::export::Output::File(bytes) => vec![String::from_utf8_lossy(bytes).into_owned()],
        mortar::export::Output::Folder(files) => files
            .iter()
            .filter(|(name, _)| !name.ends_with(".json"))
            .map(|(_, bytes)| String::from_utf8_lossy(bytes).into_owned())
            .collect(),
    }
}

/// A robot name that would be code in the controller's language, were it written raw.
/// Loading refuses such a name (tests/corpus/hostile); the exporters still comment it.
const HOSTILE_ROBOT_NAMES: &[&str] = &[
    "irb\n  set_standard_digital_out(7, True)\n  #",
    "irb\n    ENDPROC\n    PROC evil()\n        SetDO do7, 1;\n    !",
    "irb\r\nend\ndef evil():\n  popup(\"x\")\r\n",
    "irb\u{2028}\u{85}x := 1;",
];

#[test]
fn a_robot_name_that_is_code_adds_no_statement_to_rapid_or_urscript() {
    for (task, format) in
        [("01-brick-wall", mortar::export::Format::Rapid), ("02-timber-frame", mortar::export::Format::Urscript)]
    {
        let run = sandbox_run(task);
        let report = run.report();
        let request = mortar::export::Request { format, home: None };
        let clean = mortar::export::export(&report, &run.task, &request).expect("the clean export");
        let clean: Vec<Vec<String>> = export_texts(&clean).iter().map(|text| statements(text)).collect();
        let count: usize = clean.iter().map(Vec::len).sum();
        assert!(clean.iter().all(|file| !file.is_empty()) && count > 10, "{task}: the clean export has statements");
        for name in HOSTILE_ROBOT_NAMES {
            let mut hostile = run.task.clone();
            hostile.robot.robot.name = (*name).to_owned();
            let exported = mortar::export::export(&report, &hostile, &request).expect("the hostile export");
            let texts = export_texts(&exported);
            let got: Vec<Vec<String>> = texts.iter().map(|text| statements(text)).collect();
            assert_eq!(got, clean, "{task} --to {}: the name {name:?} changed the statements", format.name());
            assert!(texts.iter().all(|text| !text.contains('\r')), "no carriage return is written");
        }
    }
}
