//! Task 5, nine struts stacked with a person: the reference program meets every
//! condition, and each special condition can fail: a strut laid without the person's
//! signal, a wait with the arm in the person's zone, and a strut let go before it rests
//! on its supports.

use crate::common::{detail, errors, unmet};
use serde_json::Value;

const TASK: &str = "tasks/05-shared-struts.toml";
/// The reference program's open_gripper() that lets each strut go.
const RELEASE_LINE: u64 = 26;

fn report_of(source: &str) -> Value {
    crate::common::report_for(TASK, source)
}

fn variant(from: &str, to: &str) -> String {
    crate::common::variant_of(TASK, from, to)
}

#[test]
fn the_reference_program_builds_the_stack_with_the_person_meeting_every_condition() {
    let report = report_of(&crate::common::reference_of(TASK));
    assert_eq!(report["condition_recall"], 1.0, "{:#}", report["conditions"]);
    assert_eq!(errors(&report), vec![]);
    assert!(detail(&report, "signal-before-placements").contains("each of 3 placements came after a signal"));
}

#[test]
fn laying_a_strut_without_a_new_signal_fails_that_condition_alone() {
    // Both later steps of the person are asked for before strut_6: strut_9 finds its
    // supports in place, but it is laid without a signal since the robot's last placement.
    let report = report_of(&variant(
        "    wait_for_signal()\n",
        "    if step == 3:\n        wait_for_signal()\n    elif step == 6:\n        wait_for_signal()\n        wait_for_signal()\n",
    ));
    assert_eq!(report["executable"], true);
    assert_eq!(unmet(&report), vec!["signal-before-placements"], "{:#}", report["conditions"]);
    let detail = detail(&report, "signal-before-placements");
    assert!(detail.contains("strut_9 was placed (action 49) without waiting for the person's signal"), "{detail}");
    let errors = errors(&report);
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert_eq!((errors[0].0.as_str(), errors[0].1), ("wrong_action", Some(RELEASE_LINE)));
}

#[test]
fn laying_the_last_strut_before_the_persons_step_tips_it_off_its_one_support() {
    // Without the person's strut_7 and strut_8, strut_9 rests on one end on strut_6 and tips.
    let report = report_of(&variant("    wait_for_signal()\n", "    if step != 9:\n        wait_for_signal()\n"));
    assert_eq!(report["executable"], true);
    assert_eq!(
        unmet(&report),
        vec!["struts-at-targets", "signal-before-placements", "supported-on-release"],
        "{:#}",
        report["conditions"]
    );
    assert!(detail(&report, "signal-before-placements").contains("strut_9 was placed"));
    let supported = detail(&report, "supported-on-release");
    assert!(supported.starts_with("strut_9 moved") && supported.ends_with("it was not supported"), "{supported}");
    let errors = errors(&report);
    assert!(errors.contains(&(
        "wrong_parameter".into(),
        Some(RELEASE_LINE),
        format!(
            "condition supported-on-release not met: Each strut is held until it rests on its supports: let go, it moves at most 1 mm. ({supported})"
        )
    )));
    assert!(
        errors
            .iter()
            .any(|(c, l, m)| c == "wrong_action" && *l == Some(RELEASE_LINE) && m.contains("signal-before-placements"))
    );
}

#[test]
fn waiting_with_the_arm_over_the_stack_is_refused_as_a_collision_with_the_persons_zone() {
    // Without going home after a placement, the next wait_for_signal() finds the arm
    // above strut_6, inside the zone (above strut_3 it was still just outside).
    let source = variant(
        "    move_to(above(place, SAFE_DISTANCE))\n    go_home()\n",
        "    move_to(above(place, SAFE_DISTANCE))\n",
    );
    let report = report_of(&source);
    assert_eq!(report["executable"], false);
    assert_eq!(report["termination"]["action_error"]["kind"], "collision");
    let unmet = unmet(&report);
    assert!(unmet.contains(&"clear-of-person-zone".to_owned()), "{unmet:?}");
    assert!(detail(&report, "clear-of-person-zone").contains("inside the person's zone"));
    // The refusal is counted once: the zone condition does not count it twice; the
    // arm-home condition, which waiting with the arm out breaks too, is its own error.
    let errors = errors(&report);
    assert_eq!(errors.len(), 2, "{errors:?}");
    assert!(errors[1].2.starts_with("condition arm-home-before-driving-and-waiting not met"), "{errors:?}");
    assert_eq!((errors[0].0.as_str(), errors[0].1), ("wrong_parameter", Some(34)));
    assert!(
        errors[0].2.starts_with("wait_for_signal: collision: the forearm is inside the person's zone"),
        "{}",
        errors[0].2
    );
}

#[test]
fn letting_go_above_the_supports_fails_the_support_condition() {
    let report = report_of(&variant("    move_to(place)\n", "    move_to(above(place, 0.03))\n"));
    assert_eq!(report["executable"], true);
    assert_eq!(unmet(&report), vec!["supported-on-release"], "{:#}", report["conditions"]);
    let detail = detail(&report, "supported-on-release");
    assert!(detail.contains("strut_3 moved 30.0 mm after it was let go (action 15): it was not supported"), "{detail}");
    let errors = errors(&report);
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert_eq!((errors[0].0.as_str(), errors[0].1), ("wrong_parameter", Some(RELEASE_LINE)));
}
