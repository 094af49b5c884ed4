//! LLM providers over HTTP: OpenAI-compatible chat completions (OpenAI, Ollama, vLLM,
//! llama.cpp and most gateways, through a base URL) and Anthropic messages. Requests
//! time out, 429 and 5xx answers are retried with backoff, and every request and reply
//! is cached on disk by content, so a rerun costs nothing and can be replayed offline.

pub mod cache;
pub mod code;
mod protocol;

use std::path::PathBuf;
use std::time::Duration;

use serde::{Deserialize, Serialize};

/// Which protocol a provider speaks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum ProviderKind {
    /// OpenAI-compatible `/chat/completions`.
    Openai,
    /// Anthropic `/v1/messages`.
    Anthropic,
}

impl ProviderKind {
    pub fn name(self) -> &'static str {
        match self {
            ProviderKind::Openai => "openai",
            ProviderKind::Anthropic => "anthropic",
        }
    }

    /// The environment variables that hold the key and the base URL.
    pub fn key_variable(self) -> &'static str {
        match self {
            ProviderKind::Openai => "OPENAI_API_KEY",
            ProviderKind::Anthropic => "ANTHROPIC_API_KEY",
        }
    }

    pub fn base_url_variable(self) -> &'static str {
        match self {
            ProviderKind::Openai => "OPENAI_BASE_URL",
            ProviderKind::Anthropic => "ANTHROPIC_BASE_URL",
        }
    }

    fn default_base_url(self) -> &'static str {
        match self {
            ProviderKind::Openai => "https://api.openai.com/v1",
            ProviderKind::Anthropic => "https://api.anthropic.com",
        }
    }
}

/// Who says a message.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    User,
    Assistant,
}

#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Message {
    pub role: Role,
    pub content: String,
}

/// What is sent: the system prompt and the messages so far.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Conversation {
    pub system: String,
    pub messages: Vec<Message>,
}

/// How to reach a provider.
#[derive(Clone, Debug)]
pub struct ProviderConfig {
    pub kind: ProviderKind,
    pub model: String,
    pub base_url: String,
    api_key: String,
    pub timeout: Duration,
    /// Retries after a 429 or 5xx answer (so at most `retries + 1` requests).
    pub retries: u32,
    /// Wait before the first retry; it doubles for each further one (a Retry-After
    /// header, when the server sends one, is used instead).
    pub backoff: Duration,
    pub max_tokens: u32,
    /// The sample index of an evaluation cell: 0 asks for the deterministic answer
    /// (temperature 0); later samples ask for varied ones (and differ in the cache).
    pub sample: u32,
    /// Where requests and replies are cached; none disables the cache.
    pub cache_dir: Option<PathBuf>,
}

/// Why a completion failed, in categories a user can act on.
#[derive(Debug, thiserror::Error)]
pub enum LlmError {
    #[error("no API key for {provider}: set {variable} or pass --api-key")]
    MissingKey { provider: &'static str, variable: &'static str },
    #[error("cannot reach {url}: {detail}")]
    Unreachable { url: String, detail: String },
    #[error("{url} did not answer within {seconds} s")]
    Timeout { url: String, seconds: u64 },
    #[error("{url} answered HTTP {status} ({attempts} attempts): {body}")]
    Status { url: String, status: u16, attempts: u32, body: String },
    #[error("the reply from {url} is not what the {provider} protocol returns: {detail}")]
    Malformed { url: String, provider: &'static str, detail: String },
    #[error("internal: {0}")]
    Internal(String),
}

impl LlmError {
    /// A short name of the category, for transcripts and tables.
    pub fn category(&self) -> &'static str {
        match self {
            LlmError::MissingKey { .. } => "missing_key",
            LlmError::Unreachable { .. } => "unreachable",
            LlmError::Timeout { .. } => "timeout",
            LlmError::Status { .. } => "http_status",
            LlmError::Malformed { .. } => "malformed_reply",
            LlmError::Internal(_) => "internal",
        }
    }
}

