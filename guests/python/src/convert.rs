//! Python values to WIT types and back. Poses are lists `[X, Y, Z, Yaw, Pitch, Roll]`
//! (tuples and namedtuples accepted), positions `[X, Y, Z]`.

use monty_types::{MontyObject, ObjectRef};

use crate::mortar::robot::types::{Pose, Position};

/// Why a Python value could not become the WIT value a function expects.
pub type ConvertError = String;

/// The items of a list or tuple, a namedtuple included (a tuple, as CPython's
/// `isinstance(value, tuple)` takes it, so that both interpreters accept the same
/// values); `None` for any other value (sets too: their order is not the program's).
pub fn sequence<'a>(value: ObjectRef<'a>) -> Option<Vec<ObjectRef<'a>>> {
    if matches!(value.type_name(), "list" | "tuple" | "namedtuple") { value.items() } else { None }
}

/// An int or float as `f64`; `None` for anything else (bool included, as before).
pub fn as_number(value: ObjectRef<'_>) -> Option<f64> {
    match value.type_name() {
        "int" | "float" => value.as_float(),
        _ => None,
    }
}

/// The numbers of a list or tuple of exactly `expected` ints or floats.
fn numbers(value: &MontyObject, expected: usize, what: &str) -> Result<Vec<f64>, ConvertError> {
    let Some(items) = sequence(value.as_ref()) else {
        return Err(format!("{what} must be a list of {expected} numbers, got {}", value.type_name()));
    };
    if items.len() != expected {
        return Err(format!("{what} must have {expected} numbers, got {} ({})", items.len(), value.py_repr()));
    }
    items
        .iter()
        .enumerate()
        .map(|(index, item)| {
            as_number(*item).ok_or_else(|| format!("{what}[{index}] must be a number, got {}", item.type_name()))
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
        .ok_or_else(|| format!("{what} must be a string, got {}", value.type_name()))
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
    .ok_or_else(|| format!("{what} must be an integer, got {}", value.py_repr()))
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
    as_number(value.as_ref()).ok_or_else(|| format!("{what} must be a number, got {}", value.type_name()))
}

/// A list of numbers of any length (joint values).
pub fn number_list(value: &MontyObject, what: &str) -> Result<Vec<f64>, ConvertError> {
    match sequence(value.as_ref()) {
        Some(items) => numbers(value, items.len(), what),
        None => Err(format!("{what} must be a list of numbers, got {}", value.type_name())),
    }
}

/// A list of poses (waypoints).
pub fn pose_list(value: &MontyObject) -> Result<Vec<Pose>, ConvertError> {
    match sequence(value.as_ref()) {
        Some(items) => items.iter().map(|item| pose(&item.to_owned())).collect(),
        None => Err(format!("the waypoints must be a list of poses, got {}", value.type_name())),
    }
}

/// Numbers as a Python list.
pub fn floats(values: &[f64]) -> MontyObject {
    MontyObject::list(values.iter().copied().map(MontyObject::float))
}
