//! Python values to WIT types and back. Poses are lists `[X, Y, Z, Yaw, Pitch, Roll]`
//! (tuples and namedtuples accepted), positions `[X, Y, Z]`.
//!
//! The rules and the error texts are those of the CPython guest's convert.py, so that a
//! program gets the same answer, word for word, from either interpreter.

use monty_types::unstable::{self, MontyNode};
use monty_types::{MontyObject, ObjectRef};

use crate::mortar::robot::types::{Pose, Position};

/// Why a Python value could not become the WIT value a function expects.
pub type ConvertError = String;

/// The items of a list or tuple, a namedtuple included (a tuple, as CPython's
/// `isinstance(value, tuple)` takes it, so that both interpreters accept the same
/// values); `None` for any other value (sets too: their order is not the program's).
///
/// Monty evaluates a generator expression, and what `map()`, `filter()`, `zip()`,
/// `enumerate()` and `reversed()` return, to a list, so those arrive here as lists; the
/// CPython guest takes the same iterators as the lists they would be.
pub fn sequence<'a>(value: ObjectRef<'a>) -> Option<Vec<ObjectRef<'a>>> {
    if matches!(value.type_name(), "list" | "tuple" | "namedtuple") { value.items() } else { None }
}

/// An int or float as `f64`; `None` for anything else (bool included). An int beyond
/// the floats is infinite, as in the CPython guest (the host refuses it as not finite).
pub fn as_number(value: ObjectRef<'_>) -> Option<f64> {
    match value.type_name() {
        "float" => value.as_float(),
        "int" => value
            .as_float()
            .or_else(|| Some(if value.py_repr().starts_with('-') { f64::NEG_INFINITY } else { f64::INFINITY })),
        _ => None,
    }
}

/// The type name of a value for an error message, as the CPython guest writes it:
/// `type(value).__name__`, and `None` for None. Monty's own names differ for a
/// namedtuple (`namedtuple`, where CPython names the class), an exception (`Exception`)
/// and the values Monty passes only as their repr (`repr`: a range, an iterator, a dict
/// view, a function, a module); for those the name is read from the repr.
pub fn type_name(value: ObjectRef<'_>) -> String {
    match unstable::node(value) {
        MontyNode::None => "None".to_owned(),
        MontyNode::NamedTuple { type_name, .. } => type_name.rsplit('.').next().unwrap_or(type_name).to_owned(),
        MontyNode::Exception { exc_type, .. } => <&'static str>::from(*exc_type).to_owned(),
        MontyNode::Repr(text) => {
            let name = match text.strip_prefix('<') {
                Some(rest) => rest.split([' ', '>', '(']).next(),
                None => text.split('(').next(),
            }
            .filter(|name| !name.is_empty() && name.chars().all(|c| c.is_alphanumeric() || c == '_'));
            name.unwrap_or("object").to_owned()
        }
        _ => value.type_name().to_owned(),
    }
}

/// The `repr()` of a value as CPython writes it (Monty's own leaves out the comma of a
/// tuple of one item: `(1)` for `(1,)`).
pub fn repr(value: ObjectRef<'_>) -> String {
    let joined = |items: Vec<ObjectRef<'_>>| items.into_iter().map(repr).collect::<Vec<_>>().join(", ");
    match (value.type_name(), value.items()) {
        ("list", Some(items)) => format!("[{}]", joined(items)),
        ("tuple", Some(items)) if items.len() == 1 => format!("({},)", joined(items)),
        ("tuple", Some(items)) => format!("({})", joined(items)),
        ("set", Some(items)) if !items.is_empty() => format!("{{{}}}", joined(items)),
        ("frozenset", Some(items)) if !items.is_empty() => format!("frozenset({{{}}})", joined(items)),
        ("dict", _) => match value.pairs() {
            Some(pairs) => {
                let pairs: Vec<String> =
                    pairs.into_iter().map(|(key, value)| format!("{}: {}", repr(key), repr(value))).collect();
                format!("{{{}}}", pairs.join(", "))
            }
            None => value.py_repr(),
        },
        _ => match unstable::node(value) {
            MontyNode::Repr(text) => text.clone(),
            _ => value.py_repr(),
        },
    }
}

