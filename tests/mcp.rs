//! `mortar mcp` driven by clients nobody on this project wrote: the official Python MCP
//! SDK (tests/python/mcp_client.py) and the MCP Inspector's CLI (npm, pinned in
//! tests/mcp-inspector). They start the server themselves, over stdio, as an agent does.

use std::ffi::OsStr;
use std::path::PathBuf;
use std::process::Command;

use serde_json::Value;

use crate::common::{python_env, root};

fn mortar() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_mortar"))
}

/// What the Python SDK saw in one session with the server (see mcp_client.py).
fn python_session() -> Value {
    let output = python_env::run_script("mcp_client.py", &[mortar().as_os_str(), root().as_os_str()]);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "mcp_client.py failed:\n{stdout}\n{}", String::from_utf8_lossy(&output.stderr));
    serde_json::from_str(stdout.trim()).unwrap_or_else(|e| panic!("mcp_client.py printed no JSON ({e}): {stdout}"))
}

#[test]
fn the_python_sdk_lists_the_tools_runs_programs_and_cancels_an_endless_one() {
    let seen = python_session();
    assert_eq!(seen["server_name"], "mortar");
    assert_eq!(seen["capabilities"]["tools"], true);
    assert_eq!(seen["capabilities"]["resources"], true);

    // The four tools, each with an input schema and a structured-output schema.
    let tools = seen["tools"].as_object().unwrap();
    let mut names: Vec<&str> = tools.keys().map(String::as_str).collect();
    names.sort_unstable();
    assert_eq!(names, ["check_task", "describe_task", "list_tasks", "run_program"]);
    for (name, schemas) in tools {
        assert_eq!(schemas["input"]["type"], "object", "{name}");
        assert_eq!(schemas["output"]["type"], "object", "{name}");
    }
    let run_input = &tools["run_program"]["input"];
    assert_eq!(run_input["required"], serde_json::json!(["task", "code"]));
    assert_eq!(run_input["properties"]["language"]["enum"], serde_json::json!(["python", "rust"]));

    // The task files are resources.
    let resources = seen["resources"].as_array().unwrap();
    assert!(resources.iter().any(|uri| uri == "mortar://tasks/01-brick-wall"), "{resources:?}");
    assert!(seen["resource_text_start"].as_str().unwrap().contains("id = "), "{}", seen["resource_text_start"]);

    let tasks = seen["tasks"]["structured"]["tasks"].as_array().unwrap();
    let brick_wall = tasks.iter().find(|t| t["id"] == "01-brick-wall").expect("task 1 is listed");
    assert!(!brick_wall["conditions"].as_array().unwrap().is_empty());
    let describe = &seen["describe"]["structured"];
    assert_eq!(describe["method"], "flat");
    assert!(!describe["chain_of_action"].as_array().unwrap().is_empty());
    assert!(
        describe["api_library"]
            .as_array()
            .unwrap()
            .iter()
            .any(|f| f["signature"].as_str().unwrap().starts_with("move_to("))
    );
    assert!(!describe["prompt"]["user"].as_str().unwrap().is_empty());
    assert_eq!(seen["check"]["structured"]["ok"], true, "{}", seen["check"]);

    // Task 1's reference program meets the task, reported as structured content, with
    // progress notifications for the token the SDK sent.
    let reference = &seen["reference"];
    assert_eq!(reference["is_error"], false, "{reference}");
    assert_eq!(reference["structured"]["condition_recall"], 1.0, "{reference}");
    assert_eq!(reference["structured"]["report"]["condition_recall"], 1.0);
    assert_eq!(reference["structured"]["met"], true);
    let progress = seen["progress"].as_array().unwrap();
    assert!(!progress.is_empty(), "no progress notification");
    assert!(progress.last().unwrap()["message"].as_str().unwrap().starts_with("done"), "{progress:?}");

    // An endless loop is the program's failure: a successful call whose report names
    // the fuel limit; the next call works.
    let endless = &seen["endless"];
    assert_eq!(endless["is_error"], false, "{endless}");
    assert_eq!(endless["structured"]["met"], false);
    let termination = &endless["structured"]["report"]["termination"];
    assert_eq!(termination["status"], "trapped", "{termination}");
    assert_eq!(termination["kind"], "out_of_fuel", "{termination}");
    let ended = endless["structured"]["ended"].as_str().unwrap();
    assert!(ended.contains("ran out of fuel") && ended.contains("5000000000"), "{ended}");
    assert_eq!(seen["after_endless"]["structured"]["report"]["output"], "still here\n", "{}", seen["after_endless"]);

    // A cancelled endless run (fuel and deadline far beyond the wait) stops: the call
    // returns at the SDK's 1 s timeout, and the next run, which waits for the cancelled
    // one's permit, is answered at once.
    assert_eq!(seen["cancelled"], "MCPError", "{}", seen["cancelled"]);
    assert!(seen["cancel_returned_s"].as_f64().unwrap() < 2.0, "{}", seen["cancel_returned_s"]);
    assert!(seen["after_cancel_s"].as_f64().unwrap() < 2.0, "the guest was not stopped: {}", seen["after_cancel_s"]);
    assert_eq!(seen["after_cancel"]["structured"]["report"]["output"], "still here\n", "{}", seen["after_cancel"]);

    // Bad input is an MCP error that says what is wrong, and the server stays up.
    let unknown = seen["unknown_task"].as_str().unwrap();
    assert!(unknown.contains("unknown task 'no-such-task'") && unknown.contains("01-brick-wall"), "{unknown}");
    let oversize = seen["oversize"].as_str().unwrap();
    assert!(oversize.contains("a program may have at most"), "{oversize}");
    assert!(!seen["after_errors"]["structured"]["tasks"].as_array().unwrap().is_empty());

    // A program that sleeps 30 s through WASI's own clock, under a 2 s deadline: the
    // wait is simulated, so the call is answered well within the deadline's second and
    // the program's clock reads 30 s later.
    let sleeper = &seen["sleeper"]["structured"]["report"];
    assert!(sleeper["output"].as_str().unwrap_or_default().contains("woke at 30"), "{}", seen["sleeper"]);
    assert_ne!(sleeper["termination"]["kind"], "deadline", "{}", seen["sleeper"]);
    assert!(seen["sleeper_s"].as_f64().unwrap() < 3.0, "the sleep was real: {}", seen["sleeper_s"]);
}

