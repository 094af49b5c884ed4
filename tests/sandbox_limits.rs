//! Adversarial programs: every limit ends the run as a classified runtime error, the
//! host survives, and the report is still written.

use crate::common::{errors, report_json, run_with};
use mortar::sandbox::Limits;

fn runtime_error(source: &str, limits: Limits) -> (serde_json::Value, String) {
    let report = report_json(&run_with(source, limits));
    assert_eq!(report["executable"], false, "{report:#}");
    let errors = errors(&report);
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert_eq!(errors[0].0, "runtime", "{errors:?}");
    let message = errors[0].2.clone();
    (report, message)
}

#[test]
fn an_endless_loop_runs_out_of_fuel() {
    let (report, message) = runtime_error("while True:\n    pass\n", Limits::default());
    assert_eq!(report["termination"]["kind"], "out_of_fuel");
    assert!(message.contains("ran out of fuel"), "{message}");
    assert_eq!(report["fuel_consumed"], Limits::default().fuel);
}

#[test]
fn a_list_memory_bomb_is_stopped_naming_memory() {
    let (_, message) = runtime_error("x = [0] * 10**9\n", Limits::default());
    assert!(message.starts_with("MemoryError"), "{message}");
}

#[test]
fn a_string_memory_bomb_is_stopped_naming_memory() {
    let (_, message) = runtime_error("x = 'x' * 10**10\n", Limits::default());
    assert!(message.contains("memory"), "{message}");
    let (_, message) = runtime_error("x = 'x' * 10**9\n", Limits::default());
    assert!(message.starts_with("MemoryError"), "{message}");
}

#[test]
fn memory_that_grows_step_by_step_hits_the_store_limit() {
    let limits = Limits { memory_bytes: 64 << 20, ..Limits::default() };
    let (report, message) = runtime_error("x = []\nwhile True:\n    x.append('abcdefgh' * 1000)\n", limits);
    assert_eq!(report["termination"]["kind"], "out_of_memory");
    assert!(message.contains("ran out of memory: the limit is 64 MiB"), "{message}");
}

#[test]
fn deep_recursion_ends_as_a_runtime_error() {
    let (_, message) = runtime_error("def f(n):\n    return f(n + 1)\n\nf(0)\n", Limits::default());
    assert!(message.starts_with("RecursionError"), "{message}");
}

#[test]
fn the_wall_clock_deadline_backs_up_fuel() {
    let limits = Limits { fuel: u64::MAX / 2, deadline_ms: 100, ..Limits::default() };
    let (report, message) = runtime_error("while True:\n    pass\n", limits);
    assert_eq!(report["termination"]["kind"], "deadline");
    assert!(message.contains("deadline of 100 ms"), "{message}");
}

#[test]
fn the_number_of_robot_calls_is_capped() {
    let limits = Limits { max_host_calls: 10, ..Limits::default() };
    let (report, message) = runtime_error("while True:\n    get_pick_position('brick_1')\n", limits);
    assert_eq!(report["termination"]["kind"], "host_call_limit");
    assert!(message.contains("more than 10 robot API calls"), "{message}");
    assert_eq!(report["trace"].as_array().map(Vec::len), Some(10));
}

#[test]
fn past_the_error_cap_the_error_that_ended_the_run_is_still_listed_and_the_rest_counted() {
    // 150 refused calls (an object that does not exist, caught), then the call limit.
    let limits = Limits { max_host_calls: 150, ..Limits::default() };
    let source =
        "while True:\n    try:\n        get_pick_position('no_such_brick')\n    except Exception:\n        pass\n";
    let report = report_json(&run_with(source, limits));
    assert_eq!(report["termination"]["kind"], "host_call_limit", "{report:#}");
    let listed = report["errors"].as_array().unwrap();
    assert_eq!(listed.len(), mortar::metrics::MAX_REPORTED_ERRORS);
    let last = listed.last().unwrap();
    assert_eq!(last["category"], "runtime", "{last}");
    assert!(last["message"].as_str().unwrap().contains("more than 150 robot API calls"), "{last}");
    let dropped = report["errors_dropped"].as_u64().unwrap();
    let by_category: u64 =
        report["errors_dropped_by_category"].as_object().unwrap().values().filter_map(|v| v.as_u64()).sum();
    assert_eq!(dropped, by_category, "{report:#}");
    assert_eq!(report["errors_dropped_by_category"]["wrong_parameter"].as_u64(), Some(51), "{report:#}");
}

#[test]
fn the_host_keeps_working_after_a_trap() {
    let _ = run_with("x = [0] * 10**9\n", Limits::default());
    let _ = run_with("while True:\n    pass\n", Limits::default());
    let report = report_json(&run_with("check_gripper()\n", Limits::default()));
    assert_eq!(report["executable"], true);
}

#[test]
fn the_same_program_gives_the_same_report_apart_from_timing() {
    let source = std::fs::read_to_string(crate::common::root().join("tasks/00-pick-and-place.py")).unwrap();
    let first = crate::common::without_timing(report_json(&run_with(&source, Limits::default())));
    let second = crate::common::without_timing(report_json(&run_with(&source, Limits::default())));
    assert_eq!(serde_json::to_string(&first).unwrap(), serde_json::to_string(&second).unwrap());
    // Fuel, too, is the same from run to run: the guest's random source and clocks are fixed.
    assert!(first["fuel_consumed"].as_u64().unwrap() > 0);
}

#[test]
fn a_component_that_imports_the_filesystem_is_refused_naming_the_import() {
    let wasm = wat::parse_str(
        r#"(component
            (import "wasi:filesystem/types@0.2.6" (instance))
            (import "wasi:sockets/tcp@0.2.6" (instance))
        )"#,
    )
    .unwrap();
    let Err(error) = crate::common::sandbox().load_component("test", &wasm) else {
        panic!("a component importing wasi:filesystem was accepted");
    };
    let error = error.to_string();
    assert!(error.contains("wasi:filesystem/types@0.2.6, wasi:sockets/tcp@0.2.6"), "{error}");
    assert!(error.contains("does not grant"), "{error}");
}
