//! The MCP protocol side: the server's identity and capabilities, the tool list, and
//! the dispatch of each call to [`super::tools`], [`super::run_tool`] and
//! [`super::resources`].

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use rmcp::model::{
    CallToolRequestParams, CallToolResponse, CallToolResult, Implementation, ListResourcesResult, ListToolsResult,
    PaginatedRequestParams, ReadResourceRequestParams, ReadResourceResponse, ServerCapabilities, ServerConfig, Tool,
    ToolAnnotations,
};
use rmcp::service::RequestContext;
use rmcp::{ErrorData, RoleServer, ServerHandler};
use serde_json::Value;

use super::progress::Reporter;
use super::schemas::{self, object};
use super::{McpConfig, resources, run_tool, tools};
use crate::rust_build::RustBuilder;
use crate::sandbox::CancelFlag;

/// What every call shares: the configuration with its warm sandbox, the Rust builder,
/// and the permits that bound how many programs run at once.
struct Shared {
    config: McpConfig,
    rust: RustBuilder,
    runs: Arc<tokio::sync::Semaphore>,
    run_count: AtomicU64,
}

/// The `mortar mcp` server.
#[derive(Clone)]
pub struct McpServer(Arc<Shared>);

impl McpServer {
    pub fn new(config: McpConfig) -> Self {
        // A build counts against the server's cap on a call's time, as the run does.
        let build_limit = std::time::Duration::try_from_secs_f64(config.max_timeout_s)
            .map_or(RustBuilder::DEFAULT_TIMEOUT, |cap| cap.min(RustBuilder::DEFAULT_TIMEOUT));
        let rust = RustBuilder::for_sandbox(&config.sandbox).with_timeout(build_limit);
        let runs = Arc::new(tokio::sync::Semaphore::new(config.max_runs.max(1)));
        Self(Arc::new(Shared { config, rust, runs, run_count: AtomicU64::new(0) }))
    }

    fn tools(&self) -> Vec<Tool> {
        let config = &self.0.config;
        let read_only = || ToolAnnotations::new().read_only(true).destructive(false).idempotent(true).open_world(false);
        vec![
            Tool::new("list_tasks", "The tasks a program can be run on: id, title, robot, robot type and the conditions it is judged by.", object(schemas::list_tasks_input()))
                .with_raw_output_schema(object(schemas::list_tasks_output()))
                .with_annotations(read_only()),
            Tool::new("describe_task", "A task's prompt parts (environment, robot, task, Chain of Action, the API library) and the first prompt as `mortar generate --method` builds it.", object(schemas::describe_task_input()))
                .with_raw_output_schema(object(schemas::describe_task_output()))
                .with_annotations(read_only()),
            Tool::new("check_task", "Checks that a task can be solved: every piece and target within reach, the right effector, pieces resting on their tables.", object(schemas::check_task_input()))
                .with_raw_output_schema(object(schemas::check_task_output()))
                .with_annotations(read_only()),
            Tool::new("run_program", "Runs a robot program (Python, or Rust for the guest template) on a task in the WebAssembly sandbox and returns the report: whether it met the task, each condition, each error, and how the run ended. A failing program is a result, not an error.", object(schemas::run_program_input(config.max_fuel, config.max_timeout_s)))
                .with_raw_output_schema(object(schemas::run_program_output()))
                .with_annotations(ToolAnnotations::new().read_only(true).destructive(false).idempotent(true).open_world(false)),
        ]
    }

