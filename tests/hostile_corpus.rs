//! The hostile corpus (tests/corpus/hostile/cases.toml): programs and inputs that try to
//! escape, exhaust or confuse mortar, each with the classified outcome it must get. Every
//! case runs as a user runs it (the `mortar` binary), and must end with its exit code
//! (1: the program failed; 2: bad input), in under 25 s (45 s where a Rust program is
//! built first: rustc, on 2 cores beside the other cases, takes most of it), with the
//! host's peak memory under 1 GiB, and, where a run happened, with its report written.
//!
//! A case is one of:
//! - `[[python]]`: `source` run on `task` under each interpreter of `interpreters`;
//! - `[[rust]]` / `[[component]]`: a Rust source, or a WAT text built into a component;
//! - `[[file]]`: a task or program file (given as `text`, where `{root}` stands for the
//!   repository, or as `bytes_hex`) passed where `run` takes one (`as` = task | program);
//! - `[[reply]]`: an LLM's reply (`body`, the HTTP body as is) in `mortar generate`.
//!
//! `expect` lists words that must all appear in what the run says: the termination's
//! kind and the first error's category and message in the report, or the command's
//! output where no report was written. `monty` / `cpython` replace it per interpreter;
//! `expect_one_of` lists words of which at least one must appear (outcomes that depend
//! on the machine's speed, such as a work budget or the deadline, whichever comes first).
//! A `[[file]]` case with `link` is a symbolic link to that path (`/dev/zero`); one with
//! `from` starts from that repository file, with each `replace` pair applied in order
//! (task and robot files with one field made hostile); `beside` lists files written next
//! to it (a robot file the task names, a symlink out of the task's folder), made alike.
//!
//! A command still running after [`KILL_AFTER`] is killed, and its case fails.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use serde::Deserialize;
use serde_json::Value;

use crate::common::scripted_server::{Answer, ScriptedServer};

const MAX_WALL: Duration = Duration::from_secs(25);
/// The same for a case that builds a Rust program before it runs (the build has limits
/// of its own; on a loaded 2-core machine it alone took 20–25 s).
const MAX_WALL_WITH_BUILD: Duration = Duration::from_secs(45);
/// When a command that hangs is killed, so that no case can hang the test machine.
const KILL_AFTER: Duration = Duration::from_secs(60);
const MAX_PEAK_MIB: f64 = 1024.0;

#[derive(Deserialize)]
struct Corpus {
    #[serde(default)]
    python: Vec<PythonCase>,
    #[serde(default)]
    rust: Vec<SourceCase>,
    #[serde(default)]
    component: Vec<SourceCase>,
    #[serde(default)]
    file: Vec<FileCase>,
    #[serde(default)]
    reply: Vec<ReplyCase>,
}

#[derive(Deserialize)]
struct PythonCase {
    name: String,
    source: String,
    #[serde(default = "smoke_task")]
    task: String,
    #[serde(default = "both")]
    interpreters: Vec<String>,
    #[serde(default)]
    expect: Vec<String>,
    #[serde(default)]
    monty: Option<Vec<String>>,
    #[serde(default)]
    cpython: Option<Vec<String>>,
    #[serde(default)]
    expect_one_of: Vec<String>,
    #[serde(default = "failed")]
    exit: i32,
}

#[derive(Deserialize)]
struct SourceCase {
    name: String,
    source: String,
    #[serde(default = "smoke_task")]
    task: String,
    expect: Vec<String>,
    #[serde(default = "failed")]
    exit: i32,
}

#[derive(Deserialize)]
struct FileCase {
    name: String,
    #[serde(rename = "as")]
    role: String,
    #[serde(default)]
    text: Option<String>,
    #[serde(default)]
    bytes_hex: Option<String>,
    /// The file is a symbolic link to this path instead.
    #[serde(default)]
    link: Option<String>,
    /// The file starts as this repository file instead (`text` then unused).
    #[serde(default)]
    from: Option<String>,
    /// `[old, new]` pairs replaced in order in the file's text.
    #[serde(default)]
    replace: Vec<[String; 2]>,
    /// Files written beside it.
    #[serde(default)]
    beside: Vec<BesideFile>,
    /// The file's extension (`toml`, `py`, `wasm`, ...).
    extension: String,
    expect: Vec<String>,
    /// Words that must not appear in anything the command says (a secret of a file).
    #[serde(default)]
    absent: Vec<String>,
    #[serde(default = "bad_input")]
    exit: i32,
}

