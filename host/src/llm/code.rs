//! Taking the program out of an LLM's reply: the fenced code blocks.

use crate::prompt::Language;

/// The program in `reply`: its first block tagged with `language` (```python, ```rust),
/// else its first untagged block. None when the reply holds no such block.
pub fn extract(reply: &str, language: Language) -> Option<String> {
    let blocks = fenced_blocks(reply);
    let tagged = blocks.iter().find(|(tag, _)| language.fence_tags().contains(&tag.as_str()));
    tagged.or_else(|| blocks.iter().find(|(tag, _)| tag.is_empty())).map(|(_, code)| code.clone())
}

/// Every fenced block as (language tag, body). An unclosed last block runs to the end.
fn fenced_blocks(text: &str) -> Vec<(String, String)> {
    let mut blocks = Vec::new();
    let mut open: Option<(String, Vec<&str>)> = None;
    for line in text.lines() {
        let fence = line.trim_start().strip_prefix("```");
        match (&mut open, fence) {
            (None, Some(tag)) => open = Some((tag.trim().to_lowercase(), Vec::new())),
            (Some(_), Some(_)) => {
                if let Some((tag, body)) = open.take() {
                    blocks.push((tag, body.join("\n") + "\n"));
                }
            }
            (Some((_, body)), None) => body.push(line),
            (None, None) => {}
        }
    }
    if let Some((tag, body)) = open.filter(|(_, body)| !body.is_empty()) {
        blocks.push((tag, body.join("\n") + "\n"));
    }
    blocks
}

#[cfg(test)]
mod tests {
    use super::extract as extract_in;
    use crate::prompt::Language;

    fn extract(reply: &str) -> Option<String> {
        extract_in(reply, Language::Python)
    }

    #[test]
    fn a_rust_reply_gives_its_rust_block() {
        let reply = "```python\nnot this\n```\n```rust\npub fn run() {}\n```";
        assert_eq!(extract_in(reply, Language::Rust).as_deref(), Some("pub fn run() {}\n"));
    }

    #[test]
    fn the_python_block_is_taken_even_after_another() {
        let reply = "Here:\n```text\nnot code\n```\nand\n```python\nmove_to(p)\n```\ndone";
        assert_eq!(extract(reply).as_deref(), Some("move_to(p)\n"));
    }

    #[test]
    fn an_untagged_block_is_taken_when_no_python_block_is_there() {
        assert_eq!(extract("```\ngo_home()\n```").as_deref(), Some("go_home()\n"));
    }

    #[test]
    fn a_reply_without_a_block_has_no_code() {
        assert_eq!(extract("I would move the arm to the brick, then close the gripper."), None);
    }

    #[test]
    fn an_unclosed_block_runs_to_the_end_of_the_reply() {
        assert_eq!(extract("```python\ngo_home()\nopen_gripper()").as_deref(), Some("go_home()\nopen_gripper()\n"));
    }
}
