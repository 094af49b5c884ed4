//! An example skill: laying a straight course of pieces, each picked and placed with a
//! safe approach and retreat along the tool axis. A Python program loaded with
//! `mortar run TASK --program prog.py --skill course_skill.wasm` calls
//! `lay_course(["brick_1", "brick_2", "brick_3"], 1, 0.3)`.
//!
//! A skill exports two functions (the `skill` world): `functions` describes what it
//! offers (names, parameters, docs, which join the prompts' API library) and `call`
//! runs one of them.

wit_bindgen::generate!({
    world: "skill",
    path: "wit",
});

use mortar::robot::skill_types::Parameter;
use mortar::robot::types::{ActionError, Pose};
use mortar::robot::{arm, effector, perception};

struct CourseSkill;

impl Guest for CourseSkill {
    fn functions() -> Vec<FunctionInfo> {
        vec![FunctionInfo {
            name: "lay_course".into(),
            params: vec![
                parameter("pieces", "list of piece names, in laying order"),
                parameter("first_order", "assembly order of the first piece; the others follow one by one"),
                parameter("safe_distance", "approach and retreat height above pick and place, metres"),
            ],
            doc: "Lays the pieces one after another: for each, checks the gripper, approaches its pick \
                  pose from safe_distance above, grasps, retreats, approaches its place pose (assembly \
                  order first_order, first_order + 1, ...) from the same height, releases and retreats. \
                  Returns the number of pieces laid."
                .into(),
        }]
    }

    fn call(name: String, args: Vec<Value>) -> Result<Value, String> {
        match name.as_str() {
            "lay_course" => {
                let [pieces, first_order, safe_distance] = args.as_slice() else {
                    return Err(format!("lay_course takes 3 arguments, got {}", args.len()));
                };
                let Value::Texts(pieces) = pieces else {
                    return Err("pieces must be a list of piece names".into());
                };
                let Value::Integer(first_order) = first_order else {
                    return Err("first_order must be an integer".into());
                };
                let safe_distance = number(safe_distance).ok_or("safe_distance must be a number")?;
                if !(0.0..=1.0).contains(&safe_distance) {
                    return Err(format!("safe_distance must be between 0 and 1 m, got {safe_distance}"));
                }
                lay_course(pieces, *first_order, safe_distance).map_err(describe)?;
                Ok(Value::Integer(pieces.len() as i64))
            }
            other => Err(format!("this skill has no function '{other}'")),
        }
    }
}

/// Lays `pieces` in order, the first at assembly order `first_order`.
fn lay_course(pieces: &[String], first_order: i64, safe_distance: f64) -> Result<(), ActionError> {
    for (offset, name) in pieces.iter().enumerate() {
        arm::go_home()?;
        effector::check_gripper()?;
        let pick = perception::get_pick_position(name)?;
        arm::move_to(above(pick, safe_distance))?;
        arm::move_to(pick)?;
        effector::close_gripper()?;
        arm::move_to(above(pick, safe_distance))?;

        let place = perception::get_place_position(first_order + offset as i64, name)?;
        arm::move_to(above(place, safe_distance))?;
        arm::move_to(place)?;
        effector::open_gripper()?;
        arm::move_to(above(place, safe_distance))?;
    }
    Ok(())
}

fn above(pose: Pose, height: f64) -> Pose {
    Pose { z: pose.z + height, ..pose }
}

fn number(value: &Value) -> Option<f64> {
    match value {
        Value::Number(number) => Some(*number),
        Value::Integer(number) => Some(*number as f64),
        _ => None,
    }
}

fn parameter(name: &str, description: &str) -> Parameter {
    Parameter { name: name.into(), description: description.into() }
}

/// A refused action as the calling program sees it.
fn describe(error: ActionError) -> String {
    let (case, message) = match error {
        ActionError::UnknownObject(m) => ("unknown object", m),
        ActionError::Unreachable(m) => ("unreachable", m),
        ActionError::Collision(m) => ("collision", m),
        ActionError::LimitExceeded(m) => ("limit exceeded", m),
        ActionError::InvalidArgument(m) => ("invalid argument", m),
        ActionError::NotSupported(m) => ("not supported", m),
        ActionError::GraspFailed(m) => ("grasp failed", m),
    };
    format!("refused ({case}): {message}")
}

export!(CourseSkill);
