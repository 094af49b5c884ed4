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
            let line = d.spans.iter().find(|s| s.is_primary && s.file_name == program).map(|s| s.line_start);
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
