//! The world the robot acts on: tables, obstacles and pieces in a rapier3d physics
//! world. A held piece follows the tool; a released piece falls and settles; at the
//! end the world runs on to show whether the structure stands.

pub mod names;
pub mod physics;

use rapier3d_f64::prelude::RigidBodyHandle;

use crate::action::ActionError;
use crate::geometry::{Form, Pose, Position, Transform, Vec3};
use crate::robot::EffectorKind;
use crate::task::TaskFile;
use physics::Physics;

/// The floor's name as fixtures and messages give it.
pub const FLOOR: &str = "floor";

/// Whether two boxes share more than a touching face (1 mm).
pub fn boxes_overlap(a: &Transform, a_half: Vec3, b: &Transform, b_half: Vec3) -> bool {
    use rapier3d_f64::parry::query::intersection_test;
    use rapier3d_f64::parry::shape::Cuboid;
    let shrunk = |half: Vec3| Cuboid::new((half - Vec3::splat(0.001)).max(Vec3::splat(1e-4)));
    intersection_test(a, &shrunk(a_half), b, &shrunk(b_half)).is_ok_and(|r| r.intersecting)
}

/// The world-frame bounds (lowest and highest corner) of a box.
pub fn box_bounds(pose: &Transform, half: Vec3) -> (Vec3, Vec3) {
    let mut low = Vec3::splat(f64::INFINITY);
    let mut high = Vec3::splat(f64::NEG_INFINITY);
    for corner in 0..8 {
        let sign = |bit: usize| if corner & bit == 0 { -1.0 } else { 1.0 };
        let point = *pose * Vec3::new(sign(1) * half.x, sign(2) * half.y, sign(4) * half.z);
        low = low.min(point);
        high = high.max(point);
    }
    (low, high)
}

/// How far a piece set down may press into what holds it up and still rest on it,
/// metres: more than the safety policy's skin lets anything sink.
const SINK_ALLOWANCE_M: f64 = 0.005;

/// A piece let go: its name, how far it moved while the world settled, and how far its
/// underside was above what holds it up, metres.
#[derive(Clone, Debug, PartialEq)]
pub struct Released {
    pub object: String,
    pub settled_m: f64,
    pub gap_m: f64,
}

/// The highest top among `boxes` (name, bounds) under the rectangle of half extents
/// `half` around `(x, y)` and below `below_z`: its height and name (the floor at 0 when
/// none is).
fn surface_below_of<'a>(
    boxes: impl Iterator<Item = (&'a str, (Vec3, Vec3))>,
    x: f64,
    y: f64,
    half: [f64; 2],
    below_z: f64,
) -> (f64, String) {
    let mut best = (0.0, FLOOR.to_owned());
    for (name, (low, high)) in boxes {
        let overlaps = low.x < x + half[0] && high.x > x - half[0] && low.y < y + half[1] && high.y > y - half[1];
        if overlaps && high.z < below_z && high.z > best.0 {
            best = (high.z, name.to_owned());
        }
    }
    best
}

/// Thickness of the floor slab under z = 0, metres.
const FLOOR_THICKNESS_M: f64 = 0.1;
/// Longest a release may take to settle, simulated seconds.
const MAX_SETTLE_S: f64 = 3.0;

/// A piece of material in the world.
#[derive(Clone, Debug)]
pub struct Piece {
    pub name: String,
    pub kind: String,
    /// Pose of the piece's centre, as of the last physics step or tool motion.
    pub pose: Pose,
    pub size: [f64; 3],
    pub mass_kg: f64,
    pub held_by: EffectorKind,
    /// The grasp point in the piece's frame, where the material sets one.
    grasp_offset: Option<Vec3>,
    body: RigidBodyHandle,
}

impl Piece {
    pub fn half_extents(&self) -> Vec3 {
        Vec3::new(self.size[0] / 2.0, self.size[1] / 2.0, self.size[2] / 2.0)
    }

    pub fn volume_m3(&self) -> f64 {
        self.size.iter().product()
    }

    /// Where the effector takes hold: the centre for a gripper, the top face's centre
    /// for a suction cup.
    pub fn grasp_offset(&self) -> Vec3 {
        match (self.grasp_offset, self.held_by) {
            (Some(offset), _) => offset,
            (None, EffectorKind::Gripper) => Vec3::ZERO,
            (None, EffectorKind::Suction) => Vec3::new(0.0, 0.0, self.size[2] / 2.0),
        }
    }
}

