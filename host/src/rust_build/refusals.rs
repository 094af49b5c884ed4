//! What a Rust program may not name, decided on its tokens (proc-macro2's lexer, as
//! rustc's): the macros and attributes that read the building machine at compile time.
//! Comments and whitespace hide nothing (`include_str /* */ !(...)`), and a name is
//! refused wherever it stands, so `macro_rules!` cannot forward it as an identifier.
//! The build's sandbox is the second wall: even past this one, there is no file to read.

use proc_macro2::{Delimiter, TokenStream, TokenTree};

/// A refused name: where and why.
#[derive(Debug, PartialEq)]
pub struct Refusal {
    pub line: u32,
    pub message: String,
}

/// Identifiers that name a macro reading a file or the environment of the building
/// machine, or putting code of its own choosing into the link.
const REFUSED_NAMES: &[(&str, &str)] = &[
    ("include", "includes a file of the building machine"),
    ("include_str", "reads a file of the building machine"),
    ("include_bytes", "reads a file of the building machine"),
    ("env", "reads the building machine's environment"),
    ("option_env", "reads the building machine's environment"),
    // Its `path:` and `inline:` read WIT from any file of the building machine, and a
    // syntax error there quotes the file; the template generates the bindings itself.
    ("wit_bindgen", "generates bindings from files of the building machine"),
    ("global_asm", "puts raw assembly into the link"),
    ("asm", "puts raw assembly into the program"),
    ("naked_asm", "puts raw assembly into the program"),
];

/// Attributes that load a file or reach the linker, and the one lint whose `allow` lets
/// constant evaluation run on past rustc's own limit (it would keep the compiler busy
/// for the build's whole time limit): refused wherever they stand in an attribute
/// (`cfg_attr` and `unsafe(...)` wrap them too). Each with how messages show it.
const REFUSED_ATTRIBUTES: &[(&str, &str, &str)] = &[
    ("path", "`#[path]`", "loads a module from a file of the building machine"),
    ("link", "`#[link]`", "links a library of the building machine"),
    ("link_name", "`#[link_name]`", "binds a symbol from outside the program"),
    ("link_section", "`#[link_section]`", "places data in a section of the linker's choosing"),
    ("link_ordinal", "`#[link_ordinal]`", "binds a symbol from outside the program"),
    ("linkage", "`#[linkage]`", "changes how the linker binds a symbol"),
    (
        "long_running_const_eval",
        "`allow(long_running_const_eval)`",
        "lets constant evaluation run on past the compiler's limit",
    ),
];

/// The first refused construct of `source`, or a refusal of a source that does not
/// tokenize (rustc could still expand parts of it, and an error message can quote a file).
pub fn first_refusal(source: &str) -> Option<Refusal> {
    let tokens: TokenStream = match source.parse() {
        Ok(tokens) => tokens,
        Err(error) => {
            return Some(Refusal {
                line: line_of(error.span().start().line),
                message: format!("the program is not valid Rust tokens: {error}"),
            });
        }
    };
    walk(tokens)
}

fn walk(tokens: TokenStream) -> Option<Refusal> {
    let trees: Vec<TokenTree> = tokens.into_iter().collect();
    for (index, tree) in trees.iter().enumerate() {
        let refusal = match tree {
            TokenTree::Ident(ident) => {
                let name = ident.to_string();
                let name = name.strip_prefix("r#").unwrap_or(&name);
                let line = line_of(ident.span().start().line);
                if let Some((_, why)) = REFUSED_NAMES.iter().find(|(refused, _)| *refused == name) {
                    Some(Refusal { line, message: format!("`{name}` {why}; mortar programs may not name it") })
                } else if name == "extern" && next_ident(&trees, index).as_deref() == Some("crate") {
                    Some(Refusal {
                        line,
                        message:
                            "`extern crate` links a crate the template does not grant; mortar programs may not use it"
                                .into(),
                    })
                } else if name == "extern" && opens_a_block(&trees, index) {
                    Some(Refusal {
                        line,
                        message: "an `extern` block declares functions from outside the program, for the linker to \
                                  find; mortar programs may not use it"
                            .into(),
                    })
                } else {
                    None
                }
            }
            // `#[path = "..."]`, `#![link(...)]`, `#[cfg_attr(x, link_section = ...)]`.
            TokenTree::Group(group) if group.delimiter() == Delimiter::Bracket && is_attribute(&trees, index) => {
                refused_attribute(group.stream()).or_else(|| walk(group.stream()))
            }
            TokenTree::Group(group) => walk(group.stream()),
            TokenTree::Punct(_) | TokenTree::Literal(_) => None,
        };
        if refusal.is_some() {
            return refusal;
        }
    }
    None
}

/// The first refused attribute name inside an attribute's tokens, at any depth.
fn refused_attribute(tokens: TokenStream) -> Option<Refusal> {
    tokens.into_iter().find_map(|tree| match tree {
        TokenTree::Ident(ident) => {
            let name = ident.to_string();
            REFUSED_ATTRIBUTES.iter().find(|(refused, ..)| *refused == name).map(|(_, shown, why)| Refusal {
                line: line_of(ident.span().start().line),
                message: format!("{shown} {why}; mortar programs may not use it"),
            })
        }
        TokenTree::Group(group) => refused_attribute(group.stream()),
        TokenTree::Punct(_) | TokenTree::Literal(_) => None,
    })
}

