//! The replay's data, `mortar-replay/1` (viewer/FORMAT.md): the scene, every body's
//! keys, the actions with their refusals, the conditions and the report's headline. Made
//! from the report and the task; the page and the glTF file are both made from it.

use serde::Serialize;
use serde::ser::{SerializeMap, SerializeSeq, Serializer};

use crate::action::ActionError;
use crate::bounded;
use crate::cell::trace::{Effect, TraceRecord};
use crate::cell::{STABILITY_RUN_S, Start};
use crate::conditions::verdict::Status;
use crate::geometry::{Pose, Transform, Vec3};
use crate::metrics::performance::PositionError;
use crate::metrics::{ErrorCategory, Report, Termination};
use crate::policy::collision::{self, HELD_PREFIX};
use crate::robot::{Robot, RobotType};
use crate::run::Code;
use crate::sim::FixtureKind;
use crate::task::Task;

use super::tracks::{self, Part, Shape, Track};

/// The format's name and version.
pub const FORMAT: &str = "mortar-replay/1";

/// The longest call text an action shows, bytes (a path of many waypoints is long).
const MAX_CALL_BYTES: usize = 400;

/// The most points of a refused motion's tool path drawn.
const MAX_GHOST_PATH_POINTS: usize = 200;

/// The replay of one run.
#[derive(Serialize)]
pub struct Document<'a> {
    pub format: &'static str,
    pub task: TaskView<'a>,
    pub program: ProgramView<'a>,
    pub headline: Headline<'a>,
    pub timeline: Timeline,
    pub scene: SceneView<'a>,
    pub bodies: Vec<BodyView<'a>>,
    #[serde(serialize_with = "tracks_by_id")]
    pub tracks: Vec<Track>,
    pub actions: Vec<ActionView<'a>>,
    pub conditions: Vec<ConditionView<'a>>,
}

#[derive(Serialize)]
pub struct TaskView<'a> {
    pub id: &'a str,
    pub title: &'a str,
    pub robot: &'a str,
    pub robot_type: &'static str,
}

#[derive(Serialize)]
pub struct ProgramView<'a> {
    pub name: &'a str,
    pub language: &'static str,
    pub source: &'a str,
}

#[derive(Serialize)]
pub struct Headline<'a> {
    pub executable: bool,
    pub met: bool,
    pub condition_recall: f64,
    pub errors: ErrorCounts,
    pub working_time_s: f64,
    pub energy_j: f64,
    pub construction_efficiency: f64,
    pub position_error_mm: Option<&'a PositionError>,
    pub termination: &'static str,
    pub termination_message: Option<&'a str>,
}

/// The report's errors by the paper's four types.
#[derive(Default, Serialize)]
pub struct ErrorCounts {
    pub syntax: usize,
    pub runtime: usize,
    pub wrong_action: usize,
    pub wrong_parameter: usize,
}

#[derive(Serialize)]
pub struct Timeline {
    pub program_end_s: f64,
    pub end_s: f64,
    pub stability_s: f64,
}

#[derive(Serialize)]
pub struct SceneView<'a> {
    pub fixtures: Vec<FixtureView<'a>>,
    pub areas: Vec<AreaView<'a>>,
    pub workspace: Option<BoxBounds>,
    pub person_zone: Option<ZoneView>,
}

#[derive(Serialize)]
pub struct FixtureView<'a> {
    pub id: &'a str,
    pub kind: FixtureKind,
    #[serde(serialize_with = "pose_numbers")]
    pub pose: Transform,
    pub size: [f64; 3],
}

#[derive(Serialize)]
pub struct AreaView<'a> {
    pub id: &'a str,
    pub center: [f64; 3],
    pub size: [f64; 2],
}

#[derive(Serialize)]
pub struct BoxBounds {
    pub min: [f64; 3],
    pub max: [f64; 3],
}

#[derive(Serialize)]
pub struct ZoneView {
    pub center: [f64; 3],
    pub size: [f64; 3],
}

