//! Python values to WIT types and back. Poses are lists `[X, Y, Z, Yaw, Pitch, Roll]`
//! (tuples accepted), positions `[X, Y, Z]`.

use monty_types::MontyObject;

use crate::mortar::robot::types::{Pose, Position};

/// Why a Python value could not become the WIT value a function expects.
pub type ConvertError = String;

/// The numbers of a list or tuple of exactly `expected` ints or floats.
fn numbers(value: &MontyObject, expected: usize, what: &str) -> Result<Vec<f64>, ConvertError> {
    let items = match value {
        MontyObject::List(items) | MontyObject::Tuple(items) => items,
        other => {
            return Err(format!("{what} must be a list of {expected} numbers, got {}", type_name(other)));
        }
    };
    if items.len() != expected {
        return Err(format!("{what} must have {expected} numbers, got {} ({})", items.len(), value));
    }
    items
        .iter()
        .enumerate()
        .map(|(index, item)| match item {
            MontyObject::Float(number) => Ok(*number),
            #[allow(clippy::cast_precision_loss)]
            MontyObject::Int(number) => Ok(*number as f64),
            other => Err(format!("{what}[{index}] must be a number, got {}", type_name(other))),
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
    match value {
        MontyObject::String(text) => Ok(text.clone()),
        other => Err(format!("{what} must be a string, got {}", type_name(other))),
    }
}

/// An integer argument (a float with no fractional part is accepted).
pub fn integer(value: &MontyObject, what: &str) -> Result<i64, ConvertError> {
    match value {
        MontyObject::Int(number) => Ok(*number),
        #[allow(clippy::cast_possible_truncation)]
        MontyObject::Float(number) if number.fract() == 0.0 && number.abs() < 9.0e15 => Ok(*number as i64),
        other => Err(format!("{what} must be an integer, got {other}")),
    }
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
    match value {
        MontyObject::Float(number) => Ok(*number),
        #[allow(clippy::cast_precision_loss)]
        MontyObject::Int(number) => Ok(*number as f64),
        other => Err(format!("{what} must be a number, got {}", type_name(other))),
    }
}

/// A list of numbers of any length (joint values).
pub fn number_list(value: &MontyObject, what: &str) -> Result<Vec<f64>, ConvertError> {
    match value {
        MontyObject::List(items) | MontyObject::Tuple(items) => numbers(value, items.len(), what),
        other => Err(format!("{what} must be a list of numbers, got {}", type_name(other))),
    }
}

/// A list of poses (waypoints).
pub fn pose_list(value: &MontyObject) -> Result<Vec<Pose>, ConvertError> {
    match value {
        MontyObject::List(items) | MontyObject::Tuple(items) => items.iter().map(pose).collect(),
        other => Err(format!("the waypoints must be a list of poses, got {}", type_name(other))),
    }
}

/// Numbers as a Python list.
pub fn floats(values: &[f64]) -> MontyObject {
    MontyObject::List(values.iter().copied().map(MontyObject::Float).collect())
}

/// The Python type name of a value, for error messages.
fn type_name(value: &MontyObject) -> &'static str {
    match value {
        MontyObject::None => "None",
        MontyObject::Bool(_) => "bool",
        MontyObject::Int(_) | MontyObject::BigInt(_) => "int",
        MontyObject::Float(_) => "float",
        MontyObject::String(_) => "str",
        MontyObject::Bytes(_) => "bytes",
        MontyObject::List(_) => "list",
        MontyObject::Tuple(_) | MontyObject::NamedTuple { .. } => "tuple",
        MontyObject::Dict(_) => "dict",
        MontyObject::Set(_) | MontyObject::FrozenSet(_) => "set",
        _ => "object",
    }
}
