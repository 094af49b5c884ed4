//! Collision geometry: the arm as capsules, the gripper as boxes, the held piece, and
//! the scene (floor, tables, obstacles, pieces) as boxes; parry3d tests every pair whose
//! bounding boxes meet.

use std::fmt;

use rapier3d_f64::parry::bounding_volume::{Aabb, BoundingVolume};
use rapier3d_f64::parry::query::{distance, intersection_test};
use rapier3d_f64::parry::shape::{Capsule, Cuboid, Shape};

use super::distance;
use crate::geometry::{Transform, Vec3};
use crate::robot::{Configuration, EffectorKind, Robot};
use crate::sim::{FLOOR, World};

/// Robot shapes are shrunk by this much, metres, so that resting contact (a brick set
/// down on another, jaws closed on a piece) is not a collision; an overlap deeper than
/// this is.
pub const SKIN_M: f64 = 0.002;

/// How far the gripper's jaws reach past the tool centre point, metres.
const JAW_TIP_BEYOND_TCP_M: f64 = 0.02;
/// Thickness of the gripper's palm, metres.
const PALM_THICKNESS_M: f64 = 0.04;

/// The arm's turning column, standing on the floor or on the base's deck.
const ARM_COLUMN: &str = "robot base";
/// A mobile manipulator's wheeled platform.
pub const BASE: &str = "mobile base";

/// A body's name, as messages show it, borrowed from the robot's fixed words or from
/// the world: the held piece's is [`HELD_PREFIX`] and the piece's own name, put together
/// only when shown (a sweep makes a body for it at every check).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BodyName<'a> {
    Plain(&'a str),
    Held(&'a str),
}

impl<'a> BodyName<'a> {
    /// The name without the held prefix: a robot part's, or the held piece's own (the
    /// replay's id of the body).
    pub fn own(&self) -> &'a str {
        match *self {
            BodyName::Plain(name) | BodyName::Held(name) => name,
        }
    }
}

impl fmt::Display for BodyName<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BodyName::Plain(name) => f.write_str(name),
            BodyName::Held(piece) => write!(f, "{HELD_PREFIX}{piece}"),
        }
    }
}

/// One solid body with a name for messages. Robot bodies are made at every checked
/// configuration of a sweep, so a body owns no heap memory.
pub struct Body<'a> {
    pub name: BodyName<'a>,
    pub pose: Transform,
    /// Where the body sits in the robot's chain (see [`Outline::link`]); 0 in the scene.
    pub link: u8,
    solid: Solid,
    aabb: Aabb,
    /// The floor, in the scene; a part standing on it (the arm's column, the wheeled
    /// base), in the robot. Such a part and the floor are never tested.
    grounded: bool,
}

/// A body's parry shape, held by value.
enum Solid {
    Capsule(Capsule),
    Cuboid(Cuboid),
}

impl Solid {
    fn shape(&self) -> &dyn Shape {
        match self {
            Solid::Capsule(capsule) => capsule,
            Solid::Cuboid(cuboid) => cuboid,
        }
    }
}

pub use crate::geometry::Form;

/// A robot body as data: its name, its pose and its form. What the replay and the glTF
/// export draw; a [`Body`] made from it adds what the collision tests need (parry's
/// shape and the bounding box).
#[derive(Clone, Debug)]
pub struct Outline<'a> {
    pub name: BodyName<'a>,
    pub pose: Transform,
    pub form: Form,
    /// The body's place in the robot's kinematic chain, counted from the ground: the
    /// wheeled base or the airframe, then the arm's column, upper arm, forearm and
    /// wrist, then the effector, then the held piece, each present link one more than
    /// the one it hangs from. Bodies one link apart are joined, so never tested
    /// against each other (see self_collision.rs).
    pub link: u8,
}

impl<'a> Outline<'a> {
    fn cuboid(name: BodyName<'a>, pose: Transform, half: Vec3, link: u8) -> Self {
        Self { name, pose, form: Form::Cuboid { half }, link }
    }

    fn capsule(name: &'static str, a: Vec3, b: Vec3, radius: f64, link: u8) -> Self {
        Self { name: BodyName::Plain(name), pose: Transform::IDENTITY, form: Form::Capsule { a, b, radius }, link }
    }
}

impl<'a> From<Outline<'a>> for Body<'a> {
    fn from(outline: Outline<'a>) -> Self {
        let solid = match outline.form {
            Form::Capsule { a, b, radius } => Solid::Capsule(Capsule::new(a, b, radius)),
            Form::Cuboid { half } => Solid::Cuboid(Cuboid::new(half)),
        };
        let grounded = matches!(outline.name, BodyName::Plain(ARM_COLUMN | BASE));
        Body { link: outline.link, ..Body::new(outline.name, outline.pose, solid, grounded) }
    }
}

