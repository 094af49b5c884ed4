//! Task 8, the vault's two leaves built alternately with a drawing-out movement before
//! each fit-in: the reference program meets every condition, and each special condition
//! can fail.

use crate::common::{condition, errors, unmet};
use serde_json::Value;

const TASK: &str = "tasks/08-vault-leaves.toml";

fn report_of(source: &str) -> Value {
    crate::common::report_for(TASK, source)
}

fn variant(from: &str, to: &str) -> String {
    crate::common::variant_of(TASK, from, to)
}

#[test]
fn the_reference_program_builds_both_leaves_meeting_every_condition() {
    let report = report_of(&crate::common::reference_of(TASK));
    assert_eq!(report["condition_recall"], 1.0, "{:#}", report["conditions"]);
    assert_eq!(errors(&report), vec![]);
}

#[test]
fn fitting_in_without_drawing_out_fails_that_condition_as_a_wrong_action() {
    let report = report_of(&variant("    move_to(shifted(place, away, 0))\n    move_to(place)\n", ""));
    assert_eq!(report["executable"], true);
    assert_eq!(unmet(&report), vec!["drawing-out"]);
    let errors = errors(&report);
    assert_eq!(errors.len(), 1);
    assert_eq!(errors[0].0, "wrong_action");
}

#[test]
fn drawing_out_too_far_fails_the_condition() {
    let report = report_of(&variant("DRAW_OUT = 0.03", "DRAW_OUT = 0.1"));
    let detail = condition(&report, "drawing-out")["detail"].as_str().unwrap();
    assert!(detail.contains("went 0.100 m sideways"), "{detail}");
}

#[test]
fn drawing_out_into_the_cavity_towards_the_other_leaf_fails_the_condition() {
    // The right distance, the wrong way: towards the other leaf.
    let report = report_of(&variant(
        "    away = -DRAW_OUT if i % 2 == 1 else DRAW_OUT\n",
        "    away = DRAW_OUT if i % 2 == 1 else -DRAW_OUT\n",
    ));
    assert_eq!(condition(&report, "drawing-out")["met"], false, "{:#}", report["conditions"]);
    let detail = condition(&report, "drawing-out")["detail"].as_str().unwrap();
    assert!(detail.contains("drawn out towards the other leaf, into the cavity"), "{detail}");
}

#[test]
fn building_one_side_before_the_other_fails_the_alternation() {
    let source = variant("for i in range(1, 9):", "for i in [1, 3, 5, 7, 2, 4, 6, 8]:");
    let report = report_of(&source);
    assert_eq!(condition(&report, "alternating-sides")["met"], false);
    let detail = condition(&report, "alternating-sides")["detail"].as_str().unwrap();
    assert!(detail.contains("brick_3 followed brick_1 on the same side (front)"), "{detail}");
}

#[test]
fn a_drawing_out_made_as_one_cartesian_path_out_and_back_counts() {
    // Out 3 cm and back in one execute(): its two ends are the place, its corner is the
    // drawing-out.
    let report = report_of(&variant(
        "    move_to(shifted(place, away, 0))\n    move_to(place)\n",
        "    compute_cartesian_path([shifted(place, away, 0), place])\n    execute()\n",
    ));
    assert_eq!(report["condition_recall"], 1.0, "{:#}", report["conditions"]);
}

#[test]
fn a_drawing_out_along_the_leaf_is_aside_not_away() {
    let report = report_of(&variant(
        "    move_to(shifted(place, away, 0))\n",
        "    move_to([place[0] + away, place[1], place[2], place[3], place[4], place[5]])\n",
    ));
    let detail = condition(&report, "drawing-out")["detail"].as_str().unwrap();
    assert!(detail.contains("drawn out aside, not straight away from the other leaf (90°"), "{detail}");
}

#[test]
fn a_waypoint_just_above_the_place_on_the_way_down_is_part_of_the_approach() {
    // 1 cm above the place, then down to it, then the drawing-out as usual: met.
    let report = report_of(&variant(
        "    move_to(place)\n    move_to(shifted(place, away, 0))\n",
        "    move_to(shifted(place, 0, 0.01))\n    move_to(place)\n    move_to(shifted(place, away, 0))\n",
    ));
    assert_eq!(report["condition_recall"], 1.0, "{:#}", report["conditions"]);
}

#[test]
fn a_drawing_out_made_by_joint_moves_is_not_straight() {
    let report = report_of(&variant(
        "    move_to(shifted(place, away, 0))\n    move_to(place)\n",
        "    move_joints(shifted(place, away, 0))\n    move_joints(place)\n",
    ));
    let detail = condition(&report, "drawing-out")["detail"].as_str().unwrap();
    assert!(detail.contains("was drawn out by a joint move (move_joints), not straight"), "{detail}");
}
