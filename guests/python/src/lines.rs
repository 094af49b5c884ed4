//! Source lines for robot calls. Monty does not say where a suspended call is, so the
//! script is rewritten before it runs: each call of a robot function by its plain name,
//! `move_to(p)`, gets one more keyword argument, `move_to(p, __mortar_line__=12)`, which
//! the guest takes off again before the call reaches the host. Text is only inserted,
//! never a line break, so line numbers stay true. A name the script binds itself (its
//! own `def move_to`) is left alone.

use std::collections::HashSet;

use ruff_python_ast::visitor::{Visitor, walk_expr, walk_stmt};
use ruff_python_ast::{ExceptHandler, Expr, ExprContext, Parameter, Stmt};
use ruff_text_size::{Ranged, TextSize};

/// The keyword argument that carries a call's line.
pub const MARKER: &str = "__mortar_line__";

/// The script with every call of a host function (`is_host_function`: robot and skill
/// functions) marked with its line; unchanged if it does not parse (the interpreter
/// then reports the syntax error on the original).
pub fn instrument(source: &str, is_host_function: impl Fn(&str) -> bool) -> String {
    let Ok(parsed) = ruff_python_parser::parse_module(source) else {
        return source.to_owned();
    };
    let mut finder = Finder::default();
    for statement in &parsed.syntax().body {
        finder.visit_stmt(statement);
    }
    let mut calls: Vec<(usize, usize, bool)> = finder
        .calls
        .into_iter()
        .filter(|call| is_host_function(&call.name) && !finder.bound.contains(&call.name))
        .map(|call| (call.name_start, call.insert_at, call.has_arguments))
        .collect();
    // Insert from the end so that earlier offsets stay valid.
    calls.sort_unstable_by_key(|call| std::cmp::Reverse(call.1));
    let newlines: Vec<usize> = source.match_indices('\n').map(|(at, _)| at).collect();
    let mut text = source.to_owned();
    for (name_start, insert_at, has_arguments) in calls {
        let line = newlines.partition_point(|&at| at < name_start) + 1;
        let separator = if has_arguments { ", " } else { "" };
        text.insert_str(insert_at, &format!("{separator}{MARKER}={line}"));
    }
    text
}

/// Undoes the rewrite in a line of rewritten source (for tracebacks).
pub fn restore(line: &str) -> String {
    let mut out = String::with_capacity(line.len());
    let mut rest = line;
    while let Some(at) = rest.find(MARKER) {
        let before = &rest[..at];
        out.push_str(before.strip_suffix(", ").unwrap_or(before));
        // Skip `__mortar_line__=12`.
        let after = &rest[at + MARKER.len()..];
        let digits =
            after.strip_prefix('=').map_or(0, |d| d.len() - d.trim_start_matches(|c: char| c.is_ascii_digit()).len());
        rest = if digits > 0 { &after[1 + digits..] } else { after };
    }
    out.push_str(rest);
    out
}

/// A call of a function by its plain name.
struct Call {
    name: String,
    /// Where the name starts (its line is the call's line).
    name_start: usize,
    /// Where the keyword goes: after the last argument, or inside empty parentheses.
    insert_at: usize,
    has_arguments: bool,
}

/// Collects calls by plain name and every name the script binds.
#[derive(Default)]
struct Finder {
    calls: Vec<Call>,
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
                    let arguments = &call.arguments;
                    let last = arguments
                        .args
                        .iter()
                        .map(|a| a.range().end())
                        .chain(arguments.keywords.iter().map(|k| k.range.end()))
                        .max();
                    let insert_at = last.unwrap_or(arguments.range.start() + TextSize::from(1)).to_usize();
                    self.calls.push(Call {
                        name: name.id.to_string(),
                        name_start: name.range.start().to_usize(),
                        insert_at,
                        has_arguments: last.is_some(),
                    });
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