impl<'a> Body<'a> {
    fn new(name: BodyName<'a>, pose: Transform, solid: Solid, grounded: bool) -> Self {
        let aabb = match &solid {
            // An arm link's capsule lies in the world frame (its pose is the identity):
            // no transform to apply.
            Solid::Capsule(capsule) if pose == Transform::IDENTITY => capsule.local_aabb(),
            _ => solid.shape().compute_aabb(&pose),
        };
        Self { name, pose, link: 0, solid, aabb, grounded }
    }

    /// A box of the scene (the floor if so named).
    fn cuboid(name: &'a str, pose: Transform, half_extents: Vec3) -> Self {
        Self::new(BodyName::Plain(name), pose, Solid::Cuboid(Cuboid::new(half_extents)), name == FLOOR)
    }

    fn shape(&self) -> &dyn Shape {
        self.solid.shape()
    }

    pub(super) fn touches(&self, other: &Body) -> bool {
        self.aabb.intersects(&other.aabb)
            && intersection_test(&self.pose, self.shape(), &other.pose, other.shape())
                .is_ok_and(|result| result.intersecting)
    }
}

/// The fixed scene alone: the floor, the tables and the obstacles.
pub fn fixtures(world: &World) -> Vec<Body<'_>> {
    world.fixtures.iter().map(|f| Body::cuboid(&f.name, f.pose, f.half_extents)).collect()
}

/// The fixed scene and every piece but the held one.
pub fn scene(world: &World) -> Vec<Body<'_>> {
    let held = world.held_index();
    let fixtures = world.fixtures.iter().map(|f| Body::cuboid(&f.name, f.pose, f.half_extents));
    let pieces = world
        .pieces
        .iter()
        .enumerate()
        .filter(|(i, _)| Some(*i) != held)
        .map(|(_, p)| Body::cuboid(&p.name, p.pose.transform(), p.half_extents()));
    fixtures.chain(pieces).collect()
}

/// A piece the tool carries: its name, its size and where it sits in the tool's frame.
#[derive(Clone, Copy, Debug)]
pub struct Carried<'a> {
    pub name: &'a str,
    pub size: [f64; 3],
    pub in_tool: Transform,
}

/// The robot's bodies in `config`, with the held piece where the tool carries it.
pub fn robot_bodies<'w>(robot: &Robot, config: &Configuration, world: &'w World) -> Vec<Body<'w>> {
    let mut bodies = Vec::with_capacity(12);
    place_robot_bodies(robot, config, world, &mut bodies);
    bodies
}

/// [`robot_bodies`] into `bodies` (emptied first, so that a sweep allocates them once),
/// returning the tool centre point's transform they were placed by: the sweep checks
/// the workspace with it, and the arm's kinematics runs once.
pub fn place_robot_bodies<'w>(
    robot: &Robot,
    config: &Configuration,
    world: &'w World,
    bodies: &mut Vec<Body<'w>>,
) -> Transform {
    bodies.clear();
    let carried = world.held_state().map(|held| {
        let piece = &world.pieces[held.index];
        Carried { name: &piece.name, size: piece.size, in_tool: held.in_tool }
    });
    place_robot(robot, config, carried, robot.gripper_closed, &mut |outline| bodies.push(Body::from(outline)))
}

/// The robot's bodies in `config` carrying `carried` (last) with the gripper closed or
/// not, as data: as at any moment of the run, for the replay.
pub fn robot_outlines<'a>(
    robot: &Robot,
    config: &Configuration,
    carried: Option<Carried<'a>>,
    gripper_closed: bool,
) -> Vec<Outline<'a>> {
    let mut outlines = Vec::with_capacity(12);
    place_robot(robot, config, carried, gripper_closed, &mut |outline| outlines.push(outline));
    outlines
}

