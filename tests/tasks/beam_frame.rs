//! Task 4, a frame of four beams of two lengths: the reference program meets every
//! condition, and each special condition can fail.

use crate::common::{errors, unmet};
use serde_json::Value;

const TASK: &str = "tasks/04-beam-frame.toml";

fn report_of(source: &str) -> Value {
    crate::common::report_for(TASK, source)
}

fn variant(from: &str, to: &str) -> String {
    crate::common::variant_of(TASK, from, to)
}

#[test]
fn the_reference_program_assembles_the_frame_meeting_every_condition() {
    let report = report_of(&crate::common::reference_of(TASK));
    assert_eq!(report["condition_recall"], 1.0, "{:#}", report["conditions"]);
    assert_eq!(errors(&report), vec![]);
}

#[test]
fn laying_every_beam_along_x_swings_the_first_short_beam_through_the_robot_s_own_upper_arm() {
    // Kept along X, the 1.45 m short beam is carried across the arm: the policy refuses
    // the move as the robot hitting itself (before, it was laid and failed only its yaw).
    let report = report_of(&variant(
        "    place = get_place_position(step, name)\n",
        "    place = get_place_position(step, name)\n    place[3] = 0.0\n",
    ));
    assert_eq!(report["executable"], false);
    let errors = errors(&report);
    assert!(errors[0].2.contains("the held short_beam_1 would hit the robot's own upper arm"), "{errors:?}");
    assert!(crate::common::unmet(&report).contains(&"no-collision".to_owned()), "{:#}", report["conditions"]);
}

#[test]
fn laying_the_short_beams_first_fails_the_order() {
    let source = variant(
        "BEAMS = [\"long_beam_1\", \"long_beam_2\", \"short_beam_1\", \"short_beam_2\"]",
        "BEAMS = [\"short_beam_1\", \"short_beam_2\", \"long_beam_1\", \"long_beam_2\"]",
    )
    .replace("for step, name in enumerate(BEAMS, start=1):", "for name in BEAMS:\n    step = 1 + [\"long_beam_1\", \"long_beam_2\", \"short_beam_1\", \"short_beam_2\"].index(name)");
    let report = report_of(&source);
    assert_eq!(unmet(&report), vec!["long-beams-first"], "{:#}", report["conditions"]);
    assert_eq!(errors(&report)[0].0, "wrong_action");
}

#[test]
fn a_beam_asked_for_at_another_beams_step_is_a_wrong_parameter() {
    let report = report_of("p = get_place_position(3, 'long_beam_1')\n");
    let errors = errors(&report);
    assert_eq!(errors[0].0, "wrong_parameter");
    assert!(errors[0].2.contains("assembly step 3 places short_beam_1, not long_beam_1"), "{}", errors[0].2);
}
