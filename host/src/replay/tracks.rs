//! Every body's keyframes over the run: the robot's parts at the configurations the
//! planner produced and the policy swept, the pieces where physics put them or the tool
//! carried them, and the pieces' last keys at their settled poses after the stability
//! run. Within a motion the configurations are spread evenly over its duration (the
//! planner's points are evenly spaced along the path; the timing law of robot/motion.rs
//! gives the duration, not the time of each point). Keys a straight line between their
//! neighbours would put within [`TOLERANCE_M`] are left out.

use crate::cell::Start;
use crate::cell::trace::{RobotState, TraceEntry};
use crate::geometry::{Pose, Quat, Transform, Vec3};
use crate::metrics::pieces::PieceReport;
use crate::policy::collision::{self, Carried, Form, Outline};
use crate::robot::{Configuration, Robot};

/// How far a left-out key may be from where its neighbours put it, metres (at any point
/// of the body: its centre's offset plus its rotation's sweep at its farthest point).
pub const TOLERANCE_M: f64 = 0.0005;

/// The longest run of keys one straight line may replace (bounds the search).
const MAX_SPAN: usize = 64;

/// Two keys of a track are at least this far apart in time, seconds: a change that
/// takes no time (a refusal, an instant release) is shown over a millisecond.
pub const MIN_KEY_GAP_S: f64 = 0.001;

/// What a body belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    Robot,
    Tool,
    Piece,
}

/// A body's shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// Axis along the local Z, centred at the pose.
    Capsule { radius: f64, length: f64 },
    /// Full extents along the local axes.
    Box { size: [f64; 3] },
}

impl Shape {
    /// The farthest any point of the body is from its centre.
    fn reach(&self) -> f64 {
        match *self {
            Shape::Capsule { radius, length } => length / 2.0 + radius,
            Shape::Box { size } => Vec3::from(size).length() / 2.0,
        }
    }

    /// The extents a scale of 1 stands for.
    fn extents(&self) -> Vec3 {
        match *self {
            Shape::Capsule { radius, length } => Vec3::new(radius, radius, length),
            Shape::Box { size } => Vec3::from(size),
        }
    }
}

/// A body at one time: its pose and its extents relative to its shape's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Key {
    pub t: f64,
    pub pose: Transform,
    pub scale: Vec3,
}

/// One body and its keys in time order.
#[derive(Clone, Debug)]
pub struct Track {
    pub id: String,
    pub part: Part,
    pub shape: Shape,
    pub keys: Vec<Key>,
}

impl Track {
    /// Whether the body's size changes over the run (the palm as the jaws move).
    pub fn scaled(&self) -> bool {
        self.keys.iter().any(|key| (key.scale - Vec3::ONE).abs().max_element() > 1e-9)
    }

    /// Adds a key at `t`, or later by [`MIN_KEY_GAP_S`] if the last key is not before
    /// it. A body that stands still keeps two keys, where it stopped and the latest.
    fn push(&mut self, t: f64, pose: Transform, scale: Vec3) {
        let same = |key: &Key| same_place(&key.pose, &pose) && (key.scale - scale).abs().max_element() < 1e-9;
        if let [.., before, last] = &mut self.keys[..]
            && same(before)
            && same(last)
        {
            last.t = last.t.max(t);
            return;
        }
        if self.keys.last().is_some_and(|last| same(last) && t <= last.t) {
            return;
        }
        let t = match self.keys.last() {
            Some(last) if t < last.t + MIN_KEY_GAP_S => last.t + MIN_KEY_GAP_S,
            _ => t,
        };
        self.keys.push(Key { t, pose, scale });
    }
}

/// Where a policy body is: a box's pose, a capsule's axis midpoint with its Z on the axis.
pub fn pose_of(body: &Outline) -> Transform {
    placed(body).0
}

/// A body's pose and extents from the policy's body.
fn placed(body: &Outline) -> (Transform, Shape) {
    match body.form {
        Form::Capsule { a, b, radius } => {
            let axis = b - a;
            let rotation =
                if axis.length() > 1e-12 { Quat::from_rotation_arc(Vec3::Z, axis.normalize()) } else { Quat::IDENTITY };
            (Transform::from_parts((a + b) / 2.0, rotation), Shape::Capsule { radius, length: axis.length() })
        }
        Form::Cuboid { half } => (body.pose, Shape::Box { size: (half * 2.0).to_array() }),
    }
}

