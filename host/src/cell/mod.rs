//! The work cell: the robot, the world and the clock. Every action a program asks
//! for is checked by the policy, planned by the robot, applied to the world and
//! written to the trace here, in one place.

pub mod trace;

use crate::action::{Action, ActionError, ActionErrorKind, ActionValue};
use crate::geometry::Pose;
use crate::policy::SafetyPolicy;
use crate::robot::{EffectorKind, MotionKind, Robot, RobotType};
use crate::sim::World;
use crate::task::Task;
use trace::{Effect, TraceEntry};

/// What an action did besides its return value.
struct Done {
    value: ActionValue,
    duration_s: f64,
    effect: Option<Effect>,
}

impl Done {
    fn value(value: ActionValue) -> Self {
        Self {
            value,
            duration_s: 0.0,
            effect: None,
        }
    }

    fn took(duration_s: f64) -> Self {
        Self {
            value: ActionValue::Nothing,
            duration_s,
            effect: None,
        }
    }
}

/// Robot, world, simulated clock and trace of one run.
pub struct Cell {
    pub robot: Robot,
    pub world: World,
    policy: SafetyPolicy,
    targets: Vec<(i64, String, Pose)>,
    clock_s: f64,
    trace: Vec<TraceEntry>,
}

impl Cell {
    /// A fresh cell laid out as the task says.
    pub fn new(task: &Task) -> Self {
        let targets = task
            .file
            .targets
            .iter()
            .map(|t| (t.order, t.object.clone(), Pose::from_array(t.pose)))
            .collect();
        Self {
            robot: Robot::new(task.robot.clone()),
            world: World::from_task(&task.file),
            policy: SafetyPolicy::for_task(task),
            targets,
            clock_s: 0.0,
            trace: Vec::new(),
        }
    }

    /// Simulated time since the start, seconds.
    pub fn clock_s(&self) -> f64 {
        self.clock_s
    }

    pub fn trace(&self) -> &[TraceEntry] {
        &self.trace
    }

    /// Performs one action and records it, whatever the outcome.
    pub fn perform(&mut self, action: Action) -> Result<ActionValue, ActionError> {
        let start_s = self.clock_s;
        let result = self.execute(&action);
        let (outcome, value, duration_s, effect) = match result {
            Ok(done) => (Ok(()), Ok(done.value), done.duration_s, done.effect),
            Err(error) => (Err(error.clone()), Err(error), 0.0, None),
        };
        self.clock_s += duration_s;
        self.trace.push(TraceEntry {
            action,
            outcome,
            effect,
            start_s,
            duration_s,
        });
        value
    }

    fn execute(&mut self, action: &Action) -> Result<Done, ActionError> {
        match action {
            Action::GetAreaPosition { area } => Ok(Done::value(ActionValue::Position(
                self.world.area(area)?.center,
            ))),
            Action::GetPickPosition { object } => {
                let index = self.world.piece_index(object)?;
                Ok(Done::value(ActionValue::Pose(
                    self.world.pieces[index].pose,
                )))
            }
            Action::GetPlacePosition { order, object } => self.place_position(*order, object),
            Action::MoveTo(target) => self.move_tool(*target, MotionKind::Linear),
            Action::MoveJoints(target) => self.move_tool(*target, MotionKind::Joint),
            Action::GoHome => self.move_tool(self.robot.home(), MotionKind::Joint),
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
                    return Ok(Done {
                        effect: Some(Effect::Opened),
                        ..Done::took(0.0)
                    });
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

    fn place_position(&self, order: i64, object: &str) -> Result<Done, ActionError> {
        let index = self.world.piece_index(object)?;
        let name = &self.world.pieces[index].name;
        match self.targets.iter().find(|(o, _, _)| *o == order) {
            Some((_, target_object, pose)) if target_object == name => {
                Ok(Done::value(ActionValue::Pose(*pose)))
            }
            Some((_, target_object, _)) => Err(ActionError::invalid_argument(format!(
                "assembly step {order} places {target_object}, not {name}"
            ))),
            None => Err(ActionError::invalid_argument(format!(
                "the structure has no assembly step {order}; steps are 1 to {}",
                self.targets.len()
            ))),
        }
    }

    fn move_tool(&mut self, target: Pose, kind: MotionKind) -> Result<Done, ActionError> {
        target
            .check_finite()
            .map_err(ActionError::invalid_argument)?;
        let planned = self.robot.plan(target, kind)?;
        self.policy
            .check_motion(&self.robot.tool, &planned.target)?;
        self.robot.tool = planned.target;
        self.world.carry(&planned.target);
        Ok(Done::took(planned.duration_s))
    }

    fn actuation_time(&self) -> f64 {
        self.robot.description.effector.actuation_time_s
    }

    /// Closes the gripper or switches the pump on, attaching the piece at the tool.
    fn grasp(&mut self, action: &Action) -> Result<Done, ActionError> {
        if self.world.held().is_some() {
            return Err(ActionError::new(
                ActionErrorKind::GraspFailed,
                "the effector already holds a piece; release it first",
            ));
        }
        if *action == Action::CloseGripper && self.robot.gripper_closed {
            return Err(ActionError::new(
                ActionErrorKind::GraspFailed,
                "the gripper is closed; open it (open_gripper or check_gripper) before grasping",
            ));
        }
        let tool = self.robot.tool.position();
        let tolerance = self.robot.description.effector.grasp_tolerance_m;
        let nearest = self.world.nearest_piece(&tool);
        let Some((index, _)) = nearest.filter(|(_, d)| *d <= tolerance) else {
            let detail = nearest.map_or(String::new(), |(i, d)| {
                format!(
                    "; the nearest is {} at {:.3} m",
                    self.world.pieces[i].name, d
                )
            });
            return Err(ActionError::new(
                ActionErrorKind::GraspFailed,
                format!("no piece within {tolerance:.3} m of the tool centre{detail}"),
            ));
        };
        match action {
            Action::CloseGripper => self.robot.gripper_closed = true,
            _ => self.robot.suction_on = true,
        }
        self.world.attach(index);
        let object = self.world.pieces[index].name.clone();
        Ok(Done {
            effect: Some(Effect::Grasped { object }),
            ..Done::took(self.actuation_time())
        })
    }

    /// Lets go of the held piece, if any.
    fn release(&mut self) -> Done {
        let effect = match self.world.release() {
            Some(object) => Effect::Released { object },
            None => Effect::Opened,
        };
        Done {
            effect: Some(effect),
            ..Done::took(self.actuation_time())
        }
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
                self.robot.description.robot.name,
                self.robot.robot_type().describe(),
                effector_word(has)
            ),
        ))
    }

    /// Base and flight motion: refused with the robot type unless the robot has it.
    fn require_robot(&self, action: &Action, needed: RobotType) -> Result<Done, ActionError> {
        let has = self.robot.robot_type();
        let message = if has == needed {
            format!(
                "{}() is not available yet for {}",
                action.name(),
                has.describe()
            )
        } else {
            format!(
                "{}() needs {}; this task's robot {} is {}",
                action.name(),
                needed.describe(),
                self.robot.description.robot.name,
                has.describe()
            )
        };
        Err(ActionError::new(ActionErrorKind::NotSupported, message))
    }
}

fn effector_word(kind: EffectorKind) -> &'static str {
    match kind {
        EffectorKind::Gripper => "gripper",
        EffectorKind::Suction => "suction cup",
    }
}
