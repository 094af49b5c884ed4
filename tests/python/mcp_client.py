"""An independent client of `mortar mcp`: the official Python MCP SDK drives the server
over stdio and prints one JSON object of what it saw, which tests/mcp.rs asserts on.

Usage: mcp_client.py MORTAR_BINARY REPO_ROOT
"""

import asyncio
import json
import sys
import time

from mcp import ClientSession, StdioServerParameters
from mcp.client.stdio import stdio_client

ENDLESS = "while True:\n    pass\n"
QUICK = "print('still here')\n"
# CPython's original time module, rebuilt past the glue: its sleep is WASI's, which the
# host answers in simulated time (a real one would outlast the 2 s deadline by far).
SLEEPER = (
    "import sys\n"
    "spec = type('Spec', (), {'name': 'time'})()\n"
    "real_time = sys.modules['_imp'].create_builtin(spec)\n"
    "real_time.sleep(30)\n"
    "print('woke at', round(real_time.monotonic()))\n"
)


async def call(session, name, arguments, **options):
    """A tool call's result as plain data: error flag, structured content, text."""
    result = await session.call_tool(name, arguments, **options)
    text = "".join(getattr(block, "text", "") for block in result.content)
    return {"is_error": bool(result.is_error), "structured": result.structured_content, "text": text}


async def main(binary, root):
    with open(f"{root}/tasks/01-brick-wall.toml", encoding="utf-8") as task_file:
        reference_name = next(
            line.split("=", 1)[1].strip().strip('"')
            for line in task_file
            if line.startswith("reference_program")
        )
    with open(f"{root}/tasks/{reference_name}", encoding="utf-8") as program:
        reference = program.read()

    server = StdioServerParameters(
        command=binary,
        args=["mcp", "--tasks", f"{root}/tasks", "--no-cache", "--no-replay"],
        cwd=root,
    )
    seen = {}
    async with stdio_client(server) as (read, write):
        async with ClientSession(read, write) as session:
            initialized = await session.initialize()
            seen["server_name"] = initialized.server_info.name
            seen["capabilities"] = {
                "tools": initialized.capabilities.tools is not None,
                "resources": initialized.capabilities.resources is not None,
            }

            listed = await session.list_tools()
            seen["tools"] = {
                tool.name: {"input": tool.input_schema, "output": tool.output_schema} for tool in listed.tools
            }

            resources = await session.list_resources()
            seen["resources"] = [str(resource.uri) for resource in resources.resources]
            first = await session.read_resource(resources.resources[0].uri)
            seen["resource_text_start"] = first.contents[0].text[:200]

            seen["tasks"] = await call(session, "list_tasks", {})
            seen["describe"] = await call(session, "describe_task", {"task": "01-brick-wall", "method": "flat"})
            seen["check"] = await call(session, "check_task", {"task": "01-brick-wall"})

            progress = []

            async def on_progress(value, total, message):
                progress.append({"progress": value, "total": total, "message": message})

            started = time.monotonic()
            seen["reference"] = await call(
                session, "run_program", {"task": "01-brick-wall", "code": reference}, progress_callback=on_progress
            )
            seen["reference_s"] = time.monotonic() - started
            seen["progress"] = progress

            seen["endless"] = await call(session, "run_program", {"task": "01-brick-wall", "code": ENDLESS})
            seen["after_endless"] = await call(session, "run_program", {"task": "01-brick-wall", "code": QUICK})

            # Only cancellation can stop this one: more fuel and time than the test waits.
            started = time.monotonic()
            try:
                await call(
                    session,
                    "run_program",
                    {"task": "01-brick-wall", "code": ENDLESS, "fuel": 10**15, "timeout_s": 100000},
                    read_timeout_seconds=1.0,
                )
                seen["cancelled"] = "the endless call returned a result"
            except Exception as error:  # the SDK raises on its read timeout and cancels the request
                seen["cancelled"] = type(error).__name__
            seen["cancel_returned_s"] = time.monotonic() - started
            started = time.monotonic()
            seen["after_cancel"] = await call(session, "run_program", {"task": "01-brick-wall", "code": QUICK})
            seen["after_cancel_s"] = time.monotonic() - started

            try:
                await call(session, "run_program", {"task": "no-such-task", "code": QUICK})
                seen["unknown_task"] = "no error"
            except Exception as error:
                seen["unknown_task"] = str(error)
            try:
                await call(session, "run_program", {"task": "01-brick-wall", "code": "#" * (5 << 20)})
                seen["oversize"] = "no error"
            except Exception as error:
                seen["oversize"] = str(error)
            seen["after_errors"] = await call(session, "list_tasks", {})

            started = time.monotonic()
            seen["sleeper"] = await call(
                session, "run_program", {"task": "01-brick-wall", "code": SLEEPER, "timeout_s": 2}
            )
            seen["sleeper_s"] = time.monotonic() - started
    print(json.dumps(seen))


if __name__ == "__main__":
    asyncio.run(main(sys.argv[1], sys.argv[2]))
