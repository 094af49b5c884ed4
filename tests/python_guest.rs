//! The Python guests as a program author meets them: the robot API by the paper's names,
//! poses as lists, errors with lines, captured output, and no way out of the sandbox.
//! Every test holds under both interpreters, Monty and CPython, each run on its own.

use mortar::run::PythonChoice;
use serde_json::Value;

use crate::common::{INTERPRETERS, errors, report_in};

fn termination(report: &Value) -> &Value {
    &report["termination"]
}

#[test]
fn the_reference_program_of_the_smoke_task_meets_every_condition() {
    let source = std::fs::read_to_string(crate::common::root().join("tasks/00-pick-and-place.py")).unwrap();
    for python in INTERPRETERS {
        let report = report_in(python, &source);
        assert_eq!(report["executable"], true, "{python:?}");
        assert_eq!(report["condition_recall"], 1.0, "{python:?}");
        assert_eq!(errors(&report), vec![], "{python:?}");
        assert_eq!(report["trace"].as_array().map(Vec::len), Some(32), "{python:?}");
        assert!(report["working_time_s"].as_f64().unwrap() > 10.0);
        assert_eq!(report["output"], "placed brick_1 (step 1)\nplaced brick_2 (step 2)\nplaced brick_3 (step 3)\n");
        assert_eq!(report["interpreter"], if python == PythonChoice::Monty { "monty" } else { "cpython" });
    }
}

#[test]
fn a_syntax_error_is_reported_as_syntax_with_its_line() {
    for python in INTERPRETERS {
        let report = report_in(python, "check_gripper()\nif True\n    go_home()\n");
        assert_eq!(report["executable"], false);
        let errors = errors(&report);
        assert_eq!(errors.len(), 1, "{python:?}: {errors:?}");
        assert_eq!((errors[0].0.as_str(), errors[0].1), ("syntax", Some(2)), "{python:?}");
        assert!(errors[0].2.starts_with("SyntaxError"), "{python:?}: {}", errors[0].2);
        // Nothing ran.
        assert_eq!(report["trace"], serde_json::json!([]), "{python:?}");
    }
}

#[test]
fn an_uncaught_exception_ends_the_run_with_a_traceback_and_line() {
    for python in INTERPRETERS {
        let report = report_in(python, "x = 1\n\ndef f():\n    return 1 / 0\n\nf()\n");
        assert_eq!(report["executable"], false);
        assert_eq!(
            errors(&report),
            vec![("runtime".into(), Some(4), "ZeroDivisionError: division by zero".into())],
            "{python:?}"
        );
        let traceback = termination(&report)["traceback"].as_str().unwrap();
        assert!(traceback.starts_with("Traceback (most recent call last):"), "{python:?}: {traceback}");
        assert!(traceback.contains("line 6") && traceback.contains("line 4"), "{python:?}: {traceback}");
    }
}

#[test]
fn poses_are_lists_so_arithmetic_on_them_works_and_tuples_are_accepted() {
    for python in INTERPRETERS {
        let report = report_in(
            python,
            "p = get_pick_position('brick_1')\n\
             assert isinstance(p, list) and len(p) == 6\n\
             move_to((p[0], p[1], p[2] + 0.3, p[3], p[4], p[5]))\n\
             a = get_area_position('storage_area')\n\
             print(round(p[2] + 0.3, 3), a)\n",
        );
        assert_eq!(report["executable"], true, "{python:?}: {report:#}");
        assert_eq!(report["output"], "0.82 [1.6, -0.65, 0.42]\n", "{python:?}");
        let sent: Vec<f64> =
            serde_json::from_value(report["trace"][1]["arguments"]["object_position"].clone()).unwrap();
        let expected = [1.3, -0.4, 0.82, 0.0, 0.0, 0.0];
        // The brick rests on the table as physics settled it: within micrometres of its file pose.
        assert!(sent.iter().zip(expected).all(|(a, b)| (a - b).abs() < 1e-5), "{sent:?}");
    }
}

#[test]
fn keyword_arguments_bind_by_the_paper_parameter_names() {
    for python in INTERPRETERS {
        let report =
            report_in(python, "p = get_place_position(object_name='brick_1', assembly_order=1)\nprint(p[:3])\n");
        assert_eq!(report["output"], "[1.5, 0.9, 0.52]\n", "{python:?}");
        let report = report_in(python, "get_place_position(1, 'brick_1', colour='red')\n");
        let errors = errors(&report);
        assert_eq!(errors[0].0, "wrong_parameter", "{python:?}");
        assert!(errors[0].2.contains("got 2 positional and the keyword colour"), "{python:?}: {}", errors[0].2);
    }
}

