//! Plugin authors: the guest template, skills called from Python, component programs
//! from Rust and from WAT, the import check and limits on components, and Rust
//! programs built by mortar.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::components::{
    component_from_core_wat, component_from_core_wat_and_wit, course_skill, rust_programs_target_dir,
    skill_from_source, template_program,
};
use crate::common::{errors, report_json, root, sandbox, unmet};
use mortar::run::{self, Code, Program, PythonChoice, RunError, RunSetup};
use mortar::rust_build::{BuildError, RustBuilder};
use mortar::sandbox::{Limits, SandboxError, SkillComponent};
use mortar::task::Task;
use serde_json::Value;

const BRICK_WALL: &str = "tasks/01-brick-wall.toml";

fn brick_wall() -> Task {
    Task::load(&root().join(BRICK_WALL)).unwrap()
}

/// A fresh folder under the test's temporary directory.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("plugins").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A Rust builder with a cache of its own, sharing the compiled dependencies.
/// A builder in a fresh folder, caching what it builds sealed under a test key.
pub fn rust_builder(name: &str) -> RustBuilder {
    RustBuilder::new(scratch(name))
        .with_target_dir(rust_programs_target_dir())
        .with_sealer(Some(mortar::sealed::Sealer::with_key([3; 32])))
}

fn load_skill(path: &Path) -> SkillComponent {
    let name = SkillComponent::name_for(path).unwrap();
    sandbox().load_skill(&name, &std::fs::read(path).unwrap()).unwrap()
}

/// Runs `program` on task 1 with `skills` and returns the report.
fn run_on_brick_wall(program: Program, skills: &[SkillComponent], limits: Limits) -> Value {
    let rust = rust_builder("unused-builder");
    let setup = RunSetup { sandbox: sandbox(), skills, rust: &rust, limits, python: PythonChoice::Auto };
    report_json(&run::run_with(&setup, brick_wall(), program).unwrap())
}

fn component(path: &str, wasm: Vec<u8>) -> Program {
    Program { path: PathBuf::from(path), code: Code::Component(wasm) }
}

