//! Task files (tasks/*.toml): the scene, the materials, the target structure, the
//! prompt texts and the conditions, all as data.

mod condition_check;
mod schema;

pub use condition_check::{ConditionCheck, HandlingEvents, MotionStep};
pub use schema::{
    Area, Collaboration, Condition, ConditionCategory, Material, ObjectSpec, Obstacle, PersonStep, Target, TaskFile,
    Workspace,
};

use std::path::{Path, PathBuf};

use crate::load::{self, LoadError};
use crate::robot::{RobotDescription, ToolSection};

/// A task file with its robot loaded and every cross-reference checked.
#[derive(Clone, Debug)]
pub struct Task {
    pub path: PathBuf,
    pub file: TaskFile,
    pub robot: RobotDescription,
}

/// The `*.toml` files of a task folder, in name order (the order every command that
/// takes a folder runs them in).
pub fn task_files(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)?
        .filter_map(Result::ok)
        .map(|entry| entry.path())
        .filter(|path| path.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
    Ok(paths)
}

impl Task {
    /// Loads a task file and the robot file it names (relative to the task file).
    pub fn load(path: &Path) -> Result<Self, LoadError> {
        let file: TaskFile = load::toml_file(path)?;
        file.validate().map_err(|(field, problem)| LoadError::Invalid { path: path.to_path_buf(), field, problem })?;
        check_inside_the_task_folder(path, &file.reference_program)?;
        let mut robot = RobotDescription::load(&relative_to(path, &file.robot))?;
        if let Some(tool) = &file.tool {
            robot.tool = ToolSection::load(&relative_to(path, tool))?;
        }
        if let Some(base) = file.robot_base {
            robot.robot.base = base;
        }
        Ok(Self { path: path.to_path_buf(), file, robot })
    }

    /// The reference program's path (relative to the task file).
    pub fn reference_program(&self) -> PathBuf {
        relative_to(&self.path, &self.file.reference_program)
    }
}

/// The reference program, once symlinks are resolved, still lies in the task file's
/// folder (its path was checked for `..` and roots by `TaskFile::validate`). A file
/// that is not there is left to the reader of the program to report.
fn check_inside_the_task_folder(task: &Path, program: &str) -> Result<(), LoadError> {
    let folder = task.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let (Ok(folder), Ok(real)) = (folder.canonicalize(), folder.join(program).canonicalize()) else {
        return Ok(());
    };
    if real.starts_with(&folder) {
        return Ok(());
    }
    Err(LoadError::Invalid {
        path: task.to_path_buf(),
        field: "reference_program".into(),
        problem: format!("must name a file in the task file's folder; {program:?} leads out of it through a symlink"),
    })
}

/// `name` resolved against the folder of `file`.
fn relative_to(file: &Path, name: &str) -> PathBuf {
    file.parent().unwrap_or(Path::new(".")).join(name)
}