/// The robot's bodies of one moment, and the held piece's pose if it carries one.
struct Frame {
    bodies: Vec<(Transform, Shape)>,
    held: Option<(usize, Transform)>,
}

/// Builds every body's keys from the start, the trace and the settled pieces.
struct TrackBuilder<'a> {
    robot: &'a Robot,
    pieces: &'a [PieceReport],
    /// The robot's bodies first, then one per piece (in the world's order).
    tracks: Vec<Track>,
    robot_bodies: usize,
}

/// Every body's keys over the run: the robot's bodies first, then one per piece. The
/// program ends and the stability run ends at the times of `timeline`.
pub fn build<'t>(
    robot: &Robot,
    start: &Start,
    trace: impl Iterator<Item = &'t TraceEntry>,
    pieces: &[PieceReport],
    timeline: (f64, f64),
) -> Vec<Track> {
    let mut builder = TrackBuilder::new(robot, start, pieces);
    let mut state = start.robot;
    for entry in trace {
        builder.entry(&state, entry);
        state = entry.robot_after;
    }
    builder.settle(&state, timeline);
    builder.tracks
}

impl<'a> TrackBuilder<'a> {
    fn new(robot: &'a Robot, start: &Start, pieces: &'a [PieceReport]) -> Self {
        let mut builder = Self { robot, pieces, tracks: Vec::new(), robot_bodies: 0 };
        let first = builder.frame(&start.robot.config, &start.robot);
        let names = collision::robot_outlines(robot, &start.robot.config, None, start.robot.gripper_closed);
        let ids = unique_ids(names.iter().map(|body| body.name.own()));
        for ((id, body), (pose, shape)) in ids.into_iter().zip(&names).zip(&first.bodies) {
            let part = if collision::is_tool_part(body.name.own()) { Part::Tool } else { Part::Robot };
            let mut track = Track { id, part, shape: *shape, keys: Vec::new() };
            track.push(0.0, *pose, Vec3::ONE);
            builder.tracks.push(track);
        }
        builder.robot_bodies = builder.tracks.len();
        for (piece, pose) in pieces.iter().zip(&start.pieces) {
            let mut track = Track {
                id: piece.name.clone(),
                part: Part::Piece,
                shape: Shape::Box { size: piece.size },
                keys: Vec::new(),
            };
            track.push(0.0, pose.transform(), Vec3::ONE);
            builder.tracks.push(track);
        }
        builder
    }

    /// The robot's bodies at `config`, holding and gripping as `state` says.
    fn frame(&self, config: &Configuration, state: &RobotState) -> Frame {
        let carried = state.held.and_then(|held| {
            let piece = self.pieces.get(held.index)?;
            Some(Carried { name: &piece.name, size: piece.size, in_tool: held.in_tool })
        });
        let mut bodies: Vec<(Transform, Shape)> =
            collision::robot_outlines(self.robot, config, carried, state.gripper_closed).iter().map(placed).collect();
        let held = match (state.held, carried) {
            (Some(held), Some(_)) => bodies.pop().map(|(pose, _)| (held.index, pose)),
            _ => None,
        };
        Frame { bodies, held }
    }

    /// The robot's bodies, as `frame` has them, at `t`.
    fn push_frame(&mut self, t: f64, frame: &Frame) {
        for (track, (pose, shape)) in self.tracks[..self.robot_bodies].iter_mut().zip(&frame.bodies) {
            let scale = shape.extents() / track.shape.extents();
            track.push(t, *pose, scale);
        }
        if let Some((index, pose)) = frame.held
            && let Some(track) = self.tracks.get_mut(self.robot_bodies + index)
        {
            track.push(t, pose, Vec3::ONE);
        }
    }

