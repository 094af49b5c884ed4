//! Reading TOML input files with errors that name the file, the line and the field.

use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;

/// A task, robot or program file that could not be used.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error("{}: cannot read: {source}", path.display())]
    Read { path: PathBuf, source: std::io::Error },
    /// The TOML message already carries the line, column and field.
    #[error("{}: {message}", path.display())]
    Parse { path: PathBuf, message: String },
    #[error("{}: field `{field}` {problem}", path.display())]
    Invalid { path: PathBuf, field: String, problem: String },
}

/// Reads a file to a string, naming the file on failure.
pub fn text_file(path: &Path) -> Result<String, LoadError> {
    std::fs::read_to_string(path).map_err(|source| LoadError::Read { path: path.to_path_buf(), source })
}

/// Reads and deserializes a TOML file.
pub fn toml_file<T: DeserializeOwned>(path: &Path) -> Result<T, LoadError> {
    let text = text_file(path)?;
    toml::from_str(&text).map_err(|error| LoadError::Parse {
        path: path.to_path_buf(),
        message: error.to_string().trim_end().to_owned(),
    })
}
