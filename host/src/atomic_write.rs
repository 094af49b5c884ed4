//! Writing files so that a reader never sees half of one, and so that nobody can
//! redirect the write: a temporary file with a random name in the target's folder,
//! created exclusively (`O_EXCL`, which also refuses to follow a symlink planted at its
//! name), then renamed over the target (a symlink there is replaced, not followed).

use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` atomically, creating the parent folder if needed.
pub fn write(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent)?;
    // Removed again by its drop if anything below fails.
    let mut temporary = tempfile::Builder::new().prefix(".mortar-").suffix(".tmp").tempfile_in(parent)?;
    temporary.write_all(bytes)?;
    temporary.as_file().sync_all()?;
    temporary.persist(path).map_err(|error| error.error)?;
    Ok(())
}

/// Copies the regular file `from` to `to` as [`write`] writes: `from` is opened without
/// following a symlink and must be a regular file (a symlink planted among files to be
/// copied cannot bring in what it points to); a symlink at `to` is replaced.
pub fn copy(from: &Path, to: &Path) -> std::io::Result<()> {
    write(to, &crate::load::own_file_bytes(from, crate::load::MAX_OWN_FILE_BYTES)?)
}

#[cfg(test)]
mod tests {
    use super::{copy, write};

    #[test]
    fn a_symlink_at_the_target_is_replaced_and_its_target_left_alone() {
        let folder = tempfile::tempdir().expect("folder");
        let victim = folder.path().join("victim.txt");
        std::fs::write(&victim, "keep").expect("victim");
        let target = folder.path().join("report.json");
        std::os::unix::fs::symlink(&victim, &target).expect("symlink");
        write(&target, b"{}").expect("write");
        assert_eq!(std::fs::read_to_string(&victim).expect("victim"), "keep");
        assert_eq!(std::fs::read_to_string(&target).expect("target"), "{}");
        assert!(!std::fs::symlink_metadata(&target).expect("target").file_type().is_symlink());
    }

    #[test]
    fn no_temporary_file_is_left_behind() {
        let folder = tempfile::tempdir().expect("folder");
        let target = folder.path().join("out").join("report.json");
        write(&target, b"one").expect("first");
        write(&target, b"two").expect("second");
        let names: Vec<_> = std::fs::read_dir(target.parent().expect("parent"))
            .expect("list")
            .map(|entry| entry.expect("entry").file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("report.json")]);
        assert_eq!(std::fs::read(&target).expect("read"), b"two");
    }

    #[test]
    fn a_copy_refuses_a_symlink_or_a_fifo_and_replaces_a_symlink_at_its_target() {
        let folder = tempfile::tempdir().expect("folder");
        let secret = folder.path().join("secret.env");
        std::fs::write(&secret, "KEY=hunter2").expect("secret");
        let link = folder.path().join("reply.md");
        std::os::unix::fs::symlink(&secret, &link).expect("symlink");
        let copied = folder.path().join("copied.md");
        assert!(copy(&link, &copied).is_err(), "a symlink is not copied");
        assert!(!copied.exists());
        let fifo = folder.path().join("fifo");
        assert!(std::process::Command::new("mkfifo").arg(&fifo).status().expect("mkfifo").success());
        assert!(copy(&fifo, &copied).is_err(), "a FIFO is not copied, and opening it does not wait");
        let real = folder.path().join("program.py");
        std::fs::write(&real, "print(1)").expect("program");
        let planted = folder.path().join("final.py");
        std::os::unix::fs::symlink(&secret, &planted).expect("symlink");
        copy(&real, &planted).expect("copied");
        assert_eq!(
            std::fs::read_to_string(&secret).expect("secret"),
            "KEY=hunter2",
            "the planted link's target is untouched"
        );
        assert_eq!(std::fs::read_to_string(&planted).expect("final"), "print(1)");
    }
}
