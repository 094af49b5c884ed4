//! Kinematics of six-axis arms with a spherical wrist, in the OPW parameterisation
//! (Brandstötter, Angerer, Hofbaur 2014): seven lengths describe the whole chain, and
//! the inverse has a closed form with up to eight solutions.
//!
//! Joint values `q` are the robot's own (as its controller shows them); the model
//! angles are `θ = sign·q − offset`.

use serde::Deserialize;

use crate::geometry::{Mat3, Quat, Transform, Vec3};

/// The OPW parameters of an arm, metres and radians.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OpwParameters {
    pub a1: f64,
    pub a2: f64,
    pub b: f64,
    pub c1: f64,
    pub c2: f64,
    pub c3: f64,
    pub c4: f64,
    /// Model-angle offsets per joint, degrees.
    pub offsets_deg: [f64; 6],
    /// Direction of each joint relative to the model, +1 or −1.
    pub signs: [f64; 6],
}

/// Joint values of a six-axis arm, radians.
pub type Joints = [f64; 6];

/// Where the parts of the arm are for given joints: the points the collision model
/// and the gravity-torque model need, and each joint's axis.
#[derive(Clone, Debug)]
pub struct ArmFrames {
    /// Origin of each joint's axis, world frame (joints 4–6 meet at the wrist centre).
    pub joint_origins: [Vec3; 6],
    /// Unit axis of each joint, world frame.
    pub joint_axes: [Vec3; 6],
    /// The elbow's corner: where the forearm's offset (a2) meets its length (c3).
    pub forearm_start: Vec3,
    pub wrist_centre: Vec3,
    pub flange: Transform,
}

impl OpwParameters {
    /// The model angles θ of the OPW solution for the robot's joint values `q`.
    pub fn model_angles(&self, q: &Joints) -> Joints {
        std::array::from_fn(|i| self.signs[i] * q[i] - self.offsets_deg[i].to_radians())
    }

    /// The robot's value of joint `i` for model angle `theta`.
    pub fn joint_value(&self, i: usize, theta: f64) -> f64 {
        self.signs[i] * (theta + self.offsets_deg[i].to_radians())
    }

    fn joint_values(&self, theta: &Joints) -> Joints {
        std::array::from_fn(|i| self.joint_value(i, theta[i]))
    }

    /// The flange pose (origin at the flange face, Z out of it) for joints `q`,
    /// relative to the robot's base.
    pub fn forward(&self, q: &Joints) -> Transform {
        self.frames(q).flange
    }

    /// All frames of the arm for joints `q`, relative to the robot's base.
    pub fn frames(&self, q: &Joints) -> ArmFrames {
        let t = self.model_angles(q);
        let base_turn = Quat::from_rotation_z(t[0]);
        let shoulder = base_turn * Vec3::new(self.a1, self.b, self.c1);
        let elbow = shoulder + base_turn * Vec3::new(self.c2 * t[1].sin(), 0.0, self.c2 * t[1].cos());
        // The forearm frame: Rz(θ1)·Ry(θ2+θ3); its Z axis runs along the forearm.
        let forearm = base_turn * Quat::from_rotation_y(t[1] + t[2]);
        let forearm_start = elbow + forearm * Vec3::new(self.a2, 0.0, 0.0);
        let wrist_centre = forearm_start + forearm * Vec3::new(0.0, 0.0, self.c3);
        let wrist = forearm * Quat::from_rotation_z(t[3]) * Quat::from_rotation_y(t[4]) * Quat::from_rotation_z(t[5]);
        let flange_origin = wrist_centre + wrist * Vec3::new(0.0, 0.0, self.c4);
        let y1 = base_turn * Vec3::Y;
        let axis5 = forearm * Quat::from_rotation_z(t[3]) * Vec3::Y;
        let axes = [Vec3::Z, y1, y1, forearm * Vec3::Z, axis5, wrist * Vec3::Z];
        let signed = std::array::from_fn(|i| axes[i] * self.signs[i]);
        ArmFrames {
            joint_origins: [Vec3::ZERO, shoulder, elbow, wrist_centre, wrist_centre, wrist_centre],
            joint_axes: signed,
            forearm_start,
            wrist_centre,
            flange: Transform::from_parts(flange_origin, wrist),
        }
    }

