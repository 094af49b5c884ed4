//! The transcript of a generation: one JSON event per line, appended and flushed as it
//! happens, so that an interrupted run loses nothing and `--resume` can go on from it.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::prompt::PromptOptions;
use crate::sandbox::Limits;

/// What a prompt is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PromptKind {
    Initial,
    Feedback,
    Performance,
}

/// What a generation is made with besides the task and the prompt options: a transcript
/// made with other settings is not this run's to resume. Absent from transcripts of
/// older versions (they do not match).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSettings {
    /// The provider's base URL, without user info (recorded, not compared).
    pub base_url: String,
    /// The sample index (0: temperature 0).
    pub sample: u32,
    pub max_tokens: u32,
    pub limits: Limits,
    /// The skills loaded, by name.
    pub skills: Vec<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum Event {
    Start {
        task: String,
        options: PromptOptions,
        provider: String,
        model: String,
        #[serde(default)]
        settings: Option<RunSettings>,
    },
    Prompt {
        round: u32,
        kind: PromptKind,
        system: String,
        user: String,
    },
    Reply {
        round: u32,
        text: String,
        cached: bool,
    },
    Outcome {
        round: u32,
        has_code: bool,
        met: bool,
        condition_recall: f64,
        working_time_s: f64,
    },
    LlmError {
        round: u32,
        category: String,
        message: String,
    },
    Guidance {
        round: u32,
        text: String,
    },
    Accepted {
        round: u32,
    },
    End {
        met: bool,
        rounds: u32,
        final_round: Option<u32>,
    },
}

/// The transcript file of an output folder.
pub struct Transcript {
    path: PathBuf,
}

#[derive(Debug, thiserror::Error)]
pub enum TranscriptError {
    #[error("{}: {source}", path.display())]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{}: line {line}: {message}", path.display())]
    Corrupt { path: PathBuf, line: usize, message: String },
}

impl Transcript {
    pub fn at(dir: &Path) -> Self {
        Self { path: dir.join("transcript.jsonl") }
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Appends one event and flushes it to disk.
    pub fn append(&self, event: &Event) -> Result<(), TranscriptError> {
        let io = |source| TranscriptError::Io { path: self.path.clone(), source };
        let mut line = serde_json::to_string(event).map_err(|e| io(std::io::Error::other(e)))?;
        line.push('\n');
        let mut file = std::fs::OpenOptions::new().create(true).append(true).open(&self.path).map_err(io)?;
        file.write_all(line.as_bytes()).map_err(io)?;
        file.sync_data().map_err(io)
    }

    /// Every event so far; a last line cut off by a crash is dropped.
    pub fn read(&self) -> Result<Vec<Event>, TranscriptError> {
        let text = crate::load::own_text_file(&self.path)
            .map_err(|source| TranscriptError::Io { path: self.path.clone(), source })?;
        let lines: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
        let mut events = Vec::with_capacity(lines.len());
        for (i, line) in lines.iter().enumerate() {
            match serde_json::from_str(line) {
                Ok(event) => events.push(event),
                Err(_) if i + 1 == lines.len() && !text.ends_with('\n') => break,
                Err(error) => {
                    return Err(TranscriptError::Corrupt {
                        path: self.path.clone(),
                        line: i + 1,
                        message: error.to_string(),
                    });
                }
            }
        }
        Ok(events)
    }

    /// Rewrites the transcript with `events` only (drops a round cut short), atomically.
    pub fn rewrite(&self, events: &[Event]) -> Result<(), TranscriptError> {
        let mut text = String::new();
        for event in events {
            text.push_str(&serde_json::to_string(event).unwrap_or_default());
            text.push('\n');
        }
        crate::atomic_write::write(&self.path, text.as_bytes())
            .map_err(|source| TranscriptError::Io { path: self.path.clone(), source })
    }
}
