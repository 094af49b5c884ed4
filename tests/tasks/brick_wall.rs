//! Task 1, the paper's 12-brick wall on an ABB IRB6700: the reference program meets
//! every condition, and each kind of mistake shows up where a user would look for it.

use std::path::PathBuf;

use crate::common::{condition, errors, unmet};
use mortar::task::Task;
use serde_json::Value;

const TASK: &str = "tasks/01-brick-wall.toml";

fn report_of(source: &str) -> Value {
    crate::common::report_for(TASK, source)
}

fn reference() -> String {
    crate::common::reference_of(TASK)
}

fn variant(from: &str, to: &str) -> String {
    crate::common::variant_of(TASK, from, to)
}

#[test]
fn the_reference_program_builds_the_wall_meeting_every_condition() {
    let report = report_of(&reference());
    assert_eq!(report["executable"], true);
    assert_eq!(report["condition_recall"], 1.0, "{:#}", report["conditions"]);
    assert_eq!(crate::common::errors(&report), vec![]);
    // Minutes of work, as on the real arm (the paper measured 395 s with MoveIt).
    let minutes = report["working_time_s"].as_f64().unwrap() / 60.0;
    assert!((1.0..10.0).contains(&minutes), "{minutes} min");
    // The settled wall is within a millimetre of the design, brick by brick.
    let error = &report["position_error_mm"];
    assert!(error["max"].as_f64().unwrap() < 1.0, "{error}");
    assert!(report["energy_j"].as_f64().unwrap() > 500.0 * report["working_time_s"].as_f64().unwrap());
    assert!(report["construction_efficiency"].as_f64().unwrap() > 0.0);
}

#[test]
fn approaching_from_below_the_grasp_point_is_refused_as_a_wrong_parameter_with_its_line() {
    let source = variant(
        "    pick = get_pick_position(name)\n    move_to(above(pick, SAFE_DISTANCE))",
        "    pick = get_pick_position(name)\n    move_to(above(pick, -SAFE_DISTANCE))",
    );
    let line = source.lines().position(|l| l.contains("-SAFE_DISTANCE")).unwrap() as u64 + 1;
    let report = report_of(&source);
    assert_eq!(report["executable"], false);
    let errors = crate::common::errors(&report);
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert_eq!((errors[0].0.as_str(), errors[0].1), ("wrong_parameter", Some(line)));
    assert!(errors[0].2.contains("collision") && errors[0].2.contains("brick_1"), "{}", errors[0].2);
    // A protective stop: the refused motion did not move the robot.
    let refused = report["trace"].as_array().unwrap().iter().find(|e| e["outcome"] == "refused").unwrap();
    assert_eq!(refused["duration_s"], 0.0);
    assert_eq!(condition(&report, "no-collision")["met"], false);
}

#[test]
fn never_checking_the_gripper_fails_that_condition_as_a_wrong_action() {
    let report = report_of(&variant("    check_gripper()\n", ""));
    assert_eq!(report["executable"], true);
    assert_eq!(unmet(&report), vec!["gripper-checked"]);
    let errors = crate::common::errors(&report);
    assert_eq!(errors.len(), 1);
    assert_eq!(errors[0].0, "wrong_action");
    assert!(errors[0].2.contains("gripper-checked"), "{}", errors[0].2);
}

#[test]
fn laying_the_top_row_first_fails_the_order_as_a_wrong_action() {
    let report = report_of(&variant("for i in range(1, 13):", "for i in [9, 10, 11, 12, 5, 6, 7, 8, 1, 2, 3, 4]:"));
    assert_eq!(condition(&report, "bottom-up")["met"], false);
    let errors = crate::common::errors(&report);
    assert!(
        errors.iter().any(|(category, _, message)| category == "wrong_action" && message.contains("bottom-up")),
        "{errors:?}"
    );
    // With nothing under them, the top-row bricks fell.
    assert_eq!(condition(&report, "bricks-at-targets")["met"], false);
}

/// The paper's second version (its Fig. 16): home and the gripper check out of the loop
/// and a smaller safe distance, against the first. (At 0.2 m the straight transfer would
/// clip the second row: the policy refuses that, see the next test.)
#[test]
fn the_optimised_program_is_faster_and_the_report_names_the_safety_condition_it_breaks() {
    let optimised = variant("SAFE_DISTANCE = 0.3", "SAFE_DISTANCE = 0.25")
        .replace("    go_home()\n    check_gripper()\n", "")
        .replace("for i in range(1, 13):", "check_gripper()\nfor i in range(1, 13):");
    let before = report_of(&reference());
    let after = report_of(&optimised);
    assert_eq!(after["executable"], true, "{:#}", after["errors"]);
    let (t1, t2) = (before["working_time_s"].as_f64().unwrap(), after["working_time_s"].as_f64().unwrap());
    assert!(t2 < t1 - 3.0, "optimised {t2} s against {t1} s");
    assert_eq!(unmet(&after), vec!["safe-distance"]);
    let detail = condition(&after, "safe-distance")["detail"].as_str().unwrap();
    assert!(detail.contains("+0.250 m vertically") && detail.contains("not 0.3 m straight above"), "{detail}");
    assert_eq!(crate::common::errors(&after)[0].0, "wrong_parameter");
}

