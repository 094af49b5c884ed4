//! `mortar:robot/skills`: the program's calls into the skills loaded for the run.

use super::ApiHost;
use crate::sandbox::bindings::mortar::robot::skill_types::Value;
use crate::sandbox::bindings::mortar::robot::skills::{Host, SkillFunction};

impl Host for ApiHost {
    fn functions(&mut self) -> wasmtime::Result<Vec<SkillFunction>> {
        Ok(self.skills.functions())
    }

    fn call(&mut self, function: String, args: Vec<Value>) -> wasmtime::Result<Result<Value, String>> {
        self.session.lock().charge_input(function.len() + args.iter().map(size).sum::<usize>())?;
        let line = self.next_line.take();
        self.skills.call(&function, args, line)
    }
}

/// The bytes a skill value brought into the host: each element of a list counts with
/// its length word, so that a list of empty strings or lists is not free.
fn size(value: &Value) -> usize {
    match value {
        Value::None | Value::Flag(_) => 1,
        Value::Integer(_) | Value::Number(_) => 8,
        Value::Text(text) => text.len(),
        Value::Numbers(numbers) => numbers.len() * 8,
        Value::Texts(texts) => texts.iter().map(|text| 8 + text.len()).sum(),
        Value::NumberLists(lists) => lists.iter().map(|list| 8 + list.len() * 8).sum(),
    }
}
