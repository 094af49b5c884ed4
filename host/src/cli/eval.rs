//! `mortar eval`: the paper's experiments over a folder of tasks.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use clap::Args;

use super::{SandboxArgs, bad_input};
use crate::eval::{EvalPlan, Setting};
use crate::llm::{ProviderConfig, ProviderKind};
use crate::prompt::Method;
use crate::sandbox::Sandbox;
use crate::task::Task;

#[derive(Args)]
pub struct EvalArgs {
    /// The folder of task files (every *.toml in it).
    #[arg(long)]
    tasks: PathBuf,
    /// The prompt methods to compare.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "hrcpg")]
    methods: Vec<Method>,
    /// The prompt settings: full, or an ablation.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "full")]
    settings: Vec<Setting>,
    /// Samples per task, method and setting.
    #[arg(long, default_value_t = 1)]
    samples: u32,
    /// Feedback rounds after the first program, at most.
    #[arg(long, default_value_t = 5)]
    rounds: u32,
    #[arg(long)]
    provider: ProviderKind,
    #[arg(long)]
    model: String,
    #[arg(long)]
    base_url: Option<String>,
    #[arg(long)]
    api_key: Option<String>,
    /// Seconds to wait for each LLM answer.
    #[arg(long, default_value_t = 120)]
    timeout_s: u64,
    /// Retries after a 429 or 5xx answer.
    #[arg(long, default_value_t = 3)]
    retries: u32,
    /// Folder of cached LLM requests and replies [default: the component cache's `llm` folder].
    #[arg(long)]
    llm_cache: Option<PathBuf>,
    /// The output folder: a folder per cell, results.csv, results.json, report.md, charts/.
    #[arg(long)]
    out: PathBuf,
    #[command(flatten)]
    sandbox: SandboxArgs,
}

pub fn run(args: &EvalArgs) -> ExitCode {
    let entries = match std::fs::read_dir(&args.tasks) {
        Ok(entries) => entries,
        Err(error) => return bad_input(format!("{}: cannot read the folder: {error}", args.tasks.display())),
    };
    let mut paths: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
    let mut tasks = Vec::with_capacity(paths.len());
    for path in &paths {
        match Task::load(path) {
            Ok(task) => tasks.push(task),
            Err(error) => return bad_input(error),
        }
    }
    let mut provider =
        match ProviderConfig::new(args.provider, &args.model, args.api_key.clone(), args.base_url.clone()) {
            Ok(provider) => provider,
            Err(error) => return bad_input(error),
        };
    provider.timeout = Duration::from_secs(args.timeout_s.max(1));
    provider.retries = args.retries;
    provider.cache_dir = args.llm_cache.clone().or_else(|| args.sandbox.cache_dir().map(|dir| dir.join("llm")));
    let sandbox = match Sandbox::new(args.sandbox.cache_dir()) {
        Ok(sandbox) => sandbox,
        Err(error) => return bad_input(format!("internal: {error}")),
    };
    let plan = EvalPlan {
        tasks,
        methods: args.methods.clone(),
        settings: args.settings.clone(),
        samples: args.samples.max(1),
        rounds: args.rounds,
        provider,
        out_dir: args.out.clone(),
        limits: args.sandbox.limits(),
    };
    match plan.run(&sandbox) {
        Ok(results) => {
            let solved = results.iter().filter(|r| r.met).count();
            println!("{} cells, {solved} solved; report: {}", results.len(), args.out.join("report.md").display());
            ExitCode::SUCCESS
        }
        Err(error) => bad_input(error),
    }
}