    /// One action: the robot's way for a motion that happened, its state at the start
    /// and the end otherwise; the pieces physics moved.
    fn entry(&mut self, before: &RobotState, entry: &TraceEntry) {
        let (start, end) = (entry.start_s, entry.start_s + entry.duration_s);
        if entry.outcome.is_ok() && entry.path.len() > 1 {
            let frames: Vec<Frame> = entry.path.iter().map(|config| self.frame(config, before)).collect();
            let last = (frames.len() - 1) as f64;
            let times: Vec<f64> = (0..frames.len()).map(|j| start + entry.duration_s * j as f64 / last).collect();
            for j in self.kept(&frames, &times) {
                self.push_frame(times[j], &frames[j]);
            }
        } else if *before != entry.robot_after {
            let frame = self.frame(&before.config, before);
            self.push_frame(start, &frame);
            let frame = self.frame(&entry.robot_after.config, &entry.robot_after);
            self.push_frame(end, &frame);
        }
        if let Some(poses) = &entry.pieces_after {
            let held = entry.robot_after.held.map(|held| held.index);
            for (index, pose) in poses.iter().enumerate().filter(|(index, _)| Some(*index) != held) {
                let Some(track) = self.tracks.get_mut(self.robot_bodies + index) else { continue };
                let pose = pose.transform();
                if track.keys.last().is_some_and(|key| !same_place(&key.pose, &pose)) {
                    let from = track.keys.last().map(|key| key.pose).unwrap_or(pose);
                    track.push(start, from, Vec3::ONE);
                    track.push(end, pose, Vec3::ONE);
                }
            }
        }
    }

    /// The stability run from `program_end` to `end_s`: every piece goes to where it
    /// settled; the robot stands.
    fn settle(&mut self, state: &RobotState, (program_end, end_s): (f64, f64)) {
        let frame = self.frame(&state.config, state);
        self.push_frame(program_end, &frame);
        self.push_frame(end_s.max(program_end), &frame);
        for (index, piece) in self.pieces.iter().enumerate() {
            let Some(track) = self.tracks.get_mut(self.robot_bodies + index) else { continue };
            if let Some(from) = track.keys.last().map(|key| key.pose) {
                track.push(program_end, from, Vec3::ONE);
            }
            track.push(end_s.max(program_end), Pose::from_array(piece.pose).transform(), Vec3::ONE);
        }
    }

    /// The frames a straight line between kept neighbours cannot stand for: from each
    /// kept frame, a far one that keeps every frame between within [`TOLERANCE_M`] of
    /// the line.
    fn kept(&self, frames: &[Frame], times: &[f64]) -> Vec<usize> {
        let reach: Vec<f64> = self.tracks[..self.robot_bodies].iter().map(|t| t.shape.reach()).collect();
        let held_reach = frames[0]
            .held
            .and_then(|(index, _)| self.pieces.get(index))
            .map_or(0.0, |piece| Vec3::from(piece.size).length() / 2.0);
        let near = |from: usize, to: usize| {
            let span = (times[to] - times[from]).max(1e-12);
            let lines: Vec<KeyLine> =
                frames[from].bodies.iter().zip(&frames[to].bodies).map(|(a, b)| KeyLine::new(&a.0, &b.0)).collect();
            let held_line = match (frames[from].held, frames[to].held) {
                (Some(a), Some(b)) => Some(KeyLine::new(&a.1, &b.1)),
                _ => None,
            };
            (from + 1..to).all(|k| {
                let s = (times[k] - times[from]) / span;
                let mut bodies = frames[k].bodies.iter().zip(&lines).zip(&reach);
                let robot_near = bodies.all(|((at, line), reach)| line.off(&at.0, s, *reach) <= TOLERANCE_M);
                let held_near = match (frames[k].held, &held_line) {
                    (Some(at), Some(line)) => line.off(&at.1, s, held_reach) <= TOLERANCE_M,
                    _ => true,
                };
                robot_near && held_near
            })
        };
        // From each kept frame, the farthest end (at most MAX_SPAN on) whose line keeps
        // every frame between near: found by doubling the span, then halving back
        // between the last span that held and the first that did not, so a long motion
        // costs O(n log MAX_SPAN) checks of a span rather than O(n · MAX_SPAN).
        let last = frames.len() - 1;
        let mut kept = vec![0];
        let mut anchor = 0;
        while anchor < last {
            let limit = last.min(anchor + MAX_SPAN);
            let mut good = anchor + 1;
            let mut bad = limit + 1;
            let mut span = 2;
            while good < limit {
                let probe = (anchor + span).min(limit);
                if near(anchor, probe) {
                    good = probe;
                    span *= 2;
                } else {
                    bad = probe;
                    break;
                }
            }
            while bad <= limit && bad - good > 1 {
                let middle = good + (bad - good) / 2;
                if near(anchor, middle) {
                    good = middle;
                } else {
                    bad = middle;
                }
            }
            kept.push(good);
            anchor = good;
        }
        kept
    }
}

