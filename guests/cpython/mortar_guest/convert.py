"""Python values to the WIT records a robot function takes, and back.

Poses are lists [X, Y, Z, Yaw, Pitch, Roll] (tuples and namedtuples accepted),
positions [X, Y, Z]. The rules and error texts mirror guests/python/src/convert.rs (the
Monty tier), so a program gets the same message from either interpreter: bool is not a
number, any int is a number (the host refuses one out of range), an integer argument
must fit in 64 bits, a float is an integer only if it has no fractional part, and a
generator expression, or what map(), filter(), zip(), enumerate() and reversed()
return, is taken as the list it gives (Monty evaluates those to lists); a set, a dict
and its views, a string, a range and any other iterator are no sequence of numbers.
"""

import types

from wit_world.imports.types import Pose, Position

I64_MIN = -(1 << 63)
I64_MAX = (1 << 63) - 1


class ConvertError(Exception):
    """A value that cannot become the WIT value a function expects; the message is the
    text of the invalid-argument refusal."""


def type_name(value):
    """The Python type name of a value, for error messages."""
    return "None" if value is None else type(value).__name__


def is_int(value):
    """An int as Monty has it: not a bool, and within 64 bits."""
    return isinstance(value, int) and not isinstance(value, bool) and I64_MIN <= value <= I64_MAX


def as_number(value):
    """The float of an int or float, or None for anything else. An int of any size is a
    number, as in Monty: one beyond the floats is infinite, and the host refuses it."""
    if isinstance(value, float):
        return float(value)
    if isinstance(value, int) and not isinstance(value, bool):
        try:
            return float(value)
        except OverflowError:
            return float("inf") if value > 0 else float("-inf")
    return None


# The iterators Monty evaluates to lists: a generator expression's, map(), filter(),
# zip(), enumerate() and reversed() (of a list, a dict or another sequence).
AS_LISTS = (
    types.GeneratorType,
    map,
    filter,
    zip,
    enumerate,
    reversed,
    type(reversed([])),
    type(reversed({})),
    type(reversed({}.values())),
    type(reversed({}.items())),
)


def sequence(value):
    """The list or tuple `value` (a namedtuple, a tuple subclass, included), or the list
    one of the AS_LISTS iterators gives; None for any other value (sets too: their order
    is not the program's)."""
    if isinstance(value, (list, tuple)):
        return value
    if isinstance(value, AS_LISTS):
        return list(value)
    return None


def numbers(value, expected, what):
    """The numbers of a list or tuple of exactly `expected` ints or floats."""
    items = sequence(value)
    if items is None:
        raise ConvertError(f"{what} must be a list of {expected} numbers, got {type_name(value)}")
    value = items
    if len(value) != expected:
        raise ConvertError(f"{what} must have {expected} numbers, got {len(value)} ({value!r})")
    result = []
    for index, item in enumerate(value):
        number = as_number(item)
        if number is None:
            raise ConvertError(f"{what}[{index}] must be a number, got {type_name(item)}")
        result.append(number)
    return result


def pose(value):
    """A Pose from [X, Y, Z, Yaw, Pitch, Roll]."""
    x, y, z, yaw, pitch, roll = numbers(value, 6, "a pose [X, Y, Z, Yaw, Pitch, Roll]")
    return Pose(x=x, y=y, z=z, yaw=yaw, pitch=pitch, roll=roll)


def position(value):
    """A Position from [X, Y, Z]."""
    x, y, z = numbers(value, 3, "a position [X, Y, Z]")
    return Position(x=x, y=y, z=z)


def wit_text(value):
    """`value` as a string the canonical ABI can carry: a lone surrogate ("\\ud800",
    which CPython strings may hold and WIT strings may not) is written as its escape,
    instead of trapping the component when the string is lowered."""
    try:
        value.encode("utf-8")
        return str(value)
    except UnicodeEncodeError:
        return value.encode("utf-8", "backslashreplace").decode("utf-8")


def text(value, what):
    """A string argument."""
    if not isinstance(value, str):
        raise ConvertError(f"{what} must be a string, got {type_name(value)}")
    return wit_text(value)


def integer(value, what):
    """An integer argument (a float with no fractional part is accepted)."""
    if is_int(value):
        return int(value)
    if isinstance(value, float) and value.is_integer() and abs(value) < 9.0e15:
        return int(value)
    raise ConvertError(f"{what} must be an integer, got {value!r}")


def number(value, what):
    """A number argument."""
    result = as_number(value)
    if result is None:
        raise ConvertError(f"{what} must be a number, got {type_name(value)}")
    return result


def number_list(value, what):
    """A list of numbers of any length (joint values)."""
    items = sequence(value)
    if items is None:
        raise ConvertError(f"{what} must be a list of numbers, got {type_name(value)}")
    return numbers(items, len(items), what)


def pose_list(value):
    """A list of poses (waypoints)."""
    items = sequence(value)
    if items is None:
        raise ConvertError(f"the waypoints must be a list of poses, got {type_name(value)}")
    return [pose(item) for item in items]


def pose_to_python(p):
    """A Pose as the list [X, Y, Z, Yaw, Pitch, Roll]."""
    return [p.x, p.y, p.z, p.yaw, p.pitch, p.roll]


def position_to_python(p):
    """A Position as the list [X, Y, Z]."""
    return [p.x, p.y, p.z]


def floats(values):
    """Numbers as a list of floats."""
    return [float(v) for v in values]
