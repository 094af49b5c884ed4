//! The work cell: the robot, the world and the clock. Every action a program asks
//! for is planned by the robot, checked by the safety policy, applied to the world and
//! written to the trace here, in one place.

mod grasp_angle;
pub mod trace;

use crate::action::{Action, ActionError, ActionErrorKind, ActionValue};
use crate::geometry::{Pose, Position, Vec3};
use crate::policy::{self, collision};
use crate::robot::base::{PathError, RobotExtent, blocked_regions, plan_path};
use crate::robot::{Configuration, ContactMode, EffectorKind, Plan, Robot, energy};
use crate::sim::{FLOOR, Fixture, World};
use crate::task::{PersonStep, Task};
use crate::work::WorkMeter;
use grasp_angle::grasp_misalignment_deg;
use trace::{CallSite, Effect, RobotState, TraceEntry};

/// How long the world runs on after the program, to see whether the structure stands.
pub const STABILITY_RUN_S: f64 = 2.0;

/// What an action did besides its return value.
struct Done {
    value: ActionValue,
    duration_s: f64,
    /// Mechanical work of the drives (through their efficiency), joules.
    work_j: f64,
    effect: Option<Effect>,
    /// A motion's planned configurations, start to end.
    path: Vec<Configuration>,
}

impl Done {
    fn value(value: ActionValue) -> Self {
        Self { value, duration_s: 0.0, work_j: 0.0, effect: None, path: Vec::new() }
    }

    fn took(duration_s: f64) -> Self {
        Self { value: ActionValue::Nothing, duration_s, work_j: 0.0, effect: None, path: Vec::new() }
    }
}

/// The cell as the run found it: the robot and every piece, for the replay's first frame.
#[derive(Clone, Debug)]
pub struct Start {
    pub robot: RobotState,
    pub pieces: Vec<Pose>,
    /// The floor, tables and obstacles (they never move).
    pub fixtures: Vec<Fixture>,
}

/// How far a piece moved while the world ran on after the program.
#[derive(Clone, Debug, PartialEq)]
pub struct Drift {
    pub object: String,
    pub displacement_mm: f64,
    pub rotation_deg: f64,
}

/// The person of a collaborative task: their zone and the steps they have left.
struct Person {
    zone_center: Vec3,
    zone_half: Vec3,
    steps: Vec<PersonStep>,
    done: usize,
}

/// A motion planned at the primitive level, waiting for `execute`.
struct PendingPlan {
    plan: Plan,
    /// Whether it is a straight-line (Cartesian) path.
    cartesian: bool,
}

/// Robot, world, simulated clock and trace of one run.
pub struct Cell {
    pub robot: Robot,
    /// Which of the robot's own bodies the safety policy tests against each other:
    /// worked out once, from the robot's description.
    own_pairs: policy::self_collision::SelfPairs,
    pub world: World,
    targets: Vec<(i64, String, Pose)>,
    person: Option<Person>,
    pending: Option<PendingPlan>,
    /// The primitive level's velocity scaling of arm motions, in (0, 1].
    velocity_scaling: f64,
    clock_s: f64,
    trace: Vec<TraceEntry>,
    drift: Option<Vec<Drift>>,
    /// The host's work for the run: planning, sweeps, physics (see work.rs).
    work: WorkMeter,
    start: Start,
    /// Where the policy stopped the motion of the action being performed, if it did.
    stopped: Option<policy::Refusal>,
}

impl Cell {
    /// A fresh cell laid out as the task says.
    pub fn new(task: &Task) -> Self {
        let targets = task.file.targets.iter().map(|t| (t.order, t.object.clone(), Pose::from_array(t.pose))).collect();
        let person = task.file.collaboration.as_ref().map(|c| Person {
            zone_center: Vec3::from(c.zone_center),
            zone_half: Vec3::from(c.zone_size) / 2.0,
            steps: c.steps.clone(),
            done: 0,
        });
        let robot = Robot::new(task.robot.clone());
        let world = World::from_task(&task.file);
        let start =
            Start { robot: robot_state(&robot, &world), pieces: piece_poses(&world), fixtures: world.fixtures.clone() };
        let own_pairs = policy::self_collision::SelfPairs::new(&robot, &robot.configuration());
        Self {
            own_pairs,
            robot,
            world,
            start,
            stopped: None,
            targets,
            person,
            pending: None,
            velocity_scaling: 1.0,
            clock_s: 0.0,
            trace: Vec::new(),
            drift: None,
            work: WorkMeter::unlimited(),
        }
    }

