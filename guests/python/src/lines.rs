//! Source lines for robot calls. Monty does not say where a suspended call is, so the
//! script is rewritten before it runs: each call of a robot function by its plain name,
//! `move_to(p)`, becomes `__mortar_line__(12, move_to)(p)`. The marker reports line 12
//! and returns the function unchanged. Only the callee's text changes, on its own line,
//! so line numbers stay true. A name the script binds itself (its own `def move_to`) is
//! left alone.

use std::collections::HashSet;

use ruff_python_ast::visitor::{Visitor, walk_expr, walk_stmt};
use ruff_python_ast::{ExceptHandler, Expr, ExprContext, Parameter, Stmt};

use crate::api;

/// The marker function the rewritten calls go through.
pub const MARKER: &str = "__mortar_line__";

/// The script with every robot call marked with its line; unchanged if it does not parse
/// (the interpreter then reports the syntax error on the original).
pub fn instrument(source: &str) -> String {
    let Ok(parsed) = ruff_python_parser::parse_module(source) else {
        return source.to_owned();
    };
    let mut finder = Finder::default();
    for statement in &parsed.syntax().body {
        finder.visit_stmt(statement);
    }
    let mut calls: Vec<(usize, usize)> = finder
        .calls
        .into_iter()
        .filter(|(_, _, name)| api::is_robot_function(name) && !finder.bound.contains(name))
        .map(|(start, end, _)| (start, end))
        .collect();
    // Insert from the end so that earlier offsets stay valid.
    calls.sort_unstable_by_key(|call| std::cmp::Reverse(call.0));
    let newlines: Vec<usize> = source.match_indices('\n').map(|(at, _)| at).collect();
    let mut text = source.to_owned();
    for (start, end) in calls {
        let line = newlines.partition_point(|&at| at < start) + 1;
        text.insert(end, ')');
        text.insert_str(start, &format!("{MARKER}({line}, "));
    }
    text
}

/// Undoes the rewrite in a line of rewritten source (for tracebacks).
pub fn restore(line: &str) -> String {
    let mut out = String::with_capacity(line.len());
    let mut rest = line;
    while let Some(at) = rest.find(MARKER) {
        out.push_str(&rest[..at]);
        let after = &rest[at + MARKER.len()..];
        // `(12, move_to)` → `move_to`
        match (after.find(", "), after.find(')')) {
            (Some(comma), Some(close)) if after.starts_with('(') && comma < close => {
                out.push_str(&after[comma + 2..close]);
                rest = &after[close + 1..];
            }
            _ => {
                out.push_str(MARKER);
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

/// Collects calls by plain name and every name the script binds.
#[derive(Default)]
struct Finder {
    /// (start, end) byte offsets of the callee name, and the name.
    calls: Vec<(usize, usize, String)>,
    bound: HashSet<String>,
}

impl<'a> Visitor<'a> for Finder {
    fn visit_stmt(&mut self, statement: &'a Stmt) {
        match statement {
            Stmt::FunctionDef(def) => {
                self.bound.insert(def.name.id.to_string());
            }
            Stmt::ClassDef(class) => {
                self.bound.insert(class.name.id.to_string());
            }
            Stmt::Import(import) => {
                for alias in &import.names {
                    let name = alias.asname.as_ref().unwrap_or(&alias.name);
                    self.bound.insert(name.id.to_string());
                }
            }
            Stmt::ImportFrom(import) => {
                for alias in &import.names {
                    let name = alias.asname.as_ref().unwrap_or(&alias.name);
                    self.bound.insert(name.id.to_string());
                }
            }
            _ => {}
        }
        walk_stmt(self, statement);
    }

    fn visit_expr(&mut self, expression: &'a Expr) {
        match expression {
            Expr::Call(call) => {
                if let Expr::Name(name) = call.func.as_ref() {
                    let (start, end) = (name.range.start().to_usize(), name.range.end().to_usize());
                    self.calls.push((start, end, name.id.to_string()));
                }
            }
            Expr::Name(name) if name.ctx != ExprContext::Load => {
                self.bound.insert(name.id.to_string());
            }
            _ => {}
        }
        walk_expr(self, expression);
    }

    fn visit_parameter(&mut self, parameter: &'a Parameter) {
        self.bound.insert(parameter.name.id.to_string());
        ruff_python_ast::visitor::walk_parameter(self, parameter);
    }

    fn visit_except_handler(&mut self, handler: &'a ExceptHandler) {
        let ExceptHandler::ExceptHandler(handler_data) = handler;
        if let Some(name) = &handler_data.name {
            self.bound.insert(name.id.to_string());
        }
        ruff_python_ast::visitor::walk_except_handler(self, handler);
    }
}