/// Places the robot's bodies in `config` carrying `carried` (last), handing each to
/// `emit` in order; returns the tool centre point's transform.
fn place_robot<'a>(
    robot: &Robot,
    config: &Configuration,
    carried: Option<Carried<'a>>,
    gripper_closed: bool,
    emit: &mut impl FnMut(Outline<'a>),
) -> Transform {
    let shrink = |r: f64| (r - SKIN_M).max(0.001);
    let shrunk = |half: Vec3| (half - Vec3::splat(SKIN_M)).max(Vec3::splat(0.001));
    let base = config.base;
    // The next link of the chain, from the ground up.
    let mut link = 0;
    if let Some(platform) = &robot.description.base {
        let [x, y] = platform.footprint_m;
        let deck = platform.height_m;
        emit(Outline::cuboid(
            BodyName::Plain(BASE),
            Transform::from_translation(Vec3::new(base.x, base.y, base.z - deck / 2.0)),
            shrunk(Vec3::new(x / 2.0, y / 2.0, deck / 2.0)),
            link,
        ));
        link += 1;
    }
    if let Some(flight) = &robot.description.flight {
        let [x, y, z] = flight.body_size_m;
        emit(Outline::cuboid(
            BodyName::Plain("airframe"),
            Transform::from_translation(base),
            shrunk(Vec3::new(x, y, z) / 2.0),
            link,
        ));
        link += 1;
    }
    let tool = match (robot.frames(config), &robot.description.arm) {
        (Some(frames), Some(arm)) => {
            let links = &arm.links;
            let [_, shoulder, elbow, ..] = frames.joint_origins;
            for outline in [
                Outline::capsule(
                    ARM_COLUMN,
                    base + Vec3::new(0.0, 0.0, links.base_radius_m + 0.05),
                    Vec3::new(base.x, base.y, shoulder.z),
                    shrink(links.base_radius_m),
                    link,
                ),
                Outline::capsule("upper arm", shoulder, elbow, shrink(links.upper_arm_radius_m), link + 1),
                Outline::capsule("forearm", elbow, frames.forearm_start, shrink(links.forearm_radius_m), link + 2),
                Outline::capsule(
                    "forearm",
                    frames.forearm_start,
                    frames.wrist_centre,
                    shrink(links.forearm_radius_m),
                    link + 2,
                ),
                Outline::capsule(
                    "wrist",
                    frames.wrist_centre,
                    frames.flange.translation,
                    shrink(links.wrist_radius_m),
                    link + 3,
                ),
            ] {
                emit(outline);
            }
            link += 4;
            robot.tool_at(&frames)
        }
        _ => robot.tool_transform_at(config),
    };
    place_tool(robot, &tool, half_gap(robot, carried.as_ref(), gripper_closed), link, emit);
    if let Some(piece) = carried {
        let half = Vec3::from(piece.size) / 2.0 - Vec3::splat(SKIN_M);
        emit(Outline::cuboid(BodyName::Held(piece.name), tool * piece.in_tool, half, link + 1));
    }
    tool
}

/// The effector's bodies.
const GRIPPER_JAW: &str = "gripper jaw";
const GRIPPER: &str = "gripper";
const SUCTION_CUP: &str = "suction cup";

/// Whether a robot body of this name is part of the effector.
pub fn is_tool_part(name: &str) -> bool {
    matches!(name, GRIPPER_JAW | GRIPPER | SUCTION_CUP)
}

/// The name of the held piece's body: this, then the piece's name.
pub const HELD_PREFIX: &str = "held ";

/// The effector's boxes in the tool frame (Z out of the tool, origin at the tool centre),
/// each handed to `emit`: the jaws closed on `held`, or on nothing, or open.
fn place_tool<'a>(robot: &Robot, tool: &Transform, half_gap: f64, link: u8, emit: &mut impl FnMut(Outline<'a>)) {
    let spec = &robot.description.tool;
    let at = |offset: Vec3| *tool * Transform::from_translation(offset);
    let shrunk = |half: Vec3| (half - Vec3::splat(SKIN_M)).max(Vec3::splat(0.001));
    match spec.kind {
        EffectorKind::Gripper => {
            let finger_half = Vec3::new(0.04, spec.finger_thickness_m / 2.0, spec.finger_length_m / 2.0);
            let finger_z = JAW_TIP_BEYOND_TCP_M - spec.finger_length_m / 2.0;
            let finger_y = half_gap + spec.finger_thickness_m / 2.0;
            let palm_z = JAW_TIP_BEYOND_TCP_M - spec.finger_length_m - PALM_THICKNESS_M / 2.0;
            let palm_half = Vec3::new(0.06, half_gap + spec.finger_thickness_m, PALM_THICKNESS_M / 2.0);
            let column_top = palm_z - PALM_THICKNESS_M / 2.0;
            let column_half = Vec3::new(0.06, 0.06, ((spec.length_m + column_top) / 2.0).max(0.001));
            let (jaw, gripper) = (BodyName::Plain(GRIPPER_JAW), BodyName::Plain(GRIPPER));
            for outline in [
                Outline::cuboid(jaw, at(Vec3::new(0.0, finger_y, finger_z)), shrunk(finger_half), link),
                Outline::cuboid(jaw, at(Vec3::new(0.0, -finger_y, finger_z)), shrunk(finger_half), link),
                Outline::cuboid(gripper, at(Vec3::new(0.0, 0.0, palm_z)), shrunk(palm_half), link),
                Outline::cuboid(
                    gripper,
                    at(Vec3::new(0.0, 0.0, (column_top - spec.length_m) / 2.0)),
                    shrunk(column_half),
                    link,
                ),
            ] {
                emit(outline);
            }
        }
        EffectorKind::Suction => {
            let cup_half = Vec3::new(0.05, 0.05, spec.length_m / 2.0);
            let at_cup = at(Vec3::new(0.0, 0.0, -spec.length_m / 2.0));
            emit(Outline::cuboid(BodyName::Plain(SUCTION_CUP), at_cup, shrunk(cup_half), link));
        }
    }
}

