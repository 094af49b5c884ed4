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

#[cfg(test)]
mod tests {
    use super::write;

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
}