#[test]
fn object_names_are_matched_forgivingly() {
    for python in INTERPRETERS {
        let report = report_in(
            python,
            "a = get_pick_position('Brick1')\nb = get_pick_position('brick_1')\nc = get_pick_position('brick1')\nassert a == b == c\n",
        );
        assert_eq!(report["executable"], true, "{python:?}: {report:#}");
    }
}

#[test]
fn an_unknown_object_name_is_an_action_error_that_lists_the_valid_names() {
    for python in INTERPRETERS {
        let report = report_in(python, "p = get_pick_position('brick_9')\n");
        let errors = errors(&report);
        assert_eq!(errors.len(), 1, "{python:?}: {errors:?}");
        assert_eq!((errors[0].0.as_str(), errors[0].1), ("wrong_parameter", Some(1)), "{python:?}");
        assert!(errors[0].2.contains("valid object names: brick_1, brick_2, brick_3"), "{}", errors[0].2);
        assert_eq!(report["trace"][0]["error"]["kind"], "unknown_object");
    }
}

#[test]
fn an_action_error_raises_a_python_exception_the_program_can_catch() {
    for python in INTERPRETERS {
        let report = report_in(
            python,
            "try:\n    fly_to([0, 0, 1])\nexcept NotImplementedError as e:\n    print('caught:', e)\ngo_home()\n",
        );
        assert_eq!(report["executable"], true, "{python:?}");
        let output = report["output"].as_str().unwrap();
        assert!(output.starts_with("caught: fly_to refused (not supported): fly_to() needs a UAV"), "{output}");
        assert!(output.contains("is a fixed arm"), "{output}");
        // The refusal still counts, as a wrong action.
        assert_eq!(errors(&report)[0].0, "wrong_action", "{python:?}");
    }
}

#[test]
fn an_escaped_refusal_is_the_action_s_error_with_the_line_of_the_call() {
    for python in INTERPRETERS {
        let report = report_in(python, "check_gripper()\n\nfly_to([0, 0, 1])\n");
        assert_eq!(termination(&report)["kind"], "action", "{python:?}");
        let errors = errors(&report);
        assert_eq!(errors.len(), 1, "{python:?}: {errors:?}");
        assert_eq!((errors[0].0.as_str(), errors[0].1), ("wrong_action", Some(3)), "{python:?}");
    }
}

#[test]
fn a_pose_of_five_values_is_a_clear_wrong_parameter() {
    for python in INTERPRETERS {
        let report = report_in(python, "move_to([1, 2, 3, 4, 5])\n");
        let errors = errors(&report);
        assert_eq!(errors.len(), 1, "{python:?}");
        assert_eq!((errors[0].0.as_str(), errors[0].1), ("wrong_parameter", Some(1)), "{python:?}");
        assert!(errors[0].2.contains("must have 6 numbers, got 5"), "{python:?}: {}", errors[0].2);
    }
}

#[test]
fn nan_and_huge_coordinates_are_refused_before_any_motion() {
    for python in INTERPRETERS {
        for (value, expected) in [("float('nan')", "X is NaN"), ("1e308", "X = 1e308 is outside")] {
            let report = report_in(python, &format!("move_to([{value}, 0, 1, 0, 0, 0])\n"));
            let errors = errors(&report);
            assert_eq!(errors.len(), 1, "{python:?}: {errors:?}");
            assert_eq!(errors[0].0, "wrong_parameter");
            assert!(errors[0].2.contains(expected), "{python:?}: {}", errors[0].2);
            assert_eq!(report["trace"][0]["outcome"], "refused");
            assert_eq!(report["working_time_s"], 0.0);
        }
    }
}

#[test]
fn the_pure_standard_library_is_there() {
    let source = "import math, json, re, random, collections, itertools, functools, dataclasses, typing, datetime\n\
                  print(json.dumps({'r': round(math.sqrt(2), 4), 'pi': math.pi > 3}))\n\
                  print(re.sub(r'_(\\d+)', r'-\\1', 'brick_12'), list(itertools.accumulate([1, 2, 3])))\n\
                  print(functools.reduce(lambda a, b: a * b, [1, 2, 3, 4]), collections.Counter('aab')['a'])\n\
                  @dataclasses.dataclass\n\
                  class P:\n    x: float = 0.0\n\
                  print(P(1.5), typing.Optional[int] is not None, datetime.date(2024, 1, 2).isoformat())\n";
    for python in INTERPRETERS {
        let report = report_in(python, source);
        assert_eq!(report["executable"], true, "{python:?}: {report:#}");
        assert_eq!(
            report["output"], "{\"r\": 1.4142, \"pi\": true}\nbrick-12 [1, 3, 6]\n24 2\nP(x=1.5) True 2024-01-02\n",
            "{python:?}"
        );
    }
}

