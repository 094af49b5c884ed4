"""The skill functions loaded for the run, as Python callables: arguments become WIT
`value`s, the result comes back as a Python value. Mirrors
guests/python/src/skill_call.rs."""

from componentize_py_types import Err
from wit_world.imports import skills
from wit_world.imports import skill_types as st

from . import convert
from .context import caller_frame
from .robot import bind

TAKES = "a skill takes None, bool, int, float, str, a list of numbers or of strings, or a list of number lists"


def to_value(value):
    """A Python value as a skill value, or None if it has none."""
    if value is None:
        return st.Value_None_()
    if isinstance(value, bool):
        return st.Value_Flag(value)
    if isinstance(value, int):
        return st.Value_Integer(int(value)) if convert.is_int(value) else None
    if isinstance(value, float):
        return st.Value_Number(float(value))
    if isinstance(value, str):
        return st.Value_Text(convert.wit_text(value))
    items = convert.sequence(value)
    return None if items is None else list_value(items)


def list_value(items):
    """A list as `numbers`, `texts` or `number-lists`; an empty list is empty `numbers`."""
    numbers = [convert.as_number(item) for item in items]
    if None not in numbers:
        return st.Value_Numbers(numbers)
    if all(isinstance(item, str) for item in items):
        return st.Value_Texts([convert.wit_text(item) for item in items])
    lists = []
    for item in items:
        item = convert.sequence(item)
        if item is None:
            return None
        inner = [convert.as_number(number) for number in item]
        if None in inner:
            return None
        lists.append(inner)
    return st.Value_NumberLists(lists)


def to_python(value):
    """A skill's result as a Python value."""
    if isinstance(value, st.Value_None_):
        return None
    if isinstance(value, (st.Value_Numbers,)):
        return convert.floats(value.value)
    if isinstance(value, st.Value_Texts):
        return list(value.value)
    if isinstance(value, st.Value_NumberLists):
        return [convert.floats(inner) for inner in value.value]
    return value.value


def make(run, info):
    """The Python callable for the skill function `info` (a WIT function-info)."""
    name = info.name
    params = [param.name for param in info.params]

    def skill_function(*args, **kwargs):
        run.before_host_call(caller_frame())
        values = []
        for value, param in zip(bind(name, params, args, kwargs), params):
            converted = to_value(value)
            if converted is None:
                raise TypeError(f"{name}() argument '{param}': {TAKES}; got {value!r}")
            values.append(converted)
        try:
            return to_python(skills.call(name, values))
        except Err as err:
            raise RuntimeError(err.value) from None

    skill_function.__name__ = skill_function.__qualname__ = name
    skill_function.__doc__ = info.doc
    return skill_function


def functions(run):
    """Every skill function of the run, by name; of two with one name the first the
    host lists (load order) wins, as in the Monty tier."""
    found = {}
    for entry in skills.functions():
        if entry.info.name not in found:
            found[entry.info.name] = make(run, entry.info)
    return found