    /// Every joint solution that puts the flange at `flange` (relative to the base),
    /// in no particular order; none if the pose is out of reach. Joint limits are not
    /// applied here.
    pub fn inverse(&self, flange: &Transform, current: &Joints) -> Vec<Joints> {
        let arms = self.arm_solutions(flange);
        arms.each().flat_map(|arm| self.wrist_solutions(&arms, arm, current).into_iter().flatten()).collect()
    }

    /// The first half of the inverse: the model angles of joints 1–3 of every solution
    /// that puts the wrist centre where `flange` needs it (at most four). Split from the
    /// wrists so that a caller can skip the wrists of an arm solution it cannot use.
    pub fn arm_solutions(&self, flange: &Transform) -> ArmSolutions {
        let rotation = Mat3::from_quat(flange.rotation);
        let mut solutions = ArmSolutions { rotation, arms: [[0.0; 3]; 4], count: 0 };
        let tool_z = rotation.z_axis;
        let c = flange.translation - tool_z * self.c4;
        let (a1, a2, b, c1, c2, c3) = (self.a1, self.a2, self.b, self.c1, self.c2, self.c3);
        let horizontal = c.x * c.x + c.y * c.y - b * b;
        if horizontal < 0.0 {
            return solutions;
        }
        let nx1 = horizontal.sqrt() - a1;
        let height = c.z - c1;
        let s1_sq = nx1 * nx1 + height * height;
        let s2_sq = (nx1 + 2.0 * a1).powi(2) + height * height;
        let k_sq = a2 * a2 + c3 * c3;
        let (s1, s2, k) = (s1_sq.sqrt(), s2_sq.sqrt(), k_sq.sqrt());
        let psi3 = a2.atan2(c3);
        let heading = c.y.atan2(c.x);
        let shoulder_turn = b.atan2(nx1 + a1);
        let theta1 = [heading - shoulder_turn, heading + shoulder_turn - std::f64::consts::PI];

        // Front solutions (θ1 = theta1[0]) use s1, back solutions use s2.
        for (t1, s, s_sq, lean) in
            [(theta1[0], s1, s1_sq, nx1.atan2(height)), (theta1[1], s2, s2_sq, -(nx1 + 2.0 * a1).atan2(height))]
        {
            let cos2 = (s_sq + c2 * c2 - k_sq) / (2.0 * s * c2);
            let cos3 = (s_sq - c2 * c2 - k_sq) / (2.0 * c2 * k);
            if !(cos2.abs() <= 1.0 && cos3.abs() <= 1.0) || s == 0.0 {
                continue;
            }
            let (alpha, gamma) = (cos2.acos(), cos3.acos());
            let count = solutions.count;
            solutions.arms[count] = [t1, -alpha + lean, gamma - psi3];
            solutions.arms[count + 1] = [t1, alpha + lean, -gamma - psi3];
            solutions.count += 2;
        }
        solutions
    }

    /// The second half of the inverse: the joint values of the two wrists of arm
    /// solution `arm` (model angles of joints 1–3), or of the one wrist at a wrist
    /// singularity, where joint 4 stays where it is in `current`.
    pub fn wrist_solutions(&self, arms: &ArmSolutions, arm: [f64; 3], current: &Joints) -> [Option<Joints>; 2] {
        let [t1, t2, t3] = arm;
        let forearm = Quat::from_rotation_z(t1) * Quat::from_rotation_y(t2 + t3);
        let m = Mat3::from_quat(forearm.inverse()) * arms.rotation;
        // m = Rz(θ4)·Ry(θ5)·Rz(θ6)
        let (m02, m12, m22) = (m.z_axis.x, m.z_axis.y, m.z_axis.z);
        let (m20, m21) = (m.x_axis.z, m.y_axis.z);
        let s5 = (m02 * m02 + m12 * m12).sqrt();
        let wrists: [Option<[f64; 3]>; 2] = if s5 < 1e-9 {
            // Wrist singularity: only θ4 + θ6 (or θ4 − θ6) is defined; keep θ4 where it is.
            let t4 = self.model_angles(current)[3];
            let (m00, m10) = (m.x_axis.x, m.x_axis.y);
            let wrist = if m22 > 0.0 {
                [t4, 0.0, m10.atan2(m00) - t4]
            } else {
                [t4, std::f64::consts::PI, t4 - (-m10).atan2(-m00)]
            };
            [Some(wrist), None]
        } else {
            let t5 = s5.atan2(m22);
            let t4 = m12.atan2(m02);
            let t6 = m21.atan2(-m20);
            [Some([t4, t5, t6]), Some([t4 + std::f64::consts::PI, -t5, t6 + std::f64::consts::PI])]
        };
        wrists.map(|wrist| wrist.map(|[t4, t5, t6]| self.joint_values(&[t1, t2, t3, t4, t5, t6])))
    }
}

