//! The two interpreter tiers: programs written the way LLMs write them complete task 1
//! whatever Python they use (Monty runs what it can, CPython the rest, under `auto`),
//! syntax errors are reported as CPython reports them, and each interpreter gives the
//! same report for the same program every time.

use mortar::run::PythonChoice;
use mortar::sandbox::Limits;
use serde_json::Value;

use crate::common::{INTERPRETERS, errors, report_in, report_json, run_in, without_timing};

const BRICK_WALL: &str = "tasks/01-brick-wall.toml";

fn corpus() -> Vec<(String, String)> {
    crate::common::python_files("tests/corpus/llm_style")
}

#[test]
fn programs_written_the_way_llms_write_them_complete_task_1_under_auto() {
    let programs = corpus();
    assert!(programs.len() >= 20, "the corpus has {} programs", programs.len());
    let mut ran_in = std::collections::BTreeMap::<String, usize>::new();
    for (name, source) in &programs {
        let report = report_json(&run_in(PythonChoice::Auto, BRICK_WALL, source, Limits::default()));
        assert_eq!(report["condition_recall"], 1.0, "{name}: {:#}", report["conditions"]);
        assert_eq!(errors(&report), vec![], "{name}");
        assert_eq!(report["executable"], true, "{name}");
        *ran_in.entry(report["interpreter"].as_str().unwrap().to_owned()).or_default() += 1;
        if report["interpreter"] == "cpython" {
            let why = report["interpreter_fallback"].as_str().unwrap_or_default();
            assert!(why.starts_with("Monty does not support what the program uses"), "{name}: {why}");
        }
    }
    // The corpus exercises both tiers.
    assert!(ran_in.get("monty").copied().unwrap_or(0) >= 5, "{ran_in:?}");
    assert!(ran_in.get("cpython").copied().unwrap_or(0) >= 5, "{ran_in:?}");
}

#[test]
fn a_program_monty_refuses_runs_in_cpython_and_the_report_says_why() {
    let source = "class Base:\n    def __init__(self):\n        self.n = 1\n\n\
                  class Child(Base):\n    def __init__(self):\n        super().__init__()\n\n\
                  print(Child().n)\ngo_home()\n";
    let report = report_in(PythonChoice::Auto, source);
    assert_eq!(report["interpreter"], "cpython");
    assert_eq!(report["output"], "1\n");
    let why = report["interpreter_fallback"].as_str().unwrap();
    assert!(why.contains("(line 5)") && why.contains("class inheritance"), "{why}");
    // Only the CPython run is in the report: one go_home, at its line.
    assert_eq!(report["trace"].as_array().map(Vec::len), Some(1));
    assert_eq!(report["trace"][0]["line"], 10);
}

#[test]
fn under_monty_alone_what_it_lacks_is_the_program_s_error_naming_it() {
    let report = report_in(PythonChoice::Monty, "go_home()\n\ndef steps():\n    yield 1\n");
    let found = errors(&report);
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!((found[0].0.as_str(), found[0].1), ("syntax", Some(4)));
    assert!(found[0].2.starts_with("Monty does not support this"), "{}", found[0].2);
    assert!(found[0].2.contains("yield"), "{}", found[0].2);
    assert_eq!(report["trace"], serde_json::json!([]), "nothing ran");
    // A module Monty lacks is met while running: a runtime error, after what ran.
    let report = report_in(PythonChoice::Monty, "go_home()\nimport heapq\n");
    let found = errors(&report);
    assert_eq!((found[0].0.as_str(), found[0].1), ("runtime", Some(2)), "{found:?}");
    assert!(found[0].2.contains("No module named 'heapq'"), "{}", found[0].2);
    assert_eq!(report["interpreter"], "monty");
}

