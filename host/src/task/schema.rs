//! The shape of a task file, with validation of what serde cannot check.

use std::collections::HashSet;

use serde::{Deserialize, Serialize};

use crate::action::MAX_WAIT_S;
use crate::geometry::MAX_COORDINATE_M;
use crate::names;
use crate::robot::EffectorKind;
use crate::task::ConditionCheck;

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskFile {
    /// Short identifier, e.g. "01-brick-wall".
    pub id: String,
    pub title: String,
    /// The robot file, relative to the task file.
    pub robot: String,
    /// Where the robot starts instead of its file's `base`: the arm's mount for a mobile
    /// manipulator, the landing spot for a UAV, metres.
    pub robot_base: Option<[f64; 3]>,
    /// A tool file (relative to the task file) fitted instead of the robot's own.
    pub tool: Option<String>,
    /// The reference program, relative to the task file.
    pub reference_program: String,
    /// The natural-language task description used in prompts.
    pub description: String,
    /// The Chain of Action: the steps in order, used in prompts.
    pub chain_of_action: Vec<String>,
    #[serde(default)]
    pub areas: Vec<Area>,
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    /// The box the tool centre point must stay in; unbounded (but for the floor) if absent.
    pub workspace: Option<Workspace>,
    pub materials: Vec<Material>,
    pub objects: Vec<ObjectSpec>,
    pub targets: Vec<Target>,
    pub conditions: Vec<Condition>,
    /// A person who works in the cell too (task 5).
    pub collaboration: Option<Collaboration>,
}

/// A person who places some pieces of the structure themselves, step by step: each
/// `wait_for_signal()` of the robot lets them do their next step in their zone.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Collaboration {
    /// The box the person works in, centre and extent along X, Y, Z, metres.
    pub zone_center: [f64; 3],
    pub zone_size: [f64; 3],
    pub steps: Vec<PersonStep>,
}

/// One step of the person's work.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PersonStep {
    /// The pieces the person places at their targets in this step.
    pub places: Vec<String>,
    /// How long the step takes them, seconds.
    pub duration_s: f64,
}

/// A named region: storage, assembly plane.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Area {
    pub name: String,
    /// Centre of the area's top surface, metres.
    pub center: [f64; 3],
    /// Extent along X and Y, metres.
    pub size: [f64; 2],
    /// Whether a solid table stands under the area, from the floor to its surface.
    #[serde(default = "yes")]
    pub table: bool,
}

fn yes() -> bool {
    true
}

/// The allowed space of the tool, as the cell's safety fence or a controller's zone.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Workspace {
    /// Lowest X, Y, Z, metres.
    pub min: [f64; 3],
    /// Highest X, Y, Z, metres.
    pub max: [f64; 3],
}

/// A fixed box the robot must not touch.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    pub name: String,
    /// Centre of the box, metres.
    pub center: [f64; 3],
    /// Extent along X, Y, Z, metres.
    pub size: [f64; 3],
}

/// A kind of piece.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    pub kind: String,
    /// Box extent along the piece's own X, Y, Z, metres.
    pub size: [f64; 3],
    pub mass_kg: f64,
    /// The effector that can hold it.
    pub held_by: EffectorKind,
    /// Where the effector takes hold, in the piece's frame, metres: by default its centre
    /// for a gripper, the middle of its top face for a suction cup.
    pub grasp_offset: Option<[f64; 3]>,
}

/// One piece in storage.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    pub name: String,
    pub kind: String,
    /// Pose of the piece's centre [X, Y, Z, Yaw, Pitch, Roll].
    pub pose: [f64; 6],
}

