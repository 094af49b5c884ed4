//! Universal Robots URScript: `def mortar_program(): ... end`, straight moves as
//! `movel(p[x, y, z, rx, ry, rz], a, v, r)` (metres and a rotation vector in the
//! controller's base frame), joint moves as `movej([q...], a, v, r)` (radians), the
//! accelerations and speeds those of the plan, the effector on the tool flange's
//! digital outputs. URScript cannot drive a mobile base: a mobile manipulator's run is
//! split at each base stop, one script per stop, and `base_path.json` lists the
//! navigation goals between them.

use std::fmt::Write;

use serde::Serialize;

use crate::geometry::{Quat, Transform};
use crate::robot::{EffectorKind, RobotType};

use super::steps::{ArmMove, Command, Effector, Step, Wait};
use super::{Context, ExportError, Format, Output, number};

/// The blend radius of a motion the next one follows, metres.
const BLEND_M: f64 = 0.005;

/// The move to the start, which the sandbox did not check: slow (rad/s², rad/s).
const START_ACCEL: f64 = 0.5;
const START_SPEED: f64 = 0.25;

/// The format of `base_path.json`.
pub const BASE_PATH_FORMAT: &str = "mortar-base-path/1";

/// The script of a fixed arm, or a mobile manipulator's scripts and base path.
pub fn write(context: &Context<'_>) -> Result<Output, ExportError> {
    let robot = &context.task.robot;
    let io = Io::for_steps(context)?;
    let steps = &context.steps.steps;
    if robot.robot.robot_type != RobotType::MobileManipulator {
        return Ok(Output::File(script(context, &io, steps.iter(), true).into_bytes()));
    }
    // One script per stop of the base: before the first drive, and after each.
    let mut files = Vec::new();
    let mut stops = vec![StopView {
        stop: 0,
        script: script_name(0),
        action: None,
        line: None,
        goal: [context.steps.start.config.base.x, context.steps.start.config.base.y],
        waypoints: Vec::new(),
        loaded: false,
        max_speed_m_s: None,
        start_s: 0.0,
        duration_s: 0.0,
    }];
    let mut segment: Vec<&Step<'_>> = Vec::new();
    for step in steps {
        if let Command::Drive(drive) = &step.command {
            let stop = stops.len() - 1;
            files.push((script_name(stop), script(context, &io, segment.drain(..), stop == 0).into_bytes()));
            let goal = drive.corners.last().copied().unwrap_or(stops[stop].goal);
            stops.push(StopView {
                stop: stop + 1,
                script: script_name(stop + 1),
                action: Some(step.index),
                line: step.line,
                goal,
                waypoints: drive.corners.clone(),
                loaded: drive.loaded,
                max_speed_m_s: Some(drive.max_speed_m_s),
                start_s: step.start_s,
                duration_s: step.duration_s,
            });
        } else {
            segment.push(step);
        }
    }
    let last = stops.len() - 1;
    files.push((script_name(last), script(context, &io, segment.into_iter(), last == 0).into_bytes()));
    let base_path = BasePath {
        format: BASE_PATH_FORMAT,
        provenance: context.provenance.lines(),
        frame: "the task's world frame: X east, Y north, metres; each goal is where the arm's mount on the deck stands (the base's centre below it); the base keeps its heading",
        robot: &robot.robot.name,
        stops,
    };
    let json = serde_json::to_string_pretty(&base_path).map_err(|e| ExportError::Internal(e.to_string()))? + "\n";
    files.push(("base_path.json".to_owned(), json.into_bytes()));
    Ok(Output::Folder(files))
}

fn script_name(stop: usize) -> String {
    format!("stop_{stop:02}.script")
}

#[derive(Serialize)]
struct BasePath<'a> {
    format: &'static str,
    provenance: Vec<String>,
    frame: &'static str,
    robot: &'a str,
    stops: Vec<StopView>,
}

/// One stop of the base: how it gets there (none for the start) and the script to run there.
#[derive(Serialize)]
struct StopView {
    stop: usize,
    script: String,
    /// The `navigate_to` in the report's trace, and its program line.
    #[serde(skip_serializing_if = "Option::is_none")]
    action: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    line: Option<u32>,
    goal: [f64; 2],
    /// The planned way's corners, start to goal.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    waypoints: Vec<[f64; 2]>,
    loaded: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    max_speed_m_s: Option<f64>,
    start_s: f64,
    duration_s: f64,
}

/// The tool flange's outputs and the input the run needs.
struct Io {
    gripper: Option<u8>,
    suction: Option<u8>,
    person: Option<u8>,
}

impl Io {
    fn for_steps(context: &Context<'_>) -> Result<Self, ExportError> {
        let controller = &context.task.robot.controller;
        let steps = &context.steps.steps;
        let uses =
            |kind: EffectorKind| steps.iter().any(|s| matches!(&s.command, Command::Effector(e) if e.kind == kind));
        let waits = steps.iter().any(|s| matches!(s.command, Command::Wait(Wait::Person { .. })));
        let field = |used: bool, name: &'static str, value: &Option<u8>, needed: &str| {
            if used { context.controller(Format::Urscript, name, value, needed).map(Some) } else { Ok(None) }
        };
        Ok(Self {
            gripper: field(
                uses(EffectorKind::Gripper),
                "urscript_gripper_output",
                &controller.urscript_gripper_output,
                "the gripper's tool output",
            )?,
            suction: field(
                uses(EffectorKind::Suction),
                "urscript_suction_output",
                &controller.urscript_suction_output,
                "the vacuum's tool output",
            )?,
            person: field(waits, "urscript_signal_input", &controller.urscript_signal_input, "the person's signal")?,
        })
    }
}