/// Whether two poses are the same but for rounding (a nanometre, a nanoradian).
fn same_place(a: &Transform, b: &Transform) -> bool {
    a.translation.distance(b.translation) < 1e-9 && a.rotation.angle_between(b.rotation) < 1e-9
}

/// The way a body goes between two keys as the viewer draws it: the position along a
/// straight line, the turn by slerp, whose axis and angle are worked out once for every
/// frame checked against it.
struct KeyLine {
    from: Transform,
    to: Transform,
    axis: Vec3,
    angle: f64,
}

impl KeyLine {
    fn new(from: &Transform, to: &Transform) -> Self {
        let turn = from.rotation.inverse() * to.rotation;
        // The shorter way round, as slerp goes.
        let turn = if turn.w < 0.0 { -turn } else { turn };
        let (axis, angle) = turn.to_axis_angle();
        Self { from: *from, to: *to, axis, angle }
    }

    /// How far a body at `at` is from where the line puts it at `s`; past the
    /// tolerance, only that it is past it (the turn is not measured).
    fn off(&self, at: &Transform, s: f64, reach: f64) -> f64 {
        let moved = at.translation.distance(self.from.translation.lerp(self.to.translation, s));
        if moved > TOLERANCE_M || reach == 0.0 {
            return moved;
        }
        let rotation = self.from.rotation * Quat::from_axis_angle(self.axis, self.angle * s);
        moved + reach * at.rotation.angle_between(rotation)
    }
}

/// Names made unique: a name's second body gets " 2", its third " 3".
fn unique_ids<'n>(names: impl Iterator<Item = &'n str>) -> Vec<String> {
    let mut seen: Vec<&str> = Vec::new();
    names
        .map(|name| {
            let count = seen.iter().filter(|n| **n == name).count();
            seen.push(name);
            if count == 0 { name.to_owned() } else { format!("{name} {}", count + 1) }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_repeated_name_gets_a_number() {
        assert_eq!(
            unique_ids(["forearm", "wrist", "forearm", "forearm"].into_iter()),
            ["forearm", "wrist", "forearm 2", "forearm 3"]
        );
    }

    #[test]
    fn a_key_on_the_line_is_near_and_one_off_it_is_not() {
        let a = Transform::from_translation(Vec3::ZERO);
        let b = Transform::from_translation(Vec3::new(1.0, 0.0, 0.0));
        let mid = Transform::from_translation(Vec3::new(0.5, 0.0, 0.0));
        assert!(KeyLine::new(&a, &b).off(&mid, 0.5, 0.1) < 1e-12);
        let bent = Transform::from_translation(Vec3::new(0.5, 0.001, 0.0));
        assert!((KeyLine::new(&a, &b).off(&bent, 0.5, 0.1) - 0.001).abs() < 1e-12);
    }

    #[test]
    fn a_key_at_the_same_time_moves_on_by_the_gap_and_an_equal_one_is_dropped() {
        let mut track =
            Track { id: "p".into(), part: Part::Piece, shape: Shape::Box { size: [1.0; 3] }, keys: Vec::new() };
        let here = Transform::from_translation(Vec3::ZERO);
        let there = Transform::from_translation(Vec3::X);
        track.push(1.0, here, Vec3::ONE);
        track.push(1.0, here, Vec3::ONE);
        track.push(1.0, there, Vec3::ONE);
        assert_eq!(track.keys.len(), 2);
        assert!((track.keys[1].t - (1.0 + MIN_KEY_GAP_S)).abs() < 1e-12);
    }

    #[test]
    fn a_body_standing_still_keeps_where_it_stopped_and_the_latest() {
        let mut track =
            Track { id: "p".into(), part: Part::Piece, shape: Shape::Box { size: [1.0; 3] }, keys: Vec::new() };
        let here = Transform::from_translation(Vec3::ZERO);
        let there = Transform::from_translation(Vec3::X);
        for t in [0.0, 1.0, 2.0, 3.0] {
            track.push(t, here, Vec3::ONE);
        }
        track.push(4.0, there, Vec3::ONE);
        let times: Vec<f64> = track.keys.iter().map(|k| k.t).collect();
        assert_eq!(times, [0.0, 3.0, 4.0], "it stands until 3 s and moves in the last second");
    }
}
