//! The one rule for names that come from input files and can reach a file we write (an
//! exported controller program, a replay page, a report, a file name): robot, areas,
//! obstacles, objects, materials, sides, conditions and task ids. Checked at load, so that
//! no such name can carry a line break, a quote, a comment mark or a path separator into
//! what mortar writes; every writer still escapes for its own format.

/// The longest name, characters.
pub const MAX_NAME_CHARS: usize = 64;

/// The rule in words, for error messages.
pub const RULE: &str =
    "must be 1 to 64 characters: ASCII letters, digits, '_', '-' and '.', starting with a letter or digit";

/// Whether `name` follows [`RULE`]. A name that follows it is also a safe file name: no
/// separator, never `.` or `..`, never hidden.
pub fn is_valid(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|first| first.is_ascii_alphanumeric())
        && name.len() <= MAX_NAME_CHARS
        && chars.all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
}

/// Checks `name` for the field `field`: the error is (field, problem), as validators give.
pub fn check(field: &str, name: &str) -> Result<(), (String, String)> {
    if is_valid(name) { Ok(()) } else { Err((field.to_owned(), format!("{RULE}; got {:?}", shown(name)))) }
}

/// At most the first 80 characters of a refused name, for its message.
fn shown(name: &str) -> String {
    let mut shown: String = name.chars().take(80).collect();
    if shown.len() < name.len() {
        shown.push('…');
    }
    shown
}

#[cfg(test)]
mod tests {
    use super::{check, is_valid};

    #[test]
    fn the_names_of_the_shipped_tasks_and_robots_follow_the_rule() {
        for name in ["01-brick-wall", "abb-irb6700-235-2.65", "brick_12", "storage_station_3", "x.y"] {
            assert!(is_valid(name), "{name}");
        }
    }

    #[test]
    fn separators_dots_quotes_line_breaks_and_statements_are_refused() {
        for name in [
            "",
            ".",
            "..",
            ".hidden",
            "x/../../tmp/escaped",
            "/tmp/abs",
            "a\\b",
            "irb\n  set_standard_digital_out(7, True)\n  #",
            "a\"b",
            "a'b",
            "a b",
            "a#b",
            "a!b",
            "a;b",
            "-flag",
            "é",
        ] {
            assert!(!is_valid(name), "{name:?}");
        }
        assert!(!is_valid(&"a".repeat(65)));
        assert!(is_valid(&"a".repeat(64)));
    }

    #[test]
    fn the_error_names_the_field_and_the_rule() {
        let (field, problem) = check("robot.name", "a\nb").expect_err("refused");
        assert_eq!(field, "robot.name");
        assert!(problem.starts_with("must be 1 to 64 characters"), "{problem}");
        assert!(problem.ends_with(r#"got "a\nb""#), "{problem}");
    }
}