#[test]
fn a_smaller_safe_distance_makes_the_transfer_clip_the_wall_and_the_policy_refuses_it() {
    let source = variant("SAFE_DISTANCE = 0.3", "SAFE_DISTANCE = 0.2").replace("    go_home()\n", "");
    let report = report_of(&source);
    assert_eq!(report["executable"], false);
    let errors = crate::common::errors(&report);
    assert_eq!(errors[0].0, "wrong_parameter");
    assert!(errors[0].2.contains("the held brick_6 would hit brick_5"), "{}", errors[0].2);
}

#[test]
fn a_motion_out_of_the_workspace_is_refused_before_it_starts() {
    let report = report_of("move_to([1.2, -1.6, 1.0, 0, 0, 0])\n");
    let errors = crate::common::errors(&report);
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert_eq!((errors[0].0.as_str(), errors[0].1), ("wrong_parameter", Some(1)));
    assert!(
        errors[0].2.contains("the tool would leave the workspace") && errors[0].2.contains("Y = -1.50"),
        "{}",
        errors[0].2
    );
    assert_eq!(report["trace"][0]["error"]["kind"], "limit_exceeded");
}

#[test]
fn a_brick_released_5_cm_above_its_place_falls_and_settles_there() {
    let report = report_of(&variant("    move_to(place)\n", "    move_to(place if i != 1 else above(place, 0.05))\n"));
    assert_eq!(report["executable"], true);
    let release =
        report["trace"].as_array().unwrap().iter().find(|e| e["effect"]["released"]["object"] == "brick_1").unwrap();
    assert!((release["tool_after"][2].as_f64().unwrap() - 0.57).abs() < 1e-6);
    // It dropped straight onto the assembly plane and rests within millimetres of its
    // place, but a drop is no placement: the release-height condition says so.
    assert_eq!(condition(&report, "bricks-at-targets")["met"], true);
    assert_eq!(condition(&report, "stable")["met"], true);
    assert_eq!(condition(&report, "release-height")["met"], false);
    let detail = condition(&report, "release-height")["detail"].as_str().unwrap();
    assert!(detail.contains("brick_1 moved 50.") && detail.contains("let go above where it came to rest"), "{detail}");
    assert_eq!(report["met"], false);
}

#[test]
fn every_brick_let_go_100_mm_above_its_place_fails_the_release_height() {
    let report = report_of(&variant("    move_to(place)\n", "    move_to(above(place, 0.1))\n"));
    assert_eq!(report["executable"], true);
    assert_eq!(condition(&report, "release-height")["met"], false, "{:#}", report["conditions"]);
    let detail = condition(&report, "release-height")["detail"].as_str().unwrap();
    assert!(detail.contains("brick_1 moved 10"), "{detail}");
}

#[test]
fn a_brick_released_off_the_end_of_the_wall_falls_and_fails_the_target_condition() {
    let report = report_of(&variant(
        "    place = get_place_position(i, name)\n",
        "    place = get_place_position(i, name)\n    if i == 8:\n        place[0] += 0.15\n",
    ));
    assert_eq!(report["executable"], true);
    let detail = condition(&report, "bricks-at-targets")["detail"].as_str().unwrap();
    assert!(detail.contains("brick_8 is"), "{detail}");
    assert_eq!(condition(&report, "bricks-at-targets")["met"], false);
}

#[test]
fn the_wall_report_is_the_same_every_time() {
    let first = crate::common::without_timing(report_of(&reference()));
    let second = crate::common::without_timing(report_of(&reference()));
    assert_eq!(serde_json::to_string(&first).unwrap(), serde_json::to_string(&second).unwrap());
}