    /// `run_program`: checked here, run on the blocking pool under a permit, with
    /// progress where the client asked for it and the run's flag set when it cancels.
    async fn run_program(
        &self,
        request: CallToolRequestParams,
        context: RequestContext<RoleServer>,
    ) -> Result<Value, ErrorData> {
        let args = tools::arguments("run_program", request.arguments)?;
        let prepared = run_tool::prepare(&self.0.config, args)?;
        let permit = tokio::select! {
            permit = Arc::clone(&self.0.runs).acquire_owned() => permit.map_err(|_| ErrorData::internal_error("the server is shutting down", None))?,
            () = context.ct.cancelled() => return Err(ErrorData::internal_error("cancelled before it started", None)),
        };
        let reporter = context
            .meta
            .get_progress_token()
            .map(|token| Reporter::start(context.peer.clone(), token, prepared.timeout_s()));
        // Whatever ends this call (its cancellation, or the call itself dropped) stops the guest.
        let cancel = CancelOnDrop(CancelFlag::new());
        let run_number = self.0.run_count.fetch_add(1, Ordering::SeqCst) + 1;
        let mut job = tokio::task::spawn_blocking({
            let (shared, flag) = (Arc::clone(&self.0), cancel.0.clone());
            move || {
                // The permit is the run's until the guest has stopped, so that the next
                // call never starts beside a cancelled run that is still going.
                let _permit = permit;
                run_tool::execute(&shared.config, &shared.rust, prepared, &flag, run_number)
            }
        });
        let joined = tokio::select! {
            joined = &mut job => joined,
            () = context.ct.cancelled() => {
                // The guest stops at its next epoch tick, with a report nobody reads.
                cancel.0.cancel();
                (&mut job).await
            }
        };
        let result =
            joined.map_err(|error| ErrorData::internal_error(format!("internal: the run failed: {error}"), None))?;
        if let Some(reporter) = reporter {
            let message = match &result {
                Ok(value) if value["met"] == Value::Bool(true) => "done: the task is met".to_owned(),
                Ok(_) => "done: the task is not met".to_owned(),
                Err(_) => "done: the run could not happen".to_owned(),
            };
            reporter.finish(message).await;
        }
        result
    }
}

/// Sets the run's flag when dropped.
struct CancelOnDrop(CancelFlag);

impl Drop for CancelOnDrop {
    fn drop(&mut self) {
        self.0.cancel();
    }
}

impl ServerHandler for McpServer {
    fn get_info(&self) -> ServerConfig {
        ServerConfig::new(ServerCapabilities::builder().enable_tools().enable_resources().build())
            .with_server_info(
                Implementation::new("mortar", env!("CARGO_PKG_VERSION")).with_title("mortar robot-program sandbox"),
            )
            .with_instructions(
                "Run LLM-written robot programs in a WebAssembly sandbox. list_tasks names the tasks; \
                 describe_task gives a task's prompt and API library; run_program runs a program and reports \
                 which conditions it met and which errors it made.",
            )
    }

    async fn list_tools(
        &self,
        _request: Option<PaginatedRequestParams>,
        _context: RequestContext<RoleServer>,
    ) -> Result<ListToolsResult, ErrorData> {
        Ok(ListToolsResult::with_all_items(self.tools()))
    }

    fn get_tool(&self, name: &str) -> Option<Tool> {
        self.tools().into_iter().find(|tool| tool.name == name)
    }

    async fn call_tool(
        &self,
        request: CallToolRequestParams,
        context: RequestContext<RoleServer>,
    ) -> Result<CallToolResponse, ErrorData> {
        let dir = self.0.config.tasks_dir.clone();
        let value = match request.name.as_ref() {
            "list_tasks" => {
                tools::arguments::<tools::NoArgs>("list_tasks", request.arguments)?;
                tools::list_tasks(&dir)?
            }
            "describe_task" => {
                tools::describe_task(&dir, tools::arguments("describe_task", request.arguments)?, self.0.config.python)?
            }
            "check_task" => tools::check_task(&dir, tools::arguments("check_task", request.arguments)?)?,
            "run_program" => self.run_program(request, context).await?,
            other => return Err(tools::bad_input(format!("unknown tool '{}'", other.escape_debug()))),
        };
        Ok(CallToolResult::structured(value).into())
    }

    async fn list_resources(
        &self,
        _request: Option<PaginatedRequestParams>,
        _context: RequestContext<RoleServer>,
    ) -> Result<ListResourcesResult, ErrorData> {
        resources::list(&self.0.config.tasks_dir)
    }

    async fn read_resource(
        &self,
        request: ReadResourceRequestParams,
        _context: RequestContext<RoleServer>,
    ) -> Result<ReadResourceResponse, ErrorData> {
        Ok(resources::read(&self.0.config.tasks_dir, &request.uri)?.into())
    }
}
