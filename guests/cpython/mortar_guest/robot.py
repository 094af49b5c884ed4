"""The robot functions a script can call, with the paper's names, and their dispatch
to the WIT imports. The table mirrors FUNCTIONS in guests/python/src/api.rs.

A robot function binds its arguments as Python would (positional or by parameter
name; a call that does not bind is told to the host as a refused argument and raised
as a TypeError), converts them to WIT values, tells the host the calling line, calls the
import and converts the result back. A refusal (the import's `action-error`) is
raised as the Python exception `exception_for` picks.
"""

from componentize_py_types import Err
from wit_world.imports import arm, collaboration, console, effector, mobility, motion, perception
from wit_world.imports import types as wit_types

from . import convert
from .context import caller_frame

# Argument kinds: the conversion a parameter takes.
ARGUMENT = {
    "name": lambda value, what: convert.text(value, what),
    "order": lambda value, what: convert.integer(value, what),
    "pose": lambda value, what: convert.pose(value),
    "position": lambda value, what: convert.position(value),
    "number": lambda value, what: convert.number(value, what),
    "numbers": lambda value, what: convert.number_list(value, what),
    "poses": lambda value, what: convert.pose_list(value),
}

# What a parameter of each kind takes, for the message of a call that does not bind.
TAKES = {
    "name": "a string",
    "order": "an integer",
    "pose": "a pose",
    "position": "a position",
    "number": "a number",
    "numbers": "a list of numbers",
    "poses": "a list of poses",
}

# The most keywords, and the most bytes of each, the message of a call that does not
# bind names: it stays under the 256 bytes the host keeps of a refusal.
SHOWN_KEYWORDS = 3
SHOWN_KEYWORD_BYTES = 32

# Result kinds: what the import returns, as the script sees it.
RESULT = {
    "none": lambda value: None,
    "bool": bool,
    "float": float,
    "floats": convert.floats,
    "pose": convert.pose_to_python,
    "position": convert.position_to_python,
}

# name, import, ((parameter, kind), ...), result kind
FUNCTIONS = (
    ("get_area_position", perception.get_area_position, (("area_name", "name"),), "position"),
    ("get_pick_position", perception.get_pick_position, (("object_name", "name"),), "pose"),
    ("get_place_position", perception.get_place_position, (("assembly_order", "order"), ("object_name", "name")), "pose"),
    ("move_to", arm.move_to, (("object_position", "pose"),), "none"),
    ("move_joints", arm.move_joints, (("object_position", "pose"),), "none"),
    ("go_home", arm.go_home, (), "none"),
    ("slide_to", arm.slide_to, (("target", "pose"),), "none"),
    ("lift_to", arm.lift_to, (("target", "pose"),), "none"),
    ("is_holding", perception.is_holding, (), "bool"),
    ("close_gripper", effector.close_gripper, (), "none"),
    ("open_gripper", effector.open_gripper, (), "none"),
    ("turn_on_suction_pump", effector.turn_on_suction_pump, (), "none"),
    ("turn_off_suction_pump", effector.turn_off_suction_pump, (), "none"),
    ("check_gripper", effector.check_gripper, (), "none"),
    ("navigate_to", mobility.navigate_to, (("area_position", "position"),), "none"),
    ("fly_to", mobility.fly_to, (("area_position", "position"),), "none"),
    ("take_off", mobility.take_off, (), "none"),
    ("land", mobility.land, (), "none"),
    ("wait_for_signal", collaboration.wait_for_signal, (), "none"),
    ("get_current_pose", motion.get_current_pose, (), "pose"),
    ("get_current_joints", motion.get_current_joints, (), "floats"),
    ("set_max_velocity_scaling_factor", motion.set_max_velocity_scaling_factor, (("factor", "number"),), "none"),
    ("plan_to_pose", motion.plan_to_pose, (("target", "pose"),), "float"),
    ("plan_to_joints", motion.plan_to_joints, (("joints", "numbers"),), "float"),
    ("compute_cartesian_path", motion.compute_cartesian_path, (("waypoints", "poses"),), "float"),
    ("execute", motion.execute, (), "none"),
)

# action-error case: (exception type, words in the message)
REFUSALS = {
    wit_types.ActionError_UnknownObject: (LookupError, "unknown object"),
    wit_types.ActionError_Unreachable: (RuntimeError, "unreachable"),
    wit_types.ActionError_Collision: (RuntimeError, "collision"),
    wit_types.ActionError_LimitExceeded: (RuntimeError, "limit exceeded"),
    wit_types.ActionError_InvalidArgument: (ValueError, "invalid argument"),
    wit_types.ActionError_NotSupported: (NotImplementedError, "not supported"),
    wit_types.ActionError_GraspFailed: (RuntimeError, "grasp failed"),
}

# The attribute of a refusal exception that carries its WIT action-error.
ACTION_ERROR = "_mortar_action_error"