/// Where a piece goes in the finished structure, and when.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Target {
    /// 1 for the first piece placed.
    pub order: i64,
    pub object: String,
    pub pose: [f64; 6],
    /// The side of the structure the piece belongs to ("front", "back"), where the
    /// task's conditions care.
    pub side: Option<String>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ConditionCategory {
    /// What is done and in what order.
    Action,
    /// Values: heights, positions, speeds, angles.
    Parameter,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Condition {
    pub id: String,
    pub description: String,
    pub category: ConditionCategory,
    pub check: ConditionCheck,
}

impl TaskFile {
    /// Checks what serde cannot: unique names, references that exist, finite numbers.
    /// The error is (field, problem).
    pub fn validate(&self) -> Result<(), (String, String)> {
        self.check_counts()?;
        self.check_names()?;
        check_beside_the_task("reference_program", &self.reference_program)?;
        crate::load::check_extension("robot", &self.robot, "toml")?;
        if let Some(tool) = &self.tool {
            crate::load::check_extension("tool", tool, "toml")?;
        }
        let mut kinds = HashSet::new();
        for (i, material) in self.materials.iter().enumerate() {
            if !kinds.insert(material.kind.as_str()) {
                return Err((format!("materials[{i}].kind"), format!("`{}` appears twice", material.kind)));
            }
            positive(&format!("materials[{i}].size"), &material.size)?;
            if !(material.mass_kg.is_finite() && material.mass_kg > 0.0) {
                return Err((format!("materials[{i}].mass_kg"), "must be positive".to_owned()));
            }
        }
        let mut names = HashSet::new();
        for (i, object) in self.objects.iter().enumerate() {
            if !names.insert(object.name.as_str()) {
                return Err((format!("objects[{i}].name"), format!("`{}` appears twice", object.name)));
            }
            if !kinds.contains(object.kind.as_str()) {
                return Err((
                    format!("objects[{i}].kind"),
                    format!("`{}` is not a kind listed in [[materials]]", object.kind),
                ));
            }
            finite(&format!("objects[{i}].pose"), &object.pose)?;
        }
        for (i, area) in self.areas.iter().enumerate() {
            finite(&format!("areas[{i}].center"), &area.center)?;
            positive(&format!("areas[{i}].size"), &area.size)?;
            if area.table && area.center[2] <= 0.0 {
                return Err((format!("areas[{i}].center"), "a table's surface must be above the floor (Z > 0)".into()));
            }
        }
        if let Some(workspace) = &self.workspace {
            finite("workspace.min", &workspace.min)?;
            finite("workspace.max", &workspace.max)?;
            if (0..3).any(|k| workspace.min[k] >= workspace.max[k]) {
                return Err(("workspace".into(), "min must be below max on every axis".into()));
            }
        }
        for (i, obstacle) in self.obstacles.iter().enumerate() {
            finite(&format!("obstacles[{i}].center"), &obstacle.center)?;
            positive(&format!("obstacles[{i}].size"), &obstacle.size)?;
        }
        let mut orders = HashSet::new();
        for (i, target) in self.targets.iter().enumerate() {
            if !names.contains(target.object.as_str()) {
                return Err((
                    format!("targets[{i}].object"),
                    format!("`{}` is not an object listed in [[objects]]", target.object),
                ));
            }
            if !orders.insert(target.order) {
                return Err((format!("targets[{i}].order"), format!("order {} appears twice", target.order)));
            }
            // The steps are 1 to n, as get_place_position() and the order condition count them.
            if !(1..=self.targets.len() as i64).contains(&target.order) {
                return Err((
                    format!("targets[{i}].order"),
                    format!(
                        "must be an assembly step from 1 to {} (one per target), got {}",
                        self.targets.len(),
                        target.order
                    ),
                ));
            }
            finite(&format!("targets[{i}].pose"), &target.pose)?;
        }
        if let Some(collaboration) = &self.collaboration {
            finite("collaboration.zone_center", &collaboration.zone_center)?;
            positive("collaboration.zone_size", &collaboration.zone_size)?;
            for (i, step) in collaboration.steps.iter().enumerate() {
                for name in &step.places {
                    if !self.targets.iter().any(|t| &t.object == name) {
                        return Err((
                            format!("collaboration.steps[{i}].places"),
                            format!("`{name}` is not an object of [[targets]]"),
                        ));
                    }
                }
                if !(step.duration_s > 0.0 && step.duration_s <= MAX_WAIT_S) {
                    return Err((
                        format!("collaboration.steps[{i}].duration_s"),
                        format!("must be a positive number of seconds, at most {MAX_WAIT_S}"),
                    ));
                }
            }
        }
        if let Some(base) = &self.robot_base {
            finite("robot_base", base)?;
        }
        for (i, material) in self.materials.iter().enumerate() {
            if let Some(offset) = &material.grasp_offset {
                finite(&format!("materials[{i}].grasp_offset"), offset)?;
            }
        }
        let mut ids = HashSet::new();
        for (i, condition) in self.conditions.iter().enumerate() {
            if !ids.insert(condition.id.as_str()) {
                return Err((format!("conditions[{i}].id"), format!("`{}` appears twice", condition.id)));
            }
            condition
                .check
                .validate()
                .map_err(|(field, problem)| (format!("conditions[{i}].check.{field}"), problem))?;
            if let ConditionCheck::TakeOffFirstLandLast { on_area: Some(name) } = &condition.check
                && !self.areas.iter().any(|area| &area.name == name)
            {
                return Err((
                    format!("conditions[{i}].check.on_area"),
                    format!("`{name}` is not an area listed in [[areas]]"),
                ));
            }
            if let ConditionCheck::HandledFromAreas { grasps_at, places_at } = &condition.check {
                for (field, prefix) in [("grasps_at", grasps_at), ("places_at", places_at)] {
                    if !self.areas.iter().any(|area| area.name.starts_with(prefix.as_str())) {
                        return Err((
                            format!("conditions[{i}].check.{field}"),
                            format!("no area listed in [[areas]] has a name starting with `{prefix}`"),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// Every name that can reach a file mortar writes follows [`names::RULE`]; the task's
    /// id names files (replays, eval cells), so it is a safe file name too.
    fn check_names(&self) -> Result<(), (String, String)> {
        names::check("id", &self.id)?;
        let indexed = |list: &str, i: usize, field: &str| format!("{list}[{i}].{field}");
        for (i, area) in self.areas.iter().enumerate() {
            names::check(&indexed("areas", i, "name"), &area.name)?;
        }
        for (i, obstacle) in self.obstacles.iter().enumerate() {
            names::check(&indexed("obstacles", i, "name"), &obstacle.name)?;
        }
        for (i, material) in self.materials.iter().enumerate() {
            names::check(&indexed("materials", i, "kind"), &material.kind)?;
        }
        for (i, object) in self.objects.iter().enumerate() {
            names::check(&indexed("objects", i, "name"), &object.name)?;
        }
        for (i, target) in self.targets.iter().enumerate() {
            if let Some(side) = &target.side {
                names::check(&indexed("targets", i, "side"), side)?;
            }
        }
        for (i, condition) in self.conditions.iter().enumerate() {
            names::check(&indexed("conditions", i, "id"), &condition.id)?;
        }
        Ok(())
    }

    /// Refuses lists longer than [`MAX_LIST_ITEMS`]: setting up the scene costs the host
    /// time that grows with the square of the pieces, before the program runs.
    fn check_counts(&self) -> Result<(), (String, String)> {
        let steps = self.collaboration.as_ref().map_or(0, |c| c.steps.len());
        for (field, count) in [
            ("objects", self.objects.len()),
            ("targets", self.targets.len()),
            ("areas", self.areas.len()),
            ("obstacles", self.obstacles.len()),
            ("materials", self.materials.len()),
            ("conditions", self.conditions.len()),
            ("chain_of_action", self.chain_of_action.len()),
            ("collaboration.steps", steps),
        ] {
            if count > MAX_LIST_ITEMS {
                return Err((field.into(), format!("has {count} entries; at most {MAX_LIST_ITEMS} are allowed")));
            }
        }
        Ok(())
    }

    /// The material of an object.
    pub fn material_of(&self, object: &ObjectSpec) -> Option<&Material> {
        self.materials.iter().find(|material| material.kind == object.kind)
    }
}

/// The most entries of any list of a task file (objects, targets, areas, ...): the
/// largest task, 03-foam-tower, has 41 objects.
pub const MAX_LIST_ITEMS: usize = 256;

/// A file named relative to the task file that must lie beside it or below its folder:
/// a relative path of plain names only (no `..`, no root). Symlinks are checked where
/// the file is opened (see `Task::reference_program`).
fn check_beside_the_task(field: &str, path: &str) -> Result<(), (String, String)> {
    let plain = !path.is_empty()
        && std::path::Path::new(path).components().all(|c| matches!(c, std::path::Component::Normal(_)));
    if plain {
        Ok(())
    } else {
        Err((field.to_owned(), format!("must name a file beside the task file or in a folder below it, got {path:?}")))
    }
}

/// Sizes: positive, and no larger than the cell (see [`MAX_COORDINATE_M`]).
fn positive(field: &str, values: &[f64]) -> Result<(), (String, String)> {
    if values.iter().all(|v| *v > 0.0 && *v <= MAX_COORDINATE_M) {
        Ok(())
    } else {
        Err((field.to_owned(), format!("must hold positive numbers of at most {MAX_COORDINATE_M} m")))
    }
}

/// Coordinates and angles: finite and within ±[`MAX_COORDINATE_M`], as the robot API
/// takes them; far beyond, a motion's length overflows what a plan can hold.
fn finite(field: &str, values: &[f64]) -> Result<(), (String, String)> {
    if values.iter().all(|v| v.abs() <= MAX_COORDINATE_M) {
        Ok(())
    } else {
        Err((field.to_owned(), format!("must hold finite numbers within ±{MAX_COORDINATE_M} (metres or radians)")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pick_and_place() -> TaskFile {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tasks/00-pick-and-place.toml");
        toml::from_str(&std::fs::read_to_string(path).expect("the task file")).expect("the task parses")
    }

    fn refused(task: &TaskFile) -> String {
        let (field, problem) = task.validate().expect_err("refused");
        format!("{field} {problem}")
    }

    #[test]
    fn assembly_steps_must_be_one_to_n() {
        let mut task = pick_and_place();
        assert!(task.validate().is_ok());
        task.targets[0].order = -1;
        assert!(
            refused(&task).starts_with("targets[0].order must be an assembly step from 1 to 3"),
            "{}",
            refused(&task)
        );
        task.targets[0].order = 4;
        assert!(refused(&task).starts_with("targets[0].order"), "{}", refused(&task));
    }

    #[test]
    fn coordinates_beyond_the_cell_are_refused_naming_the_field() {
        let mut task = pick_and_place();
        task.robot_base = Some([1e7, 0.0, 0.0]);
        assert!(refused(&task).starts_with("robot_base must hold finite numbers within ±1000"), "{}", refused(&task));
        task.robot_base = Some([999.0, 0.0, 0.0]);
        assert!(task.validate().is_ok());
        task.objects[1].pose[0] = f64::NAN;
        assert!(refused(&task).starts_with("objects[1].pose"), "{}", refused(&task));
    }

    #[test]
    fn a_condition_with_a_nan_tolerance_is_refused_by_its_path() {
        let mut task = pick_and_place();
        let index = task.conditions.iter().position(|c| matches!(c.check, ConditionCheck::PiecesAtTargets { .. }));
        let index = index.expect("task 0 checks the targets");
        task.conditions[index].check =
            ConditionCheck::PiecesAtTargets { tolerance_mm: f64::NAN, angle_tolerance_deg: 2.0 };
        assert!(refused(&task).starts_with(&format!("conditions[{index}].check.tolerance_mm")), "{}", refused(&task));
    }

    #[test]
    fn a_scene_of_more_objects_than_the_cap_is_refused() {
        let mut task = pick_and_place();
        let object = task.objects[0].clone();
        task.objects =
            (0..=MAX_LIST_ITEMS).map(|i| ObjectSpec { name: format!("extra_{i}"), ..object.clone() }).collect();
        assert_eq!(
            refused(&task),
            format!("objects has {} entries; at most {MAX_LIST_ITEMS} are allowed", MAX_LIST_ITEMS + 1)
        );
    }
}