/// How far each of the gripper's jaws stands from the tool's axis, metres: on the
/// held piece's sides, nearly shut on nothing, or open.
fn half_gap(robot: &Robot, held: Option<&Carried>, gripper_closed: bool) -> f64 {
    match held {
        Some(piece) => piece.size[1] / 2.0,
        None if gripper_closed => 0.01,
        None => robot.description.tool.opening_width_m / 2.0,
    }
}

/// Where the jaws of a gripper that opens now start and end (their distance from the
/// tool's axis, metres); none for a suction cup or a gripper already open.
pub fn jaw_travel(robot: &Robot, world: &World) -> Option<(f64, f64)> {
    if robot.description.tool.kind != EffectorKind::Gripper || !robot.gripper_closed {
        return None;
    }
    let held = world.held_state().map(|held| {
        let piece = &world.pieces[held.index];
        Carried { name: &piece.name, size: piece.size, in_tool: held.in_tool }
    });
    Some((half_gap(robot, held.as_ref(), true), half_gap(robot, None, false)))
}

/// The effector's bodies with the tool at `tool` and the jaws `half_gap` from its axis.
pub fn tool_bodies<'w>(robot: &Robot, tool: &Transform, half_gap: f64) -> Vec<Body<'w>> {
    let mut bodies = Vec::with_capacity(4);
    place_tool(robot, tool, half_gap, 0, &mut |outline| bodies.push(Body::from(outline)));
    bodies
}

/// The bounding box (lowest and highest corner) of every body but the one named `except`.
pub fn bounding_boxes(bodies: &[Body], except: &str) -> Vec<(Vec3, Vec3)> {
    bodies.iter().filter(|b| b.name != BodyName::Plain(except)).map(|body| (body.aabb.mins, body.aabb.maxs)).collect()
}

/// The first robot body that reaches into the box at `center` with half extents `half`.
pub fn inside_box(robot_bodies: &[Body], center: Vec3, half: Vec3) -> Option<String> {
    let zone = Body::cuboid("zone", Transform::from_translation(center), half);
    robot_bodies.iter().find(|part| part.touches(&zone)).map(|part| part.name.to_string())
}

/// Whether a robot part and a scene body are never tested: the robot's column and its
/// wheeled base stand on the floor.
fn exempt(part: &Body, body: &Body) -> bool {
    part.grounded && body.grounded
}

/// Two bodies that touch: a robot part (its place in the robot's bodies, and its name)
/// and a scene body, or another of the robot's own (its place among them too).
#[derive(Clone, Debug, PartialEq)]
pub struct Contact {
    pub part_index: usize,
    pub part: String,
    pub obstacle: String,
    /// The place of the other body among the robot's, when the robot hit itself.
    pub own_part_index: Option<usize>,
}

/// The first pair of robot and scene bodies that overlap.
pub fn first_contact(robot_bodies: &[Body], scene: &[Body]) -> Option<Contact> {
    let (part_index, j) = first_touching(robot_bodies, scene, |i, j| !exempt(&robot_bodies[i], &scene[j]))?;
    Some(Contact {
        part_index,
        part: robot_bodies[part_index].name.to_string(),
        obstacle: scene[j].name.to_string(),
        own_part_index: None,
    })
}

/// The first pair (i of `a`, j of `b`) that `tested` keeps and that overlaps.
pub fn first_touching(a: &[Body], b: &[Body], tested: impl Fn(usize, usize) -> bool) -> Option<(usize, usize)> {
    for (i, first) in a.iter().enumerate() {
        for (j, second) in b.iter().enumerate() {
            if tested(i, j) && first.touches(second) {
                return Some((i, j));
            }
        }
    }
    None
}