/// The arm solutions of one flange pose (see [`OpwParameters::arm_solutions`]), in a
/// fixed array: the inverse is solved at every point of every straight line.
pub struct ArmSolutions {
    /// The flange's rotation, which the wrists need.
    rotation: Mat3,
    arms: [[f64; 3]; 4],
    count: usize,
}

impl ArmSolutions {
    /// The model angles of joints 1–3 of each arm solution.
    pub fn each(&self) -> impl Iterator<Item = [f64; 3]> + '_ {
        self.arms[..self.count].iter().copied()
    }
}

/// The ABB IRB6700-235/2.65, for the tests of modules that use its kinematics.
#[cfg(test)]
pub(crate) fn irb6700() -> OpwParameters {
    OpwParameters {
        a1: 0.32,
        a2: -0.2,
        b: 0.0,
        c1: 0.78,
        c2: 1.135,
        c3: 1.1825,
        c4: 0.2,
        offsets_deg: [0.0, 0.0, -90.0, 0.0, 0.0, 0.0],
        signs: [1.0; 6],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_zero_pose_puts_the_wrist_where_the_data_sheet_does() {
        let frames = irb6700().frames(&[0.0; 6]);
        // Wrist centre at a1 + c3 forward, c1 + c2 − a2 up; flange c4 further forward.
        assert!((frames.wrist_centre - Vec3::new(1.5025, 0.0, 2.115)).length() < 1e-12, "{:?}", frames.wrist_centre);
        assert!((frames.flange.translation - Vec3::new(1.7025, 0.0, 2.115)).length() < 1e-12);
        assert!((frames.flange.rotation * Vec3::Z - Vec3::X).length() < 1e-12);
    }

    /// The largest element difference of two rotation matrices (precise near zero,
    /// unlike an angle from acos).
    fn rotation_difference(a: Quat, b: Quat) -> f64 {
        let (a, b) = (Mat3::from_quat(a), Mat3::from_quat(b));
        (a - b).to_cols_array().iter().fold(0.0, |m, v| m.max(v.abs()))
    }

    /// A small deterministic generator (SplitMix64) for reproducible random joints.
    struct Random(u64);

    impl Random {
        fn unit(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            (z ^ (z >> 31)) as f64 / u64::MAX as f64
        }

        fn between(&mut self, low: f64, high: f64) -> f64 {
            low + (high - low) * self.unit()
        }
    }

    #[test]
    fn inverse_then_forward_round_trips_within_a_nanometre_over_random_poses() {
        let model = irb6700();
        // The IRB6700's joint ranges, kept off the wrist singularity (θ5 = 0).
        let ranges = [(-170.0, 170.0), (-65.0, 85.0), (-180.0, 70.0), (-300.0, 300.0), (5.0, 130.0), (-360.0, 360.0)];
        let mut random = Random(7);
        for _ in 0..2000 {
            let q: Joints = std::array::from_fn(|i| random.between(ranges[i].0, ranges[i].1).to_radians());
            let flange = model.forward(&q);
            let solutions = model.inverse(&flange, &q);
            assert!(solutions.len() >= 2, "{q:?} gave {} solutions", solutions.len());
            for solution in &solutions {
                let back = model.forward(solution);
                assert!((back.translation - flange.translation).length() < 1e-9, "{q:?} → {solution:?}");
                assert!(rotation_difference(back.rotation, flange.rotation) < 1e-9, "{q:?} → {solution:?}");
            }
            let same = |s: &Joints| s.iter().zip(&q).all(|(a, b)| crate::geometry::wrap_angle(a - b).abs() < 1e-7);
            assert!(solutions.iter().any(same), "{q:?} is not among its own solutions {solutions:?}");
        }
    }

    #[test]
    fn a_pose_far_out_of_reach_has_no_solution() {
        let model = irb6700();
        let far = Transform::from_parts(Vec3::new(4.0, 0.0, 1.0), Quat::IDENTITY);
        assert!(model.inverse(&far, &[0.0; 6]).is_empty());
    }
}
