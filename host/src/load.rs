//! Reading input files with errors that name the file, the line and the field.

use std::io::Read;
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;

/// The largest text input (task, robot, tool, URDF, Python or Rust program), bytes:
/// hundreds of times the largest of them, and read no further, so that `/dev/zero` or
/// a huge file is refused at once instead of filling the memory.
pub const MAX_TEXT_BYTES: u64 = 4 << 20;

/// The largest binary input (a component program or skill), bytes.
pub const MAX_COMPONENT_BYTES: u64 = 64 << 20;

/// A task, robot or program file that could not be used.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error("{}: cannot read: {source}", path.display())]
    Read { path: PathBuf, source: std::io::Error },
    #[error("{}: larger than the {} MiB an input file may have", path.display(), limit >> 20)]
    TooLarge { path: PathBuf, limit: u64 },
    /// The TOML message already carries the line, column and field; it quotes the
    /// line, which is shown escaped (see terminal.rs).
    #[error("{}: {}", path.display(), crate::terminal::escaped(message))]
    Parse { path: PathBuf, message: String },
    #[error("{}: field `{field}` {problem}", path.display())]
    Invalid { path: PathBuf, field: String, problem: String },
}

/// The most bytes mortar reads back of a file it wrote itself (a report, a transcript,
/// a cached component): far above any it writes, and a bound on a planted endless one.
pub const MAX_OWN_FILE_BYTES: u64 = 512 << 20;

/// Reads at most `limit` bytes of a file, naming the file on failure. Only `limit + 1`
/// bytes are ever read, whatever the file is (a device, a pipe, a growing file), and
/// the open does not wait (a FIFO with no writer reads as empty).
pub fn bytes_file(path: &Path, limit: u64) -> Result<Vec<u8>, LoadError> {
    use std::os::unix::fs::OpenOptionsExt;
    let read_error = |source| LoadError::Read { path: path.to_path_buf(), source };
    let nonblocking = rustix::fs::OFlags::NONBLOCK.bits() as i32;
    let file = std::fs::OpenOptions::new().read(true).custom_flags(nonblocking).open(path).map_err(read_error)?;
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes).map_err(read_error)?;
    if bytes.len() as u64 > limit {
        return Err(LoadError::TooLarge { path: path.to_path_buf(), limit });
    }
    Ok(bytes)
}

/// Reads a UTF-8 text file of at most [`MAX_TEXT_BYTES`], naming the file on failure.
pub fn text_file(path: &Path) -> Result<String, LoadError> {
    let bytes = bytes_file(path, MAX_TEXT_BYTES)?;
    String::from_utf8(bytes).map_err(|error| LoadError::Read {
        path: path.to_path_buf(),
        source: std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("stream did not contain valid UTF-8 ({})", error.utf8_error()),
        ),
    })
}

/// Reads and deserializes a TOML file.
pub fn toml_file<T: DeserializeOwned>(path: &Path) -> Result<T, LoadError> {
    let text = text_file(path)?;
    toml::from_str(&text).map_err(|error| LoadError::Parse {
        path: path.to_path_buf(),
        message: error.to_string().trim_end().to_owned(),
    })
}

/// Open flags for a file that someone else may have planted: `O_NOFOLLOW` (a symlink
/// is refused, ELOOP, not followed) and `O_NONBLOCK` (a FIFO cannot make the open wait).
pub fn no_follow_no_wait() -> i32 {
    (rustix::fs::OFlags::NOFOLLOW | rustix::fs::OFlags::NONBLOCK).bits() as i32
}

/// A file mortar wrote itself, read back: opened without following a symlink and
/// without waiting, it must be a regular file, and at most `limit` bytes of it are read.
/// What someone else planted in its place (a link, a FIFO, a device) is an error.
pub fn own_file_bytes(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    use std::os::unix::fs::OpenOptionsExt;
    let file = std::fs::OpenOptions::new().read(true).custom_flags(no_follow_no_wait()).open(path)?;
    if !file.metadata()?.is_file() {
        return Err(std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a regular file"));
    }
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(std::io::Error::new(std::io::ErrorKind::InvalidData, format!("larger than {limit} bytes")));
    }
    Ok(bytes)
}

/// [`own_file_bytes`] as UTF-8 text, at most [`MAX_OWN_FILE_BYTES`].
pub fn own_text_file(path: &Path) -> std::io::Result<String> {
    String::from_utf8(own_file_bytes(path, MAX_OWN_FILE_BYTES)?)
        .map_err(|error| std::io::Error::new(std::io::ErrorKind::InvalidData, error.utf8_error()))
}