/// A fixed box: a table under an area, or an obstacle.
#[derive(Clone, Debug)]
pub struct Fixture {
    pub name: String,
    pub kind: FixtureKind,
    pub pose: Transform,
    pub half_extents: Vec3,
}

/// What a fixture is, for who draws it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FixtureKind {
    Floor,
    Table,
    Obstacle,
}

/// A named area.
#[derive(Clone, Debug)]
pub struct AreaState {
    pub name: String,
    pub center: Position,
}

/// The held piece and where it sits in the tool's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Held {
    pub index: usize,
    pub in_tool: Transform,
}

/// Every piece, area and fixture, and the physics that moves them.
pub struct World {
    pub pieces: Vec<Piece>,
    pub areas: Vec<AreaState>,
    pub fixtures: Vec<Fixture>,
    /// The box the tool must stay in, if the task sets one.
    pub workspace: Option<crate::task::Workspace>,
    held: Option<Held>,
    physics: Physics,
}

impl World {
    /// The world as a task file lays it out, settled.
    pub fn from_task(task: &TaskFile) -> Self {
        let mut physics = Physics::new();
        let mut fixtures = vec![Fixture {
            name: FLOOR.into(),
            kind: FixtureKind::Floor,
            pose: Transform::from_translation(Vec3::new(0.0, 0.0, -FLOOR_THICKNESS_M / 2.0)),
            half_extents: Vec3::new(50.0, 50.0, FLOOR_THICKNESS_M / 2.0),
        }];
        for area in task.areas.iter().filter(|a| a.table) {
            let [x, y, top] = area.center;
            fixtures.push(Fixture {
                name: format!("{} table", area.name),
                kind: FixtureKind::Table,
                pose: Transform::from_translation(Vec3::new(x, y, top / 2.0)),
                half_extents: Vec3::new(area.size[0] / 2.0, area.size[1] / 2.0, top / 2.0),
            });
        }
        for obstacle in &task.obstacles {
            let [x, y, z] = obstacle.center;
            fixtures.push(Fixture {
                name: obstacle.name.clone(),
                kind: FixtureKind::Obstacle,
                pose: Transform::from_translation(Vec3::new(x, y, z)),
                half_extents: Vec3::new(obstacle.size[0] / 2.0, obstacle.size[1] / 2.0, obstacle.size[2] / 2.0),
            });
        }
        for fixture in &fixtures {
            physics.add_fixed_box(&fixture.pose, fixture.half_extents);
        }
        let pieces = task
            .objects
            .iter()
            .filter_map(|object| {
                let material = task.material_of(object)?;
                let pose = Pose::from_array(object.pose);
                let half = Vec3::new(material.size[0] / 2.0, material.size[1] / 2.0, material.size[2] / 2.0);
                let body = physics.add_piece(&pose.transform(), half, material.mass_kg);
                Some(Piece {
                    name: object.name.clone(),
                    kind: object.kind.clone(),
                    pose,
                    size: material.size,
                    mass_kg: material.mass_kg,
                    held_by: material.held_by,
                    grasp_offset: material.grasp_offset.map(Vec3::from),
                    body,
                })
            })
            .collect();
        let areas = task
            .areas
            .iter()
            .map(|area| AreaState {
                name: area.name.clone(),
                center: Position::new(area.center[0], area.center[1], area.center[2]),
            })
            .collect();
        let mut world = Self { pieces, areas, fixtures, workspace: task.workspace, held: None, physics };
        world.settle();
        world
    }

    /// The index of the piece a program's name refers to.
    pub fn piece_index(&self, name: &str) -> Result<usize, ActionError> {
        names::resolve(name, self.pieces.iter().map(|p| p.name.as_str()), "object")
    }

    /// The area a program's name refers to.
    pub fn area(&self, name: &str) -> Result<&AreaState, ActionError> {
        let index = names::resolve(name, self.areas.iter().map(|a| a.name.as_str()), "area")?;
        Ok(&self.areas[index])
    }

    /// The index of the held piece, if any.
    pub fn held_index(&self) -> Option<usize> {
        self.held.map(|held| held.index)
    }

    pub fn held(&self) -> Option<&Piece> {
        self.held_index().map(|index| &self.pieces[index])
    }

