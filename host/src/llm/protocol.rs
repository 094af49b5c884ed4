//! The two wire protocols: how a conversation becomes a request body and headers, and
//! where the reply's text is in the answer.

use serde_json::{Value, json};

use super::{Conversation, ProviderConfig, ProviderKind, Role};

const ANTHROPIC_VERSION: &str = "2023-06-01";

pub fn endpoint(config: &ProviderConfig) -> String {
    match config.kind {
        ProviderKind::Openai => format!("{}/chat/completions", config.base_url),
        ProviderKind::Anthropic => format!("{}/v1/messages", config.base_url),
    }
}

fn role(role: Role) -> &'static str {
    match role {
        Role::User => "user",
        Role::Assistant => "assistant",
    }
}

/// Temperature of later samples of an evaluation cell.
const SAMPLING_TEMPERATURE: f64 = 0.7;

/// The request body: sample 0 is deterministic (temperature 0), so that a cached reply
/// stands for a rerun; later samples are sampled (and, for OpenAI, seeded by their index).
pub fn body(config: &ProviderConfig, conversation: &Conversation) -> Value {
    let messages: Vec<Value> =
        conversation.messages.iter().map(|m| json!({"role": role(m.role), "content": m.content})).collect();
    let temperature = if config.sample == 0 { 0.0 } else { SAMPLING_TEMPERATURE };
    match config.kind {
        ProviderKind::Openai => {
            let mut all = vec![json!({"role": "system", "content": conversation.system})];
            all.extend(messages);
            let mut body = json!({"model": config.model, "messages": all, "temperature": temperature, "max_tokens": config.max_tokens});
            if config.sample > 0 {
                body["seed"] = json!(config.sample);
            }
            body
        }
        ProviderKind::Anthropic => {
            let mut body = json!({
                "model": config.model,
                "system": conversation.system,
                "messages": messages,
                "temperature": temperature,
                "max_tokens": config.max_tokens,
            });
            if config.sample > 0 {
                // Anthropic has no seed: the sample index keeps the cache entries apart.
                body["metadata"] = json!({"user_id": format!("mortar-sample-{}", config.sample)});
            }
            body
        }
    }
}

pub fn headers(config: &ProviderConfig, request: reqwest::RequestBuilder) -> reqwest::RequestBuilder {
    match config.kind {
        ProviderKind::Openai => request.bearer_auth(&config.api_key),
        ProviderKind::Anthropic => {
            request.header("x-api-key", &config.api_key).header("anthropic-version", ANTHROPIC_VERSION)
        }
    }
}

/// The reply's text from a successful answer, or what is wrong with it.
pub fn reply_text(config: &ProviderConfig, answer: &str) -> Result<String, String> {
    let value: Value = serde_json::from_str(answer).map_err(|e| format!("not JSON ({e})"))?;
    let text = match config.kind {
        ProviderKind::Openai => value.pointer("/choices/0/message/content").and_then(Value::as_str).map(str::to_owned),
        ProviderKind::Anthropic => value.get("content").and_then(Value::as_array).map(|parts| {
            parts
                .iter()
                .filter(|p| p.get("type").and_then(Value::as_str) == Some("text"))
                .filter_map(|p| p.get("text").and_then(Value::as_str))
                .collect::<Vec<_>>()
                .join("")
        }),
    };
    text.ok_or_else(|| match config.kind {
        ProviderKind::Openai => "no choices[0].message.content".to_owned(),
        ProviderKind::Anthropic => "no content array of text blocks".to_owned(),
    })
}