#[test]
fn syntax_is_syntax_with_its_line_as_cpython_reports_it() {
    let cases = [
        ("go_home()\nreturn\ngo_home()\n", 2, "'return' outside function"),
        ("go_home()\nfor i in range(2):\n    pass\nbreak\n", 4, "'break' outside loop"),
        ("x = 1\n\ndef f():\n    pass\nyield x\n", 5, "'yield' outside function"),
        ("```python\ngo_home()\n```\n", 1, "Markdown fence"),
    ];
    for python in [PythonChoice::Auto, PythonChoice::Cpython] {
        for (source, line, words) in cases {
            let report = report_in(python, source);
            let found = errors(&report);
            assert_eq!(found.len(), 1, "{python:?} {source:?}: {found:?}");
            assert_eq!((found[0].0.as_str(), found[0].1), ("syntax", Some(line)), "{python:?} {source:?}");
            assert!(found[0].2.contains(words), "{python:?} {source:?}: {}", found[0].2);
            assert_eq!(report["trace"], serde_json::json!([]), "{python:?} {source:?}: nothing ran");
        }
    }
    // Monty on its own: the same, but for `yield`, which it lacks and says so.
    for (source, line, words) in cases.iter().filter(|(source, ..)| !source.contains("yield")) {
        let found = errors(&report_in(PythonChoice::Monty, source));
        assert_eq!((found[0].0.as_str(), found[0].1), ("syntax", Some(*line)), "{source:?}");
        assert!(found[0].2.contains(words), "{source:?}: {}", found[0].2);
    }
}

#[test]
fn each_interpreter_gives_the_same_report_for_the_same_program_every_time() {
    // Seeded random, set order of strings, hashes, clocks, and a robot run.
    let source = "import random, time\n\
                  print(random.random(), random.randint(1, 100))\n\
                  print(sorted({'brick_1', 'brick_2', 'brick_3'}) == ['brick_1', 'brick_2', 'brick_3'])\n\
                  print({'b', 'a', 'c'} == {'a', 'b', 'c'}, hash('mortar') == hash('mortar'))\n\
                  check_gripper()\n\
                  p = get_pick_position('brick_1')\n\
                  move_to([p[0], p[1], p[2] + 0.3, p[3], p[4], p[5]])\n\
                  print(time.time())\n";
    for python in INTERPRETERS {
        let first = without_timing(report_in(python, source));
        let second = without_timing(report_in(python, source));
        assert_eq!(first["executable"], true, "{python:?}: {first:#}");
        assert_eq!(serde_json::to_string(&first).unwrap(), serde_json::to_string(&second).unwrap(), "{python:?}");
        assert!(first["fuel_consumed"].as_u64().unwrap() > 0);
    }
}

#[test]
fn the_report_names_the_interpreter_only_for_python() {
    let report: Value = report_in(PythonChoice::Auto, "go_home()\n");
    assert_eq!(report["interpreter"], "monty");
    assert!(report.get("interpreter_fallback").is_none());
}

#[test]
fn arguments_the_guest_refuses_are_counted_in_the_trace_with_their_line_under_both_interpreters() {
    // A name where a pose goes and a pose of five numbers, each caught by the program:
    // the guest's converters refuse them before any robot call, and the host counts them
    // as it counts its own refusals (a NaN, which the host refuses, for comparison).
    let source = "\
for pose in ['brick_1', [1.0, 2.0, 3.0, 0.0, 0.0], [float('nan')] * 6]:
    try:
        move_to(pose)
    except ValueError as error:
        print(type(error).__name__)
";
    for python in INTERPRETERS {
        let report = report_in(python, source);
        assert_eq!(report["output"], "ValueError\nValueError\nValueError\n", "{python:?}: {report:#}");
        let trace = report["trace"].as_array().unwrap();
        assert_eq!(trace.len(), 3, "{python:?}: {trace:#?}");
        for entry in trace {
            assert_eq!(entry["action"], "move_to", "{python:?}: {entry}");
            assert_eq!(entry["outcome"], "refused", "{python:?}: {entry}");
            assert_eq!(entry["line"], 3, "{python:?}: {entry}");
        }
        let refusals: Vec<_> =
            errors(&report).into_iter().filter(|(category, ..)| category == "wrong_parameter").collect();
        assert!(refusals.len() >= 3, "{python:?}: {refusals:?}");
        assert!(refusals.iter().take(3).all(|(_, line, _)| *line == Some(3)), "{python:?}: {refusals:?}");
        assert!(crate::common::unmet(&report).contains(&"no-refusals".to_owned()), "{python:?}: {report:#}");
    }
}

