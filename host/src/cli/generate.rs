//! `mortar generate`: the closed loop on one task with an LLM provider.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use clap::Args;

use super::{EXIT_FAILED, SandboxArgs, bad_input};
use crate::feedback_loop::{FeedbackLoop, LoopError, LoopSettings};
use crate::llm::{Client, ProviderConfig, ProviderKind};
use crate::prompt::{Method, PromptOptions};
use crate::sandbox::Sandbox;
use crate::task::Task;

#[derive(Args)]
pub struct GenerateArgs {
    /// The task file (tasks/*.toml).
    task: PathBuf,
    /// The provider's protocol.
    #[arg(long)]
    provider: ProviderKind,
    /// The model name the provider knows.
    #[arg(long)]
    model: String,
    /// The provider's base URL [default: $OPENAI_BASE_URL or $ANTHROPIC_BASE_URL, else the provider's own].
    #[arg(long)]
    base_url: Option<String>,
    /// The API key [default: $OPENAI_API_KEY or $ANTHROPIC_API_KEY].
    #[arg(long)]
    api_key: Option<String>,
    /// How the first prompt is built.
    #[arg(long, value_enum, default_value_t = Method::Hrcpg)]
    method: Method,
    /// Leave the API library out of the prompts (ablation).
    #[arg(long)]
    no_api: bool,
    /// Leave the Chain of Action out of the prompts ("vanilla" ablation).
    #[arg(long)]
    no_coa: bool,
    /// Add HRCPG's low-level part: the LLM writes move_to, move_joints and go_home on the
    /// primitive-level (MoveIt-like) API as well.
    #[arg(long)]
    low_level: bool,
    /// Feedback rounds after the first program, at most.
    #[arg(long, default_value_t = 5)]
    rounds: u32,
    /// Once every condition is met, ask for a shorter working time in a performance round.
    #[arg(long)]
    optimize: bool,
    /// Show each round and let the user accept, stop, or add guidance to the feedback.
    #[arg(long)]
    interactive: bool,
    /// The output folder: a folder per round (prompt, reply, program, report) and the transcript.
    #[arg(long)]
    out: PathBuf,
    /// Go on from the transcript in the output folder.
    #[arg(long)]
    resume: bool,
    /// Seconds to wait for each LLM answer.
    #[arg(long, default_value_t = 120)]
    timeout_s: u64,
    /// Retries after a 429 or 5xx answer.
    #[arg(long, default_value_t = 3)]
    retries: u32,
    /// Seconds before the first retry (doubling after each).
    #[arg(long, default_value_t = 1.0)]
    backoff_s: f64,
    /// Folder of cached LLM requests and replies [default: the component cache's `llm` folder].
    #[arg(long)]
    llm_cache: Option<PathBuf>,
    #[command(flatten)]
    sandbox: SandboxArgs,
}

pub fn run(args: &GenerateArgs) -> ExitCode {
    let task = match Task::load(&args.task) {
        Ok(task) => task,
        Err(error) => return bad_input(error),
    };
    let mut config = match ProviderConfig::new(args.provider, &args.model, args.api_key.clone(), args.base_url.clone())
    {
        Ok(config) => config,
        Err(error) => return bad_input(error),
    };
    config.timeout = Duration::from_secs(args.timeout_s.max(1));
    config.retries = args.retries;
    config.backoff = Duration::from_secs_f64(args.backoff_s.clamp(0.0, 60.0));
    config.cache_dir = args.llm_cache.clone().or_else(|| args.sandbox.cache_dir().map(|dir| dir.join("llm")));
    let client = match Client::new(config) {
        Ok(client) => client,
        Err(error) => return bad_input(error),
    };
    let sandbox = match Sandbox::new(args.sandbox.cache_dir()) {
        Ok(sandbox) => sandbox,
        Err(error) => return bad_input(format!("internal: {error}")),
    };
    let settings = LoopSettings {
        options: PromptOptions { method: args.method, api: !args.no_api, coa: !args.no_coa, low_level: args.low_level },
        rounds: args.rounds,
        optimize: args.optimize,
        interactive: args.interactive,
        out_dir: args.out.clone(),
        resume: args.resume,
        limits: args.sandbox.limits(),
    };
    let outcome = FeedbackLoop::new(&task, &client, &sandbox, settings).run();
    match outcome {
        Ok(outcome) => {
            let verdict = match (outcome.met, outcome.accepted) {
                (true, _) => "every condition met",
                (false, true) => "accepted by the user with conditions unmet",
                (false, false) => "not met",
            };
            println!("{}: {verdict} after round {}", task.file.id, outcome.rounds);
            if let Some(round) = outcome.final_round {
                println!("program: {} (round {round})", args.out.join("final.py").display());
            }
            if let (Some(before), Some(after)) = (outcome.working_time_before_s, outcome.working_time_after_s)
                && args.optimize
            {
                println!("working time: {before:.1} s before the performance round, {after:.1} s after");
            }
            if outcome.met || outcome.accepted { ExitCode::SUCCESS } else { ExitCode::from(EXIT_FAILED) }
        }
        Err(error @ LoopError::Llm { .. }) => {
            eprintln!("error: {error}");
            eprintln!("the transcript is in {}; rerun with --resume to go on", args.out.display());
            ExitCode::from(EXIT_FAILED)
        }
        Err(error) => bad_input(error),
    }
}
