//! How far the tool's orientation is from grasping a piece, as one rotation angle.
//!
//! Euler angles compared one by one misjudge a tool near pitch ±90°: there yaw and
//! roll turn about nearly the same axis, so a turn of 2δ can read as δ in each (and
//! no turn at all as δ in each, the other way round).

use crate::geometry::{Pose, Quat};

/// How far the tool's orientation is from grasping a piece of `size` lying at `piece`,
/// degrees: the angle of the one rotation between the tool's grasp pose and the
/// piece's, the least over the turns about the piece's own vertical axis that leave a
/// box looking the same (180°, or 90° if its footprint is square). The tool's pose is
/// its grasp pose (the tool points down into a frame whose Z is up, as
/// `Robot::tool_pose` reports it), so a correct grasp has the piece's orientation.
pub(super) fn grasp_misalignment_deg(tool: &Pose, piece: &Pose, size: [f64; 3]) -> f64 {
    let quarter_turns = if (size[0] - size[1]).abs() < 1e-9 { 1 } else { 2 };
    let (tool, piece) = (tool.rotation(), piece.rotation());
    (0..4)
        .step_by(quarter_turns)
        .map(|k| {
            let turned = piece * Quat::from_rotation_z(f64::from(k) * std::f64::consts::FRAC_PI_2);
            turned.angle_between(tool)
        })
        .fold(f64::INFINITY, f64::min)
        .to_degrees()
}

#[cfg(test)]
mod tests {
    use super::grasp_misalignment_deg;
    use crate::geometry::{Pose, Quat, Transform};

    const BRICK: [f64; 3] = [0.24, 0.115, 0.071];
    const TILE: [f64; 3] = [0.3, 0.3, 0.02];

    fn pose(yaw_deg: f64, pitch_deg: f64, roll_deg: f64) -> Pose {
        let [yaw, pitch, roll] = [yaw_deg, pitch_deg, roll_deg].map(f64::to_radians);
        Pose { x: 0.5, y: -0.2, z: 0.3, yaw, pitch, roll }
    }

    /// `pose` turned by `quat` about its own axes.
    fn turned(pose: &Pose, quat: Quat) -> Pose {
        Pose::from_transform(&Transform::from_parts(pose.position().to_vec(), pose.rotation() * quat))
    }

    #[test]
    fn near_pitch_ninety_the_angle_is_the_real_turn_not_the_euler_differences() {
        let piece = pose(20.0, 89.99, 10.0);
        // Yaw +2° and roll −1° there are one turn of about 3° about the vertical; yaw
        // +2° and roll +1°, about 1° (each compared alone: 2° both times).
        let three = grasp_misalignment_deg(&pose(22.0, 89.99, 9.0), &piece, BRICK);
        let one = grasp_misalignment_deg(&pose(22.0, 89.99, 11.0), &piece, BRICK);
        assert!((three - 3.0).abs() < 0.01, "{three}°");
        assert!((one - 1.0).abs() < 0.01, "{one}°");
    }

    #[test]
    fn a_small_turn_about_any_axis_reads_as_itself_at_any_tilt() {
        for piece in [pose(0.0, 0.0, 0.0), pose(35.0, 89.5, -20.0), pose(-60.0, -89.9, 30.0), pose(10.0, 0.0, 30.0)] {
            for axis in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.6, -0.48, 0.64]] {
                let small = Quat::from_axis_angle(axis.into(), 2_f64.to_radians());
                let angle = grasp_misalignment_deg(&turned(&piece, small), &piece, BRICK);
                assert!((angle - 2.0).abs() < 1e-6, "{piece:?} about {axis:?}: {angle}°");
            }
        }
    }

    #[test]
    fn a_turn_by_the_piece_s_symmetry_is_no_misalignment() {
        let half = Quat::from_rotation_z(std::f64::consts::PI);
        let quarter = Quat::from_rotation_z(std::f64::consts::FRAC_PI_2);
        for piece in [pose(0.0, 0.0, 0.0), pose(-45.0, 0.0, 30.0), pose(15.0, 89.9, 0.0)] {
            assert!(grasp_misalignment_deg(&turned(&piece, half), &piece, BRICK) < 1e-5);
            assert!(grasp_misalignment_deg(&turned(&piece, quarter), &piece, TILE) < 1e-5);
            let brick_quarter = grasp_misalignment_deg(&turned(&piece, quarter), &piece, BRICK);
            assert!((brick_quarter - 90.0).abs() < 1e-5, "{brick_quarter}°");
        }
    }

    #[test]
    fn a_tilt_counts_whatever_the_yaw() {
        let angle = grasp_misalignment_deg(&pose(180.0, 4.0, 0.0), &pose(0.0, 0.0, 0.0), BRICK);
        assert!((angle - 4.0).abs() < 1e-5, "{angle}°");
    }
}
