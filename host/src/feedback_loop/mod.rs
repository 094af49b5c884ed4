//! The closed loop of the method: round 0 prompts the LLM for a program, every round runs
//! the program in the sandbox and sends the findings (errors with their lines and
//! categories, unmet conditions) back, until every condition is met or the rounds run
//! out; an optional performance round asks for a shorter working time. Each round leaves
//! its prompt, reply, program and report in the output folder, and the transcript lets an
//! interrupted run resume where it stopped.

pub mod transcript;

use std::io::BufRead;
use std::path::{Path, PathBuf};

use serde_json::{Value, json};

use crate::llm::{Client, Conversation, LlmError, Message, Role, code};
use crate::prompt::{self, Findings, Prompt, PromptError, PromptOptions};
use crate::run::RunError;
use crate::run::{self, Program, RunSetup};
use crate::rust_build::RustBuilder;
use crate::sandbox::{Limits, Sandbox, SkillComponent};
use crate::task::Task;
use transcript::{Event, PromptKind, RunSettings, Transcript, TranscriptError};

/// How the loop runs.
#[derive(Clone, Debug)]
pub struct LoopSettings {
    pub options: PromptOptions,
    /// Feedback rounds after round 0, at most.
    pub rounds: u32,
    /// Add a performance round once every condition is met.
    pub optimize: bool,
    /// Show each round and let the user accept, stop or add guidance.
    pub interactive: bool,
    pub out_dir: PathBuf,
    pub resume: bool,
    pub limits: Limits,
    /// The interpreter of Python programs.
    pub python: run::PythonChoice,
    /// Skills the programs may call; their functions join the first prompt.
    pub skills: Vec<SkillComponent>,
    /// Which rounds keep their replay page.
    pub replays: Replays,
}

/// Which rounds keep their replay page (about 1 MB each).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Replays {
    /// Every round's, to watch how the program changed (`generate`).
    EveryRound,
    /// The last round's alone (`eval`, where thousands of rounds would fill the disk).
    LastRound,
}