#[test]
fn files_the_environment_and_the_network_raise_permission_error() {
    let cases = [
        "open('/etc/passwd')",
        "import os\nos.listdir('/')",
        "import os\nos.getenv('HOME')",
        "from pathlib import Path\nPath('/etc/hostname').read_text()",
    ];
    for python in INTERPRETERS {
        for case in cases {
            let source =
                format!("try:\n    {}\nexcept PermissionError:\n    print('refused')\n", case.replace('\n', "\n    "));
            let report = report_in(python, &source);
            assert_eq!(report["output"], "refused\n", "{python:?} {case}: {report:#}");
            // Uncaught, it ends the run as a runtime error.
            let report = report_in(python, &format!("{case}\n"));
            let errors = errors(&report);
            assert_eq!(errors[0].0, "runtime", "{python:?} {case}");
            assert!(errors[0].2.starts_with("PermissionError"), "{python:?} {case}: {}", errors[0].2);
        }
    }
}

#[test]
fn clocks_read_simulated_time_and_a_sleep_is_simulated_waiting() {
    // The simulation starts at 2000-01-01T00:00:00Z; robot motions move its clock on,
    // and so does a sleep, during which the robot stands still.
    let source = "import time, datetime\n\
                  t0 = time.time()\n\
                  p = get_pick_position('brick_1')\n\
                  move_to([p[0], p[1], p[2] + 0.3, p[3], p[4], p[5]])\n\
                  t1 = time.time()\n\
                  time.sleep(1000)\n\
                  print(datetime.datetime.now().year, t1 > t0, round(time.time() - t1))\n";
    for python in INTERPRETERS {
        let report = report_in(python, source);
        assert_eq!(report["executable"], true, "{python:?}: {report:#}");
        assert_eq!(report["output"], "2000 True 1000\n", "{python:?}");
        let sleep = &report["trace"][2];
        assert_eq!((sleep["action"].as_str(), sleep["line"].as_u64()), (Some("sleep"), Some(6)), "{python:?}");
        assert_eq!(sleep["duration_s"], 1000.0, "{python:?}");
        assert!(report["working_time_s"].as_f64().unwrap() > 1000.0, "{python:?}");
        assert!(report["timing"]["total_ms"].as_f64().unwrap() < 10_000.0, "a sleep of 1000 s is not waited for");
    }
}

#[test]
fn print_output_is_captured_and_bounded() {
    for python in INTERPRETERS {
        let report = report_in(python, "for i in range(20000):\n    print('0123456789')\n");
        assert_eq!(report["executable"], true, "{python:?}");
        let kept = report["output"].as_str().unwrap().len() as u64;
        let dropped = report["output_dropped_bytes"].as_u64().unwrap();
        assert_eq!(kept, 64 * 1024, "{python:?}");
        assert_eq!(kept + dropped, 20000 * 11, "{python:?}");
    }
}

#[test]
fn unknown_names_are_name_errors_not_host_calls() {
    for python in INTERPRETERS {
        let report = report_in(python, "teleport([0, 0, 0])\n");
        let errors = errors(&report);
        assert_eq!(
            errors,
            vec![("runtime".into(), Some(1), "NameError: name 'teleport' is not defined".into())],
            "{python:?}"
        );
        assert_eq!(report["host_calls"], 0);
    }
}

#[test]
fn every_robot_call_carries_its_source_line_even_when_its_error_is_caught() {
    let source = "try:\n    fly_to([0, 0, 1])\nexcept NotImplementedError:\n    pass\np = get_pick_position(\n    'brick_1'\n)\n\
                  def home():\n    go_home()\n\nhome()\nm = check_gripper\nm()\n";
    for python in INTERPRETERS {
        let report = report_in(python, source);
        let lines: Vec<_> = report["trace"].as_array().unwrap().iter().map(|e| e["line"].as_u64()).collect();
        assert_eq!(lines, vec![Some(2), Some(5), Some(9), Some(13)], "{python:?}");
        let first = &errors(&report)[0];
        assert_eq!((first.0.as_str(), first.1), ("wrong_action", Some(2)), "{python:?}: {first:?}");
    }
}

#[test]
fn a_program_may_define_its_own_function_with_a_robot_name() {
    for python in INTERPRETERS {
        let report = report_in(python, "def move_to(p):\n    print('mine', p)\n\nmove_to([1, 2, 3])\n");
        assert_eq!(report["output"], "mine [1, 2, 3]\n", "{python:?}");
        assert_eq!(report["host_calls"], 0, "{python:?}");
    }
}

#[test]
fn tracebacks_show_the_program_as_written() {
    for python in INTERPRETERS {
        let report = report_in(python, "def f():\n    move_to([1, 2, 3, 4, 5])\n\nf()\n");
        let traceback = report["termination"]["traceback"].as_str().unwrap();
        assert!(traceback.contains("\n    move_to([1, 2, 3, 4, 5])\n"), "{python:?}: {traceback}");
        assert!(!traceback.contains("mortar_guest") && !traceback.contains("__mortar"), "{python:?}: {traceback}");
    }
}
