//! mortar's integration tests, one crate so that wasmtime is linked once: each module
//! is one user-facing capability, `tasks/` one module per task of the task set.

#![allow(clippy::unwrap_used, clippy::panic)]

mod common;

mod cheating;
mod cli;
mod continuous_sweep;
mod eval_jobs;
mod eval_report;
mod export;
mod hostile;
mod hostile_corpus;
mod llm_loop;
mod mcp;
mod monty_conformance;
mod plugins;
mod prompts;
mod python_guest;
mod python_support;
mod python_tiers;
mod replay;
mod robot_bodies;
mod sandbox_limits;
mod task_rules;
mod tasks;
mod trusted_cache;
