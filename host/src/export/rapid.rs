//! ABB RAPID: one module with the tool, a target and a speed per motion, and `main`.
//! Straight moves are `MoveL` to a `robtarget` (the tool centre point in mm in wobj0,
//! the robot's base frame; its orientation as a unit quaternion, scalar first; the
//! configuration the sandbox used as `confdata`), joint moves `MoveAbsJ` to a
//! `jointtarget` (degrees). A motion ends `fine` where the robot stopped in the sandbox
//! (before a grasp or a release), in a small zone where the next motion follows.

use std::fmt::Write;

use crate::geometry::{Quat, Vec3};
use crate::robot::EffectorKind;
use crate::robot::arm::Solver;
use crate::robot::kinematics::{Joints, OpwParameters};

use super::steps::{ArmMove, Command, Effector, Step, Wait};
use super::{Context, ExportError, Format, number};

/// The zone of a motion the next one blends into: 5 mm, half the tolerance of the
/// tasks' approach positions.
const ZONE: &str = "z5";

/// The speed of the move to the start, which the sandbox did not check: slow.
const START_SPEED: &str = "v100";

/// Unused external axes.
const NO_EXTERNAL_AXES: &str = "[9E9,9E9,9E9,9E9,9E9,9E9]";

/// The tool's name in the module.
const TOOL: &str = "tMortar";

/// The module's text for the run of `context`.
pub fn write(context: &Context<'_>) -> Result<Vec<u8>, ExportError> {
    let robot = &context.task.robot;
    let Some(Solver::ClosedForm(opw)) = robot.arm.as_ref().map(|arm| &arm.solver) else {
        return Err(ExportError::Internal("RAPID needs a closed-form arm (see export::supports)".into()));
    };
    let signals = Signals::for_steps(context)?;
    let mut module = String::new();
    let name = module_name(&context.provenance.task);
    let _ = writeln!(module, "MODULE {name}");
    for line in context.provenance.lines() {
        let _ = writeln!(module, "    ! {line}");
    }
    let _ = writeln!(
        module,
        "    ! Robot {}, tool {} kg; targets in wobj0 (the robot's base frame), mm and degrees.",
        super::ascii_line(&robot.robot.name),
        number(robot.tool.mass_kg, 3)
    );
    let _ = writeln!(module, "    PERS tooldata {TOOL} := {};", tooldata(&robot.tool));
    let start = context.steps.start.config;
    let _ = writeln!(module, "    CONST jointtarget jStart := {};", jointtarget(&start.joints));
    for step in &context.steps.steps {
        if let Command::Arm(motion) = &step.command {
            declare(&mut module, step, motion, opw);
        }
    }
    let _ = writeln!(module, "    PROC main()");
    let _ = writeln!(module, "        ! The sandbox's run starts here; this move to it was not checked: slow.");
    let _ = writeln!(module, "        MoveAbsJ jStart, {START_SPEED}, fine, {TOOL};");
    for step in &context.steps.steps {
        instruction(&mut module, step, &signals);
    }
    let _ = writeln!(module, "    ENDPROC");
    let _ = writeln!(module, "ENDMODULE");
    Ok(module.into_bytes())
}

/// The digital I/O the run's effector actions and waits need.
struct Signals {
    gripper: Option<String>,
    suction: Option<String>,
    person: Option<String>,
}

impl Signals {
    fn for_steps(context: &Context<'_>) -> Result<Self, ExportError> {
        let controller = &context.task.robot.controller;
        let uses = |kind: EffectorKind| {
            context.steps.steps.iter().any(|s| matches!(&s.command, Command::Effector(e) if e.kind == kind))
        };
        let waits = context.steps.steps.iter().any(|s| matches!(s.command, Command::Wait(Wait::Person { .. })));
        let field = |used: bool, name: &'static str, value: &Option<String>, needed: &str| {
            if used { context.controller(Format::Rapid, name, value, needed).map(Some) } else { Ok(None) }
        };
        Ok(Self {
            gripper: field(
                uses(EffectorKind::Gripper),
                "rapid_gripper_signal",
                &controller.rapid_gripper_signal,
                "the gripper's SetDO",
            )?,
            suction: field(
                uses(EffectorKind::Suction),
                "rapid_suction_signal",
                &controller.rapid_suction_signal,
                "the vacuum's SetDO",
            )?,
            person: field(waits, "rapid_signal_input", &controller.rapid_signal_input, "the person's signal (WaitDI)")?,
        })
    }
}

