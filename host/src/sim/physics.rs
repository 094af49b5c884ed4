//! The rapier3d world behind the scene: fixed tables and obstacles, pieces as dynamic
//! boxes, a held piece as a kinematic body that follows the tool, and the robot's
//! bodies, where it stands when physics runs, as fixed solids a piece can land on.
//!
//! Settings (chosen so that a three-row wall of 0.2 m bricks settles to well under
//! 1 mm, see the tests in sim/mod.rs): a 1/250 s step solved in 6 substeps (rapier runs
//! one per solver iteration, so the solver's cost follows substeps per simulated second;
//! 1/500 s × 4 took a third longer on the foam tower for the same result within 0.06 mm
//! on every task, 1/250 s × 4 let the foam tower drift 0.5 mm), contacts stiffened to a
//! 200 Hz natural frequency (rapier's default is 30 Hz, which lets stacks sag by
//! millimetres), friction 0.7, no restitution. The rest windows are in seconds, so they
//! do not follow the step.

use rapier3d_f64::parry::query::intersection_test;
use rapier3d_f64::prelude::{
    ColliderBuilder, ColliderHandle, IntegrationParameters, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle,
    RigidBodyType, SpringCoefficients,
};

use crate::geometry::{Form, Transform, Vec3};

/// Simulation step, seconds.
pub const TIME_STEP_S: f64 = 1.0 / 250.0;
const CONTACT_FREQUENCY_HZ: f64 = 200.0;
const SOLVER_ITERATIONS: usize = 6;
const FRICTION: f64 = 0.7;

/// Below these speeds (m/s, rad/s) a piece counts as at rest.
const REST_LINEAR_SPEED: f64 = 1e-3;
const REST_ANGULAR_SPEED: f64 = 1e-2;
/// How long every piece must stay at rest before the world counts as settled, seconds.
const REST_S: f64 = 0.05;
/// How long at rest ends the stability run early, seconds.
const EQUILIBRIUM_S: f64 = 0.2;
/// [`REST_S`] and [`EQUILIBRIUM_S`] in steps.
const REST_STEPS: usize = (REST_S / TIME_STEP_S + 0.5) as usize;
const EQUILIBRIUM_STEPS: usize = (EQUILIBRIUM_S / TIME_STEP_S + 0.5) as usize;

/// The physics of one run.
pub struct Physics {
    world: PhysicsWorld,
    /// Steps taken so far: the host's work, metered per run (see work.rs).
    steps: u64,
    /// The robot's bodies as they stood when physics last ran.
    robot: Vec<ColliderHandle>,
}

impl Physics {
    pub fn new() -> Self {
        let mut world = PhysicsWorld::new();
        world.gravity = Vec3::new(0.0, 0.0, -9.81);
        world.integration_parameters = IntegrationParameters {
            dt: TIME_STEP_S,
            contact_softness: SpringCoefficients::new(CONTACT_FREQUENCY_HZ, 10.0),
            static_contact_softness: SpringCoefficients::new(2.0 * CONTACT_FREQUENCY_HZ, 10.0),
            num_solver_iterations: SOLVER_ITERATIONS,
            ..IntegrationParameters::default()
        };
        Self { world, steps: 0, robot: Vec::new() }
    }

    /// Puts the robot's bodies where it stands now (each a pose and a form), in place of
    /// where they stood before, leaving out any that overlaps the piece `letting_go`
    /// (the jaws or the cup that held it: they open or stop sucking as it is let go).
    pub fn place_robot(&mut self, bodies: &[(Transform, Form)], letting_go: Option<RigidBodyHandle>) {
        let PhysicsWorld { colliders, bodies: rigid, islands, soft_bodies, .. } = &mut self.world;
        for handle in self.robot.drain(..) {
            colliders.remove(handle, islands, rigid, soft_bodies, true);
        }
        let piece = letting_go.and_then(|handle| rigid.get(handle)).and_then(|body| {
            let collider = body.colliders().first().and_then(|&c| colliders.get(c))?;
            Some((*collider.position(), collider.shared_shape().clone()))
        });
        for (pose, form) in bodies {
            let builder = match *form {
                Form::Capsule { a, b, radius } => ColliderBuilder::capsule_from_endpoints(a, b, radius).position(*pose),
                Form::Cuboid { half } => ColliderBuilder::cuboid(half.x, half.y, half.z).position(*pose),
            };
            let collider = builder.friction(FRICTION).restitution(0.0).build();
            let overlaps = piece.as_ref().is_some_and(|(at, shape)| {
                intersection_test(collider.position(), collider.shape(), at, shape.as_ref())
                    .is_ok_and(|r| r.intersecting)
            });
            if !overlaps {
                self.robot.push(colliders.insert(collider));
            }
        }
    }

