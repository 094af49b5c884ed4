//! The closed loop against real HTTP servers on 127.0.0.1 that answer from a script:
//! feedback with the error's line and the unmet condition, both provider protocols,
//! retries, every failure categorised, a missing key, resuming, and the reply cache.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use crate::common::scripted_server::{Answer, ScriptedServer, anthropic_reply, openai_reply, with_program};
use serde_json::Value;

pub(crate) const TASK: &str = "tasks/01-brick-wall.toml";

/// A fresh folder for one test.
pub(crate) fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("llm-loop").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `mortar generate` on task 1 against `server`, with its output and LLM cache in `dir`.
fn generate(dir: &Path, provider: &str, server: &ScriptedServer, extra: &[&str]) -> Command {
    mortar(dir, &["generate", TASK], provider, server, extra)
}

/// A `mortar` command (`generate` or `eval`, with its own leading arguments) against
/// `server`, with its output and LLM cache in `dir`.
pub(crate) fn mortar(
    dir: &Path,
    command_args: &[&str],
    provider: &str,
    server: &ScriptedServer,
    extra: &[&str],
) -> Command {
    mortar_with_model(dir, command_args, provider, "test-model", server, extra)
}

/// [`mortar`] with another model.
fn mortar_with_model(
    dir: &Path,
    command_args: &[&str],
    provider: &str,
    model: &str,
    server: &ScriptedServer,
    extra: &[&str],
) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_mortar"));
    command
        .current_dir(crate::common::root())
        .args(command_args)
        .args(["--provider", provider, "--model", model, "--base-url", &server.url])
        .arg("--out")
        .arg(dir.join("out"))
        .arg("--llm-cache")
        .arg(dir.join("llm-cache"))
        .arg("--cache-dir")
        .arg(crate::common::cache_dir())
        .args(["--backoff-s", "0"])
        .args(extra)
        .env("OPENAI_API_KEY", "test-key")
        .env("ANTHROPIC_API_KEY", "test-key");
    command
}

pub(crate) fn output(mut command: Command) -> Output {
    command.output().unwrap()
}

pub(crate) fn text(output: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&output.stdout), String::from_utf8_lossy(&output.stderr))
}

fn reference() -> String {
    crate::common::reference_of(TASK)
}

/// Task 1's reference with a wrong safe distance: it runs, but the safe-distance
/// condition (a parameter) is not met, at line 16.
pub(crate) fn wrong_parameter() -> String {
    crate::common::variant_of(TASK, "SAFE_DISTANCE = 0.3", "SAFE_DISTANCE = 0.25")
}

/// The last user message of a recorded OpenAI request.
fn last_user_message(request: &Value) -> String {
    let messages = request["messages"].as_array().unwrap();
    messages.iter().rev().find(|m| m["role"] == "user").unwrap()["content"].as_str().unwrap().to_owned()
}