/// The declarations of one arm motion: its target and its speed. The speed is `sp`
/// and the action's index: `v` and a number would clash with the controller's
/// predefined speeds (`v100` is one, and a run has more than 100 actions).
fn declare(module: &mut String, step: &Step<'_>, motion: &ArmMove<'_>, opw: &OpwParameters) {
    let i = step.index;
    let (tool, joints) = (&motion.tool_end, &motion.end.joints);
    if motion.straight {
        let conf = confdata(opw, joints);
        let _ = writeln!(module, "    CONST robtarget p{i} := {};", robtarget(tool.translation, tool.rotation, &conf));
    } else {
        let _ = writeln!(module, "    CONST jointtarget j{i} := {};", jointtarget(joints));
    }
    let speed = motion.speed;
    // At least 1 mm/s and 1°/s: a controller refuses a speed of nought.
    let _ = writeln!(
        module,
        "    CONST speeddata sp{i} := [{},{},5000,1000];",
        number((speed.tool_m_s * 1000.0).max(1.0), 1),
        number(speed.rotation_rad_s.to_degrees().max(1.0), 1)
    );
}

/// The instructions of one step in `main`.
fn instruction(module: &mut String, step: &Step<'_>, signals: &Signals) {
    let _ = writeln!(module, "        ! {}", super::ascii_line(&step.describe()));
    let i = step.index;
    match &step.command {
        Command::Arm(motion) => {
            let zone = if motion.stops { "fine" } else { ZONE };
            if motion.straight {
                let _ = writeln!(module, "        MoveL p{i}, sp{i}, {zone}, {TOOL}\\WObj:=wobj0;");
            } else {
                let _ = writeln!(module, "        MoveAbsJ j{i}, sp{i}, {zone}, {TOOL};");
            }
        }
        Command::Effector(Effector { kind, engage, wait_s }) => {
            let signal = match kind {
                EffectorKind::Gripper => &signals.gripper,
                EffectorKind::Suction => &signals.suction,
            };
            if let Some(signal) = signal {
                let _ = writeln!(module, "        SetDO {signal}, {};", u8::from(*engage));
            }
            if *wait_s > 0.0 {
                let _ = writeln!(module, "        WaitTime {};", number(*wait_s, 3));
            }
        }
        Command::Wait(Wait::Seconds(seconds)) => {
            let _ = writeln!(module, "        WaitTime {};", number(*seconds, 3));
        }
        Command::Wait(Wait::Person { step }) => {
            if let Some(signal) = &signals.person {
                let _ = writeln!(module, "        ! The person does their step {step}; wait for their signal.");
                let _ = writeln!(module, "        WaitDI {signal}, 1;");
            }
        }
        Command::Drive(_) | Command::Flight(_) => {}
    }
}

/// `[robhold, tframe, tload]`: held by the robot, the tool centre point along the
/// flange's Z, the tool's mass and centre of gravity.
fn tooldata(tool: &crate::robot::ToolSection) -> String {
    let cog = tool.centre_of_gravity().map(|v| number(v * 1000.0, 3));
    format!(
        "[TRUE,[[0,0,{}],[1,0,0,0]],[{},[{},{},{}],[1,0,0,0],0,0,0]]",
        number(tool.length_m * 1000.0, 3),
        // A tool load of nought is refused by the controller.
        number(tool.mass_kg.max(0.001), 3),
        cog[0],
        cog[1],
        cog[2]
    )
}

/// `[[x,y,z],[q1,q2,q3,q4],confdata,extax]`, mm, the quaternion scalar first.
fn robtarget(position: Vec3, rotation: Quat, conf: &[i32; 4]) -> String {
    let q = unit_quaternion(rotation);
    let p = (position * 1000.0).to_array().map(|v| number(v, 3));
    let q = q.map(|v| number(v, 9));
    format!(
        "[[{},{},{}],[{},{},{},{}],[{},{},{},{}],{NO_EXTERNAL_AXES}]",
        p[0], p[1], p[2], q[0], q[1], q[2], q[3], conf[0], conf[1], conf[2], conf[3]
    )
}

/// `[[a1,...,a6],extax]`, degrees.
fn jointtarget(joints: &Joints) -> String {
    let q = joints.map(|v| number(v.to_degrees(), 4));
    format!("[[{},{},{},{},{},{}],{NO_EXTERNAL_AXES}]", q[0], q[1], q[2], q[3], q[4], q[5])
}

/// The rotation as `[q1, q2, q3, q4]`, scalar first, with q1 ≥ 0 (one of its two signs).
pub fn unit_quaternion(rotation: Quat) -> [f64; 4] {
    let q = rotation.normalize();
    let sign = if q.w < 0.0 { -1.0 } else { 1.0 };
    [q.w * sign, q.x * sign, q.y * sign, q.z * sign]
}

