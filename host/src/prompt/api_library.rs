//! The API library text of the prompts, generated from the WIT so that it is never
//! written twice: each robot function with its doc comment and its signature, as Python
//! calls it (`get_place_position(assembly_order, object_name)`) and as a Rust program of
//! the guest template calls it (`perception::get_place_position(assembly_order: i64,
//! object_name: &str) -> Result<Pose, ActionError>`, the types wit-bindgen gives).

use serde::Serialize;

/// The WIT interfaces a program calls, in the order the library lists them: the action
/// level, then the primitive level (`motion`).
const INTERFACES: &[(&str, &str)] = &[
    ("perception", include_str!("../../../wit/perception.wit")),
    ("arm", include_str!("../../../wit/arm.wit")),
    ("effector", include_str!("../../../wit/effector.wit")),
    ("mobility", include_str!("../../../wit/mobility.wit")),
    ("collaboration", include_str!("../../../wit/collaboration.wit")),
    ("motion", include_str!("../../../wit/motion.wit")),
];

/// The interface of the primitive level.
pub const PRIMITIVE_INTERFACE: &str = "motion";

/// One robot function as the prompt shows it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ApiFunction {
    pub interface: &'static str,
    /// The Python name, e.g. `get_pick_position`.
    pub name: String,
    /// The Python call with its parameters, e.g. `get_pick_position(object_name)`.
    pub signature: String,
    /// The Rust function of the guest template, with its module, parameter and return types.
    pub rust_signature: String,
    /// The WIT doc comment, as one paragraph.
    pub doc: String,
    /// What it returns, as the WIT writes it (`result<pose, action-error>`; empty for
    /// nothing).
    #[serde(skip)]
    pub returns: String,
}

/// Every robot function of the WIT, with its doc comment.
pub fn functions() -> Vec<ApiFunction> {
    INTERFACES.iter().flat_map(|(interface, text)| parse(interface, text)).collect()
}

/// The action-level functions (the paper's API library).
pub fn action_level() -> Vec<ApiFunction> {
    functions().into_iter().filter(|f| f.interface != PRIMITIVE_INTERFACE).collect()
}

/// The primitive-level functions.
pub fn primitive_level() -> Vec<ApiFunction> {
    functions().into_iter().filter(|f| f.interface == PRIMITIVE_INTERFACE).collect()
}

/// The functions declared in one WIT interface file: `name: func(params) -> result;`
/// lines with the `///` comment lines right above them.
fn parse(interface: &'static str, text: &str) -> Vec<ApiFunction> {
    let mut found = Vec::new();
    let mut doc: Vec<&str> = Vec::new();
    for line in text.lines().map(str::trim) {
        if let Some(comment) = line.strip_prefix("///") {
            doc.push(comment.trim());
            continue;
        }
        if let Some((name, rest)) = line.split_once(": func(") {
            let (params, result) = rest.split_once(')').unwrap_or((rest, ""));
            let params: Vec<(String, &str)> = params
                .split(',')
                .filter_map(|p| p.split_once(':'))
                .map(|(param, ty)| (snake(param.trim()), ty.trim()))
                .collect();
            let result = result.trim().trim_start_matches("->").trim().trim_end_matches(';').trim();
            let name = snake(name.trim());
            let names: Vec<&str> = params.iter().map(|(param, _)| param.as_str()).collect();
            let typed: Vec<String> =
                params.iter().map(|(param, ty)| format!("{param}: {}", rust_type(ty, Position::Parameter))).collect();
            let returns =
                if result.is_empty() { String::new() } else { format!(" -> {}", rust_type(result, Position::Result)) };
            found.push(ApiFunction {
                interface,
                signature: format!("{name}({})", names.join(", ")),
                rust_signature: format!("{interface}::{name}({}){returns}", typed.join(", ")),
                name,
                doc: doc.join(" "),
                returns: result.to_owned(),
            });
        }
        doc.clear();
    }
    found
}