/// A body: its id, what it belongs to and its shape (see FORMAT.md).
#[derive(Serialize)]
pub struct BodyView<'a> {
    pub id: String,
    pub part: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub capsule: Option<CapsuleView>,
    #[serde(rename = "box", skip_serializing_if = "Option::is_none")]
    pub cuboid: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub scaled: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kind: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none", serialize_with = "optional_pose")]
    pub target: Option<Transform>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub at_target: Option<bool>,
}

#[derive(Serialize)]
pub struct CapsuleView {
    pub radius: f64,
    pub length: f64,
}

/// One action of the trace, as the timeline lists it.
#[derive(Serialize)]
pub struct ActionView<'a> {
    pub index: usize,
    pub name: &'static str,
    pub call: String,
    pub line: Option<u32>,
    pub skill: Option<&'a str>,
    pub start_s: f64,
    pub duration_s: f64,
    pub outcome: &'static str,
    pub error: Option<&'a ActionError>,
    pub effect: Option<&'a Effect>,
    pub ghost: Option<Ghost>,
}

/// A refused motion where the policy stopped it.
#[derive(Serialize)]
pub struct Ghost {
    #[serde(serialize_with = "poses_by_id")]
    pub poses: Vec<(String, Transform)>,
    pub path: Vec<[f64; 3]>,
    pub contact: Option<ContactView>,
}

#[derive(Serialize)]
pub struct ContactView {
    pub robot: String,
    pub scene: String,
}

#[derive(Serialize)]
pub struct ConditionView<'a> {
    pub id: &'a str,
    pub description: &'a str,
    pub status: Status,
    pub detail: &'a str,
    pub evidence: Option<usize>,
}

/// The replay of the run `report` tells of, of `task`, with the program's source.
pub fn document<'a>(report: &'a Report<'a>, task: &'a Task, program_name: &'a str, code: &'a Code) -> Document<'a> {
    let robot = Robot::new(task.robot.clone());
    let program_end_s = report.working_time_s;
    let end_s = program_end_s + STABILITY_RUN_S;
    let tracks = tracks::build(
        &robot,
        report.start,
        report.trace.iter().map(|record| record.entry),
        &report.pieces,
        (program_end_s, end_s),
    );
    let bodies = body_views(&tracks, report);
    let robot_ids: Vec<String> = tracks.iter().filter(|t| t.part != Part::Piece).map(|t| t.id.clone()).collect();
    let actions = report.trace.iter().map(|record| action_view(record, &robot, report, &robot_ids)).collect();
    Document {
        format: FORMAT,
        task: TaskView {
            id: &task.file.id,
            title: &task.file.title,
            robot: &task.robot.robot.name,
            robot_type: match task.robot.robot.robot_type {
                RobotType::FixedArm => "arm",
                RobotType::MobileManipulator => "mobile",
                RobotType::Uav => "uav",
            },
        },
        program: program_view(program_name, code),
        headline: headline(report),
        timeline: Timeline { program_end_s, end_s, stability_s: STABILITY_RUN_S },
        scene: scene_view(task, report.start),
        bodies,
        tracks,
        actions,
        conditions: report
            .conditions
            .iter()
            .map(|c| ConditionView {
                id: &c.id,
                description: &c.description,
                status: c.status,
                detail: &c.detail,
                evidence: c.evidence,
            })
            .collect(),
    }
}

fn program_view<'a>(name: &'a str, code: &'a Code) -> ProgramView<'a> {
    let (language, source) = match code {
        Code::Python(source) => ("python", source.as_str()),
        Code::Rust(source) => ("rust", source.as_str()),
        Code::Component(_) => ("component", "(a compiled component: no source to show)"),
    };
    ProgramView { name, language, source }
}