    /// Steps taken since the world was made.
    pub fn steps_taken(&self) -> u64 {
        self.steps
    }

    fn step(&mut self) {
        self.world.step();
        self.steps += 1;
    }

    /// Adds a fixed box (a table, an obstacle, the floor) with centre `pose`.
    pub fn add_fixed_box(&mut self, pose: &Transform, half_extents: Vec3) {
        let collider = ColliderBuilder::cuboid(half_extents.x, half_extents.y, half_extents.z)
            .position(*pose)
            .friction(FRICTION)
            .restitution(0.0)
            .build();
        self.world.colliders.insert(collider);
    }

    /// Adds a dynamic box of `mass_kg` with centre `pose`.
    pub fn add_piece(&mut self, pose: &Transform, half_extents: Vec3, mass_kg: f64) -> RigidBodyHandle {
        let body = RigidBodyBuilder::dynamic().pose(*pose).build();
        let handle = self.world.bodies.insert(body);
        let collider = ColliderBuilder::cuboid(half_extents.x, half_extents.y, half_extents.z)
            .mass(mass_kg)
            .friction(FRICTION)
            .restitution(0.0)
            .build();
        let PhysicsWorld { colliders, bodies, .. } = &mut self.world;
        colliders.insert_with_parent(collider, handle, bodies);
        handle
    }

    /// Where a piece is now.
    pub fn pose_of(&self, handle: RigidBodyHandle) -> Option<Transform> {
        self.world.bodies.get(handle).map(|body| *body.position())
    }

    /// Takes a piece out of the dynamics: it goes where the tool puts it.
    pub fn hold(&mut self, handle: RigidBodyHandle) {
        if let Some(body) = self.world.bodies.get_mut(handle) {
            body.set_body_type(RigidBodyType::KinematicPositionBased, true);
        }
    }

    /// Moves a held piece.
    pub fn place_held(&mut self, handle: RigidBodyHandle, pose: &Transform) {
        if let Some(body) = self.world.bodies.get_mut(handle) {
            body.set_position(*pose, true);
        }
    }

    /// Gives a held piece back to the dynamics, at rest.
    pub fn release(&mut self, handle: RigidBodyHandle) {
        if let Some(body) = self.world.bodies.get_mut(handle) {
            body.set_body_type(RigidBodyType::Dynamic, true);
            body.set_linvel(Vec3::ZERO, true);
            body.set_angvel(Vec3::ZERO, true);
        }
    }

    /// Steps until every piece is at rest, or `max_s` of simulated time has passed.
    /// Returns the simulated time taken.
    pub fn settle(&mut self, max_s: f64) -> f64 {
        let max_steps = (max_s / TIME_STEP_S).ceil() as usize;
        let mut at_rest = 0;
        for step in 1..=max_steps {
            self.step();
            at_rest = if self.all_at_rest() { at_rest + 1 } else { 0 };
            if at_rest >= REST_STEPS {
                return step as f64 * TIME_STEP_S;
            }
        }
        max_steps as f64 * TIME_STEP_S
    }

    /// Steps for up to `seconds` of simulated time, stopping early once every piece has
    /// rested for [`EQUILIBRIUM_STEPS`]: a structure that is not in equilibrium picks up
    /// speed far faster than that (a brick tipping over an edge turns faster than the
    /// rest threshold within a few steps), so nothing would change afterwards.
    pub fn run_for(&mut self, seconds: f64) {
        let mut at_rest = 0;
        for _ in 0..(seconds / TIME_STEP_S).ceil() as usize {
            self.step();
            at_rest = if self.all_at_rest() { at_rest + 1 } else { 0 };
            if at_rest >= EQUILIBRIUM_STEPS {
                return;
            }
        }
    }

    fn all_at_rest(&self) -> bool {
        self.world.bodies.iter().all(|(_, body)| {
            !body.is_dynamic()
                || body.is_sleeping()
                || (body.linvel().length() < REST_LINEAR_SPEED && body.angvel().length() < REST_ANGULAR_SPEED)
        })
    }
}

impl Default for Physics {
    fn default() -> Self {
        Self::new()
    }
}
