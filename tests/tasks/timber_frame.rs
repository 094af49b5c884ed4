//! Task 2, a timber frame of three materials built by a mobile manipulator: the reference
//! program meets every condition, and each special condition can fail: each material's
//! own grasp and storage station, the drives between storage and assembly, the slower
//! loaded drive, the grasp check before it, and the beams' yaw.

use crate::common::{condition, detail, errors, unmet};
use serde_json::Value;

const TASK: &str = "tasks/02-timber-frame.toml";

fn report_of(source: &str) -> Value {
    crate::common::report_for(TASK, source)
}

fn variant(from: &str, to: &str) -> String {
    crate::common::variant_of(TASK, from, to)
}

/// The reference program's grasp check, right after the grasp and the retreat.
const GRASP_CHECK: &str =
    "    if not is_holding():\n        raise RuntimeError(f\"{name} slipped out of the gripper\")\n";

#[test]
fn the_reference_program_builds_the_frame_meeting_every_condition() {
    let report = report_of(&crate::common::reference_of(TASK));
    assert_eq!(report["condition_recall"], 1.0, "{:#}", report["conditions"]);
    assert_eq!(errors(&report), vec![]);
    assert!(detail(&report, "grasp-checked-before-driving").contains("12 loaded drives"));
}

#[test]
fn the_loaded_drive_takes_longer_than_the_same_drive_empty() {
    let report = report_of(&crate::common::reference_of(TASK));
    // Each drive with where it started, where it ended, whether a piece was held, and
    // how long it took.
    let (mut at, mut holding, mut drives) = (vec![-1.0, 0.0], false, Vec::new());
    for entry in report["trace"].as_array().unwrap() {
        let effect = &entry["effect"];
        if effect.get("grasped").is_some() {
            holding = true;
        }
        if effect.get("released").is_some() {
            holding = false;
        }
        if entry["action"] == "navigate_to" {
            let goal: Vec<f64> = entry["arguments"]["area_position"].as_array().unwrap()[..2]
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            drives.push((at.clone(), goal.clone(), holding, entry["duration_s"].as_f64().unwrap()));
            at = goal;
        }
    }
    let (storage, assembly) = ([0.0, -1.2], [0.0, 0.0]);
    let duration = |from: &[f64], to: &[f64], loaded: bool| {
        drives
            .iter()
            .find(|(a, b, l, _)| a.as_slice() == from && b.as_slice() == to && *l == loaded)
            .map(|d| d.3)
            .unwrap()
    };
    // 1.2 m at 0.8 m/s top speed and 0.5 m/s²: empty, the base never reaches its top
    // speed (2·√(1.2/0.5) s); loaded, at half speed, it cruises: 1.2/0.4 + 0.4/0.5 s.
    let empty = duration(&assembly, &storage, false);
    let loaded = duration(&storage, &assembly, true);
    assert!((empty - 2.0 * (1.2_f64 / 0.5).sqrt()).abs() < 1e-6, "{empty}");
    assert!((loaded - 3.8).abs() < 1e-6, "{loaded}");
    assert!(loaded > empty + 0.7);
}

#[test]
fn driving_off_without_checking_the_grasp_fails_that_condition_at_the_loaded_drive() {
    let report = report_of(&variant(GRASP_CHECK, ""));
    assert_eq!(report["executable"], true);
    assert_eq!(unmet(&report), vec!["grasp-checked-before-driving"]);
    assert!(
        detail(&report, "grasp-checked-before-driving")
            .contains("the base drove with long_beam_1 (action 11) before the grasp was checked"),
        "{}",
        detail(&report, "grasp-checked-before-driving")
    );
    let errors = errors(&report);
    assert_eq!(errors.len(), 1);
    // The loaded navigate_to, two lines up without the check.
    assert_eq!((errors[0].0.as_str(), errors[0].1), ("wrong_action", Some(38)));
}

#[test]
fn checking_the_gripper_before_the_grasp_does_not_count_as_checking_the_grasp() {
    let report = report_of(&variant(
        &format!("    close_gripper()\n    move_to(above(pick, APPROACH))\n{GRASP_CHECK}"),
        "    if is_holding():\n        raise RuntimeError(\"the gripper is not empty\")\n    close_gripper()\n    move_to(above(pick, APPROACH))\n",
    ));
    assert_eq!(report["executable"], true);
    assert_eq!(unmet(&report), vec!["grasp-checked-before-driving"]);
    let errors = errors(&report);
    // The grasp still goes unchecked at the loaded navigate_to.
    assert_eq!((errors[0].0.as_str(), errors[0].1), ("wrong_action", Some(40)));
}

