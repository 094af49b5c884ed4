//! Calls into the skills loaded for the run: a skill function is a Python function
//! whose arguments become WIT `value`s and whose result comes back as a Python value.

use monty_types::{ExcType, MontyException, MontyObject, ObjectRef};

use crate::mortar::robot::skill_types::Value;
use crate::mortar::robot::skills::{self, SkillFunction};
use crate::{api, convert};

/// The skill functions of this run, read once from the host.
pub struct Skills {
    functions: Vec<SkillFunction>,
}

impl Skills {
    pub fn load() -> Self {
        Self { functions: skills::functions() }
    }

    /// Whether `name` is a skill function.
    pub fn offers(&self, name: &str) -> bool {
        self.find(name).is_some()
    }

    fn find(&self, name: &str) -> Option<&SkillFunction> {
        self.functions.iter().find(|function| function.info.name == name)
    }

    /// Calls the skill function `name`; a failure inside the skill is a RuntimeError
    /// whose message names the skill.
    pub fn call(
        &self,
        name: &str,
        args: &[MontyObject],
        kwargs: &[(MontyObject, MontyObject)],
    ) -> Result<MontyObject, MontyException> {
        let Some(function) = self.find(name) else {
            return Err(MontyException::new(ExcType::NameError, Some(format!("name '{name}' is not defined"))));
        };
        let params: Vec<&str> = function.info.params.iter().map(|p| p.name.as_str()).collect();
        let bound = api::bind(name, &params, args, kwargs)?;
        let values = bound
            .iter()
            .zip(&params)
            .map(|(value, param)| {
                to_value(value).ok_or_else(|| {
                    MontyException::new(
                        ExcType::TypeError,
                        Some(format!(
                            "{name}() argument '{param}': a skill takes None, bool, int, float, str, a list of numbers or of strings, or a list of number lists; got {}",
                            convert::repr(value.as_ref())
                        )),
                    )
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        match skills::call(name, &values) {
            Ok(value) => Ok(to_python(value)),
            Err(message) => Err(MontyException::new(ExcType::RuntimeError, Some(message))),
        }
    }
}

/// A Python value as a skill value, if it has one.
fn to_value(value: &MontyObject) -> Option<Value> {
    let value = value.as_ref();
    match value.type_name() {
        "NoneType" => Some(Value::None),
        "bool" => value.as_bool().map(Value::Flag),
        "int" => value.as_int().map(Value::Integer),
        "float" => value.as_float().map(Value::Number),
        "str" => value.as_str().map(|text| Value::Text(text.to_owned())),
        _ => convert::sequence(value).and_then(|items| list_value(&items)),
    }
}

/// A list as `numbers`, `texts` or `number-lists`; an empty list is empty `numbers`.
fn list_value(items: &[ObjectRef<'_>]) -> Option<Value> {
    if let Some(numbers) = items.iter().copied().map(convert::as_number).collect::<Option<Vec<f64>>>() {
        return Some(Value::Numbers(numbers));
    }
    if let Some(texts) = items.iter().map(|item| item.as_str().map(str::to_owned)).collect::<Option<Vec<String>>>() {
        return Some(Value::Texts(texts));
    }
    items
        .iter()
        .map(|item| convert::sequence(*item)?.into_iter().map(convert::as_number).collect())
        .collect::<Option<Vec<Vec<f64>>>>()
        .map(Value::NumberLists)
}

/// A skill's result as a Python value.
fn to_python(value: Value) -> MontyObject {
    let floats = |numbers: Vec<f64>| convert::floats(&numbers);
    match value {
        Value::None => MontyObject::none(),
        Value::Flag(flag) => MontyObject::bool(flag),
        Value::Integer(number) => MontyObject::int(number),
        Value::Number(number) => MontyObject::float(number),
        Value::Text(text) => MontyObject::string(text),
        Value::Numbers(numbers) => floats(numbers),
        Value::Texts(texts) => MontyObject::list(texts.into_iter().map(MontyObject::string)),
        Value::NumberLists(lists) => MontyObject::list(lists.into_iter().map(floats)),
    }
}
