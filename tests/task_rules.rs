//! docs/task-rules.md maps every sentence of every task's description to the conditions
//! that check it (or marks it `scene (no rule)`): a rule the table does not map, a row
//! whose sentence the description no longer has, or an id that is no condition of the
//! task fails here, naming the task and the sentence. A rule (or part of one) that no
//! condition checks is written `NOT CHECKED: …` in its row; the last test below fails
//! while any is left.

use std::collections::BTreeMap;
use std::path::PathBuf;

use crate::common::root;

/// What the "Checked by" cell of a sentence that states no rule says.
const SCENE: &str = "scene (no rule)";

/// Runs of whitespace (newlines included) become one space; the ends are trimmed.
fn normalise(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The description's sentences, by the rule written at the top of docs/task-rules.md:
/// after normalising whitespace, a sentence ends at `.`, `!` or `?` followed by a space
/// or the end of the text (so "0.3 m" stays whole).
fn sentences(description: &str) -> Vec<String> {
    let text = normalise(description);
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut current = String::new();
    for (i, &c) in chars.iter().enumerate() {
        current.push(c);
        if matches!(c, '.' | '!' | '?') && chars.get(i + 1).is_none_or(|&next| next == ' ') {
            out.push(current.trim().to_owned());
            current.clear();
        }
    }
    if !current.trim().is_empty() {
        out.push(current.trim().to_owned());
    }
    out
}

/// The task files of the task set: `tasks/NN-name.toml`.
fn task_files() -> Vec<(String, PathBuf)> {
    let mut tasks: Vec<(String, PathBuf)> = std::fs::read_dir(root().join("tasks"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .filter_map(|p| {
            let stem = p.file_stem()?.to_str()?.to_owned();
            let b = stem.as_bytes();
            (b.len() > 3 && b[0].is_ascii_digit() && b[1].is_ascii_digit() && b[2] == b'-').then_some((stem, p))
        })
        .collect();
    tasks.sort();
    tasks
}

/// One row of a task's table: its sentence (normalised) and its "Checked by" cell.
struct Row {
    sentence: String,
    checked_by: String,
    line: usize,
}

/// The table's sections (`## NN-name`), each with its rows, header and rule rows left out.
fn table() -> BTreeMap<String, Vec<Row>> {
    let text = std::fs::read_to_string(root().join("docs/task-rules.md")).expect("docs/task-rules.md is readable");
    let mut sections: BTreeMap<String, Vec<Row>> = BTreeMap::new();
    let mut current: Option<String> = None;
    for (index, line) in text.lines().enumerate() {
        let line = line.trim();
        if let Some(name) = line.strip_prefix("## ") {
            let name = name.trim().to_owned();
            assert!(!sections.contains_key(&name), "docs/task-rules.md has two sections `## {name}`");
            sections.insert(name.clone(), Vec::new());
            current = Some(name);
            continue;
        }
        if line.starts_with("# ") {
            current = None;
            continue;
        }
        let Some(section) = &current else { continue };
        let Some(inner) = line.strip_prefix('|').and_then(|l| l.strip_suffix('|')) else { continue };
        let Some((sentence, checked_by)) = inner.rsplit_once('|') else {
            panic!("docs/task-rules.md line {}: a row of {section} needs two cells: {line}", index + 1)
        };
        let sentence = normalise(sentence);
        let is_rule_row = sentence.chars().all(|c| matches!(c, '-' | ':' | ' ')) && !sentence.is_empty();
        if sentence == "Sentence of the description" || is_rule_row {
            continue;
        }
        sections.get_mut(section).unwrap().push(Row { sentence, checked_by: normalise(checked_by), line: index + 1 });
    }
    sections
}

/// What a row says no condition checks, written `NOT CHECKED: …` after its ids (if any).
const NOT_CHECKED: &str = "NOT CHECKED:";

/// The cell split into its ids part and what it says is not checked.
fn split_cell(cell: &str) -> (&str, Option<&str>) {
    match cell.find(NOT_CHECKED) {
        Some(at) => (cell[..at].trim().trim_end_matches(';').trim(), Some(cell[at + NOT_CHECKED.len()..].trim())),
        None => (cell, None),
    }
}

/// The condition ids a "Checked by" cell names: one or more `` `id` `` separated by
/// commas, or none for `scene (no rule)`, optionally followed by `; NOT CHECKED: …`
/// (or only that); an error says what else the cell is.
fn ids_of(cell: &str) -> Result<Vec<String>, String> {
    let (ids, missing) = split_cell(cell);
    if missing.is_some_and(str::is_empty) {
        return Err(format!("`{cell}` says NOT CHECKED but not what is missing"));
    }
    if ids == SCENE && missing.is_none() {
        return Ok(Vec::new());
    }
    if ids.is_empty() && missing.is_some() {
        return Ok(Vec::new());
    }
    ids.split(',')
        .map(|part| {
            let part = part.trim();
            part.strip_prefix('`')
                .and_then(|p| p.strip_suffix('`'))
                .filter(|id| !id.is_empty() && !id.contains('`'))
                .map(str::to_owned)
                .ok_or_else(|| format!("`{cell}` is neither condition ids in backticks nor `{SCENE}`"))
        })
        .collect()
}

#[test]
fn the_sentences_split_at_the_end_of_a_sentence_not_inside_a_number() {
    assert_eq!(
        sentences("Move to 0.3 m above.\n  Then   go home! Done? yes.x"),
        ["Move to 0.3 m above.", "Then go home!", "Done?", "yes.x"]
    );
}

#[test]
fn every_sentence_of_every_task_is_mapped_to_the_conditions_that_check_it() {
    let tasks = task_files();
    assert!(tasks.len() >= 11, "the task set has 11 tasks, found {}", tasks.len());
    let table = table();
    let mut problems = Vec::new();
    for (name, path) in &tasks {
        let task: toml::Table = toml::from_str(&std::fs::read_to_string(path).unwrap())
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let description = task["description"].as_str().unwrap_or_else(|| panic!("{name}: no description"));
        let ids: Vec<&str> = task
            .get("conditions")
            .and_then(|c| c.as_array())
            .map(|cs| cs.iter().filter_map(|c| c.get("id")?.as_str()).collect())
            .unwrap_or_default();
        let Some(rows) = table.get(name) else {
            problems.push(format!("{name}: docs/task-rules.md has no section `## {name}`"));
            continue;
        };
        let sentences = sentences(description);
        for sentence in &sentences {
            match rows.iter().filter(|r| &r.sentence == sentence).count() {
                1 => {}
                0 => problems.push(format!("{name}: the sentence \"{sentence}\" has no row in the table")),
                n => problems.push(format!("{name}: the sentence \"{sentence}\" has {n} rows in the table")),
            }
        }
        for row in rows {
            if !sentences.contains(&row.sentence) {
                problems.push(format!(
                    "{name}: the row at line {} names \"{}\", which the description no longer has",
                    row.line, row.sentence
                ));
            }
            match ids_of(&row.checked_by) {
                Err(problem) => problems.push(format!("{name}: \"{}\": {problem}", row.sentence)),
                Ok(named) => {
                    for id in named.iter().filter(|id| !ids.contains(&id.as_str())) {
                        problems.push(format!("{name}: \"{}\": `{id}` is no condition of the task", row.sentence));
                    }
                }
            }
        }
    }
    for section in table.keys().filter(|s| !tasks.iter().any(|(name, _)| name == *s)) {
        problems.push(format!("docs/task-rules.md has a section `## {section}` for no task file"));
    }
    assert!(problems.is_empty(), "docs/task-rules.md is out of step with the tasks:\n{}", problems.join("\n"));
}

/// Fails while a row of docs/task-rules.md says a rule is NOT CHECKED: a rule a task
/// states that no condition checks, listed by task and sentence.
#[test]
fn no_rule_of_any_task_is_left_unchecked() {
    let unchecked: Vec<String> = table()
        .iter()
        .flat_map(|(task, rows)| {
            rows.iter().filter_map(move |row| {
                split_cell(&row.checked_by).1.map(|missing| format!("{task}: \"{}\": {missing}", row.sentence))
            })
        })
        .collect();
    assert!(unchecked.is_empty(), "rules no condition checks:\n{}", unchecked.join("\n"));
}
