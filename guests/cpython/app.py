"""componentize-py entry module for the `python-interpreter` world: CPython runs the
robot script the host hands over. Everything else lives in `mortar_guest`.

Built by host/build/cpython.rs:
    componentize-py -d wit -w python-interpreter componentize app -p guests/cpython -o cpython.wasm
"""

import sys

import wit_world
from componentize_py_types import Err

# Imported at build time, before componentize-py's snapshot: every module a robot
# program may use (stdlib), and the sandbox's audit hook and patches, which are then
# part of the snapshot.
from mortar_guest import runner, sandbox, stdlib  # noqa: F401  (stdlib: bundling)

sandbox.install()

# The glue leaves sys.modules (its modules keep one another by reference): a program's
# `sys.modules["mortar_guest.sandbox"]` finds nothing. See sandbox.install.
# This module (in sys.modules as "app") keeps none of them by name either.
for _name in [name for name in sys.modules if name == "mortar_guest" or name.startswith("mortar_guest.")]:
    del sys.modules[_name]


class WitWorld(wit_world.WitWorld):
    """The world's one export."""

    _run = staticmethod(runner.run)

    def run_script(self, source, filename, limits):
        """Runs the script; a failure comes back as the WIT `failure` record."""
        failure = self._run(source, filename, limits)
        if failure is not None:
            raise Err(failure)


del _name, runner, sandbox, stdlib
