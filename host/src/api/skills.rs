//! `mortar:robot/skills`: the program's calls into the skills loaded for the run.

use super::ApiHost;
use crate::sandbox::bindings::mortar::robot::skill_types::Value;
use crate::sandbox::bindings::mortar::robot::skills::{Host, SkillFunction};

impl Host for ApiHost {
    fn functions(&mut self) -> wasmtime::Result<Vec<SkillFunction>> {
        Ok(self.skills.functions())
    }

    fn call(&mut self, function: String, args: Vec<Value>) -> wasmtime::Result<Result<Value, String>> {
        let line = self.next_line.take();
        self.skills.call(&function, args, line)
    }
}
