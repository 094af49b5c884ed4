//! Positions and poses in the world frame (metres, radians), shared by every layer
//! below the API. They know nothing of WIT or wasmtime.

use serde::{Deserialize, Serialize};

/// Coordinates beyond this magnitude (metres) are refused as malformed: no cell is
/// that large, and it keeps NaN-free arithmetic far from overflow.
pub const MAX_COORDINATE_M: f64 = 1000.0;

/// A point in metres.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Position {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// A position and a Z-Y-X (yaw, pitch, roll) orientation in radians.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub yaw: f64,
    pub pitch: f64,
    pub roll: f64,
}

impl Position {
    pub fn new(x: f64, y: f64, z: f64) -> Self {
        Self { x, y, z }
    }

    /// Euclidean distance to `other`.
    pub fn distance(&self, other: &Position) -> f64 {
        ((self.x - other.x).powi(2) + (self.y - other.y).powi(2) + (self.z - other.z).powi(2)).sqrt()
    }

    pub fn as_array(&self) -> [f64; 3] {
        [self.x, self.y, self.z]
    }
}

impl Pose {
    pub fn from_array(v: [f64; 6]) -> Self {
        Self { x: v[0], y: v[1], z: v[2], yaw: v[3], pitch: v[4], roll: v[5] }
    }

    pub fn as_array(&self) -> [f64; 6] {
        [self.x, self.y, self.z, self.yaw, self.pitch, self.roll]
    }

    pub fn position(&self) -> Position {
        Position::new(self.x, self.y, self.z)
    }

    /// This pose moved by `dz` metres along the world Z axis.
    pub fn raised(&self, dz: f64) -> Pose {
        Pose { z: self.z + dz, ..*self }
    }
}

/// An angle wrapped to [-π, π].
pub fn wrap_angle(angle: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    // Within a turn either way, `rem_euclid` is this (the remainder of a smaller
    // dividend is the dividend itself), without its call to fmod: the inverse
    // kinematics wraps every joint of every candidate.
    let wrapped =
        if angle.abs() < two_pi { if angle < 0.0 { angle + two_pi } else { angle } } else { angle.rem_euclid(two_pi) };
    if wrapped > std::f64::consts::PI { wrapped - two_pi } else { wrapped }
}

/// Checks that every value is finite and within [`MAX_COORDINATE_M`]; the error names
/// the first offending field.
pub fn check_finite(fields: &[(&str, f64)]) -> Result<(), String> {
    for (name, value) in fields {
        if !value.is_finite() {
            return Err(format!("{name} is {value}; every value must be a finite number"));
        }
        if value.abs() > MAX_COORDINATE_M {
            return Err(format!("{name} = {value:e} is outside ±{MAX_COORDINATE_M} (metres or radians)"));
        }
    }
    Ok(())
}

impl Pose {
    /// Validates the pose's numbers (see [`check_finite`]).
    pub fn check_finite(&self) -> Result<(), String> {
        check_finite(&[
            ("X", self.x),
            ("Y", self.y),
            ("Z", self.z),
            ("Yaw", self.yaw),
            ("Pitch", self.pitch),
            ("Roll", self.roll),
        ])
    }
}

impl Position {
    /// Validates the position's numbers (see [`check_finite`]).
    pub fn check_finite(&self) -> Result<(), String> {
        check_finite(&[("X", self.x), ("Y", self.y), ("Z", self.z)])
    }
}

/// Vector, rotation and rigid-transform types (glam, as rapier and parry use them).
pub use rapier3d_f64::glamx::{DMat3 as Mat3, DQuat as Quat, DVec2 as Vec2, DVec3 as Vec3, EulerRot};
pub use rapier3d_f64::math::Pose as Transform;

/// A solid's shape and size: the robot's bodies, as the safety policy tests them and
/// the physics lets pieces rest on them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Form {
    /// Between two points (world frame), of a radius.
    Capsule { a: Vec3, b: Vec3, radius: f64 },
    /// A box of these half extents, placed by the body's pose.
    Cuboid { half: Vec3 },
}

impl Position {
    pub fn to_vec(&self) -> Vec3 {
        Vec3::new(self.x, self.y, self.z)
    }

    pub fn from_vec(v: Vec3) -> Self {
        Self::new(v.x, v.y, v.z)
    }
}

impl Pose {
    /// The rotation of the pose's frame: Rz(yaw)·Ry(pitch)·Rx(roll).
    pub fn rotation(&self) -> Quat {
        Quat::from_euler(EulerRot::ZYX, self.yaw, self.pitch, self.roll)
    }

    /// The pose as a rigid transform.
    pub fn transform(&self) -> Transform {
        Transform::from_parts(self.position().to_vec(), self.rotation())
    }

    /// The pose of a rigid transform.
    pub fn from_transform(transform: &Transform) -> Self {
        let (yaw, pitch, roll) = transform.rotation.to_euler(EulerRot::ZYX);
        let t = transform.translation;
        Self { x: t.x, y: t.y, z: t.z, yaw, pitch, roll }
    }

    /// The angle between this pose's orientation and `other`'s, radians.
    pub fn rotation_angle_to(&self, other: &Pose) -> f64 {
        self.rotation().angle_between(other.rotation())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The wrap as `rem_euclid` alone computes it.
    fn wrapped_by_rem_euclid(angle: f64) -> f64 {
        let wrapped = angle.rem_euclid(std::f64::consts::TAU);
        if wrapped > std::f64::consts::PI { wrapped - std::f64::consts::TAU } else { wrapped }
    }

    #[test]
    fn the_wrap_within_a_turn_is_bit_for_bit_the_remainders() {
        let tau = std::f64::consts::TAU;
        let mut angles =
            vec![0.0, -0.0, tau, -tau, std::f64::consts::PI, -std::f64::consts::PI, 1e-300, -1e-300, 40.0, -40.0];
        angles.extend([tau, -tau, std::f64::consts::PI].iter().flat_map(|a: &f64| [a.next_up(), a.next_down()]));
        angles.extend((0..20_000).map(|i| (i as f64 - 10_000.0) * 1.234_567e-3));
        for angle in angles {
            let (fast, reference) = (wrap_angle(angle), wrapped_by_rem_euclid(angle));
            assert_eq!(fast.to_bits(), reference.to_bits(), "{angle:e}: {fast:e} against {reference:e}");
        }
        assert!(wrap_angle(f64::NAN).is_nan() && wrap_angle(f64::INFINITY).is_nan());
    }
}
