//! The work cell: the robot, the world and the clock. Every action a program asks
//! for is planned by the robot, checked by the safety policy, applied to the world and
//! written to the trace here, in one place.

pub mod trace;

use crate::action::{Action, ActionError, ActionErrorKind, ActionValue};
use crate::geometry::{Pose, wrap_angle};
use crate::policy;
use crate::robot::{EffectorKind, Plan, Robot, RobotType, energy};
use crate::sim::World;
use crate::task::Task;
use trace::{Effect, TraceEntry};

/// How long the world runs on after the program, to see whether the structure stands.
pub const STABILITY_RUN_S: f64 = 2.0;

/// What an action did besides its return value.
struct Done {
    value: ActionValue,
    duration_s: f64,
    /// Mechanical work of the drives (through their efficiency), joules.
    work_j: f64,
    effect: Option<Effect>,
}

impl Done {
    fn value(value: ActionValue) -> Self {
        Self { value, duration_s: 0.0, work_j: 0.0, effect: None }
    }

    fn took(duration_s: f64) -> Self {
        Self { value: ActionValue::Nothing, duration_s, work_j: 0.0, effect: None }
    }
}

/// How far a piece moved while the world ran on after the program.
#[derive(Clone, Debug, PartialEq)]
pub struct Drift {
    pub object: String,
    pub displacement_mm: f64,
    pub rotation_deg: f64,
}

/// Robot, world, simulated clock and trace of one run.
pub struct Cell {
    pub robot: Robot,
    pub world: World,
    targets: Vec<(i64, String, Pose)>,
    clock_s: f64,
    trace: Vec<TraceEntry>,
    drift: Option<Vec<Drift>>,
}

impl Cell {
    /// A fresh cell laid out as the task says.
    pub fn new(task: &Task) -> Self {
        let targets = task.file.targets.iter().map(|t| (t.order, t.object.clone(), Pose::from_array(t.pose))).collect();
        Self {
            robot: Robot::new(task.robot.clone()),
            world: World::from_task(&task.file),
            targets,
            clock_s: 0.0,
            trace: Vec::new(),
            drift: None,
        }
    }

    /// Simulated time since the start, seconds.
    pub fn clock_s(&self) -> f64 {
        self.clock_s
    }

    pub fn trace(&self) -> &[TraceEntry] {
        &self.trace
    }

    /// The pieces' drift in the stability run, once [`finish`](Self::finish) ran.
    pub fn drift(&self) -> Option<&[Drift]> {
        self.drift.as_deref()
    }

    /// Ends the run: physics runs on and every piece's drift is recorded.
    pub fn finish(&mut self) {
        let before: Vec<Pose> = self.world.pieces.iter().map(|p| p.pose).collect();
        self.world.run_on(STABILITY_RUN_S);
        let drift = self
            .world
            .pieces
            .iter()
            .zip(before)
            .map(|(piece, before)| Drift {
                object: piece.name.clone(),
                displacement_mm: piece.pose.position().distance(&before.position()) * 1000.0,
                rotation_deg: piece.pose.rotation_angle_to(&before).to_degrees(),
            })
            .collect();
        self.drift = Some(drift);
    }

    /// Performs one action and records it, whatever the outcome. `line` is the program's
    /// source line of the call, where known.
    pub fn perform(&mut self, action: Action, line: Option<u32>) -> Result<ActionValue, ActionError> {
        let start_s = self.clock_s;
        let tool_before = self.robot.tool_pose();
        let result = self.execute(&action);
        let (outcome, value, duration_s, work_j, effect) = match result {
            Ok(done) => (Ok(()), Ok(done.value), done.duration_s, done.work_j, done.effect),
            Err(error) => (Err(error.clone()), Err(error), 0.0, 0.0, None),
        };
        self.clock_s += duration_s;
        let energy_j = work_j + energy::idle_energy_j(&self.robot, duration_s);
        let tool_after = self.robot.tool_pose();
        self.trace.push(TraceEntry {
            line,
            action,
            outcome,
            effect,
            tool_before,
            tool_after,
            start_s,
            duration_s,
            energy_j,
        });
        value
    }