/// The numbers of a list or tuple of exactly `expected` ints or floats.
fn numbers(value: &MontyObject, expected: usize, what: &str) -> Result<Vec<f64>, ConvertError> {
    let Some(items) = sequence(value.as_ref()) else {
        return Err(format!("{what} must be a list of {expected} numbers, got {}", type_name(value.as_ref())));
    };
    if items.len() != expected {
        return Err(format!("{what} must have {expected} numbers, got {} ({})", items.len(), repr(value.as_ref())));
    }
    items
        .iter()
        .enumerate()
        .map(|(index, item)| {
            as_number(*item).ok_or_else(|| format!("{what}[{index}] must be a number, got {}", type_name(*item)))
        })
        .collect()
}

/// A pose from `[X, Y, Z, Yaw, Pitch, Roll]`.
pub fn pose(value: &MontyObject) -> Result<Pose, ConvertError> {
    let v = numbers(value, 6, "a pose [X, Y, Z, Yaw, Pitch, Roll]")?;
    Ok(Pose { x: v[0], y: v[1], z: v[2], yaw: v[3], pitch: v[4], roll: v[5] })
}

/// A position from `[X, Y, Z]`.
pub fn position(value: &MontyObject) -> Result<Position, ConvertError> {
    let v = numbers(value, 3, "a position [X, Y, Z]")?;
    Ok(Position { x: v[0], y: v[1], z: v[2] })
}

/// A string argument.
pub fn text(value: &MontyObject, what: &str) -> Result<String, ConvertError> {
    value
        .as_ref()
        .as_str()
        .map(str::to_owned)
        .ok_or_else(|| format!("{what} must be a string, got {}", type_name(value.as_ref())))
}

/// An integer argument (a float with no fractional part is accepted).
pub fn integer(value: &MontyObject, what: &str) -> Result<i64, ConvertError> {
    let value_ref = value.as_ref();
    match value.type_name() {
        "int" => value_ref.as_int(),
        #[allow(clippy::cast_possible_truncation)]
        "float" => value_ref.as_float().filter(|n| n.fract() == 0.0 && n.abs() < 9.0e15).map(|n| n as i64),
        _ => None,
    }
    .ok_or_else(|| format!("{what} must be an integer, got {}", repr(value_ref)))
}

/// A pose as the Python list `[X, Y, Z, Yaw, Pitch, Roll]`.
pub fn pose_to_python(pose: &Pose) -> MontyObject {
    floats(&[pose.x, pose.y, pose.z, pose.yaw, pose.pitch, pose.roll])
}

/// A position as the Python list `[X, Y, Z]`.
pub fn position_to_python(position: &Position) -> MontyObject {
    floats(&[position.x, position.y, position.z])
}

/// A number argument.
pub fn number(value: &MontyObject, what: &str) -> Result<f64, ConvertError> {
    as_number(value.as_ref()).ok_or_else(|| format!("{what} must be a number, got {}", type_name(value.as_ref())))
}

/// A list of numbers of any length (joint values).
pub fn number_list(value: &MontyObject, what: &str) -> Result<Vec<f64>, ConvertError> {
    match sequence(value.as_ref()) {
        Some(items) => numbers(value, items.len(), what),
        None => Err(format!("{what} must be a list of numbers, got {}", type_name(value.as_ref()))),
    }
}

/// A list of poses (waypoints).
pub fn pose_list(value: &MontyObject) -> Result<Vec<Pose>, ConvertError> {
    match sequence(value.as_ref()) {
        Some(items) => items.iter().map(|item| pose(&item.to_owned())).collect(),
        None => Err(format!("the waypoints must be a list of poses, got {}", type_name(value.as_ref()))),
    }
}

/// Numbers as a Python list.
pub fn floats(values: &[f64]) -> MontyObject {
    MontyObject::list(values.iter().copied().map(MontyObject::float))
}
