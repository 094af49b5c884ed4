"""What a robot program may not do, made to fail clearly.

The sandbox proper is the Wasm boundary: the component reaches nothing but its WIT
imports, and the host links no preopened directory and no network. Without this
module a program would still see the WASI errors (FileNotFoundError for every path,
an environment the host left empty). This module turns them into the errors the
Monty tier raises:

* an audit hook (sys.addaudithook) refuses files, directories, processes, sockets and
  the like with PermissionError while a script runs; it sees every route to them
  (builtins.open, io.open, os.*, pathlib, a module reached through sys.modules);
* the os functions that read a path's metadata raise no audit event (os.stat,
  os.lstat, os.access, ...): they are wrapped to refuse likewise (os.path.exists and
  the like, which catch the error, answer False);
* os.environ is swapped for a mapping that refuses to be read while a script runs;
* `import` in the program accepts only the modules in stdlib.ALLOWED (and the few that
  the interpreter's C code imports on the program's behalf, stdlib.INTERNAL);
* time.sleep asks the host to let simulated time pass (the robot stands still, the
  trace and the working time count it) and returns at once: a real WASI sleep would
  block the host thread in real time;
* os._exit ends the script like sys.exit (a WASI exit would end the whole component
  with a trap, before the guest can report), os.abort likewise;
* the glue's modules (mortar_guest.*) are taken out of sys.modules once built, and the
  audit hook refuses what lists every object or traces every frame (gc.get_objects,
  sys.settrace, ...), so that a program cannot reach the guard's state by name;
* time.process_time reads the monotonic clock: wasi-libc emulates the CPU-time clock
  as "monotonic now minus the monotonic time at libc start", and libc started in the
  build's pre-init, so it would be negative and differ from build to build.
"""

import builtins
import collections.abc
import contextlib
import os
import sys
import time

from componentize_py_types import Err
from wit_world.imports import console

from . import context, robot, stdlib

DENIED = "robot programs have no file, environment, network or process access"

# Audit events refused while a script runs: a prefix ends in ".", the rest are exact.
DENIED_EVENTS = (
    "open",
    "builtins.input",
    "os.",
    "shutil.",
    "tempfile.",
    "glob.",
    "pathlib.",
    "socket.",
    "subprocess.",
    "_posixsubprocess.",
    "ctypes.",
    "fcntl.",
    "mmap.",
    "pty.",
    "resource.",
    "select.",
    "signal.",
    "sqlite3.",
    "syslog.",
    "urllib.",
    "http.",
    "ftplib.",
    "smtplib.",
    "webbrowser.",
    # The glue's own state is reached through the objects and frames they list or trace
    # (the guard's flag, the original import); see install() for what stays open.
    "gc.get_objects",
    "gc.get_referrers",
    "gc.get_referents",
    "sys._current_frames",
    "sys.settrace",
    "sys.setprofile",
    "sys.addaudithook",
)

_active = False


def _denied(event):
    """Whether the audit event `event` is one of DENIED_EVENTS."""
    return any(event == rule or (rule.endswith(".") and event.startswith(rule)) for rule in DENIED_EVENTS)


def _describe(event, args):
    """The refused operation as a program would read it, e.g. "open('/etc/passwd')"."""
    shown = [repr(arg) for arg in args[:1] if isinstance(arg, (str, bytes, int))]
    return f"{event}({', '.join(shown)})"


def _audit(event, args):
    """The audit hook: refuses the denied events while a script runs."""
    if _active and _denied(event):
        raise PermissionError(f"{_describe(event, args)}: {DENIED}")


class DeniedEnviron(collections.abc.MutableMapping):
    """os.environ while a script runs: every read or write is a PermissionError
    (os.getenv, os.environ[...], iteration), as in the Monty tier."""

    def _refuse(self, *_):
        raise PermissionError(f"os.environ: {DENIED}")

    __getitem__ = __setitem__ = __delitem__ = __iter__ = __len__ = _refuse
    __contains__ = get = copy = keys = items = values = _refuse

    def __repr__(self):
        return "<os.environ: not available to robot programs>"


