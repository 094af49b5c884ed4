//! The distance from a segment to a box in closed form: the clearance measures an arm
//! link (a capsule, its segment grown by a radius) against the scene's boxes at every
//! checked configuration, and this costs a few dozen flops where parry's general GJK
//! iterates over support points.

use crate::geometry::Vec3;

/// The distance from the segment `p0`–`p1` to the box of half extents `half` centred
/// at the origin and aligned with the axes (both in the box's frame); 0 where they meet.
///
/// Along the segment, p(t) = p0 + t·(p1 − p0), the squared distance to the box is a sum
/// over the axes of the squared overshoot past the nearer face, or 0 between the faces.
/// The times where p(t) crosses a face plane split [0, 1] into at most seven pieces; on
/// each the sum is one quadratic in t, whose least value on the piece is at its vertex or
/// an end. The least over the pieces is the exact distance (the function is convex).
pub fn segment_to_box(p0: Vec3, p1: Vec3, half: Vec3) -> f64 {
    let d = p1 - p0;
    let (start, along, half) = (p0.to_array(), d.to_array(), half.to_array());
    let mut times = [0.0; 8];
    times[1] = 1.0;
    let mut count = 2;
    for k in 0..3 {
        if along[k] == 0.0 {
            continue;
        }
        for face in [-half[k], half[k]] {
            let t = (face - start[k]) / along[k];
            if t > 0.0 && t < 1.0 {
                times[count] = t;
                count += 1;
            }
        }
    }
    let times = &mut times[..count];
    times.sort_unstable_by(f64::total_cmp);
    let overshoot = |k: usize, t: f64, face: f64| start[k] + t * along[k] - face;
    let mut least = f64::INFINITY;
    for piece in times.windows(2) {
        let (from, to) = (piece[0], piece[1]);
        let middle = (from + to) / 2.0;
        // The face each axis overshoots on this piece (None between the two faces), and
        // the quadratic a·t² + b·t of the overshoots (its constant does not move the vertex).
        let faces: [Option<f64>; 3] = std::array::from_fn(|k| {
            let x = start[k] + middle * along[k];
            if x > half[k] {
                Some(half[k])
            } else if x < -half[k] {
                Some(-half[k])
            } else {
                None
            }
        });
        let (mut a, mut b) = (0.0, 0.0);
        for (k, face) in faces.iter().enumerate() {
            if let Some(face) = face {
                a += along[k] * along[k];
                b += 2.0 * along[k] * (start[k] - face);
            }
        }
        let vertex = if a > 0.0 { (-b / (2.0 * a)).clamp(from, to) } else { from };
        let squared: f64 =
            faces.iter().enumerate().filter_map(|(k, face)| face.map(|face| overshoot(k, vertex, face).powi(2))).sum();
        least = least.min(squared);
    }
    least.sqrt()
}

/// The distance between the segments `p0`–`p1` and `q0`–`q1`: two arm links, which the
/// robot's clearance to itself measures at every check (the classic closest points of
/// two segments: the unconstrained pair of parameters, each clamped to [0, 1] and the
/// other recomputed from it).
pub fn segment_to_segment(p0: Vec3, p1: Vec3, q0: Vec3, q1: Vec3) -> f64 {
    let (d1, d2, r) = (p1 - p0, q1 - q0, p0 - q0);
    let (a, e, f) = (d1.length_squared(), d2.length_squared(), d2.dot(r));
    let (s, t) = if a <= f64::EPSILON && e <= f64::EPSILON {
        (0.0, 0.0)
    } else if a <= f64::EPSILON {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(r);
        if e <= f64::EPSILON {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(d2);
            let denominator = a * e - b * b;
            let mut s = if denominator > 0.0 { ((b * f - c * e) / denominator).clamp(0.0, 1.0) } else { 0.0 };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    (p0 + d1 * s).distance(q0 + d2 * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_segments_are_as_far_apart_as_their_closest_points() {
        let v = Vec3::new;
        // Crossing at right angles, 1 m apart in Z.
        assert!(
            (segment_to_segment(v(-1.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, -1.0, 1.0), v(0.0, 1.0, 1.0)) - 1.0).abs()
                < 1e-12
        );
        // Parallel, overlapping along X, 0.5 m apart.
        assert!(
            (segment_to_segment(v(0.0, 0.0, 0.0), v(2.0, 0.0, 0.0), v(1.0, 0.5, 0.0), v(3.0, 0.5, 0.0)) - 0.5).abs()
                < 1e-12
        );
        // End to end along a line, 1 m between the ends.
        assert!(
            (segment_to_segment(v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(2.0, 0.0, 0.0), v(3.0, 0.0, 0.0)) - 1.0).abs()
                < 1e-12
        );
        // A point against a segment.
        assert!(
            (segment_to_segment(v(0.5, 2.0, 0.0), v(0.5, 2.0, 0.0), v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0)) - 2.0).abs()
                < 1e-12
        );
    }
    use rand::rngs::StdRng;
    use rand::{RngExt, SeedableRng};
    use rapier3d_f64::parry::query::distance;
    use rapier3d_f64::parry::shape::{Cuboid, Segment};

    use crate::geometry::Transform;

    #[test]
    fn matches_parry_on_random_segments_and_boxes() {
        let mut rng = StdRng::seed_from_u64(17);
        let mut coordinate = || -> f64 { rng.random_range(-1.0..1.0) };
        let mut touching = 0;
        for _ in 0..5000 {
            let half = Vec3::new(coordinate().abs() + 0.01, coordinate().abs() + 0.01, coordinate().abs() + 0.01);
            let p0 = Vec3::new(coordinate(), coordinate(), coordinate()) * 1.5;
            let p1 = Vec3::new(coordinate(), coordinate(), coordinate()) * 1.5;
            let ours = segment_to_box(p0, p1, half);
            let parry = distance(&Transform::IDENTITY, &Segment::new(p0, p1), &Transform::IDENTITY, &Cuboid::new(half))
                .map(|measured| measured.distance.max(0.0));
            let Ok(parry) = parry else {
                continue;
            };
            assert!((ours - parry).abs() < 1e-9, "{p0} {p1} {half}: ours {ours}, parry {parry}");
            touching += usize::from(ours == 0.0);
        }
        assert!(touching > 100, "only {touching} segments met their box");
    }

    #[test]
    fn a_segment_along_a_face_or_a_point_is_measured() {
        let half = Vec3::new(1.0, 1.0, 1.0);
        // Parallel to the top face, 0.5 above it.
        assert!((segment_to_box(Vec3::new(-3.0, 0.0, 1.5), Vec3::new(3.0, 0.0, 1.5), half) - 0.5).abs() < 1e-12);
        // A point (both ends the same) off a corner.
        let corner = segment_to_box(Vec3::splat(2.0), Vec3::splat(2.0), half);
        assert!((corner - 3f64.sqrt()).abs() < 1e-12);
        // Through the box.
        assert_eq!(segment_to_box(Vec3::new(-2.0, 0.0, 0.0), Vec3::new(2.0, 0.0, 0.0), half), 0.0);
    }
}
