//! The `mortar` command as a user runs it: exit codes, messages that name the file,
//! line and field, the JSON report on stdout and written atomically to a file.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn mortar(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mortar"))
        .args(args)
        .env("MORTAR_CACHE_DIR", crate::common::cache_dir())
        .output()
        .expect("mortar starts")
}

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// A scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn smoke_task() -> String {
    crate::common::smoke_task_path().display().to_string()
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

#[test]
fn the_reference_program_runs_by_default_and_exits_0() {
    let output = mortar(&["run", &smoke_task()]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(text.contains("executable: yes"), "{text}");
    assert!(text.contains("conditions: 6/6 met, recall 1.00"), "{text}");
}

#[test]
fn json_goes_to_stdout_and_the_report_file_is_written() {
    let dir = scratch("json");
    let report_path = dir.join("report.json");
    let output = mortar(&["run", &smoke_task(), "--json", "--report", &report_path.display().to_string()]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let printed: serde_json::Value = serde_json::from_slice(&output.stdout).expect("stdout is JSON");
    let written: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&report_path).unwrap()).unwrap();
    assert_eq!(printed, written);
    for key in [
        "executable",
        "condition_recall",
        "conditions",
        "errors",
        "trace",
        "working_time_s",
        "fuel_consumed",
        "output",
        "timing",
    ] {
        assert!(printed.get(key).is_some(), "missing key {key}");
    }
    // No temporary file is left beside the report.
    let names: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names, vec![std::ffi::OsString::from("report.json")]);
}

#[test]
fn a_failing_program_exits_1_and_still_writes_its_report() {
    let dir = scratch("failing");
    let program = write(&dir, "bomb.py", "x = [0] * 10**9\n");
    let report_path = dir.join("report.json").display().to_string();
    let output = mortar(&["run", &smoke_task(), "--program", &program, "--report", &report_path]);
    assert_eq!(output.status.code(), Some(1));
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&report_path).unwrap()).unwrap();
    assert_eq!(report["executable"], false);
    assert!(stdout(&output).contains("MemoryError"), "{}", stdout(&output));
}