#[test]
fn a_wrong_parameter_in_round_0_is_fed_back_and_fixed_in_round_1() {
    let dir = scratch("fixed-in-round-1");
    let server = ScriptedServer::start(vec![
        Answer::ok(openai_reply(&with_program(&wrong_parameter()))),
        Answer::ok(openai_reply(&with_program(&reference()))),
    ]);
    let result = output(generate(&dir, "openai", &server, &[]));
    assert_eq!(result.status.code(), Some(0), "{}", text(&result));
    assert!(text(&result).contains("every condition met after round 1"), "{}", text(&result));

    let requests = server.requests();
    assert_eq!(requests.len(), 2);
    assert_eq!(requests[0].path, "/chat/completions");
    assert_eq!(requests[0].header("authorization"), Some("Bearer test-key"));
    let feedback = last_user_message(&requests[1].body);
    assert!(feedback.contains("wrong_parameter at line 16"), "{feedback}");
    assert!(feedback.contains("`safe-distance` (parameter)"), "{feedback}");
    assert!(feedback.contains("SAFE_DISTANCE = 0.25"), "the feedback shows the program: {feedback}");
    // The conversation goes on: round 0's prompt and reply come before the feedback.
    assert_eq!(requests[1].body["messages"].as_array().unwrap().len(), 4);

    let out = dir.join("out");
    for round in ["round-0", "round-1"] {
        for file in ["prompt.md", "reply.md", "program.py", "report.json", "replay.html"] {
            assert!(out.join(round).join(file).is_file(), "{round}/{file} is missing");
        }
    }
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("round-1/report.json")).unwrap()).unwrap();
    assert_eq!(report["condition_recall"], 1.0);
    // Each round's replay is of that round's program.
    let replay = std::fs::read_to_string(out.join("round-0/replay.html")).unwrap();
    assert!(replay.contains("SAFE_DISTANCE = 0.25"), "round 0's replay shows round 0's program");
    assert_eq!(std::fs::read_to_string(out.join("final.py")).unwrap(), reference());
    let transcript = std::fs::read_to_string(out.join("transcript.jsonl")).unwrap();
    assert_eq!(transcript.lines().filter(|l| l.contains("\"event\":\"outcome\"")).count(), 2);
}

#[test]
fn the_anthropic_protocol_sends_its_headers_and_reads_its_content_blocks() {
    let dir = scratch("anthropic");
    let server = ScriptedServer::start(vec![Answer::ok(anthropic_reply(&with_program(&reference())))]);
    let result = output(generate(&dir, "anthropic", &server, &[]));
    assert_eq!(result.status.code(), Some(0), "{}", text(&result));
    let requests = server.requests();
    assert_eq!(requests.len(), 1);
    assert_eq!(requests[0].path, "/v1/messages");
    assert_eq!(requests[0].header("x-api-key"), Some("test-key"));
    assert_eq!(requests[0].header("anthropic-version"), Some("2023-06-01"));
    assert!(requests[0].body["system"].as_str().unwrap().contains("Output format"));
    assert_eq!(requests[0].body["messages"][0]["role"], "user");
}

#[test]
fn a_429_is_retried_and_the_next_answer_used() {
    let dir = scratch("retry-429");
    let server = ScriptedServer::start(vec![
        Answer::status(429, "{\"error\": \"slow down\"}"),
        Answer::ok(openai_reply(&with_program(&reference()))),
    ]);
    let result = output(generate(&dir, "openai", &server, &[]));
    assert_eq!(result.status.code(), Some(0), "{}", text(&result));
    assert_eq!(server.requests().len(), 2);
}

#[test]
fn a_server_error_every_time_ends_with_the_status_after_the_retries() {
    let dir = scratch("500");
    let server = ScriptedServer::start(vec![Answer::status(500, "{\"error\": \"broken\"}")]);
    let result = output(generate(&dir, "openai", &server, &["--retries", "2"]));
    assert_eq!(result.status.code(), Some(1), "{}", text(&result));
    let message = text(&result);
    assert!(message.contains("(http_status)") && message.contains("HTTP 500 (3 attempts)"), "{message}");
    assert_eq!(server.requests().len(), 3);
    let transcript = std::fs::read_to_string(dir.join("out/transcript.jsonl")).unwrap();
    assert!(transcript.contains("\"category\":\"http_status\""), "{transcript}");
}

#[test]
fn a_server_that_does_not_answer_in_time_is_a_timeout() {
    let dir = scratch("timeout");
    let server = ScriptedServer::start(vec![Answer::Hang(Duration::from_secs(4))]);
    let result = output(generate(&dir, "openai", &server, &["--timeout-s", "1", "--retries", "0"]));
    assert_eq!(result.status.code(), Some(1), "{}", text(&result));
    assert!(
        text(&result).contains("(timeout)") && text(&result).contains("did not answer within 1 s"),
        "{}",
        text(&result)
    );
}