#[test]
fn grasping_a_column_at_its_middle_like_a_beam_drives_the_gripper_into_it() {
    let report = report_of(&variant(
        "    pick = get_pick_position(name)\n",
        "    pick = get_pick_position(name)\n    if kind_of(name) == \"column\":\n        pick[2] -= 0.07\n",
    ));
    assert_eq!(report["executable"], false);
    assert_eq!(condition(&report, "no-collision")["met"], false);
    assert!(
        detail(&report, "no-collision").contains("the gripper would hit column_1"),
        "{}",
        detail(&report, "no-collision")
    );
    // The move down to the grasp point, two lines further down in the variant.
    let errors = errors(&report);
    assert!(
        errors.iter().any(|(c, l, m)| c == "wrong_parameter" && *l == Some(33) && m.contains("collision")),
        "{errors:?}"
    );
}

#[test]
fn placing_without_driving_to_the_assembly_station_is_out_of_the_arms_reach() {
    let report = report_of(&variant("    navigate_to(get_area_position(\"assembly_station\"))\n", ""));
    assert_eq!(report["executable"], false);
    assert_eq!(condition(&report, "reached-from-stations")["met"], false);
    let errors = errors(&report);
    assert_eq!((errors[0].0.as_str(), errors[0].1), ("wrong_parameter", Some(41)));
    assert!(
        errors[0].2.contains("move_to: unreachable") && errors[0].2.contains("out of the arm's reach"),
        "{}",
        errors[0].2
    );
}

#[test]
fn every_material_from_one_station_leaves_the_short_beams_out_of_reach() {
    let report = report_of(&variant(
        "    navigate_to(get_area_position(kind_of(name) + \"_station\"))\n",
        "    navigate_to(get_area_position(\"long_beam_station\"))\n",
    ));
    assert_eq!(report["executable"], false);
    assert_eq!(condition(&report, "reached-from-stations")["met"], false);
    let errors = errors(&report);
    // The long beams were picked and placed; the first short beam is too far away.
    assert_eq!((errors[0].0.as_str(), errors[0].1), ("wrong_parameter", Some(30)));
    assert!(errors[0].2.starts_with("move_to: unreachable"), "{}", errors[0].2);
    assert!(detail(&report, "pieces-at-targets").contains("short_beam_1"));
}

#[test]
fn driving_with_the_arm_out_leaves_the_base_no_room_at_the_assembly_station() {
    let report = report_of(&variant("    move_to(above(pick, CLEAR))\n    go_home()\n", ""));
    assert_eq!(report["executable"], false);
    let errors = errors(&report);
    // The planner grows the scene by the arm reaching out with its load: with the arm
    // out, the station is too close to the frame.
    assert_eq!((errors[0].0.as_str(), errors[0].1), ("wrong_parameter", Some(38)));
    assert!(
        errors[0].2.starts_with("navigate_to: unreachable: the base cannot stand at [0.000, 0.000]"),
        "{}",
        errors[0].2
    );
}

#[test]
fn upper_short_beams_left_along_y_fail_the_yaw_of_their_side() {
    let report = report_of(&variant(
        "    place = get_place_position(step, name)\n",
        "    place = get_place_position(step, name)\n    if step > 10:\n        place[3] = pick[3]\n",
    ));
    assert_eq!(report["executable"], true);
    // Laid across, the upper beams do not rest where they are let go either.
    assert_eq!(unmet(&report), vec!["pieces-at-targets", "beam-yaw-matches-side", "release-height"]);
    let yaw = detail(&report, "beam-yaw-matches-side");
    assert!(yaw.contains("short_beam_3 lies at yaw") && yaw.contains("its side of the structure needs 0.0°"), "{yaw}");
    assert!(!yaw.contains("long_beam"), "{yaw}");
    assert!(errors(&report).iter().any(|(c, _, m)| c == "wrong_parameter" && m.contains("beam-yaw-matches-side")));
}

#[test]
fn placing_a_column_before_the_one_of_the_step_before_fails_the_assembly_order() {
    let source = variant(
        "for step, name in enumerate(PIECES, start=1):",
        "for name in PIECES[:4] + [\"column_2\", \"column_1\"] + PIECES[6:]:\n    step = 1 + PIECES.index(name)",
    );
    let report = report_of(&source);
    assert_eq!(report["executable"], true);
    assert_eq!(unmet(&report), vec!["assembly-order"], "{:#}", report["conditions"]);
    assert!(detail(&report, "assembly-order").contains("column_1 (step 5) was placed after step 6"));
    let errors = errors(&report);
    // The release of column_1, a line further down in the variant.
    assert_eq!((errors[0].0.as_str(), errors[0].1), ("wrong_action", Some(45)));
}

#[test]
fn never_checking_the_gripper_fails_that_condition_at_the_first_grasp() {
    let report = report_of(&variant("check_gripper()\n", ""));
    assert_eq!(report["executable"], true);
    assert_eq!(unmet(&report), vec!["gripper-checked"]);
    let errors = errors(&report);
    assert_eq!((errors[0].0.as_str(), errors[0].1), ("wrong_action", Some(31)));
}
