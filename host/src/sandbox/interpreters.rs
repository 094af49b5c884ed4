//! The built-in Python interpreters, Monty and CPython, embedded in the binary by the
//! build (guests/interpreters builds them, host/build precompiles them for the engine
//! that runs them), so that a run never compiles them and never reads executable code
//! from a folder someone else could write; and as wasm, compiled only where the
//! precompiled code does not fit this CPU.

use serde::{Deserialize, Serialize};
use wasmtime::Engine;
use wasmtime::component::Component;

use std::ptr::NonNull;

use super::cache::{CacheSource, ComponentCache};
use super::code_in_place::Aligned;

/// The interpreters' precompiled code, page-aligned so that it runs where it lies.
static MONTY_PRECOMPILED: &Aligned<[u8]> = &Aligned(*include_bytes!(concat!(env!("OUT_DIR"), "/monty.cwasm")));
static CPYTHON_PRECOMPILED: &Aligned<[u8]> = &Aligned(*include_bytes!(concat!(env!("OUT_DIR"), "/cpython.cwasm")));

/// The precompiled code in the binary, for the code-memory hook.
pub static PRECOMPILED_IN_BINARY: [&[u8]; 2] = [&MONTY_PRECOMPILED.0, &CPYTHON_PRECOMPILED.0];

/// An interpreter that runs Python programs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Interpreter {
    /// Monty, a Python interpreter written in Rust: fast to start, most of Python.
    Monty,
    /// CPython compiled for WASI: all of Python, slower to start.
    Cpython,
}

impl Interpreter {
    pub fn name(self) -> &'static str {
        match self {
            Interpreter::Monty => "monty",
            Interpreter::Cpython => "cpython",
        }
    }

    /// The interpreter as the report and messages name it.
    pub fn label(self) -> &'static str {
        match self {
            Interpreter::Monty => "Monty",
            Interpreter::Cpython => "CPython",
        }
    }

    fn embedded(self) -> Embedded {
        match self {
            Interpreter::Monty => Embedded {
                precompiled: &MONTY_PRECOMPILED.0,
                wasm: include_bytes!(concat!(env!("OUT_DIR"), "/monty.wasm")),
            },
            Interpreter::Cpython => Embedded {
                precompiled: &CPYTHON_PRECOMPILED.0,
                wasm: include_bytes!(concat!(env!("OUT_DIR"), "/cpython.wasm")),
            },
        }
    }

    /// Whether this build of mortar carries the interpreter (CPython can be left out
    /// at build time with MORTAR_WITHOUT_CPYTHON).
    pub fn is_built_in(self) -> bool {
        !self.embedded().wasm.is_empty()
    }

    /// Size of the interpreter's component, bytes.
    pub fn component_size(self) -> usize {
        self.embedded().wasm.len()
    }

    /// The interpreter ready for `engine`: the precompiled code, or (on a CPU or an
    /// engine it does not fit) the component compiled, by way of `cache`.
    pub fn load(self, engine: &Engine, cache: &ComponentCache) -> Result<(Component, CacheSource), String> {
        let embedded = self.embedded();
        if embedded.wasm.is_empty() {
            return Err(format!(
                "this mortar was built without the {} interpreter (MORTAR_WITHOUT_CPYTHON was set at build time)",
                self.label()
            ));
        }
        // SAFETY: wasmtime requires a trusted artifact of `precompile_component` for
        // this engine's settings, and (run in place) memory that outlives the code and
        // never changes. These bytes are part of this binary (static, read-only): the
        // build script wrote them with the settings of engine_config.rs, which every
        // engine uses. wasmtime also checks the version and settings, and refuses code
        // that does not fit; then the component is compiled instead.
        #[allow(unsafe_code)]
        if let Ok(component) = unsafe { Component::deserialize_raw(engine, NonNull::from(embedded.precompiled)) } {
            return Ok((component, CacheSource::Embedded));
        }
        cache.load(engine, embedded.wasm).map_err(|error| format!("{error:#}"))
    }
}

/// Which interpreter runs a Python program.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum PythonChoice {
    /// Monty only: a construct it lacks is the program's syntax error.
    Monty,
    /// CPython only.
    Cpython,
    /// Monty, and CPython for a program that uses what Monty lacks.
    #[default]
    Auto,
}

/// Which interpreter ran a Python program, and why it was not Monty where `auto` chose.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PythonRun {
    pub interpreter: Interpreter,
    /// Why Monty handed the program to CPython (`auto`): what Monty does not support.
    #[serde(rename = "interpreter_fallback", skip_serializing_if = "Option::is_none")]
    pub fallback: Option<String>,
}

/// One interpreter's bytes in the binary.
struct Embedded {
    precompiled: &'static [u8],
    wasm: &'static [u8],
}
