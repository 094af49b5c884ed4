//! The world the robot acts on. This first version is kinematic: pieces stay where
//! they are put and a held piece follows the tool. Physics comes behind the same
//! interface.

pub mod names;

use crate::action::ActionError;
use crate::geometry::{Pose, Position};
use crate::task::TaskFile;

/// A piece of material in the world.
#[derive(Clone, Debug)]
pub struct Piece {
    pub name: String,
    pub kind: String,
    pub pose: Pose,
    pub size: [f64; 3],
    pub mass_kg: f64,
}

/// A named area.
#[derive(Clone, Debug)]
pub struct AreaState {
    pub name: String,
    pub center: Position,
}

/// Every piece and area, and which piece the tool holds.
#[derive(Clone, Debug)]
pub struct World {
    pub pieces: Vec<Piece>,
    pub areas: Vec<AreaState>,
    held: Option<usize>,
}

impl World {
    /// The world as a task file lays it out.
    pub fn from_task(task: &TaskFile) -> Self {
        let pieces = task
            .objects
            .iter()
            .map(|object| {
                let material = task.material_of(object);
                Piece {
                    name: object.name.clone(),
                    kind: object.kind.clone(),
                    pose: Pose::from_array(object.pose),
                    size: material.map_or([0.0; 3], |m| m.size),
                    mass_kg: material.map_or(0.0, |m| m.mass_kg),
                }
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
        Self {
            pieces,
            areas,
            held: None,
        }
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

    /// The piece held by the tool, if any.
    pub fn held(&self) -> Option<&Piece> {
        self.held.map(|index| &self.pieces[index])
    }

    /// The piece whose centre is nearest `point`, with its distance.
    pub fn nearest_piece(&self, point: &Position) -> Option<(usize, f64)> {
        self.pieces
            .iter()
            .enumerate()
            .map(|(index, piece)| (index, piece.pose.position().distance(point)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }

    /// The tool takes hold of piece `index`.
    pub fn attach(&mut self, index: usize) {
        self.held = Some(index);
    }

    /// The tool lets go; the piece stays where the tool left it. Returns its name.
    pub fn release(&mut self) -> Option<String> {
        self.held
            .take()
            .map(|index| self.pieces[index].name.clone())
    }

    /// Moves the held piece with the tool.
    pub fn carry(&mut self, tool: &Pose) {
        if let Some(index) = self.held {
            self.pieces[index].pose = *tool;
        }
    }
}
