//! Stub robot functions for the native baselines of `mortar bench --compare`: every
//! function of the API library (read from the WIT, so that none is missing or written
//! twice) returns at once a fixed value of the type the WIT promises. CPython gets them
//! as a prelude of Python functions, native Monty as a JSON table.

use serde_json::{Value, json};

use crate::prompt::api_library;

/// Where the stubs say the tool is: 0.4 m ahead, 0.3 m up, pointing down.
const POSE: [f64; 6] = [0.4, 0.0, 0.3, 0.0, std::f64::consts::PI, 0.0];

/// Each robot function's Python signature (`get_place_position(assembly_order,
/// object_name)`) and the value its stub returns.
pub fn stubs() -> Vec<(String, String, Value)> {
    api_library::functions()
        .into_iter()
        .map(|function| {
            let value = value_of(&function.returns);
            (function.name, function.signature, value)
        })
        .collect()
}

/// A value of the WIT type `returns` (a result's success type; null for nothing).
fn value_of(returns: &str) -> Value {
    let ok = returns
        .strip_prefix("result<")
        .map_or(returns, |rest| rest.split_once(',').map_or(rest.trim_end_matches('>'), |(ok, _)| ok))
        .trim();
    match ok {
        "pose" => json!(POSE),
        "position" => json!(&POSE[..3]),
        "bool" => json!(true),
        "f64" => json!(1.0),
        "list<f64>" => json!([0.0_f64; 6].as_slice()),
        _ => Value::Null,
    }
}

/// The stubs as native Monty's table: `{"name": value}`.
pub fn monty_table() -> String {
    let table: serde_json::Map<String, Value> = stubs().into_iter().map(|(name, _, value)| (name, value)).collect();
    Value::Object(table).to_string()
}

/// A Python script that defines the stubs, then executes the program named by its first
/// argument as `__main__` and writes the time the program took (`exec_ms N`, after
/// the interpreter started and the file was read) to standard error.
pub fn python_harness() -> String {
    let mut script = String::from("import sys\nimport time\n\n");
    let mut names = Vec::new();
    for (name, signature, value) in stubs() {
        let returned = python_literal(&value);
        script.push_str(&format!("def {signature}:\n    return {returned}\n\n"));
        names.push(name);
    }
    script.push_str(&format!(
        "_globals = {{'__name__': '__main__', '__builtins__': __builtins__}}\n\
         for _name in {names:?}:\n    _globals[_name] = globals()[_name]\n\
         with open(sys.argv[1]) as _file:\n    _source = _file.read()\n\
         _started = time.perf_counter()\n\
         exec(compile(_source, sys.argv[1], 'exec'), _globals)\n\
         sys.stderr.write('exec_ms %.4f\\n' % ((time.perf_counter() - _started) * 1000))\n"
    ));
    script
}

/// A JSON value as Python writes it.
fn python_literal(value: &Value) -> String {
    match value {
        Value::Null => "None".into(),
        Value::Bool(true) => "True".into(),
        Value::Bool(false) => "False".into(),
        Value::Array(items) => format!("[{}]", items.iter().map(python_literal).collect::<Vec<_>>().join(", ")),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_stub_returns_the_type_its_function_promises() {
        let stubs = stubs();
        let value = |wanted: &str| stubs.iter().find(|(name, ..)| name == wanted).map(|(.., v)| v.clone());
        assert_eq!(value("get_pick_position"), Some(json!(POSE)));
        assert_eq!(value("get_area_position"), Some(json!([0.4, 0.0, 0.3])));
        assert_eq!(value("is_holding"), Some(json!(true)));
        assert_eq!(value("move_to"), Some(Value::Null));
        assert_eq!(value("plan_to_pose"), Some(json!(1.0)));
        assert_eq!(value("get_current_joints"), Some(json!([0.0, 0.0, 0.0, 0.0, 0.0, 0.0])));
        assert_eq!(stubs.len(), api_library::functions().len());
    }

    #[test]
    fn a_bare_python3_runs_a_reference_program_against_the_stubs_and_times_it() {
        let folder = std::env::temp_dir().join(format!("mortar-stubs-{}", std::process::id()));
        std::fs::create_dir_all(&folder).expect("a temporary folder");
        let harness = folder.join("with_stubs.py");
        std::fs::write(&harness, python_harness()).expect("the harness is written");
        let program = concat!(env!("CARGO_MANIFEST_DIR"), "/../tasks/01-brick-wall.py");
        let output = std::process::Command::new("python3")
            .args(["-I", "-S"])
            .arg(&harness)
            .arg(program)
            .output()
            .expect("python3 runs");
        let _ = std::fs::remove_dir_all(&folder);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(output.status.success(), "{stderr}");
        let ms: Option<f64> =
            stderr.lines().find_map(|line| line.strip_prefix("exec_ms ")).and_then(|ms| ms.trim().parse().ok());
        assert!(ms.is_some_and(|ms| ms > 0.0), "no time in {stderr:?}");
    }

    #[test]
    fn the_harness_defines_every_stub_as_python() {
        let harness = python_harness();
        assert!(harness.contains("def get_place_position(assembly_order, object_name):\n    return [0.4, 0.0, 0.3, 0.0, 3.141592653589793, 0.0]\n"));
        assert!(harness.contains("def move_to(object_position):\n    return None\n"));
        assert!(harness.contains("def is_holding():\n    return True\n"));
    }
}