# The os functions that reach the file system without an audit event (see the module's
# docstring); importlib holds its own reference to posix.stat and is left as it is.
UNAUDITED = ("stat", "lstat", "access", "readlink", "statvfs", "pathconf", "getxattr", "listxattr")


def _guarded(name, function):
    """`function` (os.`name`), refused while a script runs."""

    def guarded(*args, **kwargs):
        if _active:
            raise PermissionError(f"{_describe('os.' + name, args)}: {DENIED}")
        return function(*args, **kwargs)

    guarded.__name__ = guarded.__qualname__ = name
    guarded.__doc__ = function.__doc__
    return guarded


def sleep(seconds):
    """time.sleep as the host's simulated wait (see the module's docstring), with
    CPython's checks of the argument."""
    if isinstance(seconds, bool) or not isinstance(seconds, (int, float)):
        raise TypeError(f"'{type(seconds).__name__}' object cannot be interpreted as an integer or float")
    if seconds != seconds:
        raise ValueError("Invalid value NaN (not a number)")
    if seconds < 0:
        raise ValueError("sleep length must be non-negative")
    run = context.current()
    if run is not None:
        run.before_host_call(sys._getframe(1))
    try:
        console.sleep(float(seconds))
    except Err as err:
        # A refusal like any robot function's (it ends the run as one if uncaught).
        if run is None:
            raise robot.exception_for("time.sleep", err.value) from None
        robot.refuse(run, "time.sleep", err.value)


def process_time():
    """time.process_time as the simulated time since the run started (see the module's
    docstring)."""
    return time.monotonic()


def process_time_ns():
    """time.process_time_ns, likewise."""
    return time.monotonic_ns()


def exit_now(status):
    """os._exit as sys.exit (see the module's docstring)."""
    raise SystemExit(status)


def abort():
    """os.abort as a failing exit (see the module's docstring)."""
    raise SystemExit("os.abort() called")


def restricted_import(name, globals=None, locals=None, fromlist=(), level=0):
    """`__import__` for programs: only the modules of stdlib.ALLOWED, no relative imports."""
    if level != 0:
        raise ImportError("relative imports are not available to robot programs")
    top = name.partition(".")[0]
    if top not in stdlib.ALLOWED and top not in stdlib.INTERNAL:
        raise ModuleNotFoundError(
            f"No module named '{name}' (robot programs may import: {stdlib.names()})", name=name
        )
    return _real_import(name, globals, locals, fromlist, level)


_real_import = builtins.__import__


def install():
    """Installs the hook and the patches; done once, at build time (they are in the
    snapshot).

    What stays open, and why it does not matter: a program can still reach the glue's
    globals through what Python keeps reachable from any object (a robot function's
    `__globals__`, a class found by `object.__subclasses__()`, `sys._getframe`, which
    the glue itself needs for line numbers), and so switch this guard off. The guard
    only makes the refusals clear: the Wasm wall stands without it, since the host
    links no preopened folder, an empty environment and no network (the hostile
    corpus switches the guard off and checks each).
    """
    sys.addaudithook(_audit)
    time.sleep = sleep
    time.process_time = process_time
    time.process_time_ns = process_time_ns
    for module in (os, sys.modules["posix"]):
        module._exit = exit_now
        module.abort = abort
    for name in UNAUDITED:
        if hasattr(os, name):
            setattr(os, name, _guarded(name, getattr(os, name)))


@contextlib.contextmanager
def active():
    """Refusals on for the duration of a script."""
    global _active
    environ, environb = os.environ, getattr(os, "environb", None)
    os.environ = DeniedEnviron()
    if environb is not None:
        os.environb = DeniedEnviron()
    _active = True
    try:
        yield
    finally:
        _active = False
        os.environ = environ
        if environb is not None:
            os.environb = environb