impl ProviderConfig {
    /// A provider with its key and base URL from the flags, else the usual environment
    /// variables; a missing key is an error before any request is made.
    pub fn new(
        kind: ProviderKind,
        model: &str,
        api_key: Option<String>,
        base_url: Option<String>,
    ) -> Result<Self, LlmError> {
        let from_env = |name: &str| std::env::var(name).ok().filter(|v| !v.trim().is_empty());
        let api_key = api_key
            .or_else(|| from_env(kind.key_variable()))
            .ok_or(LlmError::MissingKey { provider: kind.name(), variable: kind.key_variable() })?;
        let base_url = base_url
            .or_else(|| from_env(kind.base_url_variable()))
            .unwrap_or_else(|| kind.default_base_url().to_owned());
        Ok(Self {
            kind,
            model: model.to_owned(),
            base_url: base_url.trim_end_matches('/').to_owned(),
            api_key,
            timeout: Duration::from_secs(120),
            retries: 3,
            backoff: Duration::from_secs(1),
            max_tokens: 4096,
            sample: 0,
            cache_dir: None,
        })
    }
}

/// A completion: the reply's text, and whether it came from the cache.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Reply {
    pub text: String,
    pub cached: bool,
}

/// A client for one provider.
pub struct Client {
    config: ProviderConfig,
    http: reqwest::Client,
    runtime: tokio::runtime::Runtime,
}

impl Client {
    pub fn new(config: ProviderConfig) -> Result<Self, LlmError> {
        let http = reqwest::Client::builder()
            .timeout(config.timeout)
            .build()
            .map_err(|e| LlmError::Internal(format!("HTTP client: {e}")))?;
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .map_err(|e| LlmError::Internal(format!("runtime: {e}")))?;
        Ok(Self { config, http, runtime })
    }

    pub fn config(&self) -> &ProviderConfig {
        &self.config
    }

    /// The reply to `conversation`, from the cache if this exact request was made before.
    pub fn complete(&self, conversation: &Conversation) -> Result<Reply, LlmError> {
        let request = protocol::body(&self.config, conversation);
        let key = cache::key(self.config.kind.name(), &self.config.base_url, &request);
        if let Some(text) = self.config.cache_dir.as_deref().and_then(|dir| cache::load(dir, &key)) {
            return Ok(Reply { text, cached: true });
        }
        let text = self.runtime.block_on(self.send(&request))?;
        if let Some(dir) = self.config.cache_dir.as_deref() {
            // A cache that cannot be written costs a rerun, not this run.
            let _ = cache::store(dir, &key, &request, &text);
        }
        Ok(Reply { text, cached: false })
    }

    /// Sends the request, retrying 429 and 5xx answers with backoff.
    async fn send(&self, body: &serde_json::Value) -> Result<String, LlmError> {
        let url = protocol::endpoint(&self.config);
        let mut wait = self.config.backoff;
        let mut attempts = 0;
        loop {
            attempts += 1;
            let request = protocol::headers(&self.config, self.http.post(&url)).json(body);
            let response = request.send().await.map_err(|error| self.transport_error(&url, &error))?;
            let status = response.status();
            let retry_after = response
                .headers()
                .get("retry-after")
                .and_then(|v| v.to_str().ok())
                .and_then(|v| v.trim().parse::<u64>().ok())
                .map(|s| Duration::from_secs(s.min(60)));
            let text = response.text().await.map_err(|error| self.transport_error(&url, &error))?;
            if status.is_success() {
                return protocol::reply_text(&self.config, &text).map_err(|detail| LlmError::Malformed {
                    url: url.clone(),
                    provider: self.config.kind.name(),
                    detail,
                });
            }
            let retryable = status.as_u16() == 429 || status.is_server_error();
            if !retryable || attempts > self.config.retries {
                return Err(LlmError::Status {
                    url,
                    status: status.as_u16(),
                    attempts,
                    body: text.chars().take(300).collect(),
                });
            }
            tokio::time::sleep(retry_after.unwrap_or(wait)).await;
            wait *= 2;
        }
    }

    fn transport_error(&self, url: &str, error: &reqwest::Error) -> LlmError {
        if error.is_timeout() {
            LlmError::Timeout { url: url.to_owned(), seconds: self.config.timeout.as_secs() }
        } else {
            LlmError::Unreachable { url: url.to_owned(), detail: error.to_string() }
        }
    }
}