/// One script: the header, the tool, the move to the start if `first`, the steps.
fn script<'s, 'a: 's>(
    context: &Context<'_>,
    io: &Io,
    steps: impl Iterator<Item = &'s Step<'a>>,
    first: bool,
) -> String {
    let tool = &context.task.robot.tool;
    let mut text = String::from("def mortar_program():\n");
    for line in context.provenance.lines() {
        let _ = writeln!(text, "  # {line}");
    }
    let _ = writeln!(
        text,
        "  # Robot {}; poses in the controller's base frame, metres and radians.",
        super::ascii_line(&context.task.robot.robot.name)
    );
    let _ = writeln!(text, "  set_tcp(p[0.0, 0.0, {}, 0.0, 0.0, 0.0])", number(tool.length_m, 6));
    let cog = tool.centre_of_gravity().map(|v| number(v, 6));
    let _ = writeln!(text, "  set_payload({}, [{}, {}, {}])", number(tool.mass_kg, 3), cog[0], cog[1], cog[2]);
    if first {
        let _ = writeln!(text, "  # The sandbox's run starts here; this move to it was not checked: slow.");
        let _ = writeln!(
            text,
            "  movej({}, a={}, v={})",
            joints(&context.steps.start.config.joints),
            number(START_ACCEL, 3),
            number(START_SPEED, 3)
        );
    }
    for step in steps {
        instruction(&mut text, context, io, step);
    }
    text.push_str("end\n");
    text
}

fn instruction(text: &mut String, context: &Context<'_>, io: &Io, step: &Step<'_>) {
    let _ = writeln!(text, "  # {}", super::ascii_line(&step.describe()));
    match &step.command {
        Command::Arm(motion) => {
            let _ = writeln!(text, "  {}", arm_move(context, motion));
        }
        Command::Effector(Effector { kind, engage, wait_s }) => {
            let output = match kind {
                EffectorKind::Gripper => io.gripper,
                EffectorKind::Suction => io.suction,
            };
            if let Some(output) = output {
                let _ = writeln!(text, "  set_tool_digital_out({output}, {})", if *engage { "True" } else { "False" });
            }
            if *wait_s > 0.0 {
                let _ = writeln!(text, "  sleep({})", number(*wait_s, 3));
            }
        }
        Command::Wait(Wait::Seconds(seconds)) => {
            let _ = writeln!(text, "  sleep({})", number(*seconds, 3));
        }
        Command::Wait(Wait::Person { step }) => {
            if let Some(input) = io.person {
                let _ = writeln!(text, "  # The person does their step {step}; wait for their signal.");
                let _ = writeln!(text, "  while not get_standard_digital_in({input}):\n    sync()\n  end");
            }
        }
        Command::Drive(_) | Command::Flight(_) => {}
    }
}

/// `movel` to the motion's end pose, or `movej` to its joints.
fn arm_move(context: &Context<'_>, motion: &ArmMove<'_>) -> String {
    let speed = motion.speed;
    let blend = number(if motion.stops { 0.0 } else { BLEND_M }, 3);
    if motion.straight {
        let pose = context.in_controller_frame(&motion.tool_end);
        format!(
            "movel({}, a={}, v={}, r={blend})",
            pose_literal(&pose),
            number(speed.tool_accel_m_s2, 4),
            // A speed of nought never arrives: at least 1 mm/s.
            number(speed.tool_m_s.max(0.001), 4)
        )
    } else {
        format!(
            "movej({}, a={}, v={}, r={blend})",
            joints(&motion.end.joints),
            number(speed.joint_accel_rad_s2, 4),
            number(speed.joint_rad_s.max(0.001), 4)
        )
    }
}

/// `p[x, y, z, rx, ry, rz]`.
fn pose_literal(pose: &Transform) -> String {
    let t = pose.translation;
    let r = rotation_vector(pose.rotation);
    let values = [t.x, t.y, t.z, r[0], r[1], r[2]].map(|v| number(v, 6));
    format!("p[{}]", values.join(", "))
}

fn joints(q: &[f64; 6]) -> String {
    format!("[{}]", q.map(|v| number(v, 6)).join(", "))
}

/// The rotation as a rotation vector: its axis times its angle, the angle in [0, π].
pub fn rotation_vector(rotation: Quat) -> [f64; 3] {
    let q = rotation.normalize();
    let q = if q.w < 0.0 { -q } else { q };
    let v = crate::geometry::Vec3::new(q.x, q.y, q.z);
    let sin_half = v.length();
    if sin_half < 1e-12 {
        return (v * 2.0).to_array();
    }
    let angle = 2.0 * sin_half.atan2(q.w);
    (v / sin_half * angle).to_array()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_half_turn_about_y_is_pi_along_y() {
        let r = rotation_vector(Quat::from_rotation_y(std::f64::consts::PI));
        assert!(r[0].abs() < 1e-12 && (r[1] - std::f64::consts::PI).abs() < 1e-12 && r[2].abs() < 1e-12, "{r:?}");
        let small = rotation_vector(Quat::from_rotation_z(-0.25));
        assert!((small[2] + 0.25).abs() < 1e-12, "{small:?}");
        assert_eq!(rotation_vector(Quat::IDENTITY), [0.0; 3]);
    }
}
