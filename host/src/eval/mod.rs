//! `mortar eval`: the paper's experiments as one command. Every cell (task × method ×
//! setting × sample) runs the closed loop in a folder of its own, so an interrupted
//! evaluation resumes cell by cell (a finished cell is read back, not rerun) and the LLM
//! cache answers any request made before. The raw results go to CSV and JSON, the
//! summary to a report with tables and SVG charts, as Markdown and as one HTML page.
//! One file per job: [`tables`] (CSV, means, the report's tables as data), [`charts`]
//! (the figures) on [`svg`] (axes, bars, lines), [`markdown`] and [`html`].

pub mod charts;
pub mod html;
pub mod markdown;
mod svg;
pub mod tables;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use clap::ValueEnum;
use serde::{Deserialize, Serialize};

use crate::feedback_loop::transcript::{Event, Transcript};
use crate::feedback_loop::{FeedbackLoop, LoopError, LoopSettings, Replays};
use crate::llm::connections::ConnectionLimit;
use crate::llm::{Client, ProviderConfig};
use crate::prompt::{Findings, Language, Method, PromptOptions};
use crate::sandbox::{Limits, Sandbox};
use crate::task::Task;

/// A prompt setting: the full prompt or one of the ablations.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Setting {
    /// API library and Chain of Action.
    Full,
    /// Without the API library.
    NoApi,
    /// Without the Chain of Action ("vanilla").
    NoCoa,
}

impl Setting {
    pub fn name(self) -> &'static str {
        match self {
            Setting::Full => "full",
            Setting::NoApi => "no-api",
            Setting::NoCoa => "no-coa",
        }
    }

    fn options(self, method: Method, python: crate::run::PythonChoice) -> PromptOptions {
        PromptOptions {
            method,
            api: self != Setting::NoApi,
            coa: self != Setting::NoCoa,
            low_level: false,
            language: Language::Python,
            python,
        }
    }
}

/// The four error types, in report order.
pub const ERROR_TYPES: [&str; 4] = ["syntax", "runtime", "wrong_action", "wrong_parameter"];

/// One cell's result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CellResult {
    pub task: String,
    pub method: String,
    pub setting: String,
    pub sample: u32,
    pub met: bool,
    /// The round in which every condition was first met.
    pub solved_at_round: Option<u32>,
    /// Prompts sent (one per round).
    pub prompts: u32,
    /// Errors of the first program, by type (syntax, runtime, wrong action, wrong parameter).
    pub first_errors: [u32; 4],
    /// Errors over all rounds.
    pub total_errors: u32,
    /// Lines of the last program (non-empty lines).
    pub lines_of_code: u32,
    /// Condition recall of the last program.
    pub condition_recall: f64,
    /// Working time of the last program, simulated seconds.
    pub working_time_s: f64,
    /// An LLM failure that ended the cell, if one did.
    pub llm_error: Option<String>,
    /// The replay page of the cell's last round, relative to the output folder (none
    /// where that round's reply had no program).
    #[serde(default)]
    pub replay: Option<String>,
}

impl CellResult {
    /// How the cell ended, in words.
    pub fn verdict(&self) -> String {
        match (&self.llm_error, self.solved_at_round) {
            (Some(error), _) => format!("LLM failed ({error})"),
            (None, Some(round)) => format!("met in round {round}"),
            (None, None) => format!("not met after {} prompts", self.prompts),
        }
    }
}

/// What to evaluate.
pub struct EvalPlan {
    pub tasks: Vec<Task>,
    pub methods: Vec<Method>,
    pub settings: Vec<Setting>,
    pub samples: u32,
    pub rounds: u32,
    pub provider: ProviderConfig,
    pub out_dir: PathBuf,
    pub limits: Limits,
    /// The interpreter of Python programs.
    pub python: crate::run::PythonChoice,
    /// Worker threads running cells at once, sharing the sandbox (its engine and
    /// compiled components); each run has a store of its own.
    pub jobs: usize,
    /// The most LLM requests in flight at once, over all workers.
    pub max_connections: usize,
    /// Only this shard's cells (and no report: `--merge` writes it).
    pub shard: Option<Shard>,
}