/// ABB's `confdata` of joints `q`: the quadrants of joints 1, 4 and 6 (0 for 0°
/// to 90°, -1 for 0° to -90°) and `cfx`, which of the eight configurations the arm is
/// in: 4 if the wrist centre is behind axis 1, 2 if it is behind the lower arm (the
/// link from axis 2 to axis 3), 1 if axis 5 is negative.
pub fn confdata(opw: &OpwParameters, q: &Joints) -> [i32; 4] {
    let quadrant = |v: f64| (v.to_degrees() / 90.0).floor() as i32;
    let theta = opw.model_angles(q);
    let frames = opw.frames(q);
    let forward = Vec3::new(theta[0].cos(), theta[0].sin(), 0.0);
    let plane = |p: Vec3| (p.dot(forward), p.z);
    let wrist = plane(frames.wrist_centre);
    let shoulder = plane(frames.joint_origins[1]);
    let elbow = plane(frames.joint_origins[2]);
    let behind_axis_1 = wrist.0 < 0.0;
    let lower_arm = (elbow.0 - shoulder.0, elbow.1 - shoulder.1);
    let to_wrist = (wrist.0 - shoulder.0, wrist.1 - shoulder.1);
    // Seen from the arm's side, the wrist is in front of the lower arm when it lies
    // clockwise of it (the lower arm upright, the wrist forward).
    let behind_lower_arm = lower_arm.0 * to_wrist.1 - lower_arm.1 * to_wrist.0 > 0.0;
    let negative_axis_5 = q[4] < 0.0;
    let cfx = 4 * i32::from(behind_axis_1) + 2 * i32::from(behind_lower_arm) + i32::from(negative_axis_5);
    [quadrant(q[0]), quadrant(q[3]), quadrant(q[5]), cfx]
}

/// The module's name: `mortar_` and the task's id in RAPID's letters, at most 32.
fn module_name(task: &str) -> String {
    let name: String =
        format!("mortar_{task}").chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).take(32).collect();
    name
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_the_module_declares_or_uses_is_refused_as_a_signal() {
        use crate::robot::controller::is_taken_in_rapid;
        for name in [TOOL, ZONE, START_SPEED, "jStart", "main", "p1", "j12", "sp140", "wobj0", "fine"] {
            assert!(is_taken_in_rapid(name), "{name}");
        }
        for instruction in ["MoveAbsJ", "MoveL", "MoveJ", "SetDO", "WaitDI", "WaitTime"] {
            assert!(is_taken_in_rapid(instruction), "{instruction}");
        }
    }
    use crate::robot::kinematics::irb6700;

    #[test]
    fn the_home_pose_is_configuration_zero_and_a_negative_wrist_is_one() {
        let deg = |v: [f64; 6]| v.map(f64::to_radians);
        assert_eq!(confdata(&irb6700(), &deg([0.0, 0.0, 0.0, 0.0, 90.0, 0.0])), [0, 0, 0, 0]);
        assert_eq!(confdata(&irb6700(), &deg([0.0, 0.0, 0.0, 0.0, -30.0, 0.0])), [0, 0, 0, 1]);
        // Quadrants: 100° is the second, -10° the first below zero, 185° the third.
        assert_eq!(confdata(&irb6700(), &deg([100.0, 0.0, 0.0, -10.0, 30.0, 185.0]))[..3], [1, -1, 2]);
    }

    #[test]
    fn every_one_of_the_eight_solutions_of_a_pose_has_its_own_cfx() {
        let opw = irb6700();
        // Close enough to the base that the four back solutions are in reach too.
        let q = [0.3, -0.5, 0.4, 0.5, 0.7, -0.2];
        let flange = opw.forward(&q);
        let mut seen: Vec<i32> = opw.inverse(&flange, &q).iter().map(|s| confdata(&opw, s)[3]).collect();
        seen.sort_unstable();
        assert_eq!(seen, [0, 1, 2, 3, 4, 5, 6, 7]);
        assert_eq!(confdata(&opw, &q)[3], 0, "the wrist forward of axis 1 and of the lower arm, axis 5 positive");
    }

    #[test]
    fn the_quaternion_is_scalar_first_with_a_non_negative_scalar() {
        let q = unit_quaternion(Quat::from_rotation_y(std::f64::consts::PI) * -1.0);
        assert!(q[0] >= 0.0 && (q[2].abs() - 1.0).abs() < 1e-12, "{q:?}");
        assert_eq!(module_name("01-brick-wall"), "mortar_01_brick_wall");
    }
}