    fn execute(&mut self, action: &Action) -> Result<Done, ActionError> {
        match action {
            Action::GetAreaPosition { area } => Ok(Done::value(ActionValue::Position(self.world.area(area)?.center))),
            Action::GetPickPosition { object } => {
                let index = self.world.piece_index(object)?;
                Ok(Done::value(ActionValue::Pose(self.world.grasp_pose(index))))
            }
            Action::GetPlacePosition { order, object } => self.place_position(*order, object),
            Action::MoveTo(target) => {
                check_pose(target)?;
                let plan = self.robot.plan_linear(target)?;
                self.execute_plan(plan)
            }
            Action::MoveJoints(target) => {
                check_pose(target)?;
                let plan = self.robot.plan_joints_to(target)?;
                self.execute_plan(plan)
            }
            Action::GoHome => {
                let plan = self.robot.plan_joints(self.robot.home_joints())?;
                self.execute_plan(plan)
            }
            Action::CloseGripper => {
                self.require_effector(action, EffectorKind::Gripper)?;
                self.grasp(action)
            }
            Action::TurnOnSuctionPump => {
                self.require_effector(action, EffectorKind::Suction)?;
                self.grasp(action)
            }
            Action::OpenGripper | Action::CheckGripper => {
                self.require_effector(action, EffectorKind::Gripper)?;
                if *action == Action::CheckGripper && !self.robot.gripper_closed {
                    return Ok(Done { effect: Some(Effect::Opened), ..Done::took(0.0) });
                }
                self.robot.gripper_closed = false;
                Ok(self.release())
            }
            Action::TurnOffSuctionPump => {
                self.require_effector(action, EffectorKind::Suction)?;
                self.robot.suction_on = false;
                Ok(self.release())
            }
            Action::NavigateTo(_) => self.require_robot(action, RobotType::MobileManipulator),
            Action::FlyTo(_) => self.require_robot(action, RobotType::Uav),
        }
    }

    /// The grasp pose a piece must be released at to end at its target.
    fn place_position(&self, order: i64, object: &str) -> Result<Done, ActionError> {
        let index = self.world.piece_index(object)?;
        let piece = &self.world.pieces[index];
        match self.targets.iter().find(|(o, _, _)| *o == order) {
            Some((_, target_object, pose)) if *target_object == piece.name => {
                Ok(Done::value(ActionValue::Pose(self.world.grasp_pose_at(index, pose))))
            }
            Some((_, target_object, _)) => Err(ActionError::invalid_argument(format!(
                "assembly step {order} places {target_object}, not {}",
                piece.name
            ))),
            None => Err(ActionError::invalid_argument(format!(
                "the structure has no assembly step {order}; steps are 1 to {}",
                self.targets.len()
            ))),
        }
    }

    /// Checks the plan against the scene, then moves the robot and what it holds.
    fn execute_plan(&mut self, plan: Plan) -> Result<Done, ActionError> {
        policy::check_plan(&self.robot, &plan, &self.world)?;
        let payload = self.world.held().map_or(0.0, |piece| piece.mass_kg);
        let work_j = energy::motion_work_j(&self.robot, &plan.waypoints, payload);
        self.robot.joints = plan.end();
        self.world.carry(&self.robot.tool_transform(&self.robot.joints));
        Ok(Done { work_j, ..Done::took(plan.duration_s) })
    }

    fn actuation_time(&self) -> f64 {
        self.robot.description.tool.actuation_time_s
    }

