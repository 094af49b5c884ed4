//! The sandbox: one wasmtime engine, the compiled-component cache, the limits, and
//! running a guest to its end — whatever that end is — without harm to the host.

pub mod bindings;
pub mod cache;
pub mod cancel;
mod code_in_place;
pub mod engine_config;
pub mod imports;
pub mod interpreters;
pub mod limits;
pub mod python;
pub mod simulated_waits;
pub mod skill;
pub mod trap;
pub mod wasi;

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Mutex, PoisonError};
use std::time::{Duration, Instant};

use serde::Serialize;
use wasmtime::component::{Component, HasSelf, InstancePre, Linker, ResourceTable};
use wasmtime::{Engine, Store, UpdateDeadline};
use wasmtime_wasi::{WasiCtx, WasiCtxView, WasiView};

use crate::api::{ApiHost, Session, SharedSession};
pub use cache::CacheSource;
pub use cancel::CancelFlag;
pub use interpreters::{Interpreter, PythonChoice};
pub use limits::Limits;
pub use python::{FailureKind, ScriptFailure};
use skill::SkillSet;
pub use skill::{SkillComponent, SkillUsage};
pub use trap::{TrapKind, TrapReport};

/// How often the epoch ticks; the deadline is counted in ticks.
const EPOCH_TICK: Duration = Duration::from_millis(10);

/// The sandbox could not be set up or could not load a component.
#[derive(Debug, thiserror::Error)]
pub enum SandboxError {
    #[error("cannot set up the wasm engine: {0}")]
    Engine(String),
    #[error("cannot compile the {what} component: {message}")]
    Compile { what: String, message: String },
    #[error("the {what} component imports {}, which mortar does not grant (only the robot API and an empty WASI)", .imports.join(", "))]
    RefusedImports { what: String, imports: Vec<String> },
    #[error("cannot link the {what} component: {message}")]
    Link { what: String, message: String },
    #[error("the {what} component is not a mortar program: {message}")]
    NotAProgram { what: String, message: String },
    #[error(
        "the {what} component is not built for the `{world}` world: it lacks the export {missing} (it exports {exported})"
    )]
    MissingExports { what: String, world: String, missing: String, exported: String },
    #[error("the skill '{skill}' cannot be used: {message}")]
    Skill { skill: String, message: String },
    #[error("internal: the robot session is still shared after the run")]
    SessionShared,
}

/// The guest that runs a program.
pub enum Guest<'a> {
    /// A Python script, run by one of the built-in interpreters.
    Python { source: &'a str, filename: &'a str, interpreter: Interpreter },
    /// A component of the `program` world (Rust or any language).
    Component(&'a ProgramComponent),
}

/// A component of the `program` world, compiled and checked, ready to instantiate.
pub struct ProgramComponent {
    pre: InstancePre<SessionState>,
    source: CacheSource,
}

impl ProgramComponent {
    /// Where its compiled code came from.
    pub fn source(&self) -> CacheSource {
        self.source
    }
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Ended {
    /// The program ran to its end.
    Completed,
    /// The script raised an exception that escaped, or did not parse.
    ScriptFailed(ScriptFailure),
    /// A limit or a fault stopped the guest.
    Trapped(TrapReport),
}

/// Wall-clock figures of one run; the only part of a report that may differ between runs.
#[derive(Clone, Debug, Serialize)]
pub struct SandboxTiming {
    pub component_source: CacheSource,
    pub load_ms: f64,
    pub instantiate_ms: f64,
    pub run_ms: f64,
}

/// The result of running a guest: how it ended, what it used, and the robot state it left.
pub struct RunOutcome {
    pub ended: Ended,
    pub fuel_consumed: u64,
    pub session: Session,
    /// What each skill used.
    pub skills: Vec<SkillUsage>,
    pub timing: SandboxTiming,
}

/// The store's data: the empty WASI context, the limiter, and the robot API host.
pub struct SessionState {
    wasi: WasiCtx,
    table: ResourceTable,
    limiter: limits::MemoryLimiter,
    api: ApiHost,
}

impl WasiView for SessionState {
    fn ctx(&mut self) -> WasiCtxView<'_> {
        WasiCtxView { ctx: &mut self.wasi, table: &mut self.table }
    }
}

/// A wasmtime engine configured for deterministic, bounded runs, with its linker and
/// the Python interpreters, each made ready to instantiate on first use.
pub struct Sandbox {
    engine: Engine,
    linker: Linker<SessionState>,
    cache: cache::ComponentCache,
    interpreters: Mutex<HashMap<Interpreter, bindings::PythonInterpreterPre<SessionState>>>,
    /// This process's private build folder, made when first needed (no disk cache).
    private_dir: std::sync::OnceLock<PathBuf>,
    /// Whether guests count fuel (always, but in `mortar bench --compare`'s baseline).
    fuel: bool,
}