#[test]
fn malformed_json_is_a_malformed_reply() {
    let dir = scratch("malformed");
    let server = ScriptedServer::start(vec![Answer::raw(200, "{\"choices\": [")]);
    let result = output(generate(&dir, "openai", &server, &[]));
    assert_eq!(result.status.code(), Some(1), "{}", text(&result));
    assert!(text(&result).contains("(malformed_reply)") && text(&result).contains("not JSON"), "{}", text(&result));
}

#[test]
fn a_reply_without_code_is_a_syntax_error_that_says_so_and_the_loop_goes_on() {
    let dir = scratch("no-code");
    let server = ScriptedServer::start(vec![
        Answer::ok(openai_reply("First I would check the gripper, then pick up each brick.")),
        Answer::ok(openai_reply(&with_program(&reference()))),
    ]);
    let result = output(generate(&dir, "openai", &server, &[]));
    assert_eq!(result.status.code(), Some(0), "{}", text(&result));
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/round-0/report.json")).unwrap()).unwrap();
    assert_eq!(report["errors"][0]["category"], "syntax");
    assert!(!dir.join("out/round-0/program.py").exists());
    let feedback = last_user_message(&server.requests()[1].body);
    assert!(feedback.contains("syntax: the reply holds no program"), "{feedback}");
}

#[test]
fn a_missing_key_exits_2_before_any_request() {
    let dir = scratch("no-key");
    let server = ScriptedServer::start(vec![Answer::ok(openai_reply(&with_program(&reference())))]);
    let mut command = generate(&dir, "openai", &server, &[]);
    command.env_remove("OPENAI_API_KEY");
    let result = output(command);
    assert_eq!(result.status.code(), Some(2), "{}", text(&result));
    assert!(text(&result).contains("no API key for openai: set OPENAI_API_KEY"), "{}", text(&result));
    assert!(server.requests().is_empty());
}

#[test]
fn a_generation_killed_after_round_0_resumes_at_round_1() {
    let dir = scratch("resume");
    // Round 0 is answered; round 1's request hangs until the process is killed.
    let first = ScriptedServer::start(vec![
        Answer::ok(openai_reply(&with_program(&wrong_parameter()))),
        Answer::Hang(Duration::from_secs(60)),
    ]);
    let mut child = generate(&dir, "openai", &first, &[]).spawn().unwrap();
    let report = dir.join("out/round-0/report.json");
    let started = Instant::now();
    while first.requests().len() < 2 && started.elapsed() < Duration::from_secs(120) {
        std::thread::sleep(Duration::from_millis(50));
    }
    assert!(report.is_file(), "round 0 finished before round 1 was asked for");
    child.kill().unwrap();
    child.wait().unwrap();

    let second = ScriptedServer::start(vec![Answer::ok(openai_reply(&with_program(&reference())))]);
    let result = output(generate(&dir, "openai", &second, &["--resume"]));
    assert_eq!(result.status.code(), Some(0), "{}", text(&result));
    let requests = second.requests();
    assert_eq!(requests.len(), 1, "round 0 is not asked for again");
    assert!(last_user_message(&requests[0].body).starts_with("Round 1:"));
    assert_eq!(requests[0].body["messages"].as_array().unwrap().len(), 4);
    let transcript = std::fs::read_to_string(dir.join("out/transcript.jsonl")).unwrap();
    assert_eq!(transcript.lines().filter(|l| l.contains("\"event\":\"prompt\"")).count(), 2, "{transcript}");
}

