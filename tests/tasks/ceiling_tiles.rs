//! Task 7, nine ceiling tiles pushed up through a suspended grid by a mobile manipulator:
//! the reference program meets every condition, and each special condition can fail.
//!
//! The grid's row openings are 0.56 m between the runners' edges; a tile is 0.6 m along Y
//! and 0.015 m thick, so rolled by θ about X it is 0.6·cos θ + 0.015·sin θ wide: it passes
//! from about 23° (0.55 m at 25°, 0.53 m at the reference's 30°), and hits a runner below.

use crate::common::{condition, errors, unmet};
use serde_json::Value;

const TASK: &str = "tasks/07-ceiling-tiles.toml";

/// The reference program's line that pushes the tilted tile up through its opening.
const PUSH_UP_LINE: u64 = 36;
/// Its line that turns the suction pump off at the place.
const RELEASE_LINE: u64 = 39;

fn report_of(source: &str) -> Value {
    crate::common::report_for(TASK, source)
}

fn variant(from: &str, to: &str) -> String {
    crate::common::variant_of(TASK, from, to)
}

/// A run the safety policy stopped when the held tile would have hit a main runner on
/// the way up: a wrong parameter at the push-up line, no-collision unmet.
fn assert_stopped_by_a_runner(report: &Value) {
    assert_eq!(report["executable"], false);
    assert!(unmet(report).contains(&"no-collision".to_owned()), "{:#}", report["conditions"]);
    let errors = errors(report);
    assert_eq!(errors.len(), 1, "{errors:?}");
    let (category, line, message) = &errors[0];
    assert_eq!((category.as_str(), *line), ("wrong_parameter", Some(PUSH_UP_LINE)), "{errors:?}");
    assert!(message.contains("the held tile_1 would hit main_runner_"), "{message}");
    assert!(message.contains("protective stop"), "{message}");
}

#[test]
fn the_reference_program_installs_the_ceiling_meeting_every_condition() {
    let report = report_of(&crate::common::reference_of(TASK));
    assert_eq!(report["condition_recall"], 1.0, "{:#}", report["conditions"]);
    assert_eq!(errors(&report), vec![]);
    assert!(report["position_error_mm"]["max"].as_f64().unwrap() < 2.0);
    let detail = condition(&report, "tilted-insertion")["detail"].as_str().unwrap();
    assert!(detail.contains("each of 9 pieces passed the grid tilted at least 25°"), "{detail}");
}

#[test]
fn pushing_a_level_tile_up_hits_the_runners_and_is_refused() {
    let report = report_of(&variant("TILT = math.radians(30)", "TILT = 0.0"));
    assert_stopped_by_a_runner(&report);
}

#[test]
fn a_tile_rolled_too_little_still_hits_a_runner() {
    // 20°: 0.569 m wide, wider than the 0.56 m opening.
    let report = report_of(&variant("TILT = math.radians(30)", "TILT = math.radians(20)"));
    assert_stopped_by_a_runner(&report);
}

#[test]
fn a_tilt_that_just_clears_the_runners_but_is_under_25_degrees_fails_tilted_insertion() {
    // 24°: 0.554 m wide, so it passes without collision, but the task asks for 25°.
    let report = report_of(&variant("TILT = math.radians(30)", "TILT = math.radians(24)"));
    assert_eq!(report["executable"], true, "{:#}", report["errors"]);
    // The roll the description states is checked twice: where the tile crosses the
    // grid plane, and at the end of the roll and of the push up (the insertion steps).
    assert_eq!(unmet(&report), vec!["tilted-insertion", "insertion-steps"], "{:#}", report["conditions"]);
    let detail = condition(&report, "tilted-insertion")["detail"].as_str().unwrap();
    assert!(detail.contains("tile_1 went up through the grid plane tilted only 24.0°"), "{detail}");
    let steps = condition(&report, "insertion-steps")["detail"].as_str().unwrap();
    assert!(steps.contains("ended tilted by 24.0°, under 25°"), "{steps}");
    let errors = errors(&report);
    assert_eq!(errors.len(), 2, "{errors:?}");
    assert_eq!((errors[0].0.as_str(), errors[0].1), ("wrong_parameter", Some(RELEASE_LINE)), "{errors:?}");
}

#[test]
fn letting_a_tile_go_before_it_is_level_fails_tilted_insertion() {
    // Levelled only to 5° and let go just above the runners: the tile drops onto them.
    let source = variant(
        "    move_to(at(place, z=LEVEL_Z))\n    move_to(place)\n",
        "    move_to(at(place, z=LEVEL_Z, tilt=math.radians(5)))\n    move_to(at(place, z=place[2] + 0.03, tilt=math.radians(5)))\n",
    );
    let report = report_of(&source);
    let tilted = condition(&report, "tilted-insertion");
    assert_eq!(tilted["met"], false);
    let detail = tilted["detail"].as_str().unwrap();
    assert!(detail.contains("tile_1 (action 17) was let go tilted, not levelled"), "{detail}");
    let errors = errors(&report);
    assert!(
        errors
            .iter()
            .any(|(c, l, m)| c == "wrong_parameter" && *l == Some(RELEASE_LINE) && m.contains("tilted-insertion")),
        "{errors:?}"
    );
    // Let go tilted, the tile comes to rest on the runners and on the cup under it (the
    // robot is a solid in the physics), not through the cup, which can retreat.
    assert_eq!(report["executable"], true);
}

#[test]
fn installing_the_last_row_before_the_middle_one_fails_the_assembly_order() {
    let report = report_of(&variant("for i in range(1, 10):", "for i in [1, 2, 3, 7, 8, 9, 4, 5, 6]:"));
    assert_eq!(report["executable"], true, "{:#}", report["errors"]);
    assert_eq!(unmet(&report), vec!["assembly-order"], "{:#}", report["conditions"]);
    let errors = errors(&report);
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert_eq!(errors[0].0, "wrong_action");
    assert!(errors[0].2.contains("tile_4 (step 4) was placed after step 9"), "{errors:?}");
}

#[test]
fn the_pull_out_made_as_two_straight_moves_along_one_line_is_one_pull() {
    // Half the 0.5 m first, then the rest: one stated motion, made as two commands.
    let report = report_of(&variant(
        "    move_to(at(pick, z=pick[2] + LIFT_OFF, dy=-PULL_OUT))\n",
        "    move_to(at(pick, z=pick[2] + LIFT_OFF, dy=-PULL_OUT / 2))\n    move_to(at(pick, z=pick[2] + LIFT_OFF, dy=-PULL_OUT))\n",
    ));
    assert_eq!(report["condition_recall"], 1.0, "{:#}", report["conditions"]);
}