impl Sandbox {
    /// The default cache location (see [`cache::ComponentCache::default_directory`]).
    pub fn default_cache_dir() -> Option<PathBuf> {
        cache::ComponentCache::default_directory()
    }

    /// Where Rust programs are built and their components kept: `rust/` in the cache
    /// folder, or (with the cache in memory only) a private folder of this process.
    pub fn rust_dir(&self) -> PathBuf {
        if let Some(dir) = self.cache.directory() {
            return dir.join("rust");
        }
        self.private_dir
            .get_or_init(|| {
                crate::sealed::private_temporary_folder("rust")
                    .unwrap_or_else(|_| std::env::temp_dir().join(format!("mortar-rust-{}", std::process::id())))
            })
            .clone()
    }

    /// The key the disk cache seals its files with, where there is a trusted one.
    pub fn sealer(&self) -> Option<crate::sealed::Sealer> {
        self.cache.sealer().cloned()
    }

    /// Why the cache folder given is not used (its files would not be trusted), if so.
    pub fn cache_refused(&self) -> Option<&str> {
        self.cache.refused()
    }

    /// Sets up the engine. `cache_dir` holds precompiled components (none: memory only).
    pub fn new(cache_dir: Option<PathBuf>) -> Result<Self, SandboxError> {
        Self::with_fuel(cache_dir, true)
    }

    /// [`Sandbox::new`], or (`fuel` false) an engine that counts no fuel: runs are then
    /// bounded by the deadline and the host's limits only. For measuring what fuel
    /// costs; the interpreters are compiled for it on first use (and cached).
    pub fn with_fuel(cache_dir: Option<PathBuf>, fuel: bool) -> Result<Self, SandboxError> {
        let mut config = engine_config::config_with_fuel(fuel);
        config.with_custom_code_memory(Some(code_in_place::hook(&interpreters::PRECOMPILED_IN_BINARY)));
        let engine = Engine::new(&config).map_err(|e| SandboxError::Engine(e.to_string()))?;
        start_epoch_ticker(&engine);
        let mut linker = Linker::new(&engine);
        let link = |e: wasmtime::Error| SandboxError::Link { what: "robot API".into(), message: e.to_string() };
        wasmtime_wasi::p2::add_to_linker_sync(&mut linker).map_err(link)?;
        simulated_waits::link(&mut linker).map_err(link)?;
        bindings::PythonInterpreter::add_to_linker::<SessionState, HasSelf<ApiHost>>(&mut linker, |state| {
            &mut state.api
        })
        .map_err(link)?;
        Ok(Self {
            engine,
            linker,
            cache: cache::ComponentCache::new(cache_dir),
            interpreters: Mutex::new(HashMap::new()),
            private_dir: std::sync::OnceLock::new(),
            fuel,
        })
    }

    /// Compiles (or loads from the cache) a component and checks that it imports only
    /// what mortar grants. `what` names it in errors.
    pub fn load_component(&self, what: &str, wasm: &[u8]) -> Result<(Component, CacheSource), SandboxError> {
        let (component, source) = self
            .cache
            .load(&self.engine, wasm)
            .map_err(|e| SandboxError::Compile { what: what.into(), message: format!("{e:#}") })?;
        check_imports(&self.engine, &component, what, imports::Grant::Program)?;
        Ok((component, source))
    }

    /// A built-in interpreter, loaded from the binary on first use.
    fn python(
        &self,
        interpreter: Interpreter,
    ) -> Result<(bindings::PythonInterpreterPre<SessionState>, CacheSource), SandboxError> {
        let mut loaded = self.interpreters.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(pre) = loaded.get(&interpreter) {
            return Ok((pre.clone(), CacheSource::Memory));
        }
        let what = format!("{} interpreter", interpreter.label());
        let (component, source) = interpreter
            .load(&self.engine, &self.cache)
            .map_err(|message| SandboxError::Compile { what: what.clone(), message })?;
        let grant = match interpreter {
            Interpreter::Monty => imports::Grant::Program,
            Interpreter::Cpython => imports::Grant::Cpython,
        };
        check_imports(&self.engine, &component, &what, grant)?;
        let link = |e: wasmtime::Error| SandboxError::Link { what: what.clone(), message: e.to_string() };
        let instance_pre = self.linker.instantiate_pre(&component).map_err(link)?;
        let pre = bindings::PythonInterpreterPre::new(instance_pre).map_err(link)?;
        loaded.insert(interpreter, pre.clone());
        Ok((pre, source))
    }