    /// The grasp pose of piece `index` where it lies now, to the micrometre and
    /// microradian (what a perception system could report; it hides solver noise).
    pub fn grasp_pose(&self, index: usize) -> Pose {
        let pose = self.grasp_pose_at(index, &self.pieces[index].pose);
        Pose::from_array(pose.as_array().map(|v| (v * 1e6).round() / 1e6))
    }

    /// The grasp pose piece `index` would have with its centre at `pose`.
    pub fn grasp_pose_at(&self, index: usize, pose: &Pose) -> Pose {
        let transform = pose.transform();
        let point = transform.translation + transform.rotation * self.pieces[index].grasp_offset();
        Pose { x: point.x, y: point.y, z: point.z, ..*pose }
    }

    /// The tool takes hold of piece `index`, keeping it where it is relative to the tool.
    pub fn attach(&mut self, index: usize, tool: &Transform) {
        let in_tool = tool.inv_mul(&self.pieces[index].pose.transform());
        self.physics.hold(self.pieces[index].body);
        self.held = Some(Held { index, in_tool });
    }

    /// What the tool holds now, and how.
    pub fn held_state(&self) -> Option<Held> {
        self.held
    }

    /// Where the held piece would be with the tool at `tool`.
    pub fn held_pose_at(&self, tool: &Transform) -> Option<(usize, Transform)> {
        self.held.map(|held| (held.index, *tool * held.in_tool))
    }

    /// Moves the held piece with the tool.
    pub fn carry(&mut self, tool: &Transform) {
        if let Some((index, pose)) = self.held_pose_at(tool) {
            self.physics.place_held(self.pieces[index].body, &pose);
            self.pieces[index].pose = Pose::from_transform(&pose);
        }
    }

    /// Puts the robot's bodies (each a pose and a form) where it stands now, for the
    /// physics that runs next: a piece let go lands on the robot, not through it. The
    /// bodies overlapping the held piece, which hold it, are left out.
    pub fn place_robot(&mut self, bodies: &[(Transform, Form)]) {
        let held = self.held.map(|held| self.pieces[held.index].body);
        self.physics.place_robot(bodies, held);
    }

    /// The tool lets go: the piece falls and the world settles. Returns its name and
    /// how far it moved while settling, metres (a supported piece barely moves).
    pub fn release(&mut self) -> Option<Released> {
        let held = self.held?;
        let gap_m = self.gap_under(held.index);
        self.held = None;
        let before = self.pieces[held.index].pose.position();
        self.physics.release(self.pieces[held.index].body);
        self.settle();
        let piece = &self.pieces[held.index];
        Some(Released { object: piece.name.clone(), settled_m: piece.pose.position().distance(&before), gap_m })
    }

    /// How far the underside of piece `index` is above the highest floor, fixture or
    /// other piece under it (the robot is no support), metres; 0 where it sinks into one.
    /// What counts as under it tops out [`SINK_ALLOWANCE_M`] above its underside.
    fn gap_under(&self, index: usize) -> f64 {
        let piece = &self.pieces[index];
        let (low, high) = box_bounds(&piece.pose.transform(), piece.half_extents());
        let centre = (low + high) / 2.0;
        let half = [(high.x - low.x) / 2.0, (high.y - low.y) / 2.0];
        let others = self.solid_boxes_but(index);
        let (top, _) = surface_below_of(others, centre.x, centre.y, half, low.z + SINK_ALLOWANCE_M);
        (low.z - top).max(0.0)
    }

