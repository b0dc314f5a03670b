//! Outputs that never look complete unless they are: each file is written
//! beside its destination under a hidden `.NAME.*.partial` name and renamed
//! over it at the end; a failure removes the partial file.

use std::io::Write;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};

/// Where `path` leads: the target of a symlink, so that the link stays a
/// link; an existing path must be a regular file (not a device, a folder or
/// a pipe), since a rename would replace it.
fn destination(path: &Path) -> Result<PathBuf> {
    let Ok(meta) = std::fs::metadata(path) else {
        return Ok(path.to_path_buf());
    };
    if !meta.is_file() {
        bail!("{} exists and is not a regular file", path.display());
    }
    std::fs::canonicalize(path).with_context(|| format!("cannot resolve {}", path.display()))
}

/// Runs `write` on a fresh partial file beside `path` (given its path, for
/// writers that open files themselves), then renames it to `path`.
pub fn commit<T>(path: &Path, write: impl FnOnce(&Path) -> Result<T>) -> Result<T> {
    let path = destination(path)?;
    let name = path
        .file_name()
        .with_context(|| format!("{} has no file name", path.display()))?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let partial = tempfile::Builder::new()
        .prefix(&format!(".{}.", name.to_string_lossy()))
        .suffix(".partial")
        // As `File::create` would: what the umask leaves of rw-rw-rw-.
        .permissions(std::fs::Permissions::from_mode(0o666))
        .tempfile_in(dir)
        .with_context(|| format!("cannot write in {}", dir.display()))?;
    // Dropping `partial` on an early return removes the file.
    let value = write(partial.path())?;
    partial
        .persist(&path)
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(value)
}

/// Writes `path` through [`commit`], synced before the rename.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<&std::fs::File>) -> Result<()>,
) -> Result<()> {
    commit(path, |partial| {
        let file = std::fs::OpenOptions::new()
            .write(true)
            .truncate(true)
            .open(partial)?;
        let mut buffered = std::io::BufWriter::new(&file);
        write(&mut buffered)?;
        buffered.flush()?;
        drop(buffered);
        file.sync_all()?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn files(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn a_failing_writer_leaves_nothing_and_keeps_the_old_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.csv");
        let failed = write_atomically(&path, |w| {
            w.write_all(b"half a file")?;
            bail!("the disk is full")
        });
        assert!(failed.unwrap_err().to_string().contains("disk is full"));
        assert!(files(dir.path()).is_empty(), "{:?}", files(dir.path()));

        std::fs::write(&path, "old").unwrap();
        assert!(write_atomically(&path, |_| bail!("no")).is_err());
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
        assert_eq!(files(dir.path()), ["out.csv"]);

        write_atomically(&path, |w| Ok(w.write_all(b"new")?)).unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new");
        assert_eq!(files(dir.path()), ["out.csv"]);
    }

    #[test]
    fn a_symlink_is_followed_and_a_device_refused() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("target.csv");
        std::fs::write(&target, "old").unwrap();
        let link = dir.path().join("link.csv");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        write_atomically(&link, |w| Ok(w.write_all(b"new")?)).unwrap();
        assert!(std::fs::symlink_metadata(&link).unwrap().is_symlink());
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");

        let err = write_atomically(Path::new("/dev/null"), |_| Ok(())).unwrap_err();
        assert!(err.to_string().contains("not a regular file"), "{err}");
        assert!(
            write_atomically(dir.path(), |_| Ok(())).is_err(),
            "a folder"
        );
    }
}
