//! The robot functions a Python script can call, with the paper's names, and their
//! dispatch to the WIT imports. This table is the one place that lists them.

use monty_types::{ExcType, MontyException, MontyObject};

use crate::convert;
use crate::mortar::robot::types::ActionError;
use crate::mortar::robot::{arm, collaboration, effector, mobility, motion, perception};

/// What kind of value a parameter takes; decides the conversion and the error text.
#[derive(Clone, Copy)]
enum Kind {
    Name,
    Order,
    Pose,
    Position,
    Number,
    Numbers,
    Poses,
}

/// One robot function as Python sees it.
struct Function {
    name: &'static str,
    params: &'static [(&'static str, Kind)],
}

const FUNCTIONS: &[Function] = &[
    Function { name: "get_area_position", params: &[("area_name", Kind::Name)] },
    Function { name: "get_pick_position", params: &[("object_name", Kind::Name)] },
    Function { name: "get_place_position", params: &[("assembly_order", Kind::Order), ("object_name", Kind::Name)] },
    Function { name: "move_to", params: &[("object_position", Kind::Pose)] },
    Function { name: "move_joints", params: &[("object_position", Kind::Pose)] },
    Function { name: "go_home", params: &[] },
    Function { name: "slide_to", params: &[("target", Kind::Pose)] },
    Function { name: "lift_to", params: &[("target", Kind::Pose)] },
    Function { name: "is_holding", params: &[] },
    Function { name: "close_gripper", params: &[] },
    Function { name: "open_gripper", params: &[] },
    Function { name: "turn_on_suction_pump", params: &[] },
    Function { name: "turn_off_suction_pump", params: &[] },
    Function { name: "check_gripper", params: &[] },
    Function { name: "navigate_to", params: &[("area_position", Kind::Position)] },
    Function { name: "fly_to", params: &[("area_position", Kind::Position)] },
    Function { name: "take_off", params: &[] },
    Function { name: "land", params: &[] },
    Function { name: "wait_for_signal", params: &[] },
    Function { name: "get_current_pose", params: &[] },
    Function { name: "get_current_joints", params: &[] },
    Function { name: "set_max_velocity_scaling_factor", params: &[("factor", Kind::Number)] },
    Function { name: "plan_to_pose", params: &[("target", Kind::Pose)] },
    Function { name: "plan_to_joints", params: &[("joints", Kind::Numbers)] },
    Function { name: "compute_cartesian_path", params: &[("waypoints", Kind::Poses)] },
    Function { name: "execute", params: &[] },
];

/// Whether `name` is a robot function.
pub fn is_robot_function(name: &str) -> bool {
    FUNCTIONS.iter().any(|function| function.name == name)
}

/// How a call failed.
pub enum CallError {
    /// The robot refused the action, or its arguments were not valid for it.
    Action(ActionError),
    /// The arguments do not bind to the function's parameters (too many or too few, a
    /// keyword it does not take, one given twice): told to the host, which counts it as
    /// a refused argument, and raised as the TypeError Python raises, with this message.
    Unbound(String),
    /// The call itself is malformed in Python terms (arity, unknown keyword).
    Python(MontyException),
}

/// A bound argument, converted to the type its parameter takes.
enum Arg {
    Name(String),
    Order(i64),
    Pose(crate::mortar::robot::types::Pose),
    Position(crate::mortar::robot::types::Position),
    Number(f64),
    Numbers(Vec<f64>),
    Poses(Vec<crate::mortar::robot::types::Pose>),
}

/// Calls the robot function `name` with Python arguments.
pub fn call(name: &str, args: &[MontyObject], kwargs: &[(MontyObject, MontyObject)]) -> Result<MontyObject, CallError> {
    let Some(function) = FUNCTIONS.iter().find(|function| function.name == name) else {
        return Err(CallError::Python(MontyException::new(
            ExcType::NameError,
            Some(format!("name '{name}' is not defined")),
        )));
    };
    let params: Vec<&str> = function.params.iter().map(|(param, _)| *param).collect();
    let Ok(values) = bind(function.name, &params, args, kwargs) else {
        let message = unbound(function, args, kwargs);
        crate::mortar::robot::console::refused_arguments(name, &message);
        return Err(CallError::Unbound(message));
    };
    let mut converted = Vec::with_capacity(values.len());
    for ((param, kind), value) in function.params.iter().zip(&values) {
        let what = format!("argument '{param}'");
        let arg = match kind {
            Kind::Name => convert::text(value, &what).map(Arg::Name),
            Kind::Order => convert::integer(value, &what).map(Arg::Order),
            Kind::Pose => convert::pose(value).map(Arg::Pose),
            Kind::Position => convert::position(value).map(Arg::Position),
            Kind::Number => convert::number(value, &what).map(Arg::Number),
            Kind::Numbers => convert::number_list(value, &what).map(Arg::Numbers),
            Kind::Poses => convert::pose_list(value).map(Arg::Poses),
        }
        .map_err(|message| {
            // Counted by the host as its own refusals are, then raised here.
            crate::mortar::robot::console::refused_arguments(name, &message);
            CallError::Action(ActionError::InvalidArgument(message))
        })?;
        converted.push(arg);
    }
    dispatch(name, &converted).map_err(CallError::Action)
}

