//! The API library text of the prompts, generated from the WIT doc comments so that it
//! is never written twice: each robot function with its Python signature and its doc.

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
    /// The WIT doc comment, as one paragraph.
    pub doc: String,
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
            let params = rest.split(')').next().unwrap_or_default();
            let names: Vec<String> = params
                .split(',')
                .filter_map(|p| p.split(':').next())
                .map(|p| snake(p.trim()))
                .filter(|p| !p.is_empty())
                .collect();
            let name = snake(name.trim());
            found.push(ApiFunction {
                interface,
                signature: format!("{name}({})", names.join(", ")),
                name,
                doc: doc.join(" "),
            });
        }
        doc.clear();
    }
    found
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
}