/// Loads task 1 with its robot file and URDF passed through `edit_robot` and `edit_urdf`.
fn load_with_robot(name: &str, edit_robot: impl Fn(String) -> String, edit_urdf: impl Fn(String) -> String) -> String {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bad-robot").join(name);
    std::fs::create_dir_all(&dir).unwrap();
    let robots = crate::common::root().join("robots");
    let robot = std::fs::read_to_string(robots.join("abb-irb6700-235-265.toml")).unwrap();
    std::fs::write(dir.join("robot.toml"), edit_robot(robot)).unwrap();
    std::fs::create_dir_all(dir.join("tools")).unwrap();
    std::fs::copy(robots.join("tools/parallel-gripper.toml"), dir.join("tools/parallel-gripper.toml")).unwrap();
    let urdf = std::fs::read_to_string(robots.join("abb-irb6700-235-265.urdf")).unwrap();
    std::fs::write(dir.join("abb-irb6700-235-265.urdf"), edit_urdf(urdf)).unwrap();
    let task_text = std::fs::read_to_string(crate::common::root().join("tasks/01-brick-wall.toml"))
        .unwrap()
        .replace("../robots/abb-irb6700-235-265.toml", "robot.toml");
    std::fs::write(dir.join("task.toml"), task_text).unwrap();
    Task::load(&dir.join("task.toml")).err().map(|e| e.to_string()).unwrap_or_default()
}

#[test]
fn a_bad_robot_file_names_the_file_and_field() {
    let error = load_with_robot("scaling", |r| r.replace("speed_scaling = 0.5", "speed_scaling = 1.5"), |u| u);
    assert!(
        error.contains("robot.toml: field `arm.motion.speed_scaling` is a fraction and must be at most 1"),
        "{error}"
    );
    let error = load_with_robot("typo", |r| r.replace("payload_kg", "payload"), |u| u);
    assert!(error.contains("robot.toml: TOML parse error at line") && error.contains("payload"), "{error}");
}

#[test]
fn a_bad_urdf_names_the_file_and_joint() {
    let error = load_with_robot(
        "limits",
        |r| r,
        |u| {
            u.replace(
                r#"lower="-1.1344640137963142" upper="1.4835298641951802""#,
                r#"lower="1.5" upper="1.4835298641951802""#,
            )
        },
    );
    assert!(error.contains("abb-irb6700-235-265.urdf: field `joint `joint_2` limit` needs lower < upper"), "{error}");
    let error = load_with_robot("xml", |r| r, |u| u.replace("</robot>", ""));
    assert!(error.contains("abb-irb6700-235-265.urdf: field `xml`"), "{error}");
}

#[test]
fn opw_parameters_that_disagree_with_the_urdf_are_refused() {
    let error = load_with_robot("mismatch", |r| r.replace("c2 = 1.135", "c2 = 1.2"), |u| u);
    assert!(
        error.contains("robot.toml: field `arm.opw` the OPW parameters do not describe the URDF's chain"),
        "{error}"
    );
    assert!(error.contains("65.0 mm"), "{error}");
}

/// The low-level policy of the hierarchical method: the program's own `move_to`, on the
/// primitive level.
const OWN_MOVE_TO: &str = "def move_to(object_position):\n    fraction = compute_cartesian_path([object_position])\n    if fraction < 1.0:\n        raise RuntimeError(f\"only {fraction} of the straight path can be followed\")\n    execute()\n\n\n";

#[test]
fn a_program_s_own_move_to_on_the_primitive_level_replaces_the_robot_s_and_builds_the_wall() {
    let report = report_of(&format!("{OWN_MOVE_TO}{}", crate::common::reference_of(TASK)));
    assert_eq!(report["condition_recall"], 1.0, "{:#}", report["conditions"]);
    let actions: Vec<&str> =
        report["trace"].as_array().unwrap().iter().map(|e| e["action"].as_str().unwrap()).collect();
    assert!(!actions.contains(&"move_to"), "the robot's move_to was never called");
    assert_eq!(actions.iter().filter(|a| **a == "compute_cartesian_path").count(), 72);
    assert_eq!(actions.iter().filter(|a| **a == "execute").count(), 72);
}

#[test]
fn the_safety_policy_checks_every_primitive_motion() {
    // Straight down through the storage table: no part of the path can be followed, and
    // nothing is left to execute.
    let report = report_of(
        "p = get_pick_position(\"brick_1\")\nprint(compute_cartesian_path([[p[0], p[1], 0.1, p[3], p[4], p[5]]]))\nexecute()\n",
    );
    assert_eq!(report["output"], "0.0\n");
    let found = errors(&report);
    assert_eq!((found[0].0.as_str(), found[0].1), ("wrong_action", Some(3)));
    assert!(found[0].2.contains("execute(): nothing is planned"), "{}", found[0].2);
    // A joint motion that ends inside the table is refused when it is planned.
    let report = report_of("p = get_pick_position(\"brick_1\")\nplan_to_pose([p[0], p[1], 0.3, p[3], p[4], p[5]])\n");
    let refused = errors(&report);
    assert_eq!((refused[0].0.as_str(), refused[0].1), ("wrong_parameter", Some(2)));
    assert!(refused[0].2.contains("plan_to_pose: collision"), "{}", refused[0].2);
}