/// A file beside a `[[file]]` case's input: `text`, or a repository file (`from`) with
/// `replace` applied, or a symbolic link (`link`).
#[derive(Deserialize)]
struct BesideFile {
    name: String,
    #[serde(default)]
    text: Option<String>,
    #[serde(default)]
    from: Option<String>,
    #[serde(default)]
    replace: Vec<[String; 2]>,
    #[serde(default)]
    link: Option<String>,
}

/// The text of a corpus file: `text` or the repository's `from`, with `{root}` standing
/// for the repository and each `replace` pair applied.
fn corpus_text(text: Option<&str>, from: Option<&str>, replace: &[[String; 2]]) -> String {
    let root = crate::common::root();
    let base = match from {
        Some(from) => std::fs::read_to_string(root.join(from)).unwrap_or_else(|e| panic!("{from}: {e}")),
        None => text.unwrap_or_default().to_owned(),
    };
    let root = root.display().to_string();
    replace.iter().fold(base.replace("{root}", &root), |text, [old, new]| {
        assert!(text.contains(old.as_str()), "the corpus replaces {old:?}, which the file does not hold");
        text.replace(old.as_str(), &new.replace("{root}", &root))
    })
}

#[derive(Deserialize)]
struct ReplyCase {
    name: String,
    body: String,
    #[serde(default = "ok")]
    status: u16,
    expect: Vec<String>,
    #[serde(default = "failed")]
    exit: i32,
}

fn smoke_task() -> String {
    "tasks/00-pick-and-place.toml".into()
}
fn both() -> Vec<String> {
    vec!["monty".into(), "cpython".into()]
}
fn failed() -> i32 {
    1
}
fn bad_input() -> i32 {
    2
}
fn ok() -> u16 {
    200
}