/// What a kind of parameter takes, for the message of a call that does not bind.
fn takes(kind: Kind) -> &'static str {
    match kind {
        Kind::Name => "a string",
        Kind::Order => "an integer",
        Kind::Pose => "a pose",
        Kind::Position => "a position",
        Kind::Number => "a number",
        Kind::Numbers => "a list of numbers",
        Kind::Poses => "a list of poses",
    }
}

/// The most keywords, and the most bytes of each, the message of a call that does not
/// bind names: it stays under the 256 bytes the host keeps of a refusal.
const SHOWN_KEYWORDS: usize = 3;
const SHOWN_KEYWORD_BYTES: usize = 32;

/// The message of a call whose arguments do not bind to `function`'s parameters, in the
/// words of the CPython guest's robot.py (`unbound`): what the function takes and what
/// the call gave, e.g. "move_to() takes 1 argument (object_position: a pose), got 0
/// positional and the keyword pose".
fn unbound(function: &Function, args: &[MontyObject], kwargs: &[(MontyObject, MontyObject)]) -> String {
    let signature = match function.params {
        [] => "no arguments".to_owned(),
        params => {
            let listed: Vec<String> = params.iter().map(|(param, kind)| format!("{param}: {}", takes(*kind))).collect();
            let plural = if params.len() == 1 { "" } else { "s" };
            format!("{} argument{plural} ({})", params.len(), listed.join(", "))
        }
    };
    let keyword = |key: &MontyObject| {
        let key = key.as_ref().as_str().map_or_else(|| convert::repr(key.as_ref()), str::to_owned);
        if key.len() <= SHOWN_KEYWORD_BYTES {
            return key;
        }
        let mut end = SHOWN_KEYWORD_BYTES;
        while !key.is_char_boundary(end) {
            end -= 1;
        }
        format!("{}…", &key[..end])
    };
    let mut keywords: Vec<String> = kwargs.iter().take(SHOWN_KEYWORDS).map(|(key, _)| keyword(key)).collect();
    if kwargs.len() > SHOWN_KEYWORDS {
        keywords.push(format!("{} more", kwargs.len() - SHOWN_KEYWORDS));
    }
    let got = match (args.len(), keywords.len()) {
        (0, 0) => "none".to_owned(),
        (positional, 0) => format!("{positional} positional"),
        (positional, 1) => format!("{positional} positional and the keyword {}", keywords[0]),
        (positional, _) => format!("{positional} positional and the keywords {}", keywords.join(", ")),
    };
    format!("{}() takes {signature}, got {got}", function.name)
}

/// Matches positional and keyword arguments to the parameters of `function`, as Python would.
pub fn bind(
    function: &str,
    params: &[&str],
    args: &[MontyObject],
    kwargs: &[(MontyObject, MontyObject)],
) -> Result<Vec<MontyObject>, MontyException> {
    let arity = params.len();
    let type_error = |message: String| MontyException::new(ExcType::TypeError, Some(message));
    if args.len() > arity {
        return Err(type_error(format!(
            "{}() takes {arity} positional argument{} but {} were given",
            function,
            if arity == 1 { "" } else { "s" },
            args.len()
        )));
    }
    let mut slots: Vec<Option<MontyObject>> = args.iter().cloned().map(Some).collect();
    slots.resize(arity, None);
    for (key, value) in kwargs {
        let Some(key) = key.as_ref().as_str() else {
            return Err(type_error(format!("{function}() keywords must be strings")));
        };
        let Some(index) = params.iter().position(|param| *param == key) else {
            return Err(type_error(format!("{function}() got an unexpected keyword argument '{key}'")));
        };
        if slots[index].is_some() {
            return Err(type_error(format!("{function}() got multiple values for argument '{key}'")));
        }
        slots[index] = Some(value.clone());
    }
    slots
        .into_iter()
        .zip(params)
        .map(|(slot, param)| {
            slot.ok_or_else(|| type_error(format!("{function}() missing required argument: '{param}'")))
        })
        .collect()
}