def bind(function, params, args, kwargs):
    """Matches positional and keyword arguments to `params`, as Python would, with the
    Monty tier's TypeError texts."""
    arity = len(params)
    if len(args) > arity:
        plural = "" if arity == 1 else "s"
        raise TypeError(f"{function}() takes {arity} positional argument{plural} but {len(args)} were given")
    slots = list(args) + [_MISSING] * (arity - len(args))
    for key, value in kwargs.items():
        if key not in params:
            raise TypeError(f"{function}() got an unexpected keyword argument '{key}'")
        index = params.index(key)
        if slots[index] is not _MISSING:
            raise TypeError(f"{function}() got multiple values for argument '{key}'")
        slots[index] = value
    for slot, param in zip(slots, params):
        if slot is _MISSING:
            raise TypeError(f"{function}() missing required argument: '{param}'")
    return slots


_MISSING = object()


def unbound(function, params, args, kwargs):
    """The message of a call whose arguments do not bind to the robot function's
    `params` ((parameter, kind) pairs), in the words of the Monty tier's api.rs
    (`unbound`): what the function takes and what the call gave, e.g. "move_to() takes
    1 argument (object_position: a pose), got 0 positional and the keyword pose"."""
    if params:
        listed = ", ".join(f"{param}: {TAKES[kind]}" for param, kind in params)
        plural = "" if len(params) == 1 else "s"
        signature = f"{len(params)} argument{plural} ({listed})"
    else:
        signature = "no arguments"

    def keyword(key):
        key = convert.wit_text(key)
        encoded = key.encode("utf-8")
        if len(encoded) <= SHOWN_KEYWORD_BYTES:
            return key
        return encoded[:SHOWN_KEYWORD_BYTES].decode("utf-8", "ignore") + "\u2026"

    keys = list(kwargs)
    keywords = [keyword(key) for key in keys[:SHOWN_KEYWORDS]]
    if len(keys) > SHOWN_KEYWORDS:
        keywords.append(f"{len(keys) - SHOWN_KEYWORDS} more")
    if not args and not keywords:
        got = "none"
    elif not keywords:
        got = f"{len(args)} positional"
    elif len(keywords) == 1:
        got = f"{len(args)} positional and the keyword {keywords[0]}"
    else:
        got = f"{len(args)} positional and the keywords {', '.join(keywords)}"
    return f"{function}() takes {signature}, got {got}"


def exception_for(function, error):
    """The Python exception an action error raises: the type says what went wrong in
    Python's terms, the message is the host's."""
    exc_type, case = REFUSALS.get(type(error), (RuntimeError, "refused"))
    exception = exc_type(f"{function} refused ({case}): {error.value}")
    setattr(exception, ACTION_ERROR, error)
    return exception


def refuse(run, function, error):
    """Raises the refusal `error` of `function`, remembered for the failure report."""
    exception = exception_for(function, error)
    run.last_refusal = (f"{type(exception).__name__}: {exception}", error)
    raise exception from None


def refuse_unbound(run, function, message):
    """Raises the TypeError of a call that does not bind, remembered, as the invalid
    argument the host counted it as, for the failure report."""
    error = wit_types.ActionError_InvalidArgument(message)
    exception = TypeError(message)
    setattr(exception, ACTION_ERROR, error)
    run.last_refusal = (f"TypeError: {exception}", error)
    raise exception from None


def make(run, name, wit_function, params, result):
    """The Python callable for one robot function."""
    names = [param for param, _ in params]
    kinds = [ARGUMENT[kind] for _, kind in params]
    to_python = RESULT[result]

    def robot_function(*args, **kwargs):
        try:
            values = bind(name, names, args, kwargs)
        except TypeError:
            # Counted by the host as a refused argument, then raised as Python would.
            message = unbound(name, params, args, kwargs)
            run.before_host_call(caller_frame())
            console.refused_arguments(name, message)
            refuse_unbound(run, name, message)
        # Converted before the host hears of the call: a generator argument runs the
        # program's code (robot calls too) here, where Monty ran it before the call.
        refusal = None
        try:
            converted = [kind(value, f"argument '{param}'") for kind, value, param in zip(kinds, values, names)]
        except convert.ConvertError as error:
            refusal = str(error)
        run.before_host_call(caller_frame())
        if refusal is not None:
            # Counted by the host as its own refusals are, then raised here.
            console.refused_arguments(name, refusal)
            refuse(run, name, wit_types.ActionError_InvalidArgument(refusal))
        try:
            returned = wit_function(*converted)
        except Err as err:
            refuse(run, name, err.value)
        return to_python(returned)

    robot_function.__name__ = robot_function.__qualname__ = name
    robot_function.__doc__ = (wit_function.__doc__ or "").strip()
    return robot_function


def functions(run):
    """Every robot function, by its Python name, bound to `run`."""
    return {name: make(run, name, wit_function, params, result) for name, wit_function, params, result in FUNCTIONS}