fn corpus() -> Corpus {
    let path = crate::common::root().join("tests/corpus/hostile/cases.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn scratch(name: &str) -> PathBuf {
    let slug: String = name.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("hostile-corpus").join(slug);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// What one case's command did.
struct Outcome {
    code: Option<i32>,
    /// Whether it was killed for running past [`KILL_AFTER`].
    killed: bool,
    elapsed: Duration,
    peak_mib: f64,
    /// The report, where the command wrote one.
    report: Option<Value>,
    said: String,
}

/// Runs `command`, following its peak memory, with its report (if any) in `report`;
/// kills it after [`KILL_AFTER`].
fn run(mut command: Command, report: &Path) -> Outcome {
    let started = Instant::now();
    let mut child = command.stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().expect("mortar starts");
    let status_file = format!("/proc/{}/status", child.id());
    let watcher = std::thread::spawn(move || {
        let mut peak_kib = 0.0_f64;
        while let Ok(status) = std::fs::read_to_string(&status_file) {
            if let Some(line) = status.lines().find(|l| l.starts_with("VmHWM:")) {
                let value = line.trim_start_matches("VmHWM:").trim().trim_end_matches("kB").trim();
                peak_kib = peak_kib.max(value.parse().unwrap_or(0.0));
            }
            if status.contains("zombie") {
                break;
            }
            std::thread::sleep(Duration::from_millis(10));
        }
        peak_kib / 1024.0
    });
    let stdout = drain(child.stdout.take());
    let stderr = drain(child.stderr.take());
    let (status, killed) = wait_or_kill(&mut child, started + KILL_AFTER);
    let elapsed = started.elapsed();
    let (stdout, stderr) = (stdout.join().unwrap(), stderr.join().unwrap());
    let said = format!("{}{}", String::from_utf8_lossy(&stdout), String::from_utf8_lossy(&stderr));
    let report = std::fs::read_to_string(report).ok().and_then(|text| serde_json::from_str(&text).ok());
    Outcome { code: status.code(), killed, elapsed, peak_mib: watcher.join().unwrap(), report, said }
}

/// Reads a child's pipe to its end on a thread of its own (a full pipe would block it).
fn drain(pipe: Option<impl std::io::Read + Send + 'static>) -> std::thread::JoinHandle<Vec<u8>> {
    std::thread::spawn(move || {
        let mut bytes = Vec::new();
        if let Some(mut pipe) = pipe {
            let _ = pipe.read_to_end(&mut bytes);
        }
        bytes
    })
}

/// Waits for `child` until `deadline`, then kills it; its status, and whether it was killed.
fn wait_or_kill(child: &mut std::process::Child, deadline: Instant) -> (std::process::ExitStatus, bool) {
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return (status, false);
        }
        if Instant::now() >= deadline {
            let _ = child.kill();
            return (child.wait().unwrap(), true);
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn mortar() -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_mortar"));
    command.current_dir(crate::common::root()).env("MORTAR_CACHE_DIR", crate::common::cache_dir());
    command
}

/// `mortar run` of `program` on `task`, with the report written to the case's folder.
fn run_program(dir: &Path, task: &str, program: &Path, extra: &[&str]) -> Outcome {
    let report = dir.join("report.json");
    let mut command = mortar();
    command.args(["run", task, "--program"]).arg(program).arg("--report").arg(&report).args(extra);
    run(command, &report)
}

/// What an outcome says, for matching `expect`: the report's termination kind and first
/// error, or the command's output.
fn said(outcome: &Outcome) -> String {
    match &outcome.report {
        Some(report) => format!(
            "{} {} {} | {}",
            report["termination"]["kind"].as_str().unwrap_or(report["termination"]["status"].as_str().unwrap_or("")),
            report["errors"][0]["category"].as_str().unwrap_or(""),
            report["errors"][0]["message"].as_str().unwrap_or(""),
            outcome.said
        ),
        None => outcome.said.clone(),
    }
}

/// What a case's outcome must say: every word of `all`, and one of `any` (if any).
struct Expect<'a> {
    all: &'a [String],
    any: &'a [String],
}

impl<'a> Expect<'a> {
    fn all(all: &'a [String]) -> Self {
        Self { all, any: &[] }
    }
}

/// Checks one outcome against the case's expectation; returns the problem, if any.
fn judge(
    name: &str,
    outcome: &Outcome,
    expect: Expect<'_>,
    exit: i32,
    needs_report: bool,
    max_wall: Duration,
) -> Option<String> {
    let said = said(outcome);
    let mut problems = Vec::new();
    if outcome.killed {
        problems.push(format!("killed after {KILL_AFTER:?}"));
    }
    if outcome.code != Some(exit) {
        problems.push(format!("exit {:?}, not {exit}", outcome.code));
    }
    if outcome.elapsed >= max_wall {
        problems.push(format!("took {:?}", outcome.elapsed));
    }
    if outcome.peak_mib >= MAX_PEAK_MIB {
        problems.push(format!("peak memory {:.0} MiB", outcome.peak_mib));
    }
    if needs_report && outcome.report.is_none() {
        problems.push("no report was written".into());
    }
    if let Some(missing) = expect.all.iter().find(|word| !said.contains(word.as_str())) {
        problems.push(format!("{missing:?} not said"));
    }
    if !expect.any.is_empty() && !expect.any.iter().any(|word| said.contains(word.as_str())) {
        problems.push(format!("none of {:?} said", expect.any));
    }
    (!problems.is_empty()).then(|| format!("{name}: {} — it said: {}", problems.join("; "), cut(&said)))
}

fn cut(text: &str) -> String {
    text.chars().take(600).collect()
}

/// Runs every case on two threads; returns the failures and how many ran.
fn run_all(cases: Vec<Box<dyn FnOnce() -> Option<String> + Send>>) -> (Vec<String>, usize) {
    let count = cases.len();
    let queue = std::sync::Mutex::new(cases);
    let failures = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..2 {
            scope.spawn(|| {
                loop {
                    let next = queue.lock().unwrap().pop();
                    let Some(case) = next else { break };
                    if let Some(failure) = case() {
                        failures.lock().unwrap().push(failure);
                    }
                }
            });
        }
    });
    (failures.into_inner().unwrap(), count)
}