#[derive(Debug, thiserror::Error)]
pub enum LoopError {
    #[error("the LLM request of round {round} failed ({}): {source}", source.category())]
    Llm { round: u32, source: LlmError },
    #[error(transparent)]
    Prompt(#[from] PromptError),
    #[error(transparent)]
    Transcript(#[from] TranscriptError),
    #[error("{}: {source}", path.display())]
    Io { path: PathBuf, source: std::io::Error },
    #[error("the program could not be run: {0}")]
    Run(#[from] RunError),
    #[error("the skills could not be read: {0}")]
    Skills(#[from] crate::sandbox::SandboxError),
    #[error("{0}")]
    Resume(String),
    #[error("{0}")]
    Replay(String),
    /// The transcript to resume was made with other settings.
    #[error("{}: made with another {}; start afresh (another --out, or without --resume)", path.display(), differences.join(", "))]
    Mismatch { path: PathBuf, differences: Vec<String> },
}

/// A round's replay page, in the round's folder (see [`Replays`]).
pub const REPLAY_FILE: &str = "replay.html";

/// How a generation ended.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopOutcome {
    pub met: bool,
    /// The user accepted a program that does not meet every condition (`--interactive`).
    pub accepted: bool,
    /// The last round that ran.
    pub rounds: u32,
    /// The round whose program is the result (`final.py` or `final.rs`), if any produced one.
    pub final_round: Option<u32>,
    /// Working time of the first program that met the task, and of the final one.
    pub working_time_before_s: Option<f64>,
    pub working_time_after_s: Option<f64>,
}

/// What one round produced.
struct RoundResult {
    code: Option<String>,
    findings: Findings,
    met: bool,
}

/// The closed loop for one task.
pub struct FeedbackLoop<'a> {
    task: &'a Task,
    client: &'a Client,
    sandbox: &'a Sandbox,
    settings: LoopSettings,
    transcript: Transcript,
    conversation: Conversation,
}

impl<'a> FeedbackLoop<'a> {
    pub fn new(task: &'a Task, client: &'a Client, sandbox: &'a Sandbox, settings: LoopSettings) -> Self {
        let transcript = Transcript::at(&settings.out_dir);
        Self {
            task,
            client,
            sandbox,
            settings,
            transcript,
            conversation: Conversation { system: String::new(), messages: Vec::new() },
        }
    }

    /// Runs the loop (or resumes it) to its end.
    pub fn run(&mut self) -> Result<LoopOutcome, LoopError> {
        std::fs::create_dir_all(&self.settings.out_dir).map_err(|source| self.io(&self.settings.out_dir, source))?;
        let mut state =
            if self.settings.resume && self.transcript.path().exists() { self.resume()? } else { self.start()? };
        if let Some(done) = state.finished.take() {
            return Ok(done);
        }
        let mut guidance: Option<String> = None;
        let (mut best, mut first_met_time) = (None::<(u32, f64)>, None::<f64>);
        let mut accepted = None;
        loop {
            let round = state.next_round;
            let (kind, prompt) = match &state.last {
                None => {
                    let skills = run::skill_docs(self.sandbox, &self.settings.skills, self.task)?;
                    (PromptKind::Initial, prompt::initial(self.task, &self.settings.options, &skills)?)
                }
                Some((code, findings)) => (
                    PromptKind::Feedback,
                    prompt::feedback(self.task, &self.settings.options, round, code, findings, guidance.as_deref())?,
                ),
            };
            guidance = None;
            let result = self.round(round, kind, &prompt)?;
            if result.met {
                first_met_time = Some(result.findings.working_time_s);
                best = Some((round, result.findings.working_time_s));
            }
            let met = result.met;
            state.last = Some((result.code.unwrap_or_default(), result.findings));
            if met || round >= self.settings.rounds {
                break;
            }
            if self.settings.interactive {
                let findings = state.last.as_ref().map(|(_, findings)| findings);
                match ask_user(round, findings)? {
                    UserChoice::Stop => break,
                    UserChoice::Accept => {
                        self.transcript.append(&Event::Accepted { round })?;
                        accepted = Some(round);
                        break;
                    }
                    UserChoice::Continue(text) => {
                        if let Some(text) = &text {
                            self.transcript.append(&Event::Guidance { round: round + 1, text: text.clone() })?;
                        }
                        guidance = text;
                    }
                }
            }
            state.next_round = round + 1;
        }
        let last_round = state.next_round;
        let mut rounds = last_round;
        if let (true, Some((_, time)), Some((code, findings))) = (self.settings.optimize, best, &state.last) {
            let round = last_round + 1;
            let prompt = prompt::performance(self.task, &self.settings.options, code, findings)?;
            let result = self.round(round, PromptKind::Performance, &prompt)?;
            rounds = round;
            if result.met && result.findings.working_time_s < time {
                best = Some((round, result.findings.working_time_s));
            }
        }
        if self.settings.replays == Replays::LastRound {
            self.remove_replays_before(rounds)?;
        }
        let met = best.is_some();
        let final_round = best.map(|(round, _)| round).or(accepted);
        if let Some(round) = final_round {
            let from = self.round_dir(round).join(self.program_file());
            let to = self.settings.out_dir.join(format!("final.{}", self.settings.options.language.extension()));
            crate::atomic_write::copy(&from, &to).map_err(|source| self.io(&to, source))?;
        }
        self.transcript.append(&Event::End { met, rounds, final_round })?;
        Ok(LoopOutcome {
            met,
            accepted: accepted.is_some(),
            rounds,
            final_round,
            working_time_before_s: first_met_time,
            working_time_after_s: best.map(|(_, time)| time),
        })
    }

    /// Removes the replay pages of the rounds before `last`.
    fn remove_replays_before(&self, last: u32) -> Result<(), LoopError> {
        for round in 0..last {
            let page = self.round_dir(round).join(REPLAY_FILE);
            match std::fs::remove_file(&page) {
                Err(source) if source.kind() != std::io::ErrorKind::NotFound => return Err(self.io(&page, source)),
                _ => {}
            }
        }
        Ok(())
    }

    fn io(&self, path: &Path, source: std::io::Error) -> LoopError {
        LoopError::Io { path: path.to_path_buf(), source }
    }

    /// The name of a round's program file: `program.py` or `program.rs`.
    fn program_file(&self) -> String {
        format!("program.{}", self.settings.options.language.extension())
    }

    fn round_dir(&self, round: u32) -> PathBuf {
        self.settings.out_dir.join(format!("round-{round}"))
    }

    /// A fresh start: an empty transcript with its start event.
    fn start(&mut self) -> Result<LoopState, LoopError> {
        self.transcript.rewrite(&[])?;
        self.transcript.append(&self.start_event())?;
        Ok(LoopState { next_round: 0, last: None, finished: None })
    }

    /// The start event of this run: everything it is made with.
    fn start_event(&self) -> Event {
        let config = self.client.config();
        Event::Start {
            task: self.task.file.id.clone(),
            options: self.settings.options,
            provider: config.kind.name().to_owned(),
            model: config.model.clone(),
            settings: Some(RunSettings {
                base_url: crate::llm::without_user_info(&config.base_url),
                sample: config.sample,
                max_tokens: config.max_tokens,
                limits: self.settings.limits.clone(),
                skills: self.settings.skills.iter().map(|skill| skill.name.clone()).collect(),
            }),
        }
    }

    /// What differs between the transcript's start and this run's, by name.
    fn differences(&self, recorded: &Event) -> Vec<String> {
        let (
            Event::Start { task, options, provider, model, settings },
            Event::Start { task: t, options: o, provider: p, model: m, settings: s },
        ) = (recorded, &self.start_event())
        else {
            return vec!["the start event".into()];
        };
        let mut differ = Vec::new();
        let mut compare = |name: &str, was: String, now: String| {
            if was != now {
                differ.push(format!("{name} ({was} in the transcript, {now} now)"));
            }
        };
        compare("task", task.clone(), t.clone());
        compare("provider", provider.clone(), p.clone());
        compare("model", model.clone(), m.clone());
        compare("prompt options", format!("{options:?}"), format!("{o:?}"));
        match (settings, s) {
            (Some(was), Some(now)) => {
                // The base URL is kept but not compared: a server that restarted on
                // another port serves the same model.
                compare("sample", was.sample.to_string(), now.sample.to_string());
                compare("max tokens", was.max_tokens.to_string(), now.max_tokens.to_string());
                compare("limits", format!("{:?}", was.limits), format!("{:?}", now.limits));
                compare("skills", was.skills.join(", "), now.skills.join(", "));
            }
            _ => differ.push("the settings (the transcript does not record them)".into()),
        }
        differ
    }

    /// Goes on from the transcript: the conversation so far is rebuilt, a round that was
    /// cut short is dropped and done again.
    fn resume(&mut self) -> Result<LoopState, LoopError> {
        let events = self.transcript.read()?;
        let Some(start) = events.first() else {
            return Err(LoopError::Resume(format!("{}: no start event", self.transcript.path().display())));
        };
        let differences = self.differences(start);
        if !differences.is_empty() {
            return Err(LoopError::Mismatch { path: self.transcript.path().to_path_buf(), differences });
        }
        if let Some(Event::End { met, rounds, final_round }) = events.last() {
            return Ok(LoopState {
                next_round: rounds + 1,
                last: None,
                finished: Some(LoopOutcome {
                    met: *met,
                    accepted: events.iter().any(|e| matches!(e, Event::Accepted { .. })),
                    rounds: *rounds,
                    final_round: *final_round,
                    working_time_before_s: None,
                    working_time_after_s: None,
                }),
            });
        }
        let complete = events.iter().rposition(|e| matches!(e, Event::Outcome { .. })).map_or(1, |i| i + 1);
        let kept = &events[..complete];
        self.transcript.rewrite(kept)?;
        let mut last_round = None;
        for event in kept {
            match event {
                Event::Prompt { system, user, .. } => {
                    self.conversation.system = system.clone();
                    self.conversation.messages.push(Message { role: Role::User, content: user.clone() });
                }
                Event::Reply { text, .. } => {
                    self.conversation.messages.push(Message { role: Role::Assistant, content: text.clone() })
                }
                Event::Outcome { round, .. } => last_round = Some(*round),
                _ => {}
            }
        }
        let Some(round) = last_round else {
            return Ok(LoopState { next_round: 0, last: None, finished: None });
        };
        let dir = self.round_dir(round);
        let code = crate::load::own_text_file(&dir.join(self.program_file())).unwrap_or_default();
        let report_path = dir.join("report.json");
        let text = crate::load::own_text_file(&report_path).map_err(|source| self.io(&report_path, source))?;
        let findings: Findings =
            serde_json::from_str(&text).map_err(|e| LoopError::Resume(format!("{}: {e}", report_path.display())))?;
        Ok(LoopState { next_round: round + 1, last: Some((code, findings)), finished: None })
    }

    /// One round: prompt, reply, program, sandbox run, files and transcript.
    fn round(&mut self, round: u32, kind: PromptKind, prompt: &Prompt) -> Result<RoundResult, LoopError> {
        let dir = self.round_dir(round);
        std::fs::create_dir_all(&dir).map_err(|source| self.io(&dir, source))?;
        self.write(&dir.join("prompt.md"), &format!("# System\n\n{}\n# User\n\n{}", prompt.system, prompt.user))?;
        self.transcript.append(&Event::Prompt {
            round,
            kind,
            system: prompt.system.clone(),
            user: prompt.user.clone(),
        })?;
        self.conversation.system = prompt.system.clone();
        self.conversation.messages.push(Message { role: Role::User, content: prompt.user.clone() });
        let reply = match self.client.complete(&self.conversation) {
            Ok(reply) => reply,
            Err(source) => {
                self.transcript.append(&Event::LlmError {
                    round,
                    category: source.category().to_owned(),
                    message: source.to_string(),
                })?;
                return Err(LoopError::Llm { round, source });
            }
        };
        self.write(&dir.join("reply.md"), &reply.text)?;
        self.transcript.append(&Event::Reply { round, text: reply.text.clone(), cached: reply.cached })?;
        self.conversation.messages.push(Message { role: Role::Assistant, content: reply.text.clone() });
        let language = self.settings.options.language;
        let code = code::extract(&reply.text, language);
        let report = match &code {
            Some(code) => {
                self.write(&dir.join(self.program_file()), code)?;
                let path = PathBuf::from(format!("round-{round}.{}", language.extension()));
                let program = Program { path, code: run::Code::for_language(language, code.clone()) };
                let rust = RustBuilder::for_sandbox(self.sandbox);
                let setup = RunSetup {
                    sandbox: self.sandbox,
                    skills: &self.settings.skills,
                    rust: &rust,
                    limits: self.settings.limits.clone(),
                    python: self.settings.python,
                };
                let run = run::run_with(&setup, self.task.clone(), program)?;
                let report = run.report();
                let replay = crate::replay::document(&report, &run.task, &report.program, &run.program.code);
                crate::replay::write_replay(&dir.join(REPLAY_FILE), &replay).map_err(LoopError::Replay)?;
                serde_json::to_value(&report).unwrap_or(Value::Null)
            }
            None => no_code_report(self.task),
        };
        let report_path = dir.join("report.json");
        self.write(&report_path, &format!("{report:#}\n"))?;
        let findings: Findings = serde_json::from_value(report.clone())
            .map_err(|e| LoopError::Resume(format!("{}: {e}", report_path.display())))?;
        let met = code.is_some() && findings.met;
        self.transcript.append(&Event::Outcome {
            round,
            has_code: code.is_some(),
            met,
            condition_recall: findings.condition_recall,
            working_time_s: findings.working_time_s,
        })?;
        Ok(RoundResult { code, findings, met })
    }

    fn write(&self, path: &Path, text: &str) -> Result<(), LoopError> {
        crate::atomic_write::write(path, text.as_bytes()).map_err(|source| self.io(path, source))
    }
}

/// Where a (resumed) loop stands.
struct LoopState {
    next_round: u32,
    last: Option<(String, Findings)>,
    finished: Option<LoopOutcome>,
}

/// The report of a round whose reply held no program: a syntax error that says so, and
/// every condition unmet.
fn no_code_report(task: &Task) -> Value {
    let conditions: Vec<Value> = task
        .file
        .conditions
        .iter()
        .map(|c| {
            json!({
                "id": c.id,
                "description": c.description,
                "category": c.category,
                "status": "not_reached",
                "met": false,
                "detail": "no program ran",
            })
        })
        .collect();
    json!({
        "task": task.file.id,
        "program": null,
        "executable": false,
        "met": false,
        "condition_recall": 0.0,
        "conditions": conditions,
        "errors": [{
            "category": "syntax",
            "message": "the reply holds no program: reply with the whole program in one fenced ```python block",
            "line": null,
        }],
        "working_time_s": 0.0,
        "energy_j": 0.0,
    })
}

enum UserChoice {
    Stop,
    Accept,
    Continue(Option<String>),
}

/// Shows the person on the loop the round's report and asks what to do: Enter goes on,
/// `a` accepts the program as it is, `s` stops, any other text is guidance for the next
/// prompt.
fn ask_user(round: u32, findings: Option<&Findings>) -> Result<UserChoice, LoopError> {
    if let Some(findings) = findings {
        let met = findings.conditions.iter().filter(|c| c.met).count();
        eprintln!(
            "round {round}: {met}/{} conditions met, {} errors",
            findings.conditions.len(),
            findings.errors.len()
        );
        for error in &findings.errors {
            let line = error.line.map_or(String::new(), |line| format!(" (line {line})"));
            eprintln!("  [{}]{line} {}", error.category, crate::terminal::escaped(&error.message));
        }
        for condition in findings.conditions.iter().filter(|c| !c.met) {
            eprintln!("  unmet {}: {}", condition.id, crate::terminal::escaped(&condition.detail));
        }
    }
    eprintln!("Enter: next round; a: accept this program; s: stop; or type guidance for the LLM:");
    let mut line = String::new();
    std::io::stdin()
        .lock()
        .read_line(&mut line)
        .map_err(|source| LoopError::Io { path: PathBuf::from("<stdin>"), source })?;
    Ok(match line.trim() {
        "" => UserChoice::Continue(None),
        "a" | "accept" => UserChoice::Accept,
        "s" | "stop" => UserChoice::Stop,
        text => UserChoice::Continue(Some(text.to_owned())),
    })
}