    /// Another piece (not the held one) that overlaps piece `index` put at `pose` by more
    /// than a millimetre.
    pub fn occupant_of(&self, index: usize, pose: &Pose) -> Option<&str> {
        let (at, half) = (pose.transform(), self.pieces[index].half_extents());
        self.pieces
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != index && Some(*i) != self.held_index())
            .find(|(_, other)| boxes_overlap(&at, half, &other.pose.transform(), other.half_extents()))
            .map(|(_, other)| other.name.as_str())
    }

    /// Someone else (the person of a collaborative task) sets piece `index` down at
    /// `pose`; the world settles.
    pub fn set_down(&mut self, index: usize, pose: &Pose) {
        let body = self.pieces[index].body;
        self.physics.hold(body);
        self.physics.place_held(body, &pose.transform());
        self.physics.release(body);
        self.settle();
    }

    /// Every fixture and every piece but the held one, with its world-frame bounds
    /// (lowest and highest corner).
    pub fn solid_boxes(&self) -> impl Iterator<Item = (&str, (Vec3, Vec3))> {
        self.solid_boxes_but(usize::MAX)
    }

    /// [`solid_boxes`](Self::solid_boxes) without piece `except` either.
    fn solid_boxes_but(&self, except: usize) -> impl Iterator<Item = (&str, (Vec3, Vec3))> {
        let held = self.held_index();
        let fixtures = self.fixtures.iter().map(|f| (f.name.as_str(), box_bounds(&f.pose, f.half_extents)));
        let pieces = self
            .pieces
            .iter()
            .enumerate()
            .filter(move |(i, _)| Some(*i) != held && *i != except)
            .map(|(_, p)| (p.name.as_str(), box_bounds(&p.pose.transform(), p.half_extents())));
        fixtures.chain(pieces)
    }

    /// The highest surface under the rectangle of half extents `half` around `(x, y)`:
    /// its height and what it is (the floor at 0 when nothing stands there).
    pub fn surface_below(&self, x: f64, y: f64, half: [f64; 2], below_z: f64) -> (f64, String) {
        surface_below_of(self.solid_boxes(), x, y, half, below_z)
    }

    /// Runs physics until everything rests; updates the pieces' poses.
    fn settle(&mut self) {
        self.physics.settle(MAX_SETTLE_S);
        self.sync_poses();
    }

    /// Runs physics on for `seconds` (the stability test at the end of a run).
    /// Physics steps taken since the world was made.
    pub fn physics_steps(&self) -> u64 {
        self.physics.steps_taken()
    }

    pub fn run_on(&mut self, seconds: f64) {
        self.physics.run_for(seconds);
        self.sync_poses();
    }

    fn sync_poses(&mut self) {
        for piece in &mut self.pieces {
            if let Some(pose) = self.physics.pose_of(piece.body) {
                piece.pose = Pose::from_transform(&pose);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A table at 0.42 m and bricks at the given centres.
    fn world_with_bricks(centres: &[[f64; 3]]) -> World {
        let mut text = String::from(
            r#"id = "t"
title = "t"
robot = "r.toml"
reference_program = "p.py"
description = "d"
chain_of_action = []
targets = []
conditions = []

[[areas]]
name = "table"
center = [0.0, 0.0, 0.42]
size = [1.0, 1.0]

[[materials]]
kind = "brick"
size = [0.2, 0.2, 0.2]
mass_kg = 12.0
held_by = "gripper"
"#,
        );
        for (i, [x, y, z]) in centres.iter().enumerate() {
            text.push_str(&format!(
                "\n[[objects]]\nname = \"brick_{i}\"\nkind = \"brick\"\npose = [{x}, {y}, {z}, 0.0, 0.0, 0.0]\n"
            ));
        }
        let task: TaskFile = toml::from_str(&text).expect("the test task parses");
        World::from_task(&task)
    }

    #[test]
    fn a_column_of_three_bricks_settles_without_sagging() {
        let mut world = world_with_bricks(&[[0.0, 0.0, 0.52], [0.0, 0.0, 0.72], [0.0, 0.0, 0.92]]);
        world.run_on(2.0);
        for (piece, z) in world.pieces.iter().zip([0.52, 0.72, 0.92]) {
            let sag_mm = (z - piece.pose.z) * 1000.0;
            assert!(sag_mm.abs() < 0.1, "{} sags {sag_mm} mm", piece.name);
        }
    }

    #[test]
    fn a_brick_let_go_above_the_table_falls_and_rests_on_it() {
        let world = world_with_bricks(&[[0.1, 0.0, 0.57]]);
        let piece = &world.pieces[0];
        assert!((piece.pose.z - 0.52).abs() < 0.001, "{:?}", piece.pose);
        assert!((piece.pose.x - 0.1).abs() < 0.001);
    }

    #[test]
    fn a_brick_mostly_over_the_edge_tips_off_the_table() {
        // The table ends at x = 0.5; the brick's centre is 5 cm beyond it.
        let world = world_with_bricks(&[[0.55, 0.0, 0.52]]);
        assert!(world.pieces[0].pose.z < 0.3, "{:?}", world.pieces[0].pose);
    }
}