    /// Compiles, checks and prepares a component of the `program` world.
    pub fn load_program(&self, what: &str, wasm: &[u8]) -> Result<ProgramComponent, SandboxError> {
        let (component, source) = self.load_component(what, wasm)?;
        self.require_exports(&component, what, &["run"], "program")?;
        let pre = self
            .linker
            .instantiate_pre(&component)
            .map_err(|e| SandboxError::Link { what: what.into(), message: format!("{e:#}") })?;
        Ok(ProgramComponent { pre, source })
    }

    /// Compiles, checks and prepares a component of the `skill` world; `name` is the
    /// name programs call it by.
    pub fn load_skill(&self, name: &str, wasm: &[u8]) -> Result<SkillComponent, SandboxError> {
        let what = format!("skill '{name}'");
        let (component, _) = self.load_component(&what, wasm)?;
        self.require_exports(&component, &what, &["functions", "call"], "skill")?;
        let pre = self
            .linker
            .instantiate_pre(&component)
            .map_err(|e| SandboxError::Link { what: what.clone(), message: format!("{e:#}") })?;
        Ok(SkillComponent { name: name.to_owned(), pre })
    }

    /// Checks that `component` exports the functions of `world`, before anything runs.
    fn require_exports(
        &self,
        component: &Component,
        what: &str,
        names: &[&str],
        world: &str,
    ) -> Result<(), SandboxError> {
        let exported = imports::exported_functions(&self.engine, component);
        let missing: Vec<&str> = names.iter().copied().filter(|name| !exported.iter().any(|e| e == name)).collect();
        if missing.is_empty() {
            return Ok(());
        }
        Err(SandboxError::MissingExports {
            what: what.to_owned(),
            world: world.to_owned(),
            missing: missing.join(", "),
            exported: if exported.is_empty() { "nothing".to_owned() } else { exported.join(", ") },
        })
    }

    /// Runs `guest` against `session`, with `skills` callable, under `limits`. Only a
    /// broken sandbox or an unusable skill is an error; every way the program can end
    /// is an [`Ended`].
    pub fn run(
        &self,
        guest: Guest<'_>,
        session: Session,
        skills: &[SkillComponent],
        limits: &Limits,
    ) -> Result<RunOutcome, SandboxError> {
        self.run_cancellable(guest, session, skills, limits, &CancelFlag::new())
    }

    /// [`Sandbox::run`], stopped (program and skills alike) at the next epoch tick
    /// after `cancel` is set: it then ends as [`TrapKind::Cancelled`].
    pub fn run_cancellable(
        &self,
        guest: Guest<'_>,
        session: Session,
        skills: &[SkillComponent],
        limits: &Limits,
        cancel: &CancelFlag,
    ) -> Result<RunOutcome, SandboxError> {
        let load_started = Instant::now();
        let (pre, component_source) = match &guest {
            Guest::Python { interpreter, .. } => {
                let (pre, source) = self.python(*interpreter)?;
                (pre.instance_pre().clone(), source)
            }
            Guest::Component(program) => (program.pre.clone(), program.source),
        };
        let load_ms = elapsed_ms(load_started);

        let session = SharedSession::new(session);
        let skill_set = SkillSet::start(skills, &session, limits, |api| self.new_store(api, limits, cancel))?;
        let mut store = self.new_store(ApiHost::for_program(session, skill_set), limits, cancel);
        let instantiate_started = Instant::now();
        let instance = pre.instantiate(&mut store);
        let instantiate_ms = elapsed_ms(instantiate_started);

        let run_started = Instant::now();
        let result = instance.and_then(|instance| match guest {
            Guest::Python { source, filename, .. } => {
                let script_limits = bindings::mortar::robot::script::ScriptLimits {
                    memory_bytes: limits.memory_bytes as u64,
                    max_recursion_depth: limits.max_recursion_depth,
                };
                let run = bindings::PythonInterpreter::new(&mut store, &instance)?;
                Ok(run.call_run_script(&mut store, source, filename, script_limits)?.map_err(python::script_failure))
            }
            Guest::Component(_) => {
                let run = instance
                    .get_typed_func::<(), (Result<(), String>,)>(&mut store, "run")
                    .map_err(|e| wasmtime::Error::new(NotAProgram(format!("{e:#}"))))?;
                Ok(run.call(&mut store, ())?.0.map_err(ScriptFailure::runtime))
            }
        });
        let run_ms = elapsed_ms(run_started);

        let ended = match result {
            Ok(Ok(())) => Ended::Completed,
            Ok(Err(failure)) => Ended::ScriptFailed(failure),
            Err(error) => {
                if let Some(NotAProgram(message)) = error.downcast_ref::<NotAProgram>() {
                    return Err(SandboxError::NotAProgram { what: "program".into(), message: message.clone() });
                }
                let refused_growth = store.data().limiter.refused_growth_to;
                exited(&error)
                    .unwrap_or_else(|| Ended::Trapped(trap::classify(&error, "the program", limits, refused_growth)))
            }
        };
        let fuel_consumed = if self.fuel { limits.fuel.saturating_sub(store.get_fuel().unwrap_or(0)) } else { 0 };
        let (session, skills) = store.into_data().api.into_session().ok_or(SandboxError::SessionShared)?;
        Ok(RunOutcome {
            ended,
            fuel_consumed,
            session,
            skills,
            timing: SandboxTiming { component_source, load_ms, instantiate_ms, run_ms },
        })
    }