/// Where a WIT type stands: wit-bindgen borrows strings and lists it takes, and owns
/// those it returns.
#[derive(Clone, Copy, PartialEq)]
enum Position {
    Parameter,
    Result,
}

/// The Rust type wit-bindgen generates for a WIT type of the robot API.
fn rust_type(wit: &str, position: Position) -> String {
    let wit = wit.trim();
    let inner = |prefix: &str| wit.strip_prefix(prefix).and_then(|rest| rest.strip_suffix('>'));
    if let Some(args) = inner("result<") {
        let (ok, error) = args.split_once(',').map_or((args, "_"), |(ok, error)| (ok.trim(), error.trim()));
        let ok = if ok == "_" { "()".to_owned() } else { rust_type(ok, Position::Result) };
        return format!("Result<{ok}, {}>", rust_type(error, Position::Result));
    }
    if let Some(item) = inner("list<") {
        let item = rust_type(item, Position::Result);
        return if position == Position::Parameter { format!("&[{item}]") } else { format!("Vec<{item}>") };
    }
    if let Some(item) = inner("option<") {
        return format!("Option<{}>", rust_type(item, position));
    }
    match wit {
        "string" if position == Position::Parameter => "&str".to_owned(),
        "string" => "String".to_owned(),
        "s64" => "i64".to_owned(),
        "s32" => "i32".to_owned(),
        "u64" => "u64".to_owned(),
        "u32" => "u32".to_owned(),
        "f64" => "f64".to_owned(),
        "f32" => "f32".to_owned(),
        "bool" => "bool".to_owned(),
        // Records and variants: `pose` is `Pose`, `action-error` is `ActionError`.
        other => other.split('-').map(capitalized).collect(),
    }
}

fn capitalized(word: &str) -> String {
    let mut chars = word.chars();
    chars.next().map_or_else(String::new, |first| first.to_uppercase().chain(chars).collect())
}

/// A WIT kebab-case name in Python's snake case.
fn snake(name: &str) -> String {
    name.replace('-', "_")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_function_of_the_wit_is_in_the_library_with_its_doc() {
        let functions = functions();
        let names: Vec<&str> = functions.iter().map(|f| f.name.as_str()).collect();
        for expected in ["get_area_position", "get_place_position", "move_to", "slide_to", "navigate_to", "fly_to"] {
            assert!(names.contains(&expected), "{expected} missing from {names:?}");
        }
        let declared: usize = INTERFACES.iter().map(|(_, text)| text.matches(": func(").count()).sum();
        assert_eq!(functions.len(), declared);
        let place = functions.iter().find(|f| f.name == "get_place_position").map(|f| f.signature.as_str());
        assert_eq!(place, Some("get_place_position(assembly_order, object_name)"));
        assert!(functions.iter().all(|f| !f.doc.is_empty()), "every function has a doc comment");
    }

    #[test]
    fn the_rust_form_names_the_module_the_types_and_the_result() {
        let functions = functions();
        let rust = |name: &str| functions.iter().find(|f| f.name == name).map(|f| f.rust_signature.clone());
        assert_eq!(
            rust("get_place_position").as_deref(),
            Some("perception::get_place_position(assembly_order: i64, object_name: &str) -> Result<Pose, ActionError>")
        );
        assert_eq!(rust("is_holding").as_deref(), Some("perception::is_holding() -> bool"));
        assert_eq!(rust("go_home").as_deref(), Some("arm::go_home() -> Result<(), ActionError>"));
        assert_eq!(
            rust("compute_cartesian_path").as_deref(),
            Some("motion::compute_cartesian_path(waypoints: &[Pose]) -> Result<f64, ActionError>")
        );
        assert_eq!(
            rust("get_current_joints").as_deref(),
            Some("motion::get_current_joints() -> Result<Vec<f64>, ActionError>")
        );
    }
}