#[test]
fn every_hostile_case_ends_classified_in_bounded_time_and_memory() {
    let corpus = corpus();
    let mut cases: Vec<Box<dyn FnOnce() -> Option<String> + Send>> = Vec::new();
    let mut kinds: BTreeMap<&str, usize> = BTreeMap::new();
    for case in corpus.python {
        for interpreter in case.interpreters.clone() {
            *kinds.entry("python").or_default() += 1;
            let expect = match interpreter.as_str() {
                "monty" => case.monty.clone(),
                _ => case.cpython.clone(),
            }
            .unwrap_or_else(|| case.expect.clone());
            let (name, source, task, exit) = (case.name.clone(), case.source.clone(), case.task.clone(), case.exit);
            let any = case.expect_one_of.clone();
            cases.push(Box::new(move || {
                let dir = scratch(&format!("{name}-{interpreter}"));
                let program = dir.join("program.py");
                std::fs::write(&program, &source).unwrap();
                let outcome = run_program(&dir, &task, &program, &["--python", &interpreter]);
                let expect = Expect { all: &expect, any: &any };
                judge(&format!("{name} ({interpreter})"), &outcome, expect, exit, true, MAX_WALL)
            }));
        }
    }
    for (kind, list, extension) in [("rust", corpus.rust, "rs"), ("component", corpus.component, "wasm")] {
        for case in list {
            *kinds.entry(kind).or_default() += 1;
            cases.push(Box::new(move || {
                let dir = scratch(&case.name);
                let program = dir.join(format!("program.{extension}"));
                if extension == "wasm" {
                    let wasm = wat::parse_str(&case.source).map_err(|e| e.to_string());
                    std::fs::write(&program, wasm.unwrap_or_else(|_| case.source.clone().into_bytes())).unwrap();
                } else {
                    std::fs::write(&program, &case.source).unwrap();
                }
                let outcome = run_program(&dir, &case.task, &program, &[]);
                let max_wall = if extension == "rs" { MAX_WALL_WITH_BUILD } else { MAX_WALL };
                judge(&case.name, &outcome, Expect::all(&case.expect), case.exit, case.exit == 1, max_wall)
            }));
        }
    }
    for case in corpus.file {
        *kinds.entry("file").or_default() += 1;
        cases.push(Box::new(move || {
            let dir = scratch(&case.name);
            let file = dir.join(format!("input.{}", case.extension));
            for beside in &case.beside {
                let path = dir.join(&beside.name);
                match &beside.link {
                    Some(target) => std::os::unix::fs::symlink(target, &path).unwrap(),
                    None => {
                        let text = corpus_text(beside.text.as_deref(), beside.from.as_deref(), &beside.replace);
                        std::fs::write(&path, text).unwrap();
                    }
                }
            }
            let bytes = match (&case.text, &case.bytes_hex) {
                (_, None) if case.text.is_some() || case.from.is_some() => {
                    corpus_text(case.text.as_deref(), case.from.as_deref(), &case.replace).into_bytes()
                }
                (None, Some(hex)) => {
                    (0..hex.len() / 2).map(|i| u8::from_str_radix(&hex[2 * i..2 * i + 2], 16).unwrap()).collect()
                }
                _ => Vec::new(),
            };
            match &case.link {
                Some(target) => std::os::unix::fs::symlink(target, &file).unwrap(),
                None => std::fs::write(&file, bytes).unwrap(),
            }
            let outcome = match case.role.as_str() {
                "task" => {
                    let reference = crate::common::root().join("tasks/00-pick-and-place.py");
                    run_program(&dir, &file.display().to_string(), &reference, &[])
                }
                _ => run_program(&dir, "tasks/00-pick-and-place.toml", &file, &[]),
            };
            let leaked = case.absent.iter().find(|word| said(&outcome).contains(word.as_str()));
            let judged = judge(&case.name, &outcome, Expect::all(&case.expect), case.exit, case.exit == 1, MAX_WALL);
            judged.or_else(|| leaked.map(|word| format!("{}: {word:?} was said", case.name)))
        }));
    }
    for case in corpus.reply {
        *kinds.entry("reply").or_default() += 1;
        cases.push(Box::new(move || {
            let dir = scratch(&case.name);
            let server = ScriptedServer::start(vec![Answer::raw(case.status, &case.body)]);
            let mut command = mortar();
            command
                .args(["generate", "tasks/00-pick-and-place.toml", "--provider", "openai", "--model", "m"])
                .args(["--base-url", &server.url, "--rounds", "0", "--retries", "0", "--api-key", "k"])
                .arg("--out")
                .arg(dir.join("out"))
                .arg("--llm-cache")
                .arg(dir.join("llm"));
            let outcome = run(command, &dir.join("out/round-0/report.json"));
            judge(&case.name, &outcome, Expect::all(&case.expect), case.exit, false, MAX_WALL)
        }));
    }
    let (failures, count) = run_all(cases);
    eprintln!("{count} hostile runs: {kinds:?}");
    assert!(count >= 100, "the corpus has {count} runs");
    assert!(failures.is_empty(), "{} of {count} cases went wrong:\n{}", failures.len(), failures.join("\n"));
}