/// Four courses of three bricks through the example skill, then home.
const COURSES_PROGRAM: &str = "\
for row in range(4):
    first = row * 3 + 1
    laid = lay_course([f\"brick_{first + k}\" for k in range(3)], first, 0.3)
    print(f\"row {row}: {laid}\")
go_home()
";

#[test]
fn the_template_builds_to_a_component_that_lays_the_brick_wall() {
    let report = run_on_brick_wall(component("mortar_program.wasm", template_program()), &[], Limits::default());
    assert_eq!(report["executable"], true, "{report:#}");
    assert_eq!(report["condition_recall"], 1.0, "unmet: {:?}", unmet(&report));
    assert_eq!(report["trace"].as_array().unwrap().len(), 145);
}

#[test]
fn a_python_program_calling_the_course_skill_completes_task_1_with_the_skill_in_the_trace() {
    let skill = load_skill(&course_skill(&scratch("course-skill")));
    let report = run_on_brick_wall(Program::python("courses.py", COURSES_PROGRAM), &[skill], Limits::default());
    assert_eq!(report["condition_recall"], 1.0, "unmet: {:?}", unmet(&report));
    assert_eq!(report["output"], "row 0: 3\nrow 1: 3\nrow 2: 3\nrow 3: 3\n");
    let trace = report["trace"].as_array().unwrap();
    let (by_skill, by_program): (Vec<&Value>, Vec<&Value>) = trace.iter().partition(|e| e.get("skill").is_some());
    assert_eq!(by_skill.len(), 144, "12 bricks × 12 actions inside the skill");
    assert!(by_skill.iter().all(|e| e["skill"] == "course_skill" && e["line"] == 3), "{:#}", by_skill[0]);
    assert_eq!(by_program.len(), 1);
    assert_eq!((by_program[0]["action"].as_str(), by_program[0]["line"].as_u64()), (Some("go_home"), Some(5)));
    let usage = &report["skills"][0];
    assert_eq!((usage["skill"].as_str(), usage["calls"].as_u64()), (Some("course_skill"), Some(4)));
    assert!(usage["fuel_consumed"].as_u64().unwrap() > 0);
}

/// The same courses from a Rust program, through `call_skill`.
const RUST_COURSES_PROGRAM: &str = "\
use crate::{Failure, Value, arm, call_skill, print};

pub fn run() -> Result<(), Failure> {
    for row in 0..4_i64 {
        let first = row * 3 + 1;
        let pieces = (0..3).map(|k| format!(\"brick_{}\", first + k)).collect();
        let laid = call_skill(\"lay_course\", &[Value::Texts(pieces), Value::Integer(first), Value::Number(0.3)])?;
        let Value::Integer(laid) = laid else { return Err(\"lay_course returns a count\".into()) };
        print(&format!(\"row {row}: {laid}\"));
    }
    arm::go_home()?;
    call_skill(\"lay_course\", &[Value::Texts(vec![\"brick_1\".into()])])?;
    Ok(())
}
";

#[test]
fn a_rust_program_calls_the_course_skill_and_sees_its_error_as_a_failure() {
    let skill = load_skill(&course_skill(&scratch("course-skill-from-rust")));
    let builder = rust_builder("calls-a-skill");
    let setup = RunSetup {
        sandbox: sandbox(),
        skills: &[skill],
        rust: &builder,
        limits: Limits::default(),
        python: PythonChoice::Auto,
    };
    let program = Program { path: PathBuf::from("courses.rs"), code: Code::Rust(RUST_COURSES_PROGRAM.to_owned()) };
    let report = report_json(&run::run_with(&setup, brick_wall(), program).unwrap());
    assert_eq!(report["condition_recall"], 1.0, "unmet: {:?}", unmet(&report));
    assert_eq!(report["output"], "row 0: 3\nrow 1: 3\nrow 2: 3\nrow 3: 3\n");
    let trace = report["trace"].as_array().unwrap();
    assert_eq!(trace.iter().filter(|e| e["skill"] == "course_skill").count(), 144);
    assert_eq!(trace.last().unwrap()["action"], "go_home");
    assert_eq!(report["skills"][0]["calls"], 5);
    assert_eq!(report["termination"]["kind"], "runtime", "the last call's error ends the program");
    assert_eq!(
        report["termination"]["message"],
        "lay_course (skill 'course_skill'): lay_course takes 3 arguments, got 1"
    );
}

#[test]
fn a_run_with_a_skill_gives_the_same_report_every_time() {
    let skill = load_skill(&course_skill(&scratch("course-skill-determinism")));
    let program = || Program::python("courses.py", COURSES_PROGRAM);
    let first = run_on_brick_wall(program(), std::slice::from_ref(&skill), Limits::default());
    let second = run_on_brick_wall(program(), &[skill], Limits::default());
    assert_eq!(crate::common::without_timing(first), crate::common::without_timing(second));
}

#[test]
fn the_course_skill_describes_its_function_for_the_prompts() {
    let skill = load_skill(&course_skill(&scratch("course-skill-docs")));
    let docs = run::skill_docs(sandbox(), &[skill], &brick_wall()).unwrap();
    assert_eq!(docs.len(), 1);
    assert_eq!(docs[0].skill, "course_skill");
    assert_eq!(docs[0].signature, "lay_course(pieces, first_order, safe_distance)");
    assert!(docs[0].doc.starts_with("Lays the pieces one after another"), "{}", docs[0].doc);
    assert!(docs[0].doc.contains("safe_distance: approach and retreat height"), "{}", docs[0].doc);
}

#[test]
fn a_skill_error_is_a_python_exception_naming_the_skill() {
    let skill = load_skill(&course_skill(&scratch("course-skill-errors")));
    let program = "\
try:
    lay_course(safe_distance='high', pieces=['brick_1'], first_order=1)
except RuntimeError as error:
    print(error)
lay_course(['brick_99'], 1, 0.3)
";
    let report = run_on_brick_wall(Program::python("bad.py", program), &[skill], Limits::default());
    assert_eq!(report["output"], "lay_course (skill 'course_skill'): safe_distance must be a number\n");
    assert_eq!(report["executable"], false);
    let found = errors(&report);
    let runtime = found.iter().find(|(category, _, _)| category == "runtime").unwrap();
    assert_eq!(runtime.1, Some(5));
    assert!(runtime.2.contains("skill 'course_skill'") && runtime.2.contains("unknown object"), "{runtime:?}");
}

/// The example skill with a function that never returns.
const SPINNING_SKILL: &str = r#"
wit_bindgen::generate!({ world: "skill", path: "wit" });

use mortar::robot::skill_types::Parameter;

struct Spinning;

impl Guest for Spinning {
    fn functions() -> Vec<FunctionInfo> {
        vec![FunctionInfo {
            name: "spin".into(),
            params: vec![Parameter { name: "seed".into(), description: "a number".into() }],
            doc: "Never returns.".into(),
        }]
    }

    fn call(_name: String, args: Vec<Value>) -> Result<Value, String> {
        let mut x = match args.first() { Some(Value::Integer(n)) => *n as u64, _ => 1 };
        loop {
            x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
        }
    }
}

export!(Spinning);
"#;

#[test]
fn an_endless_loop_in_a_skill_ends_with_a_fuel_error_the_program_can_catch() {
    let skill = load_skill(&skill_from_source(&scratch("spinning"), "spinning", SPINNING_SKILL));
    let program = "\
try:
    spin(1)
except RuntimeError as error:
    print(error)
try:
    spin(2)
except RuntimeError as error:
    print(error)
go_home()
spin(3)
";
    let limits = Limits { fuel: 50_000_000, ..Limits::default() };
    let report = run_on_brick_wall(Program::python("spin.py", program), &[skill], limits);
    let output = report["output"].as_str().unwrap();
    let lines: Vec<&str> = output.lines().collect();
    assert_eq!(lines.len(), 2, "{output}");
    assert!(lines[0].starts_with("spin: the skill 'spinning' ran out of fuel"), "{output}");
    assert!(lines[1].contains("the skill 'spinning' is stopped"), "{output}");
    let usage = &report["skills"][0];
    assert_eq!(usage["calls"], 3);
    assert!(usage["fuel_consumed"].as_u64().unwrap() >= 50_000_000);
    assert!(usage["stopped"].as_str().unwrap().contains("ran out of fuel"), "{usage:#}");
    // The program itself went on: its go_home ran, then the uncaught call failed it.
    assert_eq!(report["trace"].as_array().unwrap().len(), 1);
    assert_eq!(report["termination"]["kind"], "runtime");
    assert_eq!(report["termination"]["line"], 10);
    assert!(report["termination"]["message"].as_str().unwrap().contains("'spinning'"), "{report:#}");
}

#[test]
fn skills_offering_the_same_function_are_refused() {
    let dir = scratch("twice");
    let first = course_skill(&dir);
    let second = dir.join("again.wasm");
    std::fs::copy(&first, &second).unwrap();
    let skills = [load_skill(&first), load_skill(&second)];
    let rust = rust_builder("unused-builder-twice");
    let setup = RunSetup {
        sandbox: sandbox(),
        skills: &skills,
        rust: &rust,
        limits: Limits::default(),
        python: PythonChoice::Auto,
    };
    let error = run::run_with(&setup, brick_wall(), Program::python("p.py", "pass\n")).err().unwrap();
    let RunError::Sandbox(SandboxError::Skill { skill, message }) = error else { panic!("{error}") };
    assert_eq!(skill, "again");
    assert!(message.contains("'lay_course' is offered by an earlier skill"), "{message}");
}

/// A program in core WAT: prints, sends the arm home, returns Ok.
const WAT_PROGRAM: &str = r#"
(module
  (import "mortar:robot/console@0.1.0" "print" (func $print (param i32 i32)))
  (import "mortar:robot/arm@0.1.0" "go-home" (func $go_home (param i32)))
  (memory (export "memory") 1)
  (global $heap (mut i32) (i32.const 4096))
  (data (i32.const 16) "hello from WAT\n")
  (func (export "cabi_realloc") (param i32 i32 i32 i32) (result i32)
    (local $at i32)
    (local.set $at (i32.and (i32.add (global.get $heap) (i32.sub (local.get 2) (i32.const 1)))
                            (i32.sub (i32.const 0) (local.get 2))))
    (global.set $heap (i32.add (local.get $at) (local.get 3)))
    (local.get $at))
  (func (export "run") (result i32)
    (call $print (i32.const 16) (i32.const 15))
    (call $go_home (i32.const 512))
    (i32.store8 (i32.const 256) (i32.const 0))
    (i32.const 256)))
"#;

#[test]
fn a_component_built_from_wat_without_rust_runs_as_a_program() {
    let wasm = component_from_core_wat("program", WAT_PROGRAM);
    let report = run_on_brick_wall(component("hello.wasm", wasm), &[], Limits::default());
    assert_eq!(report["executable"], true, "{report:#}");
    assert_eq!(report["output"], "hello from WAT\n");
    let trace = report["trace"].as_array().unwrap();
    assert_eq!(trace.len(), 1);
    assert_eq!((trace[0]["action"].as_str(), trace[0]["outcome"].as_str()), (Some("go_home"), Some("ok")));
    // Nothing was built, so the bricks stay where they are.
    assert!(unmet(&report).contains(&"bricks-at-targets".to_owned()));
}

#[test]
fn a_component_that_grows_memory_without_end_is_stopped_by_the_memory_limit() {
    let growing = WAT_PROGRAM.replace(
        "(call $print (i32.const 16) (i32.const 15))",
        "(loop $grow (br_if $grow (i32.ne (memory.grow (i32.const 16)) (i32.const -1)))) unreachable",
    );
    let limits = Limits { memory_bytes: 16 << 20, ..Limits::default() };
    let report = run_on_brick_wall(component("grow.wasm", component_from_core_wat("program", &growing)), &[], limits);
    assert_eq!(report["termination"]["status"], "trapped", "{report:#}");
    assert_eq!(report["termination"]["kind"], "out_of_memory");
    assert!(report["termination"]["message"].as_str().unwrap().contains("the limit is 16 MiB"), "{report:#}");
}

#[test]
fn a_component_importing_what_mortar_does_not_grant_is_refused_naming_the_import() {
    for import in ["wasi:filesystem/preopens@0.2.6", "wasi:sockets/tcp@0.2.6", "acme:robot/arm@1.0.0"] {
        let wasm = wat::parse_str(format!(r#"(component (import "{import}" (instance)))"#)).unwrap();
        let error = sandbox().load_program("sneaky.wasm", &wasm).err().unwrap();
        let SandboxError::RefusedImports { imports, .. } = &error else { panic!("{error}") };
        assert_eq!(imports, &vec![import.to_owned()]);
        assert!(error.to_string().contains(import), "{error}");
    }
}

#[test]
fn a_component_without_run_is_not_a_program() {
    let skill = std::fs::read(course_skill(&scratch("not-a-program"))).unwrap();
    let rust = rust_builder("unused-builder-not-a-program");
    let setup = RunSetup {
        sandbox: sandbox(),
        skills: &[],
        rust: &rust,
        limits: Limits::default(),
        python: PythonChoice::Auto,
    };
    let error = run::run_with(&setup, brick_wall(), component("skill.wasm", skill)).err().unwrap();
    assert!(matches!(error, RunError::Sandbox(SandboxError::MissingExports { .. })), "{error}");
    assert!(error.to_string().contains("lacks the export run (it exports functions, call)"), "{error}");
    // And a program is not a skill.
    let error = sandbox().load_skill("wall", &template_program()).err().unwrap();
    assert!(error.to_string().contains("lacks the export functions, call (it exports run)"), "{error}");
}

#[test]
fn a_rust_program_with_a_type_error_is_a_syntax_error_with_its_line() {
    let source = "use crate::{Failure, arm};\n\npub fn run() -> Result<(), Failure> {\n    arm::go_home()?;\n    let height: f64 = \"high\";\n    Ok(())\n}\n";
    let builder = rust_builder("type-error");
    let Err(BuildError::Program(failure)) = builder.build(source) else { panic!("the program must not build") };
    assert_eq!(failure.line, Some(5));
    assert_eq!(failure.message, "E0308: mismatched types");
    assert!(failure.traceback.contains("src/program.rs:5"), "{}", failure.traceback);

    let setup = RunSetup {
        sandbox: sandbox(),
        skills: &[],
        rust: &builder,
        limits: Limits::default(),
        python: PythonChoice::Auto,
    };
    let program = Program { path: PathBuf::from("typo.rs"), code: Code::Rust(source.to_owned()) };
    let report = report_json(&run::run_with(&setup, brick_wall(), program).unwrap());
    assert_eq!(errors(&report), vec![("syntax".to_owned(), Some(5), "E0308: mismatched types".to_owned())]);
    assert_eq!(report["trace"].as_array().unwrap().len(), 0);
}

#[test]
fn a_rust_program_that_opens_a_file_fails_in_the_report_naming_the_import() {
    let source = "use crate::Failure;\n\npub fn run() -> Result<(), Failure> {\n    let text = std::fs::read_to_string(\"/etc/passwd\").map_err(|e| e.to_string())?;\n    crate::print(&text);\n    Ok(())\n}\n";
    let builder = rust_builder("opens-a-file");
    let setup = RunSetup {
        sandbox: sandbox(),
        skills: &[],
        rust: &builder,
        limits: Limits::default(),
        python: PythonChoice::Auto,
    };
    let program = Program { path: PathBuf::from("snoop.rs"), code: Code::Rust(source.to_owned()) };
    let report = report_json(&run::run_with(&setup, brick_wall(), program).unwrap());
    assert_eq!(report["termination"]["kind"], "runtime", "{report:#}");
    assert!(report["termination"]["message"].as_str().unwrap().contains("wasi:filesystem/"), "{report:#}");
    assert_eq!(report["output"], "");
}

#[test]
fn a_rust_build_past_its_time_limit_is_stopped() {
    let builder = rust_builder("time-limit");
    // Built once with the default limit, so that only the program is left to compile.
    builder.build("pub fn run() -> Result<(), crate::Failure> {\n    Ok(())\n}\n").unwrap();
    let slow = builder.clone().with_timeout(std::time::Duration::from_millis(1));
    let Err(BuildError::Program(failure)) =
        slow.build("pub fn run() -> Result<(), crate::Failure> {\n    Err(\"no\".into())\n}\n")
    else {
        panic!("a 1 ms build cannot finish")
    };
    assert!(failure.message.contains("passed its time limit"), "{}", failure.message);
}

#[test]
fn the_template_s_wit_is_a_copy_of_ours() {
    let ours = root().join("wit");
    let copy = root().join("guest-template/wit");
    let names = |dir: &Path| {
        let mut names: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name()).collect();
        names.sort();
        names
    };
    assert_eq!(names(&ours), names(&copy));
    for name in names(&ours) {
        let (a, b) = (std::fs::read(ours.join(&name)).unwrap(), std::fs::read(copy.join(&name)).unwrap());
        assert!(a == b, "guest-template/wit/{name:?} differs from wit/; copy it: cp wit/*.wit guest-template/wit/");
    }
}

#[test]
fn building_the_same_rust_source_twice_compiles_once() {
    let source = std::fs::read_to_string(root().join("guest-template/src/program.rs")).unwrap();
    let builder = rust_builder("build-twice");
    let first = builder.build(&source).unwrap();
    let second = builder.build(&source).unwrap();
    assert!(first.compiled);
    assert!(!second.compiled);
    assert_eq!(first.wasm, second.wasm);

    let setup = RunSetup {
        sandbox: sandbox(),
        skills: &[],
        rust: &builder,
        limits: Limits::default(),
        python: PythonChoice::Auto,
    };
    let program = Program { path: PathBuf::from("wall.rs"), code: Code::Rust(source) };
    let report = report_json(&run::run_with(&setup, brick_wall(), program).unwrap());
    assert_eq!(report["condition_recall"], 1.0, "unmet: {:?}", unmet(&report));
}

#[test]
fn the_cli_runs_a_program_with_a_skill_and_names_a_bad_skill_file() {
    let dir = scratch("cli");
    let skill = course_skill(&dir);
    let program = dir.join("courses.py");
    std::fs::write(&program, COURSES_PROGRAM).unwrap();
    let mortar = |args: &[&std::ffi::OsStr]| {
        Command::new(env!("CARGO_BIN_EXE_mortar"))
            .current_dir(root())
            .env("MORTAR_CACHE_DIR", crate::common::cache_dir())
            .args(args)
            .output()
            .unwrap()
    };
    let ok = mortar(&[
        "run".as_ref(),
        BRICK_WALL.as_ref(),
        "--program".as_ref(),
        program.as_os_str(),
        "--skill".as_ref(),
        skill.as_os_str(),
    ]);
    assert_eq!(ok.status.code(), Some(0), "{}", String::from_utf8_lossy(&ok.stderr));

    let not_a_component = dir.join("broken.wasm");
    std::fs::write(&not_a_component, b"\0asm but not really").unwrap();
    let bad = mortar(&[
        "run".as_ref(),
        BRICK_WALL.as_ref(),
        "--program".as_ref(),
        program.as_os_str(),
        "--skill".as_ref(),
        not_a_component.as_os_str(),
    ]);
    assert_eq!(bad.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(stderr.contains("broken.wasm") && stderr.contains("skill 'broken'"), "{stderr}");
}

/// WASI's poll and monotonic clock as a bare component imports them (the parts used).
const WASI_CLOCK_WIT: &[(&str, &str)] = &[
    ("io.wit", "package wasi:io@0.2.6;\ninterface poll {\n  resource pollable { block: func(); }\n}\n"),
    (
        "clocks.wit",
        "package wasi:clocks@0.2.6;\ninterface monotonic-clock {\n  use wasi:io/poll@0.2.6.{pollable};\n  \
         now: func() -> u64;\n  subscribe-duration: func(when: u64) -> pollable;\n}\n",
    ),
    (
        "sleeper.wit",
        "package test:sleeper;\nworld sleeper {\n  include mortar:robot/program@0.1.0;\n  \
         import wasi:clocks/monotonic-clock@0.2.6;\n}\n",
    ),
];

/// A program that waits `SECONDS` on WASI's monotonic clock (subscribe, then block on the
/// pollable, as any language's sleep does), then prints "slept" if the clock moved on by
/// that much and "did not" otherwise.
const WAT_SLEEPER: &str = r#"
(module
  (import "mortar:robot/console@0.1.0" "print" (func $print (param i32 i32)))
  (import "wasi:clocks/monotonic-clock@0.2.6" "now" (func $now (result i64)))
  (import "wasi:clocks/monotonic-clock@0.2.6" "subscribe-duration" (func $subscribe (param i64) (result i32)))
  (import "wasi:io/poll@0.2.6" "[method]pollable.block" (func $block (param i32)))
  (memory (export "memory") 1)
  (global $heap (mut i32) (i32.const 4096))
  (data (i32.const 16) "slept\n")
  (data (i32.const 32) "did not\n")
  (func (export "cabi_realloc") (param i32 i32 i32 i32) (result i32)
    (local $at i32)
    (local.set $at (i32.and (i32.add (global.get $heap) (i32.sub (local.get 2) (i32.const 1)))
                            (i32.sub (i32.const 0) (local.get 2))))
    (global.set $heap (i32.add (local.get $at) (local.get 3)))
    (local.get $at))
  (func (export "run") (result i32)
    (local $start i64)
    (local.set $start (call $now))
    (call $block (call $subscribe (i64.const NANOS)))
    (if (i64.ge_u (i64.sub (call $now) (local.get $start)) (i64.const NANOS))
      (then (call $print (i32.const 16) (i32.const 6)))
      (else (call $print (i32.const 32) (i32.const 8))))
    (i32.store8 (i32.const 256) (i32.const 0))
    (i32.const 256)))
"#;

fn sleeper(seconds: u64) -> Program {
    let wat = WAT_SLEEPER.replace("NANOS", &(seconds * 1_000_000_000).to_string());
    component("sleeper.wasm", component_from_core_wat_and_wit(WASI_CLOCK_WIT, "sleeper", &wat))
}

#[test]
fn a_component_s_wait_on_the_wasi_clock_is_simulated_standing_time() {
    // 30 s of waiting under a 2 s deadline: a real wait would block the host call past
    // the deadline, and the run would end as a deadline.
    let limits = Limits { deadline_ms: 2000, ..Limits::default() };
    let report = run_on_brick_wall(sleeper(30), &[], limits);
    assert_eq!(report["termination"]["status"], "completed", "{report:#}");
    assert_eq!(report["output"], "slept\n");
    let trace = report["trace"].as_array().unwrap();
    assert_eq!(trace.len(), 1, "{report:#}");
    assert_eq!(trace[0]["action"], "sleep");
    assert_eq!(trace[0]["arguments"]["seconds"], 30.0, "{report:#}");
    assert!(report["working_time_s"].as_f64().unwrap() >= 30.0, "{report:#}");
}

#[test]
fn a_component_s_wait_of_two_hours_on_the_wasi_clock_ends_the_run() {
    let report = run_on_brick_wall(sleeper(7200), &[], Limits::default());
    assert_eq!(report["termination"]["status"], "trapped", "{report:#}");
    let message = report["termination"]["message"].as_str().unwrap();
    assert!(message.contains("waited 7200 s on WASI's monotonic clock, which the cell refused"), "{message}");
    assert_eq!(report["output"], "", "the program did not go on after the refused wait");
}