#[test]
fn a_rerun_is_answered_from_the_cache_without_requests() {
    let dir = scratch("cache");
    let server = ScriptedServer::start(vec![
        Answer::ok(openai_reply(&with_program(&wrong_parameter()))),
        Answer::ok(openai_reply(&with_program(&reference()))),
        Answer::status(500, "only two answers were scripted"),
    ]);
    assert_eq!(output(generate(&dir, "openai", &server, &[])).status.code(), Some(0));
    assert_eq!(server.requests().len(), 2);
    std::fs::remove_dir_all(dir.join("out")).unwrap();
    let result = output(generate(&dir, "openai", &server, &["--retries", "0"]));
    assert_eq!(result.status.code(), Some(0), "{}", text(&result));
    assert_eq!(server.requests().len(), 2, "the rerun made no request");
    let transcript = std::fs::read_to_string(dir.join("out/transcript.jsonl")).unwrap();
    assert_eq!(transcript.matches("\"cached\":true").count(), 2, "{transcript}");
}

/// A folder with copies of tasks 0 and 1 whose robot is named by its absolute path.
pub(crate) fn two_tasks(dir: &Path) -> PathBuf {
    let tasks = dir.join("tasks");
    std::fs::create_dir_all(&tasks).unwrap();
    let robot = crate::common::root().join("robots/abb-irb6700-235-265.toml");
    for name in ["00-pick-and-place", "01-brick-wall"] {
        let text = std::fs::read_to_string(crate::common::root().join(format!("tasks/{name}.toml")))
            .unwrap()
            .replace("\"../robots/abb-irb6700-235-265.toml\"", &format!("{:?}", robot.display().to_string()));
        std::fs::write(tasks.join(format!("{name}.toml")), text).unwrap();
    }
    tasks
}

#[test]
fn eval_over_two_tasks_and_two_methods_writes_tables_and_charts_and_reruns_without_requests() {
    let dir = scratch("eval");
    let tasks = two_tasks(&dir);
    let program = |task: &str| Answer::ok(openai_reply(&with_program(&crate::common::reference_of(task))));
    // Task 0 is solved at once; task 1's first program has a wrong parameter, its
    // feedback round fixes it.
    let server = ScriptedServer::start(vec![Answer::ByContent(vec![
        ("Round 1:".into(), program(TASK)),
        ("brick_3 from storage".into(), program("tasks/00-pick-and-place.toml")),
        ("brick_12, each".into(), Answer::ok(openai_reply(&with_program(&wrong_parameter())))),
    ])]);
    let tasks = tasks.to_string_lossy().into_owned();
    let eval_args = ["eval", "--methods", "hrcpg,flat", "--settings", "full", "--samples", "1", "--tasks", &tasks];
    let eval = || output(mortar(&dir, &eval_args, "openai", &server, &[]));
    let first = eval();
    assert_eq!(first.status.code(), Some(0), "{}", text(&first));
    assert!(text(&first).contains("4 cells, 4 solved"), "{}", text(&first));
    assert!(text(&first).contains("] 4/4 01-brick-wall flat full sample 0: met in round 1"), "{}", text(&first));
    assert_eq!(server.requests().len(), 6);

    let out = dir.join("out");
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5, "{csv}");
    assert!(csv.lines().nth(1).unwrap().starts_with("00-pick-and-place,hrcpg,full,0,true,0,1,0,0,0,0,0,"), "{csv}");
    assert!(csv.lines().nth(3).unwrap().starts_with("01-brick-wall,hrcpg,full,0,true,1,2,0,0,0,1,1,"), "{csv}");
    let results: Value = serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(results.as_array().unwrap().len(), 4);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    for part in [
        "(Table 5 layout)",
        "| hrcpg | full | 0.00 | 0.00 | 0.00 | 0.50 | 0.50 | 2/2 |",
        "(Fig. 9)",
        "(Fig. 11)",
        "| flat | 50 % | 100 % |",
        "(Fig. 8)",
        "| hrcpg | 1.50 | 0.50 |",
    ] {
        assert!(report.contains(part), "{part} missing from\n{report}");
    }
    for chart in ["errors-by-type", "solved-by-round", "prompts-errors-lines"] {
        let svg = std::fs::read_to_string(out.join(format!("charts/{chart}.svg"))).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"), "{chart}");
        assert!(svg.contains("hrcpg") && svg.contains("flat"), "{chart} names both methods");
    }

    let second = eval();
    assert_eq!(second.status.code(), Some(0), "{}", text(&second));
    assert_eq!(server.requests().len(), 6, "the rerun made no new request");
    assert_eq!(std::fs::read_to_string(out.join("results.csv")).unwrap(), csv);

    // Into the same folder with another model: every cell is done again.
    let other = output(mortar_with_model(&dir, &eval_args, "openai", "another-model", &server, &[]));
    assert_eq!(other.status.code(), Some(0), "{}", text(&other));
    assert_eq!(server.requests().len(), 12, "every cell asked the other model");
    let transcripts = ["00-pick-and-place", "01-brick-wall"].iter().flat_map(|task| {
        ["hrcpg-full", "flat-full"].map(|cell| out.join(format!("cells/{task}/{cell}/sample-0/transcript.jsonl")))
    });
    for transcript in transcripts {
        let first_line = std::fs::read_to_string(&transcript).unwrap().lines().next().unwrap().to_owned();
        assert!(first_line.contains("\"model\":\"another-model\""), "{}: {first_line}", transcript.display());
    }
}