/// Measures how far apart two sets of bodies are (the robot and the scene, or the
/// robot and itself); a sweep keeps one for all its samples, so that its working list
/// is allocated once and the nearest pair of one sample is tried first at the next.
#[derive(Default)]
pub struct Clearance {
    /// Pairs (the squared distance of their boxes, a body of the first set, one of the
    /// second) still to measure.
    candidates: Vec<(f64, usize, usize)>,
    /// The pair found nearest by the last measurement.
    last_nearest: Option<(usize, usize)>,
}

impl Clearance {
    /// How far the robot's bodies are from the scene, at least, metres: 0 where two
    /// touch. See [`measure_pairs`](Self::measure_pairs).
    pub fn measure(&mut self, robot_bodies: &[Body], scene: &[Body]) -> f64 {
        self.measure_pairs(robot_bodies, scene, |i, j| !exempt(&robot_bodies[i], &scene[j]))
    }

    /// How far apart the pairs of bodies (i of `a`, j of `b`) that `tested` keeps are,
    /// at least, metres: 0 where two touch. The pair nearest at the last sample is
    /// measured exactly first (microseconds): between two samples the robot moves
    /// little, so it is still the nearest or close to it. Then every pair's boxes are
    /// measured (nanoseconds each), and, nearest boxes first, only the pairs whose
    /// boxes are nearer than the nearest bodies found so far are measured exactly: no
    /// other pair can be nearer (a body lies inside its box), so this is the minimum
    /// over every pair, for a handful of exact measurements.
    pub fn measure_pairs(&mut self, a: &[Body], b: &[Body], tested: impl Fn(usize, usize) -> bool) -> f64 {
        let exact = |i: usize, j: usize| {
            let (first, second) = (&a[i], &b[j]);
            exact_distance(first, second, box_distance_squared(&first.aabb, &second.aabb).sqrt())
        };
        let last = self.last_nearest.filter(|&(i, j)| i < a.len() && j < b.len() && tested(i, j));
        let mut nearest = last.map_or(f64::INFINITY, |(i, j)| exact(i, j));
        let mut nearest_pair = last;
        self.candidates.clear();
        let within = nearest * nearest;
        for (i, first) in a.iter().enumerate() {
            for (j, second) in b.iter().enumerate() {
                let squared = box_distance_squared(&first.aabb, &second.aabb);
                if squared < within && last != Some((i, j)) && tested(i, j) {
                    self.candidates.push((squared, i, j));
                }
            }
        }
        self.candidates.sort_unstable_by(|x, y| x.0.total_cmp(&y.0));
        for &(squared, i, j) in &self.candidates {
            if nearest == 0.0 || squared >= nearest * nearest {
                break;
            }
            let measured = exact(i, j);
            if measured < nearest {
                nearest = measured;
                nearest_pair = Some((i, j));
            }
        }
        self.last_nearest = nearest_pair;
        nearest
    }
}

/// The distance between two bodies (0 where they overlap): an arm link against a box or
/// another link in closed form (distance.rs), two boxes by parry (their boxes' distance if parry cannot
/// measure the pair).
fn exact_distance(part: &Body, body: &Body, between_boxes: f64) -> f64 {
    let capsule_to_box = |capsule: &Capsule, at: &Transform, cuboid: &Cuboid, box_pose: &Transform| {
        let [a, b] = [capsule.segment.a, capsule.segment.b].map(|p| box_pose.inverse_transform_point(*at * p));
        (distance::segment_to_box(a, b, cuboid.half_extents) - capsule.radius).max(0.0)
    };
    match (&part.solid, &body.solid) {
        (Solid::Capsule(capsule), Solid::Cuboid(cuboid)) => {
            return capsule_to_box(capsule, &part.pose, cuboid, &body.pose);
        }
        (Solid::Cuboid(cuboid), Solid::Capsule(capsule)) => {
            return capsule_to_box(capsule, &body.pose, cuboid, &part.pose);
        }
        (Solid::Capsule(first), Solid::Capsule(second)) => {
            let [a, b] = [first.segment.a, first.segment.b].map(|p| part.pose * p);
            let [c, d] = [second.segment.a, second.segment.b].map(|p| body.pose * p);
            return (distance::segment_to_segment(a, b, c, d) - first.radius - second.radius).max(0.0);
        }
        (Solid::Cuboid(_), Solid::Cuboid(_)) => {}
    }
    distance(&part.pose, part.shape(), &body.pose, body.shape())
        .map_or(between_boxes, |measured| measured.distance)
        .max(0.0)
}

/// The squared distance between two axis-aligned boxes (0 where they overlap): squared,
/// so that the many pairs a measurement rules out cost no square root.
fn box_distance_squared(a: &Aabb, b: &Aabb) -> f64 {
    (a.mins - b.maxs).max(b.mins - a.maxs).max(Vec3::ZERO).length_squared()
}