fn headline<'a>(report: &'a Report<'a>) -> Headline<'a> {
    let mut errors = ErrorCounts::default();
    for error in &report.errors {
        match error.category {
            ErrorCategory::Syntax => errors.syntax += 1,
            ErrorCategory::Runtime => errors.runtime += 1,
            ErrorCategory::WrongAction => errors.wrong_action += 1,
            ErrorCategory::WrongParameter => errors.wrong_parameter += 1,
        }
    }
    let (termination, termination_message) = match &report.termination {
        Termination::Completed => ("completed", None),
        Termination::Failed(failure) => ("failed", Some(failure.message.as_str())),
        Termination::Trapped(trap) => ("trapped", Some(trap.message.as_str())),
    };
    Headline {
        executable: report.executable,
        met: report.met,
        condition_recall: report.condition_recall,
        errors,
        working_time_s: report.working_time_s,
        energy_j: report.energy_j,
        construction_efficiency: report.construction_efficiency,
        position_error_mm: report.position_error_mm.as_ref(),
        termination,
        termination_message,
    }
}

fn scene_view<'a>(task: &'a Task, start: &'a Start) -> SceneView<'a> {
    SceneView {
        fixtures: start
            .fixtures
            .iter()
            .map(|f| FixtureView { id: &f.name, kind: f.kind, pose: f.pose, size: (f.half_extents * 2.0).to_array() })
            .collect(),
        areas: task.file.areas.iter().map(|a| AreaView { id: &a.name, center: a.center, size: a.size }).collect(),
        workspace: task.file.workspace.as_ref().map(|w| BoxBounds { min: w.min, max: w.max }),
        person_zone: task.file.collaboration.as_ref().map(|c| ZoneView { center: c.zone_center, size: c.zone_size }),
    }
}

fn body_views<'a>(tracks: &[Track], report: &'a Report<'a>) -> Vec<BodyView<'a>> {
    tracks
        .iter()
        .map(|track| {
            let piece =
                (track.part == Part::Piece).then(|| report.pieces.iter().find(|p| p.name == track.id)).flatten();
            let (capsule, cuboid) = match track.shape {
                Shape::Capsule { radius, length } => (Some(CapsuleView { radius, length }), None),
                Shape::Box { size } => (None, Some(size)),
            };
            BodyView {
                id: track.id.clone(),
                part: match track.part {
                    Part::Robot => "robot",
                    Part::Tool => "tool",
                    Part::Piece => "piece",
                },
                capsule,
                cuboid,
                scaled: track.scaled(),
                kind: piece.map(|p| p.kind.as_str()),
                target: piece.and_then(|p| p.target).map(|t| Pose::from_array(t).transform()),
                at_target: piece.map(|p| p.at_target),
            }
        })
        .collect()
}

/// `name(key=value, …)`, cut to [`MAX_CALL_BYTES`].
fn call_text(record: &TraceRecord<'_>) -> String {
    let arguments = match &record.arguments {
        serde_json::Value::Object(fields) => {
            fields.iter().map(|(key, value)| format!("{key}={value}")).collect::<Vec<_>>().join(", ")
        }
        _ => String::new(),
    };
    bounded::cut_to(&format!("{}({arguments})", record.action), MAX_CALL_BYTES)
}

fn action_view<'a>(
    record: &'a TraceRecord<'a>,
    robot: &Robot,
    report: &Report<'_>,
    robot_ids: &[String],
) -> ActionView<'a> {
    let entry = record.entry;
    ActionView {
        index: record.index,
        name: record.action,
        call: call_text(record),
        line: record.line,
        skill: record.skill,
        start_s: record.start_s,
        duration_s: record.duration_s,
        outcome: record.outcome,
        error: record.error,
        effect: record.effect,
        ghost: (entry.outcome.is_err() && !entry.path.is_empty()).then(|| ghost(entry, robot, report, robot_ids)),
    }
}