#[test]
fn resuming_a_generation_with_another_model_is_refused_naming_it() {
    let dir = scratch("resume-other-model");
    let server = ScriptedServer::start(vec![Answer::ok(openai_reply(&with_program(&reference())))]);
    let first = output(generate(&dir, "openai", &server, &[]));
    assert_eq!(first.status.code(), Some(0), "{}", text(&first));
    let resumed =
        output(mortar_with_model(&dir, &["generate", TASK], "openai", "another-model", &server, &["--resume"]));
    assert_eq!(resumed.status.code(), Some(2), "{}", text(&resumed));
    assert!(text(&resumed).contains("model (test-model in the transcript, another-model now)"), "{}", text(&resumed));
    let fuel = output(generate(&dir, "openai", &server, &["--resume", "--fuel", "1000"]));
    assert_eq!(fuel.status.code(), Some(2), "{}", text(&fuel));
    assert!(text(&fuel).contains("limits ("), "{}", text(&fuel));
}

#[test]
fn the_performance_round_keeps_a_faster_program_that_still_meets_every_condition() {
    let dir = scratch("optimize");
    let faster = reference().trim_end().trim_end_matches("go_home()").to_owned();
    let server = ScriptedServer::start(vec![
        Answer::ok(openai_reply(&with_program(&reference()))),
        Answer::ok(openai_reply(&with_program(&faster))),
    ]);
    let result = output(generate(&dir, "openai", &server, &["--optimize"]));
    assert_eq!(result.status.code(), Some(0), "{}", text(&result));
    assert!(
        text(&result).contains("working time: 154.4 s before the performance round, 153.3 s after"),
        "{}",
        text(&result)
    );
    let prompt = std::fs::read_to_string(dir.join("out/round-1/prompt.md")).unwrap();
    assert!(prompt.contains("Make the robot work faster") && prompt.contains("154.4 s"), "{prompt}");
    assert_eq!(std::fs::read_to_string(dir.join("out/final.py")).unwrap().trim_end(), faster.trim_end());
}

#[test]
fn interactive_guidance_from_the_user_joins_the_next_feedback() {
    let dir = scratch("interactive");
    let server = ScriptedServer::start(vec![
        Answer::ok(openai_reply(&with_program(&wrong_parameter()))),
        Answer::ok(openai_reply(&with_program(&reference()))),
    ]);
    let mut command = generate(&dir, "openai", &server, &["--interactive"]);
    command
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped());
    let mut child = command.spawn().unwrap();
    {
        use std::io::Write;
        let mut stdin = child.stdin.take().unwrap();
        stdin.write_all(b"Keep the safe distance at 0.3 m.\n").unwrap();
    }
    let result = child.wait_with_output().unwrap();
    assert_eq!(result.status.code(), Some(0), "{}", text(&result));
    let feedback = last_user_message(&server.requests()[1].body);
    assert!(feedback.contains("## Guidance from the user\nKeep the safe distance at 0.3 m."), "{feedback}");
}

