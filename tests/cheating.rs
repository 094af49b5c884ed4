//! Programs that try to pass without doing the task (tests/corpus/cheating): each fails
//! exactly the conditions it breaks, with their lines, and the reference programs of
//! every task still meet every condition.
//!
//! Each program's header says what it must get: `# task:` the task file, `# unmet:` the
//! conditions it fails, `# not_reached:` those it never got to (met by none), and
//! `# line: id=N` the line the condition's error names.

use std::collections::BTreeSet;

use serde_json::Value;

use crate::common::{report_for, root};

/// What a program's header promises.
#[derive(Default)]
struct Expected {
    task: String,
    unmet: BTreeSet<String>,
    not_reached: BTreeSet<String>,
    lines: Vec<(String, u64)>,
}

fn expected(source: &str) -> Expected {
    let mut expected = Expected::default();
    let list = |value: &str| value.split(',').map(|id| id.trim().to_owned()).filter(|id| !id.is_empty()).collect();
    for line in source.lines().take_while(|line| line.starts_with('#')) {
        let Some((key, value)) = line.trim_start_matches('#').trim().split_once(':') else { continue };
        match key.trim() {
            "task" => expected.task = value.trim().to_owned(),
            "unmet" => expected.unmet = list(value),
            "not_reached" => expected.not_reached = list(value),
            "line" => {
                let (id, line) = value.trim().split_once('=').unwrap();
                expected.lines.push((id.to_owned(), line.parse().unwrap()));
            }
            _ => {}
        }
    }
    expected
}

/// The ids of the report's conditions with `status`.
fn with_status(report: &Value, status: &str) -> BTreeSet<String> {
    report["conditions"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["status"] == status)
        .map(|c| c["id"].as_str().unwrap().to_owned())
        .collect()
}

#[test]
fn programs_that_try_to_pass_without_doing_the_task_fail_what_they_break() {
    let programs = crate::common::python_files("tests/corpus/cheating");
    assert!(programs.len() >= 7, "{} programs", programs.len());
    for (name, source) in programs {
        let expected = expected(&source);
        let report = report_for(&expected.task, &source);
        assert_eq!(report["met"], false, "{name}");
        assert_eq!(with_status(&report, "unmet"), expected.unmet, "{name}: unmet: {:#}", report["conditions"]);
        assert_eq!(with_status(&report, "not_reached"), expected.not_reached, "{name}: not reached");
        for (id, line) in &expected.lines {
            let error = report["errors"].as_array().unwrap().iter().find(|e| {
                e["message"].as_str().unwrap_or_default().contains(&format!("condition {id} not met"))
                    || (id == "no-collision" && e["message"].as_str().unwrap_or_default().contains("collision"))
            });
            assert_eq!(
                error.and_then(|e| e["line"].as_u64()),
                Some(*line),
                "{name}: the line of {id}: {:#}",
                report["errors"]
            );
        }
        let met = report["conditions"].as_array().unwrap().iter().filter(|c| c["status"] == "met").count();
        let total = report["conditions"].as_array().unwrap().len();
        assert_eq!(report["condition_recall"], met as f64 / total as f64, "{name}");
    }
}

#[test]
fn an_empty_program_scores_nothing_on_every_task() {
    let tasks = root().join("tasks");
    let mut count = 0;
    for entry in std::fs::read_dir(&tasks).unwrap().filter_map(Result::ok) {
        let path = entry.path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let task = format!("tasks/{}", path.file_name().unwrap().to_string_lossy());
        let report = report_for(&task, "");
        assert_eq!(report["condition_recall"], 0.0, "{task}: {:#}", report["conditions"]);
        assert_eq!(report["met"], false, "{task}");
        count += 1;
    }
    assert_eq!(count, 11);
}

#[test]
fn every_reference_program_still_meets_every_condition() {
    for entry in std::fs::read_dir(root().join("tasks")).unwrap().filter_map(Result::ok) {
        let path = entry.path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let task = format!("tasks/{}", path.file_name().unwrap().to_string_lossy());
        let report = report_for(&task, &crate::common::reference_of(&task));
        assert_eq!(report["met"], true, "{task}: {:#}", report["errors"]);
        assert_eq!(report["condition_recall"], 1.0, "{task}");
    }
}