    /// The functions `skills` offer, read from instances made against `session` (which
    /// they must not act on).
    pub fn skill_functions(
        &self,
        skills: &[SkillComponent],
        session: Session,
        limits: &Limits,
    ) -> Result<Vec<bindings::mortar::robot::skills::SkillFunction>, SandboxError> {
        let session = SharedSession::new(session);
        let set = SkillSet::start(skills, &session, limits, |api| self.new_store(api, limits, &CancelFlag::new()))?;
        Ok(set.functions())
    }

    /// A store with fuel, memory limiter and deadline set; `cancel` stops it at the
    /// next tick.
    fn new_store(&self, api: ApiHost, limits: &Limits, cancel: &CancelFlag) -> Store<SessionState> {
        let clock = api.session().lock().clock().clone();
        let state = SessionState {
            wasi: wasi::empty_context(&clock),
            table: ResourceTable::new(),
            limiter: limits::MemoryLimiter::new(limits.memory_bytes),
            api,
        };
        let mut store = Store::new(&self.engine, state);
        store.limiter(|state| &mut state.limiter);
        if self.fuel {
            // Fuel is on in the engine config, so setting it cannot fail.
            let _ = store.set_fuel(limits.fuel);
        }
        // Every tick calls back: a cancelled run stops at once, any other when its
        // ticks are spent (the wall-clock deadline, as an interrupt trap).
        let mut ticks_left = limits.deadline_ms.div_ceil(EPOCH_TICK.as_millis().max(1) as u64).max(1);
        let cancel = cancel.clone();
        store.set_epoch_deadline(1);
        store.epoch_deadline_callback(move |_| {
            if cancel.is_cancelled() {
                return Err(wasmtime::Error::new(cancel::Cancelled));
            }
            ticks_left = ticks_left.saturating_sub(1);
            if ticks_left == 0 {
                return Err(wasmtime::Trap::Interrupt.into());
            }
            Ok(UpdateDeadline::Continue(1))
        });
        store
    }
}

/// Refuses a component that imports more than `grant` allows, naming the imports.
fn check_imports(
    engine: &Engine,
    component: &Component,
    what: &str,
    grant: imports::Grant,
) -> Result<(), SandboxError> {
    let refused = imports::refused_imports(engine, component, grant);
    if refused.is_empty() {
        return Ok(());
    }
    Err(SandboxError::RefusedImports { what: what.to_owned(), imports: refused })
}

/// How a program that called WASI's exit ended (`std::process::exit`): status 0 as a
/// program that ran to its end, any other as its runtime error; `None` for any other
/// error. (WASI's exit carries only success or failure: `exit(3)` arrives as 1.)
fn exited(error: &wasmtime::Error) -> Option<Ended> {
    let status = error.downcast_ref::<wasmtime_wasi::I32Exit>()?.0;
    Some(match status {
        0 => Ended::Completed,
        _ => Ended::ScriptFailed(ScriptFailure::runtime(format!("the program exited with exit status {status}"))),
    })
}

/// A component that lacks the `program` world's `run` export.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
struct NotAProgram(String);

/// Advances the engine's epoch in the background, so that a run past its deadline is
/// interrupted even if fuel somehow did not stop it.
fn start_epoch_ticker(engine: &Engine) {
    let weak = engine.weak();
    std::thread::spawn(move || {
        while let Some(engine) = weak.upgrade() {
            engine.increment_epoch();
            drop(engine);
            std::thread::sleep(EPOCH_TICK);
        }
    });
}

fn elapsed_ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1000.0
}
