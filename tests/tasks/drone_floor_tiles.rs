//! Task 10, a UAV lays six floor tiles with a suction cup: the reference program meets
//! every condition; the take-off and landing rules, the payload and the place of release
//! can each fail; hovering costs more with a load.

use crate::common::{condition, errors, unmet};
use serde_json::Value;

const TASK: &str = "tasks/10-drone-floor-tiles.toml";

fn report_of(source: &str) -> Value {
    crate::common::report_for(TASK, source)
}

fn variant(from: &str, to: &str) -> String {
    crate::common::variant_of(TASK, from, to)
}

#[test]
fn the_reference_program_lays_the_floor_meeting_every_condition() {
    let report = report_of(&crate::common::reference_of(TASK));
    assert_eq!(report["condition_recall"], 1.0, "{:#}", report["conditions"]);
    assert_eq!(errors(&report), vec![]);
}

#[test]
fn flying_before_take_off_is_a_wrong_action() {
    let report = report_of(&variant("take_off()\n", ""));
    assert_eq!(report["executable"], false);
    let errors = errors(&report);
    assert_eq!(errors[0].0, "wrong_action");
    assert_eq!(errors[0].1, Some(12));
    assert!(errors[0].2.contains("fly_to() needs the UAV in the air; call take_off() first"), "{}", errors[0].2);
}

#[test]
fn ending_in_the_air_fails_the_landing_rule() {
    let report = report_of(&variant("land()\n", ""));
    assert_eq!(unmet(&report), vec!["take-off-and-land"]);
    let detail = condition(&report, "take-off-and-land")["detail"].as_str().unwrap();
    assert!(detail.contains("the run ended with the UAV still in the air"), "{detail}");
    assert_eq!(errors(&report)[0].0, "wrong_action");
}

#[test]
fn landing_2_3_m_from_the_pad_fails_the_landing_rule() {
    let report = report_of(&variant("fly_to([pad[0], pad[1], 1.0])\n", "fly_to([pad[0] + 2.3, pad[1], 1.0])\n"));
    assert_eq!(report["executable"], true, "{:#}", report["termination"]);
    assert_eq!(unmet(&report), vec!["take-off-and-land"], "{:#}", report["conditions"]);
    let detail = condition(&report, "take-off-and-land")["detail"].as_str().unwrap();
    assert!(detail.starts_with("landed at [2.300, 0.000], off landing_pad"), "{detail}");
}

#[test]
fn switching_the_pump_off_above_the_place_fails_the_release_rule() {
    let report =
        report_of(&variant("    fly_to(above(place, 0))\n    turn_off_suction_pump()", "    turn_off_suction_pump()"));
    let failed = unmet(&report);
    assert!(failed.contains(&"released-at-targets".to_owned()), "{failed:?}");
    let detail = condition(&report, "released-at-targets")["detail"].as_str().unwrap();
    assert!(detail.contains("tile_1 was let go 300 mm from its place"), "{detail}");
}

#[test]
fn the_ceramic_tile_is_above_the_payload_and_refused_with_the_masses() {
    let report = report_of(
        "take_off()\npick = get_pick_position(\"ceramic_tile\")\nfly_to([pick[0], pick[1], pick[2] + 0.3])\n\
         fly_to(pick[:3])\nturn_on_suction_pump()\n",
    );
    assert_eq!(condition(&report, "payload")["met"], false);
    let errors = errors(&report);
    assert_eq!(errors[0].0, "wrong_parameter");
    assert_eq!(errors[0].1, Some(5));
    assert!(
        errors[0].2.contains("ceramic_tile weighs 0.9 kg; with the 0.08 kg tool that exceeds the 0.42 kg payload"),
        "{}",
        errors[0].2
    );
}

#[test]
fn climbing_with_a_tile_costs_more_energy_than_the_same_climb_empty() {
    let report = report_of(&crate::common::reference_of(TASK));
    let trace = report["trace"].as_array().unwrap();
    let climb = |after: &str| {
        let at = trace.iter().position(|e| e["action"] == after).unwrap();
        let entry = &trace[at + 1];
        assert_eq!(entry["action"], "fly_to");
        (entry["duration_s"].as_f64().unwrap(), entry["energy_j"].as_f64().unwrap())
    };
    let (loaded_s, loaded_j) = climb("turn_on_suction_pump");
    let (empty_s, empty_j) = climb("turn_off_suction_pump");
    assert!((loaded_s - empty_s).abs() < 1e-9, "the same 0.3 m climb: {loaded_s} s and {empty_s} s");
    // Hover power grows as mass^1.5 and the climb's work with the mass.
    assert!(loaded_j > empty_j * 1.05, "{loaded_j} J loaded, {empty_j} J empty");
}