/// A refused motion's ghost: the robot's bodies where the policy stopped it, the tool's
/// way there, and the bodies that touched.
fn ghost(entry: &crate::cell::trace::TraceEntry, robot: &Robot, report: &Report<'_>, robot_ids: &[String]) -> Ghost {
    // The state the motion started in: the state after the action before it, which a
    // refusal kept.
    let state = entry.robot_after;
    let carried = state.held.and_then(|held| {
        let piece = report.pieces.get(held.index)?;
        Some(collision::Carried { name: &piece.name, size: piece.size, in_tool: held.in_tool })
    });
    let stop = entry.path.last().copied().unwrap_or(state.config);
    let bodies = collision::robot_outlines(robot, &stop, carried, state.gripper_closed);
    let poses = bodies
        .iter()
        .enumerate()
        .map(|(index, body)| {
            let id = robot_ids.get(index).cloned().unwrap_or_else(|| body.name.own().to_owned());
            (id, tracks::pose_of(body))
        })
        .collect();
    let stride = entry.path.len().div_ceil(MAX_GHOST_PATH_POINTS).max(1);
    let tool_at =
        |config: &crate::robot::Configuration| robot.tool_pose_at(config).position().as_array().map(|v| round(v, 5));
    let mut path: Vec<[f64; 3]> = entry.path.iter().step_by(stride).map(tool_at).collect();
    if let Some(last) = entry.path.last().filter(|_| !(entry.path.len() - 1).is_multiple_of(stride)) {
        path.push(tool_at(last));
    }
    let contact = entry.contact.as_ref().map(|contact| ContactView {
        robot: robot_ids.get(contact.part_index).cloned().unwrap_or_else(|| body_id(&contact.part)),
        scene: contact
            .own_part_index
            .and_then(|i| robot_ids.get(i).cloned())
            .unwrap_or_else(|| contact.obstacle.clone()),
    });
    Ghost { poses, path, contact }
}

/// The replay's id of a robot body the policy names: a held piece is the piece.
fn body_id(name: &str) -> String {
    name.strip_prefix(HELD_PREFIX).unwrap_or(name).to_owned()
}

/// Rounds to `digits` decimals: the document stays small and reads the same each time.
fn round(value: f64, digits: i32) -> f64 {
    let scale = 10f64.powi(digits);
    (value * scale).round() / scale
}

/// A pose as `[x, y, z, qx, qy, qz, qw]`, to 10 µm and 1e-6.
fn pose_array(pose: &Transform) -> [f64; 7] {
    let (t, q) = (pose.translation, pose.rotation);
    [round(t.x, 5), round(t.y, 5), round(t.z, 5), round(q.x, 6), round(q.y, 6), round(q.z, 6), round(q.w, 6)]
}

fn pose_numbers<S: Serializer>(pose: &Transform, serializer: S) -> Result<S::Ok, S::Error> {
    pose_array(pose).serialize(serializer)
}

fn optional_pose<S: Serializer>(pose: &Option<Transform>, serializer: S) -> Result<S::Ok, S::Error> {
    pose.as_ref().map(pose_array).serialize(serializer)
}

fn poses_by_id<S: Serializer>(poses: &[(String, Transform)], serializer: S) -> Result<S::Ok, S::Error> {
    let mut map = serializer.serialize_map(Some(poses.len()))?;
    for (id, pose) in poses {
        map.serialize_entry(id, &pose_array(pose))?;
    }
    map.end()
}

/// The tracks as a map from body id to keys, in the bodies' order.
fn tracks_by_id<S: Serializer>(tracks: &[Track], serializer: S) -> Result<S::Ok, S::Error> {
    struct Keys<'t>(&'t Track);
    impl Serialize for Keys<'_> {
        fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
            let scaled = self.0.scaled();
            let mut seq = serializer.serialize_seq(Some(self.0.keys.len()))?;
            for key in &self.0.keys {
                let mut numbers = vec![round(key.t, 6)];
                numbers.extend(pose_array(&key.pose));
                if scaled {
                    let Vec3 { x, y, z } = key.scale;
                    numbers.extend([round(x, 6), round(y, 6), round(z, 6)]);
                }
                seq.serialize_element(&numbers)?;
            }
            seq.end()
        }
    }
    let mut map = serializer.serialize_map(Some(tracks.len()))?;
    for track in tracks {
        map.serialize_entry(&track.id, &Keys(track))?;
    }
    map.end()
}