#[test]
fn calls_that_do_not_bind_are_counted_as_refused_arguments_with_their_line_under_both_interpreters() {
    // The task 0 reference program with an unknown keyword and an argument too many,
    // each caught: the robot did all it was asked, but the calls are counted as refused
    // arguments, as a value the converters refuse is, and the task is not met.
    let source = format!(
        "{}\
try:
    move_to(pose=[1.0, 0.0, 1.0, 0.0, 0.0, 0.0])
except TypeError:
    pass
try:
    go_home(1.0)
except TypeError:
    pass
",
        crate::common::reference_of("tasks/00-pick-and-place.toml")
    );
    let first = u64::try_from(source.lines().position(|line| line.contains("pose=")).unwrap() + 1).unwrap();
    for python in INTERPRETERS {
        let report = report_in(python, &source);
        assert_eq!(report["met"], false, "{python:?}: {report:#}");
        assert_eq!(crate::common::unmet(&report), ["no-refusals"], "{python:?}: {report:#}");
        assert_eq!(
            errors(&report),
            [
                (
                    "wrong_parameter".to_owned(),
                    Some(first),
                    "move_to: invalid argument: move_to() takes 1 argument (object_position: a pose), got 0 positional and the keyword pose".to_owned()
                ),
                (
                    "wrong_parameter".to_owned(),
                    Some(first + 4),
                    "go_home: invalid argument: go_home() takes no arguments, got 1 positional".to_owned()
                ),
            ],
            "{python:?}: {report:#}"
        );
    }
    // Skill-free: too many, too few, an unknown keyword and one given twice, each caught
    // as the TypeError Python raises, with the same words under both interpreters; a
    // keyword the function takes still binds.
    let source = "\
calls = [
    lambda: move_to([1.3, -0.4, 1.2, 0, 0, 0], [1.3, -0.4, 1.2, 0, 0, 0]),
    lambda: get_place_position(1),
    lambda: check_gripper(force=True),
    lambda: move_to([1.3, -0.4, 1.2, 0, 0, 0], object_position=[1.3, -0.4, 1.2, 0, 0, 0]),
]
for call in calls:
    try:
        call()
    except TypeError as error:
        print(error)
print(get_place_position(object_name='brick_1', assembly_order=1)[:3])
";
    let expected_output = "\
move_to() takes 1 argument (object_position: a pose), got 2 positional
get_place_position() takes 2 arguments (assembly_order: an integer, object_name: a string), got 1 positional
check_gripper() takes no arguments, got 0 positional and the keyword force
move_to() takes 1 argument (object_position: a pose), got 1 positional and the keyword object_position
[1.5, 0.9, 0.52]
";
    let lines = [2, 3, 4, 5];
    for python in INTERPRETERS {
        let report = report_in(python, source);
        assert_eq!(report["output"], expected_output, "{python:?}: {report:#}");
        let refused: Vec<(String, Option<u64>)> = errors(&report)
            .into_iter()
            .filter(|(_, _, message)| message.contains("invalid argument"))
            .map(|(category, line, _)| (category, line))
            .collect();
        let expected: Vec<(String, Option<u64>)> =
            lines.iter().map(|&line| ("wrong_parameter".to_owned(), Some(line))).collect();
        assert_eq!(refused, expected, "{python:?}: {report:#}");
        let trace = report["trace"].as_array().unwrap();
        assert!(trace.iter().take(4).all(|entry| entry["outcome"] == "refused"), "{python:?}: {trace:#?}");
        assert_eq!(trace[4]["outcome"], "ok", "{python:?}: {trace:#?}");
        assert!(crate::common::unmet(&report).contains(&"no-refusals".to_owned()), "{python:?}: {report:#}");
    }
}