/// Reads and deserializes a TOML file that another input file names (a task's robot
/// file, a robot's tool file). Its errors give the line, the column and what is wrong,
/// but never quote the file's lines: the path is the naming file's to choose, and may
/// lead to any file of the machine.
pub fn referenced_toml_file<T: DeserializeOwned>(path: &Path) -> Result<T, LoadError> {
    let text = text_file(path)?;
    toml::from_str(&text).map_err(|error| {
        let place = error.span().map_or_else(String::new, |span| {
            let before = &text.as_bytes()[..span.start.min(text.len())];
            let line = before.iter().filter(|&&byte| byte == b'\n').count() + 1;
            let column = before.iter().rev().take_while(|&&byte| byte != b'\n').count() + 1;
            format!(" at line {line}, column {column}")
        });
        LoadError::Parse { path: path.to_path_buf(), message: format!("TOML parse error{place}: {}", error.message()) }
    })
}

/// Checks that a file named in field `field` has the extension `extension` (`toml`,
/// `urdf`): a robot, tool or URDF path cannot name any other file of the machine.
pub fn check_extension(field: &str, name: &str, extension: &str) -> Result<(), (String, String)> {
    if Path::new(name).extension().is_some_and(|e| e == extension) {
        Ok(())
    } else {
        Err((field.to_owned(), format!("must name a .{extension} file, got {name:?}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_endless_file_is_refused_after_its_limit() {
        let error = bytes_file(Path::new("/dev/zero"), 1 << 20).expect_err("endless");
        assert_eq!(error.to_string(), "/dev/zero: larger than the 1 MiB an input file may have");
        let error = text_file(Path::new("/dev/urandom")).expect_err("endless");
        assert!(matches!(error, LoadError::TooLarge { limit: MAX_TEXT_BYTES, .. }), "{error}");
    }

    #[test]
    fn a_file_within_its_limit_is_read_whole() {
        let dir = std::env::temp_dir().join(format!("mortar-load-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a scratch folder");
        let path = dir.join("four.txt");
        std::fs::write(&path, "four").expect("written");
        assert_eq!(bytes_file(&path, 4).expect("at the limit"), b"four");
        assert!(matches!(bytes_file(&path, 3), Err(LoadError::TooLarge { .. })));
        std::fs::write(&path, b"\xff").expect("written");
        let error = text_file(&path).expect_err("not UTF-8").to_string();
        assert!(error.contains("did not contain valid UTF-8 (invalid utf-8 sequence"), "{error}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_parse_error_quotes_its_line_escaped() {
        let error = LoadError::Parse { path: "task.toml".into(), message: "2 | \u{1b}[31mrobot = 3".into() };
        assert_eq!(error.to_string(), "task.toml: 2 | \\u{1b}[31mrobot = 3");
    }

    #[test]
    fn a_referenced_file_s_error_names_its_place_but_quotes_none_of_it() {
        let dir = std::env::temp_dir().join(format!("mortar-load-ref-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a scratch folder");
        let path = dir.join("secret.toml");
        std::fs::write(&path, "[robot]\nname = \"x\"\nOPENAI_API_KEY=sk-hunter2-secret\n").expect("written");
        let error = referenced_toml_file::<toml::Value>(&path).expect_err("not TOML").to_string();
        assert!(error.contains("TOML parse error at line 3, column"), "{error}");
        assert!(!error.contains("hunter2"), "{error}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_robot_tool_or_urdf_path_must_have_its_extension() {
        assert!(check_extension("robot", "../robots/x.toml", "toml").is_ok());
        let (field, problem) = check_extension("robot", "/etc/passwd", "toml").expect_err("refused");
        assert_eq!((field.as_str(), problem.as_str()), ("robot", "must name a .toml file, got \"/etc/passwd\""));
        assert!(check_extension("urdf", "/tmp/secret.env", "urdf").is_err());
    }

    #[test]
    fn a_fifo_reads_as_empty_at_once_and_a_planted_file_is_not_taken_for_one_of_ours() {
        let dir = std::env::temp_dir().join(format!("mortar-load-fifo-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a scratch folder");
        let fifo = dir.join("skill.wasm");
        assert!(std::process::Command::new("mkfifo").arg(&fifo).status().expect("mkfifo").success());
        assert_eq!(bytes_file(&fifo, 1 << 20).expect("no writer: empty"), b"");
        assert!(own_file_bytes(&fifo, 1 << 20).is_err(), "a FIFO is not a file mortar wrote");
        let link = dir.join("entry.cwasm");
        std::os::unix::fs::symlink("/dev/zero", &link).expect("symlink");
        assert!(own_file_bytes(&link, 1 << 20).is_err(), "a symlink is not followed");
        let real = dir.join("report.json");
        std::fs::write(&real, "{}").expect("written");
        assert_eq!(own_text_file(&real).expect("read"), "{}");
        assert!(own_file_bytes(&real, 1).is_err(), "past its limit");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
