//! The compiler's errors from cargo's JSON messages, located in the program's file.

use serde::Deserialize;

/// One compiler error.
#[derive(Debug, PartialEq)]
pub struct CompileError {
    /// "E0308: mismatched types", or the message alone when it has no code.
    pub message: String,
    /// The line in the program file of the error's primary span, if it lies there.
    pub line: Option<u32>,
    /// The error as rustc prints it.
    pub rendered: String,
}

#[derive(Deserialize)]
struct CargoMessage {
    reason: String,
    message: Option<Diagnostic>,
}

#[derive(Deserialize)]
struct Diagnostic {
    message: String,
    level: String,
    code: Option<Code>,
    #[serde(default)]
    spans: Vec<Span>,
    rendered: Option<String>,
}

#[derive(Deserialize)]
struct Code {
    code: String,
}

#[derive(Deserialize)]
struct Span {
    file_name: String,
    line_start: u32,
    is_primary: bool,
    /// For a span inside a macro's expansion: where the macro was called.
    expansion: Option<Box<Expansion>>,
}

#[derive(Deserialize)]
struct Expansion {
    span: Span,
}

impl Span {
    /// The line in `program` of this span, or of the macro call it was expanded from.
    fn line_in(&self, program: &str) -> Option<u32> {
        if self.file_name == program {
            return Some(self.line_start);
        }
        self.expansion.as_ref().and_then(|expansion| expansion.span.line_in(program))
    }
}

/// The errors among cargo's JSON lines, in the order the compiler gave them; `program`
/// is the program's path relative to the crate (its spans give the lines).
pub fn errors(cargo_json: &str, program: &str) -> Vec<CompileError> {
    cargo_json
        .lines()
        .filter_map(|line| serde_json::from_str::<CargoMessage>(line).ok())
        .filter(|m| m.reason == "compiler-message")
        .filter_map(|m| m.message)
        .filter(|d| d.level == "error" && !d.message.starts_with("aborting due to"))
        .map(|d| {
            let primary = d.spans.iter().filter(|s| s.is_primary).find_map(|s| s.line_in(program));
            let line = primary.or_else(|| d.spans.iter().find_map(|s| s.line_in(program)));
            let message = match &d.code {
                Some(code) => format!("{}: {}", code.code, d.message),
                None => d.message.clone(),
            };
            CompileError { message, line, rendered: d.rendered.unwrap_or(d.message) }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_error_inside_a_macro_gets_the_line_of_the_macro_call() {
        let json = r#"{"reason":"compiler-message","message":{"message":"mismatched types","level":"error","code":{"code":"E0308"},"spans":[{"file_name":"/rustc/abc/library/alloc/src/macros.rs","line_start":120,"is_primary":true,"expansion":{"span":{"file_name":"src/program.rs","line_start":11,"is_primary":false,"expansion":null}}}],"rendered":"error"}}"#;
        assert_eq!(errors(json, "src/program.rs")[0].line, Some(11));
    }

    #[test]
    fn an_error_gets_its_code_and_the_line_in_the_program() {
        let json = concat!(
            r#"{"reason":"compiler-artifact","target":{}}"#,
            "\n",
            r#"{"reason":"compiler-message","message":{"message":"mismatched types","level":"error","code":{"code":"E0308"},"spans":[{"file_name":"src/lib.rs","line_start":3,"is_primary":false},{"file_name":"src/program.rs","line_start":7,"is_primary":true}],"rendered":"error[E0308]: mismatched types\n"}}"#,
            "\n",
            r#"{"reason":"compiler-message","message":{"message":"unused variable","level":"warning","code":null,"spans":[],"rendered":"warning"}}"#,
            "\n",
            r#"{"reason":"compiler-message","message":{"message":"aborting due to 1 previous error","level":"error","code":null,"spans":[],"rendered":"error: aborting"}}"#,
        );
        let found = errors(json, "src/program.rs");
        assert_eq!(
            found,
            vec![CompileError {
                message: "E0308: mismatched types".into(),
                line: Some(7),
                rendered: "error[E0308]: mismatched types\n".into()
            }]
        );
    }
}