#[test]
fn a_namedtuple_pose_and_a_set_of_numbers_get_the_same_answer_from_both_interpreters() {
    // A namedtuple is a tuple in both; a set is no pose in either (its order is not the
    // program's).
    let source = "\
from collections import namedtuple
Pose = namedtuple('Pose', 'x y z yaw pitch roll')
check_gripper()
move_to(Pose(*get_pick_position('brick_1')))
try:
    move_to({1.0, 2.0, 3.0, 4.0, 5.0, 6.0})
except ValueError:
    print('a set is refused')
";
    let outcomes: Vec<Value> = INTERPRETERS
        .into_iter()
        .map(|python| {
            let report = report_in(python, source);
            let trace: Vec<Value> = report["trace"]
                .as_array()
                .unwrap()
                .iter()
                .map(|entry| serde_json::json!([entry["action"], entry["outcome"]]))
                .collect();
            serde_json::json!({"output": report["output"], "trace": trace})
        })
        .collect();
    assert_eq!(outcomes[0], outcomes[1], "Monty and CPython differ");
    let trace = outcomes[0]["trace"].as_array().unwrap();
    assert_eq!(trace[2], serde_json::json!(["move_to", "ok"]), "{outcomes:#?}");
    assert_eq!(trace[3], serde_json::json!(["move_to", "refused"]), "{outcomes:#?}");
    assert_eq!(outcomes[0]["output"], "a set is refused\n");
}

/// One program of tests/corpus/both_interpreters: its first line names its task
/// (`# Task: tasks/….toml`), its second the verdict it gets (`# Expect: met` or
/// `# Expect: not met`).
struct CorpusProgram {
    name: String,
    task: String,
    expect_met: bool,
    source: String,
}

fn both_interpreters_corpus() -> Vec<CorpusProgram> {
    crate::common::python_files("tests/corpus/both_interpreters")
        .into_iter()
        .map(|(name, source)| {
            let mut header = source.lines();
            let task = header.next().and_then(|line| line.strip_prefix("# Task: ")).map(str::to_owned);
            let expect = header.next().and_then(|line| line.strip_prefix("# Expect: "));
            let (Some(task), Some(expect @ ("met" | "not met"))) = (task, expect) else {
                panic!("{name}: the first two lines must be `# Task: tasks/….toml` and `# Expect: met|not met`");
            };
            CorpusProgram { name, task, expect_met: expect == "met", source }
        })
        .collect()
}