#[test]
fn a_server_that_is_not_there_is_unreachable() {
    let dir = scratch("unreachable");
    let absent = ScriptedServer::absent();
    let result = output(generate(&dir, "openai", &absent, &["--retries", "0"]));
    assert_eq!(result.status.code(), Some(1), "{}", text(&result));
    assert!(text(&result).contains("(unreachable)") && text(&result).contains("cannot reach"), "{}", text(&result));
}

#[test]
fn interactive_shows_the_round_s_report_and_the_user_can_accept_the_program() {
    let dir = scratch("accept");
    let server = ScriptedServer::start(vec![Answer::ok(openai_reply(&with_program(&wrong_parameter())))]);
    let mut command = generate(&dir, "openai", &server, &["--interactive"]);
    command
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped());
    let mut child = command.spawn().unwrap();
    {
        use std::io::Write;
        child.stdin.take().unwrap().write_all(b"a\n").unwrap();
    }
    let result = child.wait_with_output().unwrap();
    assert_eq!(result.status.code(), Some(0), "{}", text(&result));
    let shown = text(&result);
    assert!(shown.contains("round 0: 6/7 conditions met, 1 errors"), "{shown}");
    assert!(shown.contains("[wrong_parameter] (line 16)") && shown.contains("unmet safe-distance"), "{shown}");
    assert!(shown.contains("accepted by the user with conditions unmet"), "{shown}");
    assert_eq!(server.requests().len(), 1);
    assert_eq!(std::fs::read_to_string(dir.join("out/final.py")).unwrap(), wrong_parameter());
}

/// The guest template's program (task 1 in Rust) in a reply's ```rust block.
fn with_rust_program(program: &str) -> String {
    format!("Here is the program.\n\n```rust\n{program}```\n")
}

#[test]
fn a_rust_program_with_a_type_error_is_fed_back_as_a_syntax_error_and_fixed() {
    let dir = scratch("rust-type-error");
    let good = std::fs::read_to_string(crate::common::root().join("guest-template/src/program.rs")).unwrap();
    let bad = good.replace("let name = format!(\"brick_{order}\");", "let name: f64 = format!(\"brick_{order}\");");
    assert_ne!(bad, good);
    let bad_line = bad.lines().position(|l| l.contains("let name: f64")).unwrap() + 1;
    let server = ScriptedServer::start(vec![
        Answer::ok(openai_reply(&with_rust_program(&bad))),
        Answer::ok(openai_reply(&with_rust_program(&good))),
    ]);
    let result = output(generate(&dir, "openai", &server, &["--language", "rust"]));
    assert_eq!(result.status.code(), Some(0), "{}", text(&result));

    let requests = server.requests();
    let system = requests[0].body["messages"][0]["content"].as_str().unwrap().to_owned();
    assert!(system.contains("```rust") && system.contains("pub fn run() -> Result<(), Failure>"), "{system}");
    let feedback = last_user_message(&requests[1].body);
    assert!(feedback.contains(&format!("syntax at line {bad_line}")), "{feedback}");
    assert!(feedback.contains("E0308: mismatched types"), "{feedback}");
    let out = dir.join("out");
    assert!(out.join("round-0/program.rs").is_file());
    assert_eq!(std::fs::read_to_string(out.join("final.rs")).unwrap(), good);
}

