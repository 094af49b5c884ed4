//! mortar: a WebAssembly component sandbox for robot programs written by LLMs.
//!
//! Data flows one way: a task and its robot are loaded ([`task`], [`robot`]); the
//! [`sandbox`] runs the program in a Wasm guest; the guest's robot calls arrive in
//! [`api`], which translates them into [`action::Action`]s for the work [`cell`]: the
//! [`policy`] checks, the robot plans and times, the world ([`sim`]) moves; the trace
//! and the final world become the report ([`metrics`]).

pub mod action;
pub mod api;
pub mod atomic_write;
pub mod bench;
pub mod bounded;
pub mod cell;
pub mod check;
pub mod cli;
pub mod conditions;
pub mod digest;
pub mod eval;
pub mod export;
pub mod feedback_loop;
pub mod geometry;
pub mod llm;
pub mod load;
pub mod mcp;
pub mod metrics;
pub mod names;
pub mod policy;
pub mod prompt;
pub mod replay;
pub mod robot;
pub mod run;
pub mod rust_build;
pub mod sandbox;
pub mod sealed;
pub mod sim;
pub mod task;
pub mod terminal;
pub mod work;
pub mod workers;