    /// Closes the gripper or switches the pump on, attaching the piece at the tool.
    fn grasp(&mut self, action: &Action) -> Result<Done, ActionError> {
        let failed = |message: String| ActionError::new(ActionErrorKind::GraspFailed, message);
        if let Some(piece) = self.world.held() {
            return Err(failed(format!("the effector already holds {}; release it first", piece.name)));
        }
        if *action == Action::CloseGripper && self.robot.gripper_closed {
            return Err(failed(
                "the gripper is closed; open it (open_gripper or check_gripper) before grasping".into(),
            ));
        }
        let tool = self.robot.tool_pose();
        let spec = &self.robot.description.tool;
        let nearest = (0..self.world.pieces.len())
            .map(|i| (i, self.world.grasp_pose(i).position().distance(&tool.position())))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let Some((index, distance)) = nearest else {
            return Err(failed("there is no piece in the scene".into()));
        };
        let piece = &self.world.pieces[index];
        if distance > spec.grasp_tolerance_m {
            return Err(failed(format!(
                "no piece's grasp point within {:.0} mm of the tool centre; the nearest, {}, is {:.0} mm away",
                spec.grasp_tolerance_m * 1000.0,
                piece.name,
                distance * 1000.0
            )));
        }
        let misalignment = grasp_misalignment_deg(&tool, &piece.pose, piece.size);
        if misalignment > spec.grasp_angle_tolerance_deg {
            return Err(failed(format!(
                "the tool is turned {misalignment:.1}° from {}'s grasp orientation (at most {}°)",
                piece.name, spec.grasp_angle_tolerance_deg
            )));
        }
        if spec.kind == EffectorKind::Gripper && piece.size[1] > spec.opening_width_m {
            return Err(failed(format!(
                "{} is {:.0} mm wide between the jaws; the gripper opens {:.0} mm",
                piece.name,
                piece.size[1] * 1000.0,
                spec.opening_width_m * 1000.0
            )));
        }
        let payload = self.robot.description.robot.payload_kg;
        if piece.mass_kg + spec.mass_kg > payload {
            return Err(ActionError::new(
                ActionErrorKind::LimitExceeded,
                format!(
                    "{} weighs {} kg; with the {} kg tool that exceeds the {} kg payload",
                    piece.name, piece.mass_kg, spec.mass_kg, payload
                ),
            ));
        }
        match action {
            Action::CloseGripper => self.robot.gripper_closed = true,
            _ => self.robot.suction_on = true,
        }
        let object = piece.name.clone();
        self.world.attach(index, &self.robot.tool_transform(&self.robot.joints));
        Ok(Done { effect: Some(Effect::Grasped { object }), ..Done::took(self.actuation_time()) })
    }

    /// Lets go of the held piece, if any; the world settles.
    fn release(&mut self) -> Done {
        let effect = match self.world.release() {
            Some(object) => Effect::Released { object },
            None => Effect::Opened,
        };
        Done { effect: Some(effect), ..Done::took(self.actuation_time()) }
    }

    fn require_effector(&self, action: &Action, needed: EffectorKind) -> Result<(), ActionError> {
        let has = self.robot.effector();
        if has == needed {
            return Ok(());
        }
        Err(ActionError::new(
            ActionErrorKind::NotSupported,
            format!(
                "{}() needs a {}; {} ({}) carries a {}",
                action.name(),
                effector_word(needed),
                self.robot.name(),
                self.robot.robot_type().describe(),
                effector_word(has)
            ),
        ))
    }

    /// Base and flight motion: refused with the robot type unless the robot has it.
    fn require_robot(&self, action: &Action, needed: RobotType) -> Result<Done, ActionError> {
        let has = self.robot.robot_type();
        let message = if has == needed {
            format!("{}() is not available for {} in this version of mortar", action.name(), has.describe())
        } else {
            format!(
                "{}() needs {}; this task's robot {} is {}",
                action.name(),
                needed.describe(),
                self.robot.name(),
                has.describe()
            )
        };
        Err(ActionError::new(ActionErrorKind::NotSupported, message))
    }
}

fn check_pose(pose: &Pose) -> Result<(), ActionError> {
    pose.check_finite().map_err(ActionError::invalid_argument)
}

/// How far the tool's orientation is from grasping a piece of `size` lying at `piece`,
/// degrees: a box looks the same turned by 180° about its vertical axis (90° if its
/// footprint is square).
fn grasp_misalignment_deg(tool: &Pose, piece: &Pose, size: [f64; 3]) -> f64 {
    let symmetry = if (size[0] - size[1]).abs() < 1e-9 { std::f64::consts::FRAC_PI_2 } else { std::f64::consts::PI };
    let yaw = wrap_angle(tool.yaw - piece.yaw);
    let yaw_off = (yaw - symmetry * (yaw / symmetry).round()).abs();
    let tilt = wrap_angle(tool.pitch - piece.pitch).abs().max(wrap_angle(tool.roll - piece.roll).abs());
    yaw_off.max(tilt).to_degrees()
}

fn effector_word(kind: EffectorKind) -> &'static str {
    match kind {
        EffectorKind::Gripper => "gripper",
        EffectorKind::Suction => "suction cup",
    }
}