    /// The cell with the host's work for the run metered by `work`.
    pub fn with_work(mut self, work: WorkMeter) -> Self {
        self.work = work;
        self
    }

    /// The host's work for the run so far.
    pub fn work(&self) -> &WorkMeter {
        &self.work
    }

    /// Simulated time since the start, seconds.
    pub fn clock_s(&self) -> f64 {
        self.clock_s
    }

    pub fn trace(&self) -> &[TraceEntry] {
        &self.trace
    }

    /// The robot and the pieces before the first action.
    pub fn start(&self) -> &Start {
        &self.start
    }

    /// The pieces' drift in the stability run, once [`finish`](Self::finish) ran.
    pub fn drift(&self) -> Option<&[Drift]> {
        self.drift.as_deref()
    }

    /// Ends the run: physics runs on and every piece's drift is recorded.
    pub fn finish(&mut self) {
        let before: Vec<Pose> = self.world.pieces.iter().map(|p| p.pose).collect();
        self.robot_into_physics();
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
    /// An action stopped by the host's work limits is not recorded (it did not happen)
    /// and its error ([`ActionErrorKind::HostLimit`]) ends the run; the physics an action
    /// made is charged after it.
    pub fn perform(&mut self, action: Action, site: CallSite) -> Result<ActionValue, ActionError> {
        let start_s = self.clock_s;
        let tool_before = self.robot.tool_pose();
        let power_before = self.standing_power_w();
        let steps_before = self.world.physics_steps();
        let pieces_before = piece_poses(&self.world);
        self.stopped = None;
        let result = self.execute(&action);
        if let Err(error) = &result
            && error.kind == ActionErrorKind::HostLimit
        {
            return Err(error.clone());
        }
        let stopped = self.stopped.take();
        let (outcome, value, duration_s, work_j, effect, path, contact) = match result {
            Ok(done) => (Ok(()), Ok(done.value), done.duration_s, done.work_j, done.effect, done.path, None),
            Err(error) => {
                let (path, contact) = stopped.map(|s| (s.swept, s.contact.map(|c| *c))).unwrap_or_default();
                (Err(error.clone()), Err(error), 0.0, 0.0, None, path, contact)
            }
        };
        let pieces_after = piece_poses(&self.world);
        let held = self.world.held_index();
        let moved = pieces_before.iter().zip(&pieces_after).enumerate().any(|(i, (a, b))| Some(i) != held && a != b);
        self.clock_s += duration_s;
        // A take-off hovers from its start, a landing until its end: the higher power counts.
        let energy_j = work_j + power_before.max(self.standing_power_w()) * duration_s;
        let tool_after = self.robot.tool_pose();
        self.trace.push(TraceEntry {
            line: site.line,
            skill: site.skill,
            action: action.for_trace(),
            outcome,
            effect,
            tool_before,
            tool_after,
            start_s,
            duration_s,
            energy_j,
            robot_after: robot_state(&self.robot, &self.world),
            path,
            contact,
            pieces_after: moved.then_some(pieces_after),
        });
        self.work.charge(self.world.physics_steps() - steps_before)?;
        value
    }

    /// Records an action refused before it reached the robot (its values were over the
    /// caps where they entered); returns the refusal.
    pub fn refuse(&mut self, action: Action, site: CallSite, error: ActionError) -> ActionError {
        let tool = self.robot.tool_pose();
        self.trace.push(TraceEntry {
            line: site.line,
            skill: site.skill,
            action: action.for_trace(),
            outcome: Err(error.clone()),
            effect: None,
            tool_before: tool,
            tool_after: tool,
            start_s: self.clock_s,
            duration_s: 0.0,
            energy_j: 0.0,
            robot_after: robot_state(&self.robot, &self.world),
            path: Vec::new(),
            contact: None,
            pieces_after: None,
        });
        error
    }

    /// Charges `bytes` of a program's input to the run's work.
    pub fn charge_input(&mut self, bytes: usize) -> Result<(), ActionError> {
        self.work.charge_bytes(bytes)
    }

    /// A plan, its configurations charged to the run's work (each one an inverse
    /// kinematics solve or an interpolation).
    fn charged(&mut self, plan: Plan) -> Result<Plan, ActionError> {
        self.work.charge(plan.waypoints.len() as u64)?;
        Ok(plan)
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
                let plan = self.robot.plan_linear("move_to", target, None)?;
                let plan = self.charged(plan)?;
                self.arm_motion(plan)
            }
            Action::MoveJoints(target) => {
                check_pose(target)?;
                let plan = self.robot.plan_joints_to(target)?;
                let plan = self.charged(plan)?;
                self.arm_motion(plan)
            }
            Action::GoHome => {
                let plan = self.robot.plan_home()?;
                let plan = self.charged(plan)?;
                self.arm_motion(plan)
            }
            Action::SlideTo(target) | Action::LiftTo(target) => {
                check_pose(target)?;
                let mode = if matches!(action, Action::SlideTo(_)) { ContactMode::Slide } else { ContactMode::Lift };
                let plan = self.robot.plan_contact(mode, target)?;
                let plan = self.charged(plan)?;
                self.arm_motion(plan)
            }
            Action::GetCurrentPose => Ok(Done::value(ActionValue::Pose(self.robot.tool_pose()))),
            Action::GetCurrentJoints => {
                self.robot.arm_for("get_current_joints")?;
                Ok(Done::value(ActionValue::Numbers(self.robot.joints.to_vec())))
            }
            Action::SetVelocityScaling(factor) => {
                if !(*factor > 0.0 && *factor <= 1.0) {
                    return Err(ActionError::invalid_argument(format!(
                        "set_max_velocity_scaling_factor(): the factor must be in (0, 1], got {factor}"
                    )));
                }
                let slowest = crate::action::MIN_VELOCITY_SCALING;
                if *factor < slowest {
                    return Err(ActionError::invalid_argument(format!(
                        "set_max_velocity_scaling_factor(): the factor must be at least {slowest} (slower, a motion takes forever), got {}",
                        crate::action::shown(*factor)
                    )));
                }
                self.velocity_scaling = *factor;
                Ok(Done::value(ActionValue::Nothing))
            }
            Action::PlanToPose(target) => {
                check_pose(target)?;
                let plan = self.robot.plan_joints_to(target)?;
                let plan = self.charged(plan)?;
                self.keep_plan(plan, false)
            }
            Action::PlanToJoints(joints) => {
                let joints: [f64; 6] = joints.as_slice().try_into().map_err(|_| {
                    ActionError::invalid_argument(format!("plan_to_joints(): six joint values, got {}", joints.len()))
                })?;
                crate::geometry::check_finite(&joints.map(|v| ("joint value", v)))
                    .map_err(ActionError::invalid_argument)?;
                let plan = self.robot.plan_joints("plan_to_joints", joints)?;
                let plan = self.charged(plan)?;
                self.keep_plan(plan, false)
            }
            Action::ComputeCartesianPath(waypoints) => self.cartesian_path(waypoints),
            Action::Execute => self.execute_pending(),
            Action::IsHolding => Ok(Done::value(ActionValue::Flag(self.world.held().is_some()))),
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
                policy::check_gripper_opening(&self.robot, &self.world, &mut self.work)?;
                self.robot.gripper_closed = false;
                Ok(self.release())
            }
            Action::TurnOffSuctionPump => {
                self.require_effector(action, EffectorKind::Suction)?;
                self.robot.suction_on = false;
                Ok(self.release())
            }
            Action::NavigateTo(goal) => self.navigate(goal),
            Action::FlyTo(target) => self.fly(target),
            Action::TakeOff => self.take_off(),
            Action::Land => self.land(),
            Action::WaitForSignal => self.wait_for_signal(),
            Action::MalformedCall { message, .. } => Err(ActionError::invalid_argument(message.clone())),
            Action::Sleep(seconds) => {
                let longest = crate::action::MAX_WAIT_S;
                if !(0.0..=longest).contains(seconds) {
                    return Err(ActionError::invalid_argument(format!(
                        "sleep(): the time must be from 0 to {longest} seconds (an hour); got {}",
                        crate::action::shown(*seconds)
                    )));
                }
                Ok(Done::took(*seconds))
            }
        }
    }

    /// An arm motion at the primitive level's velocity scaling.
    fn arm_motion(&mut self, mut plan: Plan) -> Result<Done, ActionError> {
        plan.duration_s /= self.velocity_scaling;
        self.execute_plan(plan, &[])
    }

    /// Checks a primitive-level plan against the scene and keeps it for `execute`;
    /// returns its duration.
    fn keep_plan(&mut self, plan: Plan, cartesian: bool) -> Result<Done, ActionError> {
        self.sweep(&plan)?;
        let duration = plan.duration_s / self.velocity_scaling;
        self.pending = Some(PendingPlan { plan, cartesian });
        Ok(Done::value(ActionValue::Number(duration)))
    }

    /// Plans straight segments through `waypoints` as far as they can be followed and
    /// keeps that part; returns the fraction of the path's length it covers.
    fn cartesian_path(&mut self, waypoints: &[Pose]) -> Result<Done, ActionError> {
        if waypoints.is_empty() {
            return Err(ActionError::invalid_argument("compute_cartesian_path(): no waypoints"));
        }
        for (i, waypoint) in waypoints.iter().enumerate() {
            waypoint
                .check_finite()
                .map_err(|problem| ActionError::invalid_argument(format!("waypoint {i}: {problem}")))?;
        }
        let start = self.robot.tool_pose().position();
        let lengths: Vec<f64> = std::iter::once(start)
            .chain(waypoints.iter().map(Pose::position))
            .collect::<Vec<_>>()
            .windows(2)
            .map(|w| w[0].distance(&w[1]))
            .collect();
        let total: f64 = lengths.iter().sum();
        let mut probe = self.robot.clone();
        let mut path: Option<Plan> = None;
        let mut followed = 0.0;
        for (waypoint, length) in waypoints.iter().zip(&lengths) {
            // A segment that cannot be followed ends the path; the host's limits end the run.
            let Ok(segment) = probe.plan_linear("compute_cartesian_path", waypoint, None) else {
                break;
            };
            self.work.charge(segment.waypoints.len() as u64)?;
            match policy::check_plan(&probe, &segment, &self.world, &self.own_pairs, &mut self.work) {
                Ok(()) => {}
                Err(error) if error.kind == ActionErrorKind::HostLimit => return Err(error),
                Err(_) => break,
            }
            probe.apply(&segment);
            followed += length;
            path = Some(match path {
                None => segment,
                Some(mut joined) => {
                    joined.waypoints.extend(segment.waypoints.into_iter().skip(1));
                    joined.duration_s += segment.duration_s;
                    joined
                }
            });
        }
        let fraction = if total > 0.0 {
            followed / total
        } else if path.is_some() {
            1.0
        } else {
            0.0
        };
        self.pending = path.map(|plan| PendingPlan { plan, cartesian: true });
        Ok(Done::value(ActionValue::Number(fraction)))
    }

    /// Runs the kept plan, checked again against the scene as it is now.
    fn execute_pending(&mut self) -> Result<Done, ActionError> {
        let Some(PendingPlan { plan, cartesian }) = self.pending.take() else {
            return Err(ActionError::new(
                ActionErrorKind::NotSupported,
                "execute(): nothing is planned; call plan_to_pose, plan_to_joints or compute_cartesian_path first",
            ));
        };
        if plan.waypoints.first() != Some(&self.robot.configuration()) {
            return Err(ActionError::new(
                ActionErrorKind::NotSupported,
                "execute(): the plan no longer starts where the robot is (it moved since it was planned)",
            ));
        }
        let done = self.arm_motion(plan)?;
        Ok(Done { effect: Some(Effect::Executed { cartesian }), ..done })
    }

    /// What the robot draws now while standing or hovering, watts.
    fn standing_power_w(&self) -> f64 {
        energy::standing_power_w(&self.robot, self.world.held().map_or(0.0, |piece| piece.mass_kg))
    }

    /// Drives the base around the scene to stand at `goal`.
    fn navigate(&mut self, goal: &Position) -> Result<Done, ActionError> {
        goal.check_finite().map_err(ActionError::invalid_argument)?;
        let Some(base) = self.robot.description.base.clone() else {
            return Err(self.robot.not_a("mobile manipulator", "navigate_to"));
        };
        let start = [self.robot.base.x, self.robot.base.y];
        let bodies = policy::collision::robot_bodies(&self.robot, &self.robot.configuration(), &self.world);
        let centre = self.robot.base.with_z(0.0);
        let parts = policy::collision::bounding_boxes(&bodies, policy::collision::BASE)
            .into_iter()
            .map(|(low, high)| (low - centre, high - centre))
            .collect();
        let extent = RobotExtent { base_half: base.footprint_m.map(|v| v / 2.0), deck_height: base.height_m, parts };
        let scene = self.world.solid_boxes().filter(|(name, _)| *name != FLOOR);
        let obstacles = blocked_regions(scene, &extent);
        let half = [0.0, 0.0];
        let unreachable = |message: String| ActionError::new(ActionErrorKind::Unreachable, message);
        let legs = plan_path(start, [goal.x, goal.y], half, base.clearance_m, base.grid_m, &obstacles, &mut self.work).map_err(
            |error| match error {
                PathError::GoalBlocked(name) => unreachable(format!(
                    "the base cannot stand at [{:.3}, {:.3}]: it would come within {} m of {name}",
                    goal.x, goal.y, base.clearance_m
                )),
                PathError::StartBlocked(name) => ActionError::new(
                    ActionErrorKind::Collision,
                    format!("the robot touches {name} where it stands (its base, or its arm or load at that height); lift the arm clear before driving"),
                ),
                PathError::Stopped(error) => error,
                PathError::NoPath => unreachable(format!(
                    "no collision-free way for the base from [{:.3}, {:.3}] to [{:.3}, {:.3}]",
                    start[0], start[1], goal.x, goal.y
                )),
            },
        )?;
        let loaded = self.world.held().is_some();
        let plan =
            self.robot.plan_drive(&legs, loaded).ok_or_else(|| self.robot.not_a("wheeled base", "navigate_to"))?;
        let plan = self.charged(plan)?;
        self.execute_plan(plan, &legs)
    }

    /// The UAV's flight part, or a refusal naming the robot type.
    fn require_flight(&self, function: &str) -> Result<crate::robot::flight::FlightSection, ActionError> {
        self.robot.description.flight.clone().ok_or_else(|| self.robot.not_a("UAV", function))
    }

    /// Flies the UAV's tool centre point to `target` in a straight line.
    fn fly(&mut self, target: &Position) -> Result<Done, ActionError> {
        target.check_finite().map_err(ActionError::invalid_argument)?;
        self.require_flight("fly_to")?;
        if !self.robot.airborne {
            return Err(ActionError::new(
                ActionErrorKind::NotSupported,
                "fly_to() needs the UAV in the air; call take_off() first",
            ));
        }
        let plan = self.robot.plan_flight("fly_to", self.robot.body_for_tool(target.to_vec()))?;
        let plan = self.charged(plan)?;
        self.execute_plan(plan, &[])
    }

    fn take_off(&mut self) -> Result<Done, ActionError> {
        let flight = self.require_flight("take_off")?;
        if self.robot.airborne {
            return Err(ActionError::new(ActionErrorKind::NotSupported, "take_off(): the UAV is already flying"));
        }
        let ground = self.robot.base.z - flight.landed_centre_height_m();
        let tool = self.robot.tool_transform().translation;
        let body = self.robot.body_for_tool(Vec3::new(tool.x, tool.y, ground + flight.take_off_height_m));
        let plan = self.robot.plan_flight("take_off", body)?;
        let plan = self.charged(plan)?;
        let done = self.execute_plan(plan, &[])?;
        self.robot.airborne = true;
        Ok(done)
    }

    fn land(&mut self) -> Result<Done, ActionError> {
        let flight = self.require_flight("land")?;
        if !self.robot.airborne {
            return Err(ActionError::new(ActionErrorKind::NotSupported, "land(): the UAV is not flying"));
        }
        if let Some(piece) = self.world.held() {
            return Err(ActionError::new(
                ActionErrorKind::NotSupported,
                format!("land(): the UAV holds {}; release it before landing", piece.name),
            ));
        }
        let body = self.robot.base;
        let half = [flight.body_size_m[0] / 2.0, flight.body_size_m[1] / 2.0];
        let (surface, name) = self.world.surface_below(body.x, body.y, half, body.z);
        if name != FLOOR {
            return Err(ActionError::new(
                ActionErrorKind::Unreachable,
                format!(
                    "land(): below the UAV is {name} (top at {surface:.3} m), not free floor; fly over free floor first"
                ),
            ));
        }
        let plan =
            self.robot.plan_flight("land", Vec3::new(body.x, body.y, surface + flight.landed_centre_height_m()))?;
        let plan = self.charged(plan)?;
        let done = self.execute_plan(plan, &[])?;
        self.robot.airborne = false;
        Ok(done)
    }

    /// Hands over to the person for their next step and waits for their signal.
    fn wait_for_signal(&mut self) -> Result<Done, ActionError> {
        let not_supported = |message: String| ActionError::new(ActionErrorKind::NotSupported, message);
        let Some(person) = &self.person else {
            return Err(not_supported("wait_for_signal(): no person works in this task's cell".into()));
        };
        let Some(step) = person.steps.get(person.done).cloned() else {
            return Err(not_supported(format!(
                "wait_for_signal(): the person has done all {} of their steps; no signal will come",
                person.steps.len()
            )));
        };
        let bodies = policy::collision::robot_bodies(&self.robot, &self.robot.configuration(), &self.world);
        if let Some(part) = policy::collision::inside_box(&bodies, person.zone_center, person.zone_half) {
            return Err(ActionError::new(
                ActionErrorKind::Collision,
                format!(
                    "the {part} is inside the person's zone; they do not start their step while the robot is there: move out of the zone first"
                ),
            ));
        }
        self.robot_into_physics();
        let mut placed = Vec::new();
        for name in &step.places {
            let index = self.world.piece_index(name)?;
            if self.world.held_index() == Some(index) {
                return Err(not_supported(format!(
                    "wait_for_signal(): the person cannot lay {name}: the robot holds it; put it back first"
                )));
            }
            if let Some((_, _, pose)) = self.targets.iter().find(|(_, object, _)| object == name) {
                if let Some(other) = self.world.occupant_of(index, pose) {
                    return Err(not_supported(format!(
                        "wait_for_signal(): the person cannot lay {name}: {other} lies in its place"
                    )));
                }
                self.world.set_down(index, pose);
                placed.push(name.clone());
            }
        }
        if let Some(person) = &mut self.person {
            person.done += 1;
        }
        let effect = Effect::Signalled { step: self.person.as_ref().map_or(0, |p| p.done), placed };
        Ok(Done { effect: Some(effect), ..Done::took(step.duration_s) })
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

    /// Checks the plan against the scene, then moves the robot and what it holds. `legs`
    /// are the base's corner points when it drives.
    fn execute_plan(&mut self, plan: Plan, legs: &[[f64; 2]]) -> Result<Done, ActionError> {
        self.sweep(&plan)?;
        let payload = self.world.held().map_or(0.0, |piece| piece.mass_kg);
        let work_j = energy::motion_work_j(&self.robot, &plan.waypoints, payload, legs);
        self.robot.apply(&plan);
        self.world.carry(&self.robot.tool_transform());
        Ok(Done { work_j, ..Done::took(plan.duration_s) }.along(plan.waypoints))
    }

    /// The policy's sweep of `plan`; a refusal's way is kept for the trace.
    fn sweep(&mut self, plan: &Plan) -> Result<(), ActionError> {
        policy::sweep_plan(&self.robot, plan, &self.world, &self.own_pairs, &mut self.work).map_err(|refusal| {
            let error = refusal.error.clone();
            self.stopped = Some(refusal);
            error
        })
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
        let payload = self.robot.payload_limit_kg();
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
        self.world.attach(index, &self.robot.tool_transform());
        Ok(Done { effect: Some(Effect::Grasped { object }), ..Done::took(self.actuation_time()) })
    }

    /// Lets go of the held piece, if any; the world settles.
    fn release(&mut self) -> Done {
        self.robot_into_physics();
        let effect = match self.world.release() {
            Some(released) => Effect::Released {
                object: released.object,
                settled_mm: released.settled_m * 1000.0,
                gap_mm: released.gap_m * 1000.0,
            },
            None => Effect::Opened,
        };
        Done { effect: Some(effect), ..Done::took(self.actuation_time()) }
    }

    /// The robot's bodies, where it stands, into the physics that runs next.
    fn robot_into_physics(&mut self) {
        let outlines =
            collision::robot_outlines(&self.robot, &self.robot.configuration(), None, self.robot.gripper_closed);
        let bodies: Vec<_> = outlines.iter().map(|outline| (outline.pose, outline.form)).collect();
        self.world.place_robot(&bodies);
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
}

impl Done {
    /// The same, having moved the robot along `path`.
    fn along(self, path: Vec<Configuration>) -> Self {
        Self { path, ..self }
    }
}

/// The robot's configuration and what its tool holds, now.
fn robot_state(robot: &Robot, world: &World) -> RobotState {
    RobotState { config: robot.configuration(), held: world.held_state(), gripper_closed: robot.gripper_closed }
}

/// Every piece's pose, now.
fn piece_poses(world: &World) -> Vec<Pose> {
    world.pieces.iter().map(|piece| piece.pose).collect()
}

fn check_pose(pose: &Pose) -> Result<(), ActionError> {
    pose.check_finite().map_err(ActionError::invalid_argument)
}

fn effector_word(kind: EffectorKind) -> &'static str {
    match kind {
        EffectorKind::Gripper => "gripper",
        EffectorKind::Suction => "suction cup",
    }
}
