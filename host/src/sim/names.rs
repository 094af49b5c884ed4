//! Forgiving name lookup: `Brick1`, `brick_1` and `brick 1` all name `brick1`.

use crate::action::{ActionError, ActionErrorKind};

/// The comparison key of a name: lower case, letters and digits only.
fn key(name: &str) -> String {
    name.chars().filter(char::is_ascii_alphanumeric).map(|c| c.to_ascii_lowercase()).collect()
}

/// The index of the candidate that `requested` names. `what` ("object", "area")
/// words the error, which lists every valid name.
pub fn resolve<'a>(
    requested: &str,
    candidates: impl Iterator<Item = &'a str> + Clone,
    what: &str,
) -> Result<usize, ActionError> {
    let wanted = key(requested);
    if let Some(index) = candidates.clone().position(|name| !wanted.is_empty() && key(name) == wanted) {
        return Ok(index);
    }
    let valid: Vec<&str> = candidates.collect();
    Err(ActionError::new(
        ActionErrorKind::UnknownObject,
        format!(
            "there is no {what} named {requested:?}; valid {what} names: {}",
            if valid.is_empty() { "(none)".to_owned() } else { valid.join(", ") }
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::resolve;

    const NAMES: [&str; 2] = ["brick_1", "brick_2"];

    #[test]
    fn spelling_variants_name_the_same_object() {
        for spelling in ["brick_1", "Brick1", "brick1", "BRICK 1", "brick-1"] {
            assert_eq!(resolve(spelling, NAMES.into_iter(), "object").ok(), Some(0), "{spelling}");
        }
    }

    #[test]
    fn an_unknown_name_lists_the_valid_ones() {
        let error = resolve("brick_9", NAMES.into_iter(), "object").err().map(|e| e.message);
        assert_eq!(
            error.as_deref(),
            Some("there is no object named \"brick_9\"; valid object names: brick_1, brick_2")
        );
    }
}