/// Runs the Inspector's CLI (`mcp-inspector --cli`, as `npx @modelcontextprotocol/inspector
/// --cli` runs it) with `args`, against the server it starts over stdio.
fn inspector(args: &[&str]) -> std::process::Output {
    let folder = root().join("tests/mcp-inspector");
    let launcher = folder.join("node_modules/@modelcontextprotocol/inspector/clients/launcher/build/index.js");
    if !launcher.is_file() {
        let status = Command::new("npm")
            .args(["ci", "--no-audit", "--no-fund", "--prefix"])
            .arg(&folder)
            .status()
            .expect("npm runs");
        assert!(status.success(), "npm ci --prefix tests/mcp-inspector failed");
    }
    let tasks = root().join("tasks");
    let home = std::env::temp_dir().join(format!("mortar-inspector-home-{}", std::process::id()));
    Command::new("node")
        .arg(&launcher)
        .arg("--cli")
        .args(args)
        .arg("--")
        .arg(mortar())
        .args([OsStr::new("mcp"), OsStr::new("--tasks"), tasks.as_os_str(), OsStr::new("--no-replay")])
        // Its catalog and secrets go to a folder of the test's own, not the user's home.
        .env("HOME", &home)
        .env("MCP_CATALOG_PATH", home.join("mcp.json"))
        .output()
        .expect("node runs the inspector")
}

#[test]
fn the_inspector_cli_lists_the_tools_and_runs_a_program() {
    let listed = inspector(&["--method", "tools/list"]);
    let stdout = String::from_utf8_lossy(&listed.stdout);
    assert!(listed.status.success(), "tools/list failed: {stdout}\n{}", String::from_utf8_lossy(&listed.stderr));
    let tools: Value = serde_json::from_str(&stdout).unwrap();
    let names: Vec<&str> = tools["tools"].as_array().unwrap().iter().map(|t| t["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["list_tasks", "describe_task", "check_task", "run_program"]);

    let code = std::fs::read_to_string(root().join("tasks/01-brick-wall.py")).unwrap();
    let code_arg = format!("code={code}");
    let ran = inspector(&[
        "--method",
        "tools/call",
        "--tool-name",
        "run_program",
        "--tool-arg",
        "task=01-brick-wall",
        "--tool-arg",
        &code_arg,
    ]);
    let stdout = String::from_utf8_lossy(&ran.stdout);
    assert!(ran.status.success(), "tools/call failed: {stdout}\n{}", String::from_utf8_lossy(&ran.stderr));
    let result: Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(result["structuredContent"]["met"], true, "{result}");
    assert_eq!(result["structuredContent"]["condition_recall"], 1.0);
}