/// What must not depend on the interpreter: the verdict, whether the program ran to its
/// end, each condition's status, the errors (category, line, message) and the robot's
/// actions (name, outcome, line). The output may differ where Python leaves it to the
/// interpreter (the programs print nothing of that kind); the fuel always does.
fn interpreter_independent(report: &Value) -> Value {
    let conditions: Vec<Value> = report["conditions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|condition| serde_json::json!([condition["id"], condition["status"]]))
        .collect();
    let trace: Vec<Value> = report["trace"]
        .as_array()
        .unwrap()
        .iter()
        .map(|entry| serde_json::json!([entry["action"], entry["outcome"], entry["line"]]))
        .collect();
    serde_json::json!({
        "met": report["met"],
        "executable": report["executable"],
        "conditions": conditions,
        "errors": errors(report),
        "trace": trace,
    })
}

#[test]
fn each_program_of_the_both_interpreters_corpus_gets_one_verdict_under_monty_and_cpython() {
    // Sequences, sets, dicts and namedtuples used as LLMs use them in robot programs, the
    // right way and the wrong ways (a dict, a set, a name, None, a bool or five numbers
    // where a pose goes): Monty and CPython must agree on everything but the fuel.
    let programs = both_interpreters_corpus();
    assert!(programs.len() >= 20, "the corpus has {} programs", programs.len());
    let mut met = 0;
    for program in &programs {
        let [monty, cpython] = INTERPRETERS.map(|python| {
            let report = report_json(&run_in(python, &program.task, &program.source, Limits::default()));
            let name = if python == PythonChoice::Monty { "monty" } else { "cpython" };
            assert_eq!(report["interpreter"], name, "{}", program.name);
            interpreter_independent(&without_timing(report))
        });
        assert_eq!(monty, cpython, "{}: Monty (left) and CPython (right) differ", program.name);
        assert_eq!(monty["met"], program.expect_met, "{}: {monty:#}", program.name);
        met += usize::from(program.expect_met);
    }
    // The corpus tests both verdicts.
    assert!(met >= 5 && programs.len() - met >= 5, "{met} of {} programs met", programs.len());
}

#[test]
fn the_guest_converters_take_and_refuse_the_same_values_in_the_same_words_under_both_interpreters() {
    // Each value where a pose, a position, a number, joints, waypoints, an order or a name
    // goes: what each interpreter's converter says of it (or "ok" and the host's answer)
    // must be the same, word for word. Monty makes lists of generator expressions and of
    // what map(), zip(), enumerate() and reversed() return, so CPython takes those too.
    let source = "\
from collections import namedtuple
P = namedtuple('P', 'x y z yaw pitch roll')
p = get_pick_position('brick_1')
up = [p[0], p[1], p[2] + 0.3, p[3], p[4], p[5]]
def f():
    pass
values = [P(*up), [P(*p), 0, 0, 0, 0, 0], (v for v in up), map(float, up), reversed(up[::-1]),
          zip(up, up), enumerate(up), (v for v in up[:5]), range(6), iter(up), {'x': 1}.values(),
          {1.0, 2.0}, 'brick_1', None, [None] * 6, [True] * 6, [10**400] * 6, f, ValueError('x'),
          [1, (1,), 'x', {1: (2,)}, 8.5, 1e100, -0.0]]
for call, each in [(move_to, values), (navigate_to, [(1.0, 2.0), None]),
                   (set_max_velocity_scaling_factor, [None, '0.5', P(*p), 10**400]),
                   (plan_to_joints, [(0.0 for _ in range(6)), {'a': 0.0}]),
                   (compute_cartesian_path, [(w for w in [up]), {tuple(up)}, [up, 'x']]),
                   (get_pick_position, [b'brick_1', P(*p), None])]:
    for value in each:
        try:
            call(value)
            print('ok')
        except Exception as error:
            print(type(error).__name__, error)
for order in [True, '1', (1,), 10**30]:
    try:
        get_place_position(order, 'brick_1')
    except ValueError as error:
        print(error)
";
    let [monty, cpython] = INTERPRETERS.map(|python| {
        let report = report_in(python, source);
        assert_eq!(report["executable"], true, "{python:?}: {report:#}");
        (report["output"].as_str().unwrap().to_owned(), errors(&report))
    });
    assert_eq!(monty.0, cpython.0, "Monty (left) and CPython (right) say different things");
    assert_eq!(monty.1, cpython.1, "Monty (left) and CPython (right) count different errors");
    let said = &monty.0;
    for words in [
        "got 5 ([1.3, -0.4, 0.819998, -0.0, -0.0])",
        "[0] must be a number, got P",
        "must be a list of 6 numbers, got range",
        "must be a list of 6 numbers, got list_iterator",
        "must be a list of 6 numbers, got dict_values",
        "must be a list of 6 numbers, got None",
        "[0] must be a number, got None",
        "X is inf",
        "must be a list of 6 numbers, got function",
        "must be a list of 6 numbers, got ValueError",
        "got 7 ([1, (1,), 'x', {1: (2,)}, 8.5, 1e+100, -0.0])",
        "argument 'factor' must be a number, got P",
        "argument 'assembly_order' must be an integer, got (1,)",
    ] {
        assert!(said.contains(words), "{words:?} not in:\n{said}");
    }
    // A generator of the pose above the brick is that pose: the move is made.
    assert!(said.lines().nth(2) == Some("ok"), "{said}");
}

#[test]
fn typing_named_tuple_which_monty_lacks_runs_in_cpython_under_auto() {
    let source = "from typing import NamedTuple\n\
                  Pose = NamedTuple('Pose', [('x', float), ('y', float), ('z', float), \
                  ('yaw', float), ('pitch', float), ('roll', float)])\n\
                  check_gripper()\n\
                  move_to(Pose(*get_pick_position('brick_1'))._replace(z=1.0))\n";
    let report = report_in(PythonChoice::Auto, source);
    assert_eq!(report["interpreter"], "cpython", "{report:#}");
    let why = report["interpreter_fallback"].as_str().unwrap();
    assert!(why.contains("(line 1)") && why.contains("cannot import name 'NamedTuple'"), "{why}");
    assert_eq!(report["trace"][1]["outcome"], "ok", "{report:#}");
}