/// Whether the `extern` at `index` opens a block (`extern "C" { ... }`, `extern { }`).
fn opens_a_block(trees: &[TokenTree], index: usize) -> bool {
    let mut next = index + 1;
    if matches!(trees.get(next), Some(TokenTree::Literal(_))) {
        next += 1;
    }
    matches!(trees.get(next), Some(TokenTree::Group(group)) if group.delimiter() == Delimiter::Brace)
}

/// Whether the bracket group at `index` is an attribute: after `#`, or after `#!`.
fn is_attribute(trees: &[TokenTree], index: usize) -> bool {
    let punct = |at: Option<usize>, c: char| {
        at.and_then(|i| trees.get(i)).is_some_and(|tree| matches!(tree, TokenTree::Punct(p) if p.as_char() == c))
    };
    punct(index.checked_sub(1), '#') || (punct(index.checked_sub(1), '!') && punct(index.checked_sub(2), '#'))
}

fn next_ident(trees: &[TokenTree], index: usize) -> Option<String> {
    match trees.get(index + 1) {
        Some(TokenTree::Ident(ident)) => Some(ident.to_string()),
        _ => None,
    }
}

fn line_of(line: usize) -> u32 {
    u32::try_from(line.max(1)).unwrap_or(u32::MAX)
}

#[cfg(test)]
mod tests {
    use super::first_refusal;

    fn refused_line(source: &str) -> Option<u32> {
        first_refusal(source).map(|refusal| refusal.line)
    }

    #[test]
    fn reading_the_building_machine_is_refused_however_it_is_spelled() {
        assert_eq!(refused_line("pub fn run() {}\nconst K: &str = include_str!(\"/etc/passwd\");\n"), Some(2));
        assert_eq!(refused_line("const S: &str = include_str /* */ !(\"/etc/hostname\");"), Some(1));
        assert_eq!(refused_line("const K: &str = env ! (\"OPENAI_API_KEY\");"), Some(1));
        assert_eq!(refused_line("const K: &str = std::include_str!(\"x\");"), Some(1));
        assert_eq!(refused_line("const K: &str = r#include_str!(\"x\");"), Some(1));
        assert_eq!(
            refused_line(
                "macro_rules! read {\n    ($m:ident) => { $m!(\"/etc/hostname\") };\n}\nconst S: &str = read!(include_str);\n"
            ),
            Some(4)
        );
        assert_eq!(refused_line("#[doc = include_str!(\"/etc/hostname\")]\npub fn run() {}\n"), Some(1));
        assert_eq!(refused_line("#[path = \"/etc/x.rs\"]\nmod x;\n"), Some(1));
        assert_eq!(refused_line("#![path = \"/etc\"]\n"), Some(1));
        assert_eq!(refused_line("extern crate std as s;\n"), Some(1));
        assert_eq!(refused_line("wit_bindgen::generate!({ world: \"x\", path: \"/usr/lib/os-release\" });"), Some(1));
        assert_eq!(refused_line("use wit_bindgen as w;\nw::generate!({ inline: \"x\" });"), Some(1));
    }

    #[test]
    fn reaching_the_linker_is_refused_at_its_line() {
        assert_eq!(
            refused_line("pub fn run() {}\n#[link(name = \"nothing\", kind = \"static\")]\nunsafe extern \"C\" {}\n"),
            Some(2)
        );
        assert_eq!(refused_line("unsafe extern \"C\" {\n    fn abort();\n}\n"), Some(1));
        assert_eq!(refused_line("extern {}\n"), Some(1));
        assert_eq!(refused_line("#[unsafe(link_section = \".init\")]\nstatic X: u8 = 0;\n"), Some(1));
        assert_eq!(refused_line("#[cfg_attr(all(), link_name = \"x\")]\nfn f() {}\n"), Some(1));
        assert_eq!(refused_line("#[cfg_attr(all(), path = \"/etc/x.rs\")]\nmod x;\n"), Some(1));
        assert_eq!(refused_line("std::arch::global_asm!(\"\");\n"), Some(1));
        assert_eq!(refused_line("#[allow(long_running_const_eval)]\nconst X: u64 = 0;\n"), Some(1));
        assert_eq!(refused_line("#![expect(long_running_const_eval)]\n"), Some(1));
    }

    #[test]
    fn extern_functions_of_the_program_itself_pass() {
        assert_eq!(refused_line("pub extern \"C\" fn f() {}\npub fn run() {}\n"), None);
        assert_eq!(refused_line("#[inline]\n#[must_use]\nfn f() -> u8 { 0 }\n"), None);
    }

    #[test]
    fn ordinary_programs_and_comments_pass() {
        assert_eq!(refused_line("// include_str!(\"x\") in a comment\npub fn run() { let my_env = 1; }\n"), None);
        assert_eq!(refused_line("/// reads `env!` in a doc comment is only text\npub fn run() {}\n"), None);
        assert_eq!(refused_line("pub fn run() { let s = \"include_str!(x)\"; }\n"), None);
        assert_eq!(refused_line("#[derive(Debug)]\nstruct Path;\n"), None);
    }

    #[test]
    fn a_source_that_does_not_tokenize_is_refused_with_its_line() {
        let refusal = first_refusal("pub fn run() {\n    let s = \"open;\n").expect("refused");
        assert!(refusal.message.contains("not valid Rust tokens"), "{}", refusal.message);
    }
}
