//! Task 9, four slabs installed on a wall by a mobile manipulator with a suction cup, each
//! with a free move, a vertical lift and a horizontal slide: the reference program meets
//! every condition, and each special condition can fail.

use crate::common::{condition, errors, unmet};
use serde_json::Value;

const TASK: &str = "tasks/09-wall-slabs.toml";

fn report_of(source: &str) -> Value {
    crate::common::report_for(TASK, source)
}

fn variant(from: &str, to: &str) -> String {
    crate::common::variant_of(TASK, from, to)
}

/// The line of the reference program that contains `text` (which must be there once).
fn line_of(text: &str) -> u64 {
    let source = crate::common::reference_of(TASK);
    let lines: Vec<usize> = source.lines().enumerate().filter(|(_, l)| l.contains(text)).map(|(i, _)| i + 1).collect();
    assert_eq!(lines.len(), 1, "{text:?} is on lines {lines:?}");
    lines[0] as u64
}

/// The free move to the start of the lift, in the reference program.
const MOVE_BELOW: &str = "    move_to(shifted(place, -IN_FRONT, -BELOW))";

#[test]
fn the_reference_program_installs_the_slabs_meeting_every_condition() {
    let report = report_of(&crate::common::reference_of(TASK));
    assert_eq!(report["executable"], true);
    assert_eq!(report["condition_recall"], 1.0, "{:#}", report["conditions"]);
    assert_eq!(errors(&report), vec![]);
    assert!(report["position_error_mm"]["max"].as_f64().unwrap() < 1.0);
}

#[test]
fn pushing_the_slab_onto_the_wall_with_move_to_fails_the_motion_modes_as_a_wrong_action() {
    let report = report_of(&variant("    slide_to(place)\n", "    move_to(place)\n"));
    assert_eq!(report["executable"], true);
    assert_eq!(unmet(&report), vec!["move-lift-slide"], "{:#}", report["conditions"]);
    let detail = condition(&report, "move-lift-slide")["detail"].as_str().unwrap();
    assert!(
        detail.contains("slab_1 (action 14) was placed after move → lift → move, not move → lift → slide"),
        "{detail}"
    );
    let errors = errors(&report);
    assert_eq!(errors.len(), 1, "{errors:?}");
    // The condition points at the motion made in the wrong mode: the move in place of the slide.
    assert_eq!(
        (errors[0].0.as_str(), errors[0].1),
        ("wrong_action", Some(line_of("    slide_to(place)"))),
        "{errors:?}"
    );
}

#[test]
fn a_slab_pushed_on_with_move_to_then_a_lift_and_a_slide_of_nothing_fails_the_motion_modes() {
    // The names are right, the travel is not: the move does the work, the lift and the
    // slide go nowhere.
    let report = report_of(&variant(
        "    lift_to(shifted(place, -IN_FRONT, 0))\n    slide_to(place)\n",
        "    move_to(shifted(place, -IN_FRONT, 0))\n    move_to(place)\n    lift_to(place)\n    slide_to(place)\n",
    ));
    assert_eq!(report["executable"], true, "{:#}", report["termination"]);
    assert_eq!(condition(&report, "move-lift-slide")["met"], false, "{:#}", report["conditions"]);
    let detail = condition(&report, "move-lift-slide")["detail"].as_str().unwrap();
    assert!(detail.contains("its lift (action") && detail.contains("travelled 0.000 m"), "{detail}");
}

#[test]
fn a_lift_that_also_moves_towards_the_wall_is_refused_as_a_wrong_parameter() {
    let report = report_of(&variant("    lift_to(shifted(place, -IN_FRONT, 0))", "    lift_to(place)"));
    assert_eq!(report["executable"], false);
    assert_eq!(report["termination"]["action_error"]["kind"], "invalid_argument");
    let errors = errors(&report);
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert_eq!((errors[0].0.as_str(), errors[0].1), ("wrong_parameter", Some(line_of("    lift_to("))), "{errors:?}");
    assert!(errors[0].2.contains("lift_to() moves the tool only vertically; the target is 0.050 m away sideways"));
    // The run stopped holding slab_1 in front of the wall: nothing was installed.
    assert_eq!(condition(&report, "move-lift-slide")["detail"], "nothing was placed");
}

/// The angle of `slab` in a pieces-at-targets detail ("slab_2 is 449.8 mm and 7.6° from
/// its target"), degrees.
fn angle_in(detail: &str, slab: &str) -> f64 {
    let from = detail.find(&format!("{slab} is ")).unwrap_or_else(|| panic!("{slab} is not in {detail:?}"));
    let rest = &detail[from..];
    let angle = &rest[rest.find(" and ").unwrap() + 5..rest.find('°').unwrap()];
    angle.parse().unwrap()
}

