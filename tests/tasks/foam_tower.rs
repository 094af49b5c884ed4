//! Task 3, a UAV builds a tower of forty foam bricks: the reference program meets every
//! condition, and each flight rule can fail.

use crate::common::{condition, errors, unmet};
use serde_json::Value;

const TASK: &str = "tasks/03-foam-tower.toml";

fn report_of(source: &str) -> Value {
    crate::common::report_for(TASK, source)
}

fn variant(from: &str, to: &str) -> String {
    crate::common::variant_of(TASK, from, to)
}

#[test]
fn the_reference_program_builds_the_tower_meeting_every_condition() {
    let report = report_of(&crate::common::reference_of(TASK));
    assert_eq!(report["condition_recall"], 1.0, "{:#}", report["conditions"]);
    assert_eq!(errors(&report), vec![]);
    assert_eq!(report["executable"], true);
}

#[test]
fn carrying_bricks_too_low_over_the_tower_fails_the_carry_altitude() {
    let report = report_of(&variant("CARRY_ALTITUDE = 1.0 ", "CARRY_ALTITUDE = 0.7 "));
    // Climbing only to 0.7 m, the drone also never climbs vertically up to where a
    // carried brick clears the tower (the tool at 0.75 m).
    assert_eq!(unmet(&report), vec!["carry-altitude", "vertical-at-pick-and-place"]);
    let detail = condition(&report, "carry-altitude")["detail"].as_str().unwrap();
    assert!(detail.contains("flew brick_1 across with its underside at 0.650 m, below 0.700 m"), "{detail}");
    let errors = errors(&report);
    assert_eq!(errors.len(), 2, "{errors:?}");
    assert_eq!(errors[0].0, "wrong_parameter");
}

#[test]
fn carrying_a_brick_low_in_hops_shorter_than_a_centimetre_fails_the_carry_altitude() {
    // brick_1 goes from its pick to above its place in 9.5 mm hops with its underside at
    // 0.55 m: each hop is short, none is above the pick or the place.
    let hops = "    place = get_place_position(i, name)\n    if i == 1:\n        here = at_altitude(pick, 0.6)\n        fly_to(here)\n        target = at_altitude(place, 0.6)\n        while abs(target[0] - here[0]) + abs(target[1] - here[1]) > 0.01:\n            step = [max(-0.0095, min(0.0095, target[k] - here[k])) for k in range(2)]\n            here = [here[0] + step[0], here[1] + step[1], 0.6]\n            fly_to(here)\n";
    let report = report_of(&variant("    place = get_place_position(i, name)\n", hops));
    assert_eq!(report["executable"], true, "{:#}", report["termination"]);
    assert_eq!(condition(&report, "carry-altitude")["met"], false, "{:#}", report["conditions"]);
    let detail = condition(&report, "carry-altitude")["detail"].as_str().unwrap();
    assert!(detail.contains("flew brick_1 across with its underside at 0.55"), "{detail}");
}

#[test]
fn opening_the_gripper_at_the_carrying_altitude_fails_the_hover_at_target_rule() {
    let report =
        report_of(&variant("    fly_to(at_altitude(place, place[2]))\n    open_gripper()", "    open_gripper()"));
    let failed = unmet(&report);
    assert!(failed.contains(&"released-when-hovering-at-target".to_owned()), "{failed:?}");
    let detail = condition(&report, "released-when-hovering-at-target")["detail"].as_str().unwrap();
    assert!(detail.contains("brick_1 was let go 950 mm from its place"), "{detail}");
}

#[test]
fn a_brick_above_the_payload_is_refused_with_the_masses() {
    let report = report_of(
        "take_off()\ncheck_gripper()\npick = get_pick_position(\"concrete_block\")\n\
         fly_to([pick[0], pick[1], 1.0])\nfly_to(pick[:3])\nclose_gripper()\n",
    );
    assert_eq!(condition(&report, "payload")["met"], false);
    let errors = errors(&report);
    assert_eq!(errors[0].0, "wrong_parameter");
    assert_eq!(errors[0].1, Some(6));
    assert!(
        errors[0].2.contains("concrete_block weighs 2.2 kg; with the 0.1 kg tool that exceeds the 0.42 kg payload"),
        "{}",
        errors[0].2
    );
}

#[test]
fn landing_with_a_brick_and_flying_below_the_minimum_altitude_are_refused() {
    let report = report_of(
        "take_off()\ncheck_gripper()\npick = get_pick_position(\"brick_1\")\nfly_to([pick[0], pick[1], 1.0])\n\
         fly_to(pick[:3])\nclose_gripper()\nfly_to([pick[0], pick[1], 1.0])\nland()\n",
    );
    let landing = errors(&report);
    assert_eq!((landing[0].0.as_str(), landing[0].1), ("wrong_action", Some(8)));
    assert!(landing[0].2.contains("the UAV holds brick_1; release it before landing"), "{}", landing[0].2);

    let report = report_of("take_off()\nfly_to([1.0, 1.0, -0.05])\n");
    let low = errors(&report);
    assert_eq!(low[0].0, "wrong_parameter");
    assert!(low[0].2.contains("below the 0.1 m minimum flight altitude"), "{}", low[0].2);
}

#[test]
fn arm_and_base_motions_on_the_uav_are_wrong_actions_naming_its_type() {
    for (call, needs) in [
        ("move_to(get_pick_position(\"brick_1\"))", "move_to() moves an arm; this task's robot quadrotor-1kg is a UAV"),
        (
            "navigate_to([1.0, 0.0, 0.0])",
            "navigate_to() needs a mobile manipulator; this task's robot quadrotor-1kg is a UAV",
        ),
    ] {
        let report = report_of(&format!("take_off()\n{call}\n"));
        let found = errors(&report);
        assert_eq!(found[0].0, "wrong_action", "{call}");
        assert_eq!(found[0].1, Some(2));
        assert!(found[0].2.contains(needs), "{}", found[0].2);
    }
}