/// Runs `command`, following the child's peak memory (VmHWM) until it exits; the output
/// and the peak in MiB.
fn output_and_peak_mib(mut command: Command) -> (Output, f64) {
    let child = command.stdout(std::process::Stdio::piped()).stderr(std::process::Stdio::piped()).spawn().unwrap();
    let status_file = format!("/proc/{}/status", child.id());
    let watcher = std::thread::spawn(move || {
        let mut peak_kib = 0.0_f64;
        while let Ok(status) = std::fs::read_to_string(&status_file) {
            if let Some(line) = status.lines().find(|l| l.starts_with("VmHWM:")) {
                let kib: f64 =
                    line.trim_start_matches("VmHWM:").trim().trim_end_matches("kB").trim().parse().unwrap_or(0.0);
                peak_kib = peak_kib.max(kib);
            }
            if status.lines().any(|l| l.starts_with("State:") && l.contains("zombie")) {
                break;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        peak_kib / 1024.0
    });
    let output = child.wait_with_output().unwrap();
    (output, watcher.join().unwrap())
}

/// The total size of the files under `dir`, bytes.
fn size_of(dir: &Path) -> u64 {
    std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .flatten()
                .map(|e| if e.path().is_dir() { size_of(&e.path()) } else { e.metadata().map_or(0, |m| m.len()) })
                .sum()
        })
        .unwrap_or(0)
}

#[test]
fn a_400_mb_reply_is_a_malformed_reply_read_no_further() {
    let dir = scratch("flood");
    let server = ScriptedServer::start(vec![Answer::Flood { bytes: 400 << 20 }]);
    let started = Instant::now();
    let (output, peak_mib) =
        output_and_peak_mib(generate(&dir, "openai", &server, &["--rounds", "0", "--retries", "0"]));
    assert_eq!(output.status.code(), Some(1), "{}", text(&output));
    assert!(text(&output).contains("malformed_reply") && text(&output).contains("larger than"), "{}", text(&output));
    assert!(started.elapsed() < Duration::from_secs(30));
    assert!(peak_mib < 200.0, "mortar's peak memory was {peak_mib:.0} MiB");
    assert!(size_of(&dir) < 1 << 20, "{} bytes were written", size_of(&dir));
}

#[test]
fn a_reply_that_trickles_is_cut_by_the_total_timeout() {
    let dir = scratch("trickle");
    let server = ScriptedServer::start(vec![Answer::Trickle { every: Duration::from_secs(1) }]);
    let started = Instant::now();
    let (output, peak_mib) = output_and_peak_mib(generate(
        &dir,
        "openai",
        &server,
        &["--rounds", "0", "--retries", "0", "--timeout-s", "3"],
    ));
    assert_eq!(output.status.code(), Some(1), "{}", text(&output));
    assert!(text(&output).contains("timeout"), "{}", text(&output));
    assert!(started.elapsed() < Duration::from_secs(20), "{:?}", started.elapsed());
    assert!(peak_mib < 200.0, "mortar's peak memory was {peak_mib:.0} MiB");
}

#[test]
fn credentials_reach_no_transcript_and_no_message() {
    let dir = scratch("credentials");
    let server = ScriptedServer::absent();
    let url = server.url.replace("http://", "http://alice:hunter2@");
    let mut command = Command::new(env!("CARGO_BIN_EXE_mortar"));
    command
        .current_dir(crate::common::root())
        .args(["generate", TASK, "--provider", "openai", "--model", "m", "--base-url", &url, "--rounds", "0"])
        .args(["--retries", "0", "--api-key", "sk-very-secret"])
        .arg("--out")
        .arg(dir.join("out"))
        .arg("--llm-cache")
        .arg(dir.join("llm-cache"));
    let output = output(command);
    assert_eq!(output.status.code(), Some(1), "{}", text(&output));
    let transcript = std::fs::read_to_string(dir.join("out/transcript.jsonl")).unwrap_or_default();
    for secret in ["hunter2", "sk-very-secret"] {
        assert!(!text(&output).contains(secret), "{secret} in {}", text(&output));
        assert!(!transcript.contains(secret), "{secret} in the transcript");
    }
    assert!(text(&output).contains("unreachable"), "{}", text(&output));
}