#[test]
fn a_slab_let_go_short_of_the_corbel_falls_and_is_not_vertical() {
    // slab_2's slide stops 4 cm short: let go in front of the corbel, it drops to the
    // floor and leans against it. slab_4 then drops onto the corbel in its place, upright.
    // Every lift starts 6 cm out, so that slab_2's 2 cm is still a slide (from 5 cm out it
    // would travel 1 cm, the least a slide must, to within rounding).
    let source = variant("IN_FRONT = 0.05\n", "IN_FRONT = 0.06\n")
        .replace("    slide_to(place)\n", "    slide_to(shifted(place, -0.04 if i == 2 else 0.0, 0))\n");
    assert!(source.contains("-0.04 if i == 2"), "{source}");
    let report = report_of(&source);
    assert_eq!(report["executable"], true);
    // Dropped, it also fails the release height; its slide, and every free move 6 cm
    // out, not the 5 cm the task states, fail the installation steps.
    assert_eq!(
        unmet(&report),
        vec!["slabs-at-targets", "slabs-vertical", "release-height", "installation-steps"],
        "{:#}",
        report["conditions"]
    );
    let vertical = condition(&report, "slabs-vertical")["detail"].as_str().unwrap();
    assert!(angle_in(vertical, "slab_2") > 2.0, "{vertical}");
    // slab_1 and slab_3, installed as they should be, end at their places.
    let at_targets = condition(&report, "slabs-at-targets")["detail"].as_str().unwrap();
    assert!(!at_targets.contains("slab_1") && !at_targets.contains("slab_3"), "{at_targets}");
    assert!(errors(&report).iter().all(|(category, _, _)| category == "wrong_parameter"));
}

#[test]
fn slides_that_stop_a_centimetre_short_leave_the_slabs_vertical_but_off_their_places() {
    let report = report_of(&variant("    slide_to(place)\n", "    slide_to(shifted(place, -0.01, 0))\n"));
    assert_eq!(report["executable"], true);
    // The slide ends short of the place, as the installation steps see too.
    assert_eq!(unmet(&report), vec!["slabs-at-targets", "installation-steps"], "{:#}", report["conditions"]);
    let detail = condition(&report, "slabs-at-targets")["detail"].as_str().unwrap();
    assert!(detail.contains("slab_1 is 10.0 mm"), "{detail}");
    assert!(angle_in(detail, "slab_1") < 2.0, "{detail}");
}

#[test]
fn lifting_too_close_to_the_wall_hits_the_corbel() {
    let report = report_of(&variant("IN_FRONT = 0.05", "IN_FRONT = 0.03"));
    assert_eq!(report["executable"], false);
    assert_eq!(condition(&report, "no-collision")["met"], false);
    let detail = condition(&report, "no-collision")["detail"].as_str().unwrap();
    assert!(detail.contains("the held slab_1 would hit corbel"), "{detail}");
    let errors = errors(&report);
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert_eq!((errors[0].0.as_str(), errors[0].1), ("wrong_parameter", Some(line_of(MOVE_BELOW))), "{errors:?}");
}

#[test]
fn installing_column_by_column_fails_the_assembly_order() {
    // Physically sound (slab_3 stands on slab_1), but not the lower row first.
    let report = report_of(&variant("for i in range(1, 5):", "for i in [1, 3, 2, 4]:"));
    assert_eq!(report["executable"], true);
    assert_eq!(unmet(&report), vec!["assembly-order"], "{:#}", report["conditions"]);
    let detail = condition(&report, "assembly-order")["detail"].as_str().unwrap();
    assert!(detail.contains("slab_2 (step 2) was placed after step 3"), "{detail}");
    let errors = errors(&report);
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert_eq!((errors[0].0.as_str(), errors[0].1), ("wrong_action", Some(line_of("turn_off_suction_pump()"))));
}

#[test]
fn a_lift_made_as_two_lifts_is_one_lift() {
    let report = report_of(&variant(
        "    lift_to(shifted(place, -IN_FRONT, 0))\n",
        "    lift_to(shifted(place, -IN_FRONT, -0.05))\n    lift_to(shifted(place, -IN_FRONT, 0))\n",
    ));
    assert_eq!(report["condition_recall"], 1.0, "{:#}", report["conditions"]);
}