/// Calls the WIT import for `name` with converted arguments.
fn dispatch(name: &str, args: &[Arg]) -> Result<MontyObject, ActionError> {
    let none = |result: Result<(), ActionError>| result.map(|()| MontyObject::none());
    match (name, args) {
        ("get_area_position", [Arg::Name(area)]) => {
            perception::get_area_position(area).map(|p| convert::position_to_python(&p))
        }
        ("get_pick_position", [Arg::Name(object)]) => {
            perception::get_pick_position(object).map(|p| convert::pose_to_python(&p))
        }
        ("get_place_position", [Arg::Order(order), Arg::Name(object)]) => {
            perception::get_place_position(*order, object).map(|p| convert::pose_to_python(&p))
        }
        ("move_to", [Arg::Pose(pose)]) => none(arm::move_to(*pose)),
        ("move_joints", [Arg::Pose(pose)]) => none(arm::move_joints(*pose)),
        ("go_home", []) => none(arm::go_home()),
        ("slide_to", [Arg::Pose(pose)]) => none(arm::slide_to(*pose)),
        ("lift_to", [Arg::Pose(pose)]) => none(arm::lift_to(*pose)),
        ("is_holding", []) => Ok(MontyObject::bool(perception::is_holding())),
        ("close_gripper", []) => none(effector::close_gripper()),
        ("open_gripper", []) => none(effector::open_gripper()),
        ("turn_on_suction_pump", []) => none(effector::turn_on_suction_pump()),
        ("turn_off_suction_pump", []) => none(effector::turn_off_suction_pump()),
        ("check_gripper", []) => none(effector::check_gripper()),
        ("navigate_to", [Arg::Position(position)]) => none(mobility::navigate_to(*position)),
        ("fly_to", [Arg::Position(position)]) => none(mobility::fly_to(*position)),
        ("take_off", []) => none(mobility::take_off()),
        ("land", []) => none(mobility::land()),
        ("wait_for_signal", []) => none(collaboration::wait_for_signal()),
        ("get_current_pose", []) => Ok(convert::pose_to_python(&motion::get_current_pose())),
        ("get_current_joints", []) => motion::get_current_joints().map(|joints| convert::floats(&joints)),
        ("set_max_velocity_scaling_factor", [Arg::Number(factor)]) => {
            none(motion::set_max_velocity_scaling_factor(*factor))
        }
        ("plan_to_pose", [Arg::Pose(pose)]) => motion::plan_to_pose(*pose).map(MontyObject::float),
        ("plan_to_joints", [Arg::Numbers(joints)]) => motion::plan_to_joints(joints).map(MontyObject::float),
        ("compute_cartesian_path", [Arg::Poses(waypoints)]) => {
            motion::compute_cartesian_path(waypoints).map(MontyObject::float)
        }
        ("execute", []) => none(motion::execute()),
        _ => Err(ActionError::InvalidArgument(format!("{name}(): the interpreter has no binding for these arguments"))),
    }
}

/// The Python exception an action error raises: the type says what went wrong in
/// Python's terms, the message is the host's.
pub fn exception_for(function: &str, error: &ActionError) -> MontyException {
    let (exc_type, case, message) = match error {
        ActionError::UnknownObject(m) => (ExcType::LookupError, "unknown object", m),
        ActionError::Unreachable(m) => (ExcType::RuntimeError, "unreachable", m),
        ActionError::Collision(m) => (ExcType::RuntimeError, "collision", m),
        ActionError::LimitExceeded(m) => (ExcType::RuntimeError, "limit exceeded", m),
        ActionError::InvalidArgument(m) => (ExcType::ValueError, "invalid argument", m),
        ActionError::NotSupported(m) => (ExcType::NotImplementedError, "not supported", m),
        ActionError::GraspFailed(m) => (ExcType::RuntimeError, "grasp failed", m),
    };
    MontyException::new(exc_type, Some(format!("{function} refused ({case}): {message}")))
}