/// One of `count` shards: the cells whose index in the plan's order (tasks by file name,
/// then methods, settings and samples as given) is `index` modulo `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;

    /// `K/N`, with K < N.
    fn from_str(text: &str) -> Result<Self, String> {
        let parse = |part: &str| part.trim().parse::<usize>().ok();
        match text.split_once('/').map(|(k, n)| (parse(k), parse(n))) {
            Some((Some(index), Some(count))) if count > 0 && index < count => Ok(Self { index, count }),
            _ => Err(format!("expected K/N with 0 <= K < N (e.g. 0/4), got '{text}'")),
        }
    }
}

impl Shard {
    fn holds(self, index: usize) -> bool {
        index % self.count == self.index
    }
}

#[derive(Debug, thiserror::Error)]
pub enum EvalError {
    #[error(transparent)]
    Loop(#[from] LoopError),
    #[error("{}: {source}", path.display())]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{0}")]
    Llm(#[from] crate::llm::LlmError),
    #[error("{cell}: not finished in any of the folders merged ({folders})")]
    Unfinished { cell: String, folders: String },
}

impl EvalPlan {
    fn cell_dir(&self, task: &Task, method: Method, setting: Setting, sample: u32) -> PathBuf {
        self.out_dir
            .join("cells")
            .join(&task.file.id)
            .join(format!("{}-{}", method.name(), setting.name()))
            .join(format!("sample-{sample}"))
    }

    /// Every cell of the plan, in its stable order.
    fn cells(&self) -> Vec<Cell<'_>> {
        let mut cells = Vec::new();
        for task in &self.tasks {
            for &method in &self.methods {
                for &setting in &self.settings {
                    for sample in 0..self.samples {
                        cells.push(Cell { task, method, setting, sample });
                    }
                }
            }
        }
        cells
    }

    /// Runs every cell (of the shard, if one is given; resuming where an earlier run
    /// stopped) on `jobs` workers, and writes the results and the report (not for a
    /// shard). The results are in the plan's order whatever order the cells ended in.
    pub fn run(&self, sandbox: &Sandbox) -> Result<Vec<CellResult>, EvalError> {
        let cells: Vec<Cell<'_>> = self
            .cells()
            .into_iter()
            .enumerate()
            .filter(|(index, _)| self.shard.is_none_or(|shard| shard.holds(*index)))
            .map(|(_, cell)| cell)
            .collect();
        let connections = Arc::new(ConnectionLimit::new(self.max_connections));
        let done = AtomicUsize::new(0);
        let failed = AtomicBool::new(false);
        // Once a cell fails, the cells not yet begun are skipped (None).
        let slots = crate::workers::map_in_order(&cells, self.jobs, |cell| {
            if failed.load(Ordering::SeqCst) {
                return None;
            }
            let result = self.run_cell(sandbox, *cell, &connections);
            match &result {
                Ok(result) => progress(done.fetch_add(1, Ordering::SeqCst) + 1, cells.len(), result),
                Err(_) => failed.store(true, Ordering::SeqCst),
            }
            Some(result)
        });
        let mut results = Vec::with_capacity(cells.len());
        for slot in slots {
            match slot {
                Some(result) => results.push(result?),
                // A worker stopped early because another cell failed: that error is
                // returned below, or above if it came first.
                None => continue,
            }
        }
        if results.len() < cells.len() {
            return Err(EvalError::Unfinished { cell: "the evaluation".into(), folders: "a worker stopped".into() });
        }
        if self.shard.is_none() {
            self.write(&results)?;
        }
        Ok(results)
    }

    /// Runs one cell's closed loop (or reads it back, finished) and reads its result.
    fn run_cell(
        &self,
        sandbox: &Sandbox,
        cell: Cell<'_>,
        connections: &Arc<ConnectionLimit>,
    ) -> Result<CellResult, EvalError> {
        let Cell { task, method, setting, sample } = cell;
        let dir = self.cell_dir(task, method, setting, sample);
        let mut provider = self.provider.clone();
        provider.sample = sample;
        let client = Client::new(provider)?.with_connection_limit(Arc::clone(connections));
        let settings = LoopSettings {
            options: setting.options(method, self.python),
            rounds: self.rounds,
            optimize: false,
            interactive: false,
            out_dir: dir.clone(),
            resume: true,
            limits: self.limits.clone(),
            python: self.python,
            skills: Vec::new(),
            replays: Replays::LastRound,
        };
        let mut outcome = FeedbackLoop::new(task, &client, sandbox, settings.clone()).run();
        // A cell made with another model, method, settings or limits is not this
        // evaluation's: it is done again.
        if let Err(LoopError::Mismatch { .. }) = &outcome {
            std::fs::remove_dir_all(&dir).map_err(|source| EvalError::Io { path: dir.clone(), source })?;
            outcome = FeedbackLoop::new(task, &client, sandbox, settings).run();
        }
        let llm_error = match outcome {
            Ok(_) => None,
            Err(LoopError::Llm { source, .. }) => Some(format!("{}: {source}", source.category())),
            Err(other) => return Err(other.into()),
        };
        Ok(read_cell(&self.out_dir, &dir, cell, llm_error))
    }

    /// Gathers the finished cells of shards run into other folders into this plan's
    /// folder (a folder that is this one is left as it is), so that [`EvalPlan::run`]
    /// then reads every cell back and makes no request. A cell finished in none of
    /// them is an error that names it.
    pub fn merge(&self, folders: &[PathBuf]) -> Result<(), EvalError> {
        let names = folders.iter().map(|f| f.display().to_string()).collect::<Vec<_>>().join(", ");
        let same = |folder: &Path| match (folder.canonicalize(), self.out_dir.canonicalize()) {
            (Ok(a), Ok(b)) => a == b,
            _ => false,
        };
        for cell in self.cells() {
            let target = self.cell_dir(cell.task, cell.method, cell.setting, cell.sample);
            let relative = target.strip_prefix(&self.out_dir).unwrap_or(&target).to_path_buf();
            let source = folders.iter().map(|folder| (folder, folder.join(&relative))).find(|(_, dir)| finished(dir));
            match source {
                Some((folder, _)) if same(folder) => {}
                Some((_, dir)) => copy_folder(&dir, &target)?,
                None if finished(&target) => {}
                None => return Err(EvalError::Unfinished { cell: relative.display().to_string(), folders: names }),
            }
        }
        Ok(())
    }

    fn write(&self, results: &[CellResult]) -> Result<(), EvalError> {
        let write = |name: &str, text: &str| {
            let path = self.out_dir.join(name);
            crate::atomic_write::write(&path, text.as_bytes()).map_err(|source| EvalError::Io { path, source })
        };
        write("results.json", &(serde_json::to_string_pretty(results).unwrap_or_default() + "\n"))?;
        write("results.csv", &tables::csv(results))?;
        let folder = self.out_dir.join("charts");
        std::fs::create_dir_all(&folder).map_err(|source| EvalError::Io { path: folder.clone(), source })?;
        let charts = charts::charts(results, self.rounds);
        for (figure, svg) in &charts {
            write(&format!("charts/{}.svg", figure.stem), svg)?;
        }
        write("report.md", &markdown::markdown(results, self.rounds))?;
        write("report.html", &html::page(results, self.rounds, &charts))
    }
}

/// Which cell a folder holds.
#[derive(Clone, Copy)]
struct Cell<'a> {
    task: &'a Task,
    method: Method,
    setting: Setting,
    sample: u32,
}