#[test]
fn a_missing_task_file_exits_2_naming_it() {
    let output = mortar(&["run", "no/such/task.toml"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(stderr(&output).contains("no/such/task.toml: cannot read"), "{}", stderr(&output));
}

#[test]
fn an_invalid_task_file_exits_2_naming_the_line_and_field() {
    let dir = scratch("invalid-task");
    let original = std::fs::read_to_string(crate::common::smoke_task_path()).unwrap();
    let broken = original.replace("mass_kg = 12.0", "mass_kg = \"heavy\"");
    let task = write(&dir, "task.toml", &broken);
    let output = mortar(&["run", &task]);
    assert_eq!(output.status.code(), Some(2));
    let message = stderr(&output);
    let line = broken.lines().position(|l| l.contains("\"heavy\"")).unwrap() + 1;
    assert!(message.contains(&format!("line {line}")), "{message}");
    assert!(message.contains("mass_kg"), "{message}");
    assert!(message.contains("task.toml"), "{message}");
}

#[test]
fn a_task_that_names_a_missing_object_exits_2_naming_the_field() {
    let dir = scratch("bad-reference");
    let original = std::fs::read_to_string(crate::common::smoke_task_path()).unwrap().replace(
        "../robots/abb-irb6700-235-265.toml",
        &crate::common::root().join("robots/abb-irb6700-235-265.toml").display().to_string(),
    );
    let broken = original.replacen("object = \"brick_2\"", "object = \"brick_7\"", 1);
    let task = write(&dir, "task.toml", &broken);
    let output = mortar(&["run", &task, "--program", &write(&dir, "p.py", "pass\n")]);
    assert_eq!(output.status.code(), Some(2));
    assert!(stderr(&output).contains("field `targets[1].object` `brick_7` is not an object"), "{}", stderr(&output));
}

#[test]
fn a_missing_or_foreign_program_file_exits_2() {
    let output = mortar(&["run", &smoke_task(), "--program", "missing.py"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(stderr(&output).contains("missing.py: cannot read"), "{}", stderr(&output));
    let dir = scratch("foreign");
    let output = mortar(&["run", &smoke_task(), "--program", &write(&dir, "prog.js", "1")]);
    assert_eq!(output.status.code(), Some(2));
    assert!(
        stderr(&output)
            .contains("prog.js: mortar runs Python (.py), Rust (.rs) and component (.wasm) programs; got .js"),
        "{}",
        stderr(&output)
    );
}

#[test]
fn bad_usage_exits_2() {
    let output = mortar(&["run"]);
    assert_eq!(output.status.code(), Some(2));
    let output = mortar(&["fly"]);
    assert_eq!(output.status.code(), Some(2));
}

#[test]
fn two_runs_write_byte_identical_reports_apart_from_timing() {
    let dir = scratch("determinism");
    let mut reports = Vec::new();
    for name in ["a.json", "b.json"] {
        let path = dir.join(name).display().to_string();
        let output = mortar(&["run", &smoke_task(), "--report", &path]);
        assert_eq!(output.status.code(), Some(0));
        let text = std::fs::read_to_string(&path).unwrap();
        // Drop the `timing` object, the last key of the report.
        let cut = text.find("\n  \"timing\"").expect("timing is in the report");
        reports.push(text[..cut].to_owned());
    }
    assert_eq!(reports[0], reports[1]);
}

#[test]
fn the_interpreters_come_precompiled_in_the_binary_and_nothing_lands_in_the_cache() {
    for python in ["monty", "cpython"] {
        let cache = scratch(&format!("fresh-cache-{python}"));
        let output = Command::new(env!("CARGO_BIN_EXE_mortar"))
            .args(["run", &smoke_task(), "--json", "--python", python, "--cache-dir", &cache.display().to_string()])
            .output()
            .expect("mortar starts");
        assert_eq!(output.status.code(), Some(0), "{python}: {}", stderr(&output));
        let report: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
        assert_eq!(report["timing"]["component_source"], "embedded", "{python}");
        assert_eq!(report["interpreter"], python);
        // Nothing executable was written to (or would be read from) the cache folder.
        let written = std::fs::read_dir(&cache).map(|entries| entries.count()).unwrap_or(0);
        assert_eq!(written, 0, "{python}: the cache folder holds files");
    }
}

#[test]
fn tasks_lists_every_task_with_its_robot_and_condition_count() {
    let output = mortar(&["tasks", &crate::common::root().join("tasks").display().to_string()]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let text = stdout(&output);
    let wall = text.lines().find(|l| l.starts_with("01-brick-wall")).expect("task 1 is listed");
    assert!(wall.contains("abb-irb6700-235-2.65") && wall.contains("fixed arm"), "{wall}");
    assert_eq!(wall.split_whitespace().nth(4), Some("7"), "{wall}");
}

#[test]
fn check_passes_the_shipped_tasks_and_explains_what_is_wrong_with_a_broken_one() {
    for task in ["00-pick-and-place.toml", "01-brick-wall.toml"] {
        let output = mortar(&["check", &crate::common::root().join("tasks").join(task).display().to_string()]);
        assert_eq!(output.status.code(), Some(0), "{task}: {}", stdout(&output));
    }
    let dir = scratch("check");
    let text = std::fs::read_to_string(crate::common::root().join("tasks/01-brick-wall.toml"))
        .unwrap()
        .replace(
            "../robots/abb-irb6700-235-265.toml",
            &crate::common::root().join("robots/abb-irb6700-235-265.toml").display().to_string(),
        )
        .replace("pose = [1.9, 0.9, 0.92, 0.0, 0.0, 0.0]", "pose = [3.9, 0.9, 0.92, 0.0, 0.0, 0.0]")
        .replace("pose = [2.05, -0.95, 0.52, 0.0, 0.0, 0.0]", "pose = [2.05, -0.95, 0.62, 0.0, 0.0, 0.0]");
    let output = mortar(&["check", &write(&dir, "task.toml", &text)]);
    assert_eq!(output.status.code(), Some(1), "{}", stdout(&output));
    let report = stdout(&output);
    assert!(report.contains("3 problems"), "{report}");
    assert!(report.contains("target 12 (brick_12): cannot be placed"), "{report}");
    // Moved 2 m off the wall, the top brick has nothing under it either.
    assert!(report.contains("target 12 (brick_12): floats"), "{report}");
    assert!(report.contains("object brick_12: does not rest where the file puts it"), "{report}");
}

#[test]
fn check_finds_what_blocks_the_scene_before_any_program_runs() {
    // Task 1 with one slip each: what `mortar check` says about it, and only that.
    let brick_wall = std::fs::read_to_string(crate::common::root().join("tasks/01-brick-wall.toml")).unwrap().replace(
        "../robots/abb-irb6700-235-265.toml",
        &crate::common::root().join("robots/abb-irb6700-235-265.toml").display().to_string(),
    );
    let obstacle = |name: &str, center: &str| {
        format!("\n[[obstacles]]\nname = \"{name}\"\ncenter = {center}\nsize = [0.2, 0.2, 0.2]\n")
    };
    let target_1 = "pose = [1.3, 0.9, 0.52, 0.0, 0.0, 0.0]";
    let cases: Vec<(String, Vec<&str>)> = vec![
        // A lamp where the wrist is at home (the tool at [1.5, 0, 1.665]), also in the way
        // of brick_4's approach.
        (
            format!("{brick_wall}{}", obstacle("lamp", "[1.5, 0.0, 1.8]")),
            vec![
                "robot: at home, the robot's wrist would be inside lamp",
                "object brick_4: cannot be picked where it lies: its approach (0.3 m back from it along the tool) is blocked 0.02 m along it: the robot's forearm would be inside lamp",
            ],
        ),
        // A box 0.3 m above brick_1, where its approach begins: the forearm, which stands
        // higher still, meets it over brick_1 and its two neighbours.
        (
            format!("{brick_wall}{}", obstacle("crate", "[1.15, -0.35, 0.95]")),
            vec![
                "object brick_1: cannot be picked where it lies: its approach (0.3 m back from it along the tool) is blocked 0.02 m along it: the robot's forearm would be inside crate",
                "object brick_2: cannot be picked where it lies: its approach (0.3 m back from it along the tool) is blocked 0.02 m along it: the robot's forearm would be inside crate",
                "object brick_5: cannot be picked where it lies: its approach (0.3 m back from it along the tool) is blocked 0.02 m along it: the robot's forearm would be inside crate",
            ],
        ),
        (
            brick_wall.replacen("pose = [1.5, 0.9, 0.52, 0.0, 0.0, 0.0]", "pose = [1.35, 0.9, 0.52, 0.0, 0.0, 0.0]", 1),
            vec!["target 1 (brick_1) and target 2 (brick_2): overlap"],
        ),
        (
            brick_wall.replacen(target_1, "pose = [1.3, 0.9, 0.45, 0.0, 0.0, 0.0]", 1),
            // Sunk 7 cm into the table: its approach starts inside the table too, and the
            // brick laid on it has nothing under its centre.
            vec![
                "target 1 (brick_1): cannot be placed: its approach (0.3 m back from it along the tool) is blocked 0.02 m along it: the held brick_1 would be inside assembly_area table",
                "target 1 (brick_1): lies inside assembly_area table",
                "target 5 (brick_5): would tip over",
            ],
        ),
        // The wall's top brick 0.1 m above the course it lies on.
        (
            brick_wall.replacen("pose = [1.9, 0.9, 0.92, 0.0, 0.0, 0.0]", "pose = [1.9, 0.9, 1.02, 0.0, 0.0, 0.0]", 1),
            vec!["target 12 (brick_12): floats: nothing holds it up (its underside at 0.920 m"],
        ),
        // A small lamp just over brick_2's place: the gripper passes beside it, the held
        // brick, lifted 4 cm on its way back, does not (and brick_6, above, would lie in it).
        (
            format!(
                "{brick_wall}\n[[obstacles]]\nname = \"lamp\"\ncenter = [1.58, 0.96, 0.66]\nsize = [0.03, 0.03, 0.02]\n"
            ),
            vec![
                "target 2 (brick_2): cannot be placed: its approach (0.3 m back from it along the tool) is blocked 0.04 m along it: the held brick_2 would be inside lamp",
                "target 6 (brick_6): cannot be placed: its approach (0.3 m back from it along the tool) is blocked 0.02 m along it: the held brick_6 would be inside lamp",
                "target 6 (brick_6): lies inside lamp",
            ],
        ),
        // The top course's last brick 5 cm past the end of the course below: it tips.
        (
            brick_wall.replacen("pose = [1.9, 0.9, 0.92, 0.0, 0.0, 0.0]", "pose = [2.05, 0.9, 0.92, 0.0, 0.0, 0.0]", 1),
            vec!["target 12 (brick_12): would tip over: its centre lies beyond everything it rests on"],
        ),
        (
            brick_wall.replacen("size = [0.2, 0.2, 0.2]", "size = [0.2, 0.3, 0.2]", 1),
            vec!["material brick: is 0.3 m wide between the jaws (its size's Y), but the gripper opens only 0.28 m"],
        ),
    ];
    let dir = scratch("check-scene");
    for (text, expected) in cases {
        let output = mortar(&["check", &write(&dir, "task.toml", &text)]);
        let report = stdout(&output);
        assert_eq!(output.status.code(), Some(1), "{report}");
        let found: Vec<&str> = report.lines().skip(1).map(str::trim).collect();
        assert_eq!(found.len(), expected.len(), "{report}");
        for (line, start) in found.iter().zip(&expected) {
            assert!(line.starts_with(start), "{line:?} is not {start:?}:\n{report}");
        }
    }
}

#[test]
fn check_finds_a_condition_that_asks_for_a_height_outside_the_workspace() {
    // Task 9 with its carrying pose 2.5 m high: the workspace ends at 1.8 m.
    let text = std::fs::read_to_string(crate::common::root().join("tasks/09-wall-slabs.toml"))
        .unwrap()
        .replace("../robots/", &format!("{}/", crate::common::root().join("robots").display()))
        .replacen("ahead_m = 0.45, z_m = 0.8", "ahead_m = 0.45, z_m = 2.5", 1);
    assert!(text.contains("z_m = 2.5"), "the carrying pose is in task 9");
    let output = mortar(&["check", &write(&scratch("check-heights"), "task.toml", &text)]);
    let report = stdout(&output);
    assert_eq!(output.status.code(), Some(1), "{report}");
    assert!(
        report.contains("condition carrying-pose: asks for the tool at 2.5 m high, outside the workspace's 0 to 1.8 m"),
        "{report}"
    );
}

#[test]
fn the_suite_runs_every_reference_program_and_all_meet_their_task() {
    let output = mortar(&["suite", &crate::common::root().join("tasks").display().to_string()]);
    assert_eq!(output.status.code(), Some(0), "{}{}", stdout(&output), stderr(&output));
    let text = stdout(&output);
    let tasks = std::fs::read_dir(crate::common::root().join("tasks"))
        .unwrap()
        .filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "toml"))
        .count();
    assert!(text.contains(&format!("{tasks} tasks, {tasks} met, 0 failed")), "{text}");
}

#[test]
fn the_suite_on_several_workers_prints_what_one_prints_in_the_same_order() {
    let dir = crate::common::root().join("tasks").display().to_string();
    // Every column but the last (each task's wall time).
    let lines = |jobs: &str| {
        let output = mortar(&["suite", &dir, "--jobs", jobs]);
        assert_eq!(output.status.code(), Some(0), "{}{}", stdout(&output), stderr(&output));
        stdout(&output)
            .lines()
            .filter(|line| !line.contains(" tasks, "))
            .map(|line| line.rsplit_once(' ').map_or(line, |(columns, _)| columns).trim_end().to_string())
            .collect::<Vec<_>>()
    };
    let one = lines("1");
    assert!(one.len() > 10 && one[1].starts_with("00-pick-and-place"), "{one:?}");
    assert_eq!(one, lines("3"));
}
