//! Inverse kinematics by damped least squares on a URDF chain, for arms without a
//! spherical wrist (the UR5 class): from a seed, the joints are stepped along
//! Jᵀ(JJᵀ + λ²I)⁻¹·e until the flange's position and orientation error vanish.
//! Deterministic: the same target and seed give the same joints.

use rapier3d_f64::na::{Matrix6, Vector6};

use crate::geometry::{Transform, Vec3};
use crate::robot::kinematics::Joints;
use crate::robot::urdf::UrdfChain;

/// Damping: keeps steps bounded near singularities.
const DAMPING: f64 = 0.02;
const MAX_ITERATIONS: usize = 150;
/// Converged when position (m) and rotation (rad) errors are below this.
const TOLERANCE: f64 = 1e-10;
/// Largest joint change per iteration, radians.
const MAX_STEP_RAD: f64 = 0.3;

/// The distinct solutions reached from `near` and from a few fixed seeds (home and its
/// turned and flipped variants). When the solution nearest `near` is within limits
/// (`acceptable`), the others are not searched: continuous motions stay continuous.
pub fn solutions(
    chain: &UrdfChain,
    target: &Transform,
    near: &Joints,
    home: &Joints,
    acceptable: impl Fn(&Joints) -> bool,
) -> Vec<Joints> {
    let mut found: Vec<Joints> = Vec::new();
    if let Some(q) = solve(chain, target, near) {
        if acceptable(&q) {
            return vec![q];
        }
        found.push(q);
    }
    let heading = target.translation.y.atan2(target.translation.x);
    let seeds = [
        *home,
        [heading, home[1], home[2], home[3], home[4], home[5]],
        [heading, -home[1] - std::f64::consts::PI, -home[2], home[3], home[4], home[5]],
        [heading, home[1], home[2], home[3], -home[4], home[5]],
    ];
    for seed in seeds {
        if let Some(q) = solve(chain, target, &seed)
            && !found.iter().any(|f| f.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-6))
        {
            found.push(q);
        }
    }
    found
}

/// The joints reached from `seed` whose flange is at `target`, if the iteration converges.
pub fn solve(chain: &UrdfChain, target: &Transform, seed: &Joints) -> Option<Joints> {
    let mut q = *seed;
    for _ in 0..MAX_ITERATIONS {
        let (axes, tip) = chain.frames(&q);
        let error = pose_error(target, &tip);
        if error.fixed_rows::<3>(0).norm() < TOLERANCE && error.fixed_rows::<3>(3).norm() < TOLERANCE {
            return Some(q);
        }
        let mut jacobian = Matrix6::<f64>::zeros();
        for (column, (origin, axis)) in axes.iter().take(6).enumerate() {
            let linear = axis.cross(tip.translation - *origin);
            for (row, value) in [linear.x, linear.y, linear.z, axis.x, axis.y, axis.z].into_iter().enumerate() {
                jacobian[(row, column)] = value;
            }
        }
        let damped = jacobian * jacobian.transpose() + Matrix6::identity() * (DAMPING * DAMPING);
        let step = jacobian.transpose() * damped.cholesky()?.solve(&error);
        let largest = step.amax();
        let scale = if largest > MAX_STEP_RAD { MAX_STEP_RAD / largest } else { 1.0 };
        for (value, delta) in q.iter_mut().zip(step.iter()) {
            *value += delta * scale;
        }
        if !q.iter().all(|v| v.is_finite()) {
            return None;
        }
    }
    None
}

/// Position error and rotation error (as a rotation vector) from `tip` to `target`.
fn pose_error(target: &Transform, tip: &Transform) -> Vector6<f64> {
    let p: Vec3 = target.translation - tip.translation;
    let mut turn = target.rotation * tip.rotation.inverse();
    if turn.w < 0.0 {
        turn = -turn;
    }
    // The rotation vector 2·atan2(|v|, w)·v/|v|, exact for tiny angles too (an acos of w
    // would lose them).
    let v = Vec3::new(turn.x, turn.y, turn.z);
    let n = v.length();
    let r = if n < 1e-12 { v * 2.0 } else { v * (2.0 * n.atan2(turn.w) / n) };
    Vector6::new(p.x, p.y, p.z, r.x, r.y, r.z)
}