/// Reads a finished cell back from its folder: every round's report, the last program
/// and its replay.
fn read_cell(out_dir: &Path, dir: &Path, cell: Cell, llm_error: Option<String>) -> CellResult {
    let mut rounds: Vec<(u32, Findings, bool)> = Vec::new();
    for round in 0.. {
        let path = dir.join(format!("round-{round}/report.json"));
        let Ok(text) = crate::load::own_text_file(&path) else { break };
        let value: serde_json::Value = serde_json::from_str(&text).unwrap_or_default();
        let Ok(findings) = serde_json::from_value::<Findings>(value.clone()) else { break };
        let met = findings.met;
        rounds.push((round, findings, met));
    }
    let count = |findings: &Findings, kind: &str| findings.errors.iter().filter(|e| e.category == kind).count() as u32;
    let first_errors = rounds.first().map_or([0; 4], |(_, f, _)| ERROR_TYPES.map(|kind| count(f, kind)));
    let last_dir = rounds.last().map(|(round, _, _)| dir.join(format!("round-{round}")));
    let solved_at_round = rounds.iter().find(|(_, _, met)| *met).map(|(round, _, _)| *round);
    let last = rounds.last().map(|(_, findings, _)| findings);
    CellResult {
        task: cell.task.file.id.clone(),
        method: cell.method.name().to_owned(),
        setting: cell.setting.name().to_owned(),
        sample: cell.sample,
        met: solved_at_round.is_some(),
        solved_at_round,
        prompts: rounds.len() as u32,
        first_errors,
        total_errors: rounds.iter().map(|(_, f, _)| f.errors.len() as u32).sum(),
        lines_of_code: last_dir.as_deref().map_or(0, program_lines),
        condition_recall: last.map_or(0.0, |f| f.condition_recall),
        working_time_s: last.map_or(0.0, |f| f.working_time_s),
        llm_error,
        replay: last_dir.and_then(|round_dir| replay_link(out_dir, &round_dir)),
    }
}

/// Whether the cell folder's closed loop ran to its end.
fn finished(dir: &Path) -> bool {
    Transcript::at(dir).read().is_ok_and(|events| events.iter().any(|event| matches!(event, Event::End { .. })))
}

/// Copies a cell's folder (files and subfolders) over `to`, replacing what was there. A
/// symlink or anything else not a regular file in it is refused, naming it: a shard
/// folder is input, and a link there must not bring a file of the machine into the results.
fn copy_folder(from: &Path, to: &Path) -> Result<(), EvalError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| EvalError::Io { path, source }
    };
    if to.exists() {
        std::fs::remove_dir_all(to).map_err(io(to))?;
    }
    std::fs::create_dir_all(to).map_err(io(to))?;
    for entry in std::fs::read_dir(from).map_err(io(from))? {
        let entry = entry.map_err(io(from))?;
        let (source, target) = (entry.path(), to.join(entry.file_name()));
        // The entry's own type: a symlink is neither a folder to enter nor a file to copy.
        if entry.file_type().map_err(io(&source))?.is_dir() {
            copy_folder(&source, &target)?;
        } else {
            crate::atomic_write::copy(&source, &target).map_err(io(&source))?;
        }
    }
    Ok(())
}

/// The non-empty lines of a round's program, in whichever language it was written.
fn program_lines(round_dir: &Path) -> u32 {
    let program = Language::value_variants()
        .iter()
        .find_map(|language| std::fs::read_to_string(round_dir.join(format!("program.{}", language.extension()))).ok())
        .unwrap_or_default();
    program.lines().filter(|l| !l.trim().is_empty()).count() as u32
}

/// The round's replay page relative to `out_dir`, with `/` between folders (a link in
/// the report), if the round wrote one.
fn replay_link(out_dir: &Path, round_dir: &Path) -> Option<String> {
    let page = round_dir.join(crate::feedback_loop::REPLAY_FILE);
    let relative = page.strip_prefix(out_dir).ok().filter(|_| page.is_file())?;
    let parts: Vec<String> = relative.components().map(|c| c.as_os_str().to_string_lossy().into_owned()).collect();
    Some(parts.join("/"))
}

/// A progress bar line on stderr after each cell.
fn progress(done: usize, total: usize, result: &CellResult) {
    const WIDTH: usize = 24;
    let filled = done * WIDTH / total.max(1);
    let verdict = result.verdict();
    eprintln!(
        "[{}{}] {done}/{total} {} {} {} sample {}: {verdict}",
        "#".repeat(filled),
        ".".repeat(WIDTH - filled),
        result.task,
        result.method,
        result.setting,
        result.sample
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh round folder holding `file` with three lines, one of them blank.
    fn round_with(name: &str, file: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("mortar-eval-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("a temporary folder");
        std::fs::write(dir.join(file), "a = 1\n\n  b = 2\n").expect("the program is written");
        dir
    }

    #[test]
    fn lines_of_code_are_counted_in_a_rust_program_as_in_a_python_one() {
        for file in ["program.py", "program.rs"] {
            let dir = round_with(file, file);
            assert_eq!(program_lines(&dir), 2, "{file}");
            let _ = std::fs::remove_dir_all(&dir);
        }
    }

    #[test]
    fn a_replay_is_linked_relative_to_the_output_with_slashes_and_only_if_it_is_there() {
        let out = round_with("replay", "program.py");
        let round = out.join("cells/t/hrcpg-full/sample-0/round-2");
        std::fs::create_dir_all(&round).expect("a round folder");
        assert_eq!(replay_link(&out, &round), None, "no page yet");
        std::fs::write(round.join(crate::feedback_loop::REPLAY_FILE), "<!DOCTYPE html>").expect("a page");
        assert_eq!(replay_link(&out, &round).as_deref(), Some("cells/t/hrcpg-full/sample-0/round-2/replay.html"));
        let _ = std::fs::remove_dir_all(&out);
    }
}
