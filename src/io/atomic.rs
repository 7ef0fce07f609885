use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::error::SlipError;

/// An output file written under a temporary name beside its destination and renamed into
/// place by [`AtomicFile::commit`]: readers never see a half-written file, and an interrupted
/// or failed run leaves no file at the destination.
///
/// A destination that is a symbolic link keeps the link: the file it points to is replaced.
/// A destination that exists and is not a regular file (a device such as `/dev/null`, a named
/// pipe) is written in place, since there is no file to replace and a rename would remove it.
///
/// Dropping it without committing removes the temporary file.
pub struct AtomicFile {
    destination: PathBuf,
    /// The temporary file and the path it is renamed to; `None` when writing in place.
    replace: Option<(PathBuf, PathBuf)>,
    writer: Option<BufWriter<File>>,
}

/// What a file error keeps as its source: the operating system's error itself, or another
/// error (a serialiser's) or a description, turned into one of kind `Other`.
pub(crate) trait IoSource {
    fn into_io(self) -> std::io::Error;
}

impl IoSource for std::io::Error {
    fn into_io(self) -> std::io::Error {
        self
    }
}

impl IoSource for &str {
    fn into_io(self) -> std::io::Error {
        std::io::Error::other(self.to_string())
    }
}

impl IoSource for serde_json::Error {
    fn into_io(self) -> std::io::Error {
        self.into()
    }
}

impl IoSource for csv::Error {
    fn into_io(self) -> std::io::Error {
        self.into()
    }
}

impl<W> IoSource for csv::IntoInnerError<W> {
    fn into_io(self) -> std::io::Error {
        self.into_error()
    }
}

pub(crate) fn io_error(path: &Path, err: impl IoSource) -> SlipError {
    SlipError::io(path.display(), err.into_io())
}

impl AtomicFile {
    /// Opens a temporary file for `destination` in the same directory.
    pub fn create(destination: impl AsRef<Path>) -> Result<Self, SlipError> {
        Self::open(destination.as_ref(), None)
    }

    /// Opens a temporary file for `destination` in `directory`, which must be on the same file
    /// system: a directory that a killed run's leftovers are cleared from (a chunk directory),
    /// so that they do not stay beside the outputs.
    pub fn create_in(destination: impl AsRef<Path>, directory: &Path) -> Result<Self, SlipError> {
        Self::open(destination.as_ref(), Some(directory))
    }

    /// The temporary file in `directory`, or beside the file the destination names.
    fn open(destination: &Path, directory: Option<&Path>) -> Result<Self, SlipError> {
        let (file, replace) = if Self::writes_in_place(destination) {
            let file = OpenOptions::new()
                .write(true)
                .open(destination)
                .map_err(|e| io_error(destination, e))?;
            (file, None)
        } else {
            let path = follow_links(destination)?;
            let name = path
                .file_name()
                .ok_or_else(|| io_error(destination, "not a file name"))?
                .to_string_lossy();
            // Through a link the file may be on another file system than `directory`: the
            // temporary file goes beside it, so that the rename stays on one.
            let beside = path.parent().unwrap_or(Path::new(""));
            let directory = directory.filter(|_| path == destination).unwrap_or(beside);
            let temporary = directory.join(format!(".{name}.partial-{}", std::process::id()));
            let file = File::create(&temporary).map_err(|e| io_error(&temporary, e))?;
            (file, Some((temporary, path)))
        };
        Ok(AtomicFile {
            destination: destination.to_path_buf(),
            replace,
            writer: Some(BufWriter::new(file)),
        })
    }

    /// Whether `destination` exists and is not a regular file (a device such as `/dev/null`, a
    /// named pipe), which is written in place instead of replaced.
    pub fn writes_in_place(destination: &Path) -> bool {
        std::fs::metadata(destination).is_ok_and(|m| !m.is_file())
    }

    /// The final path.
    pub fn destination(&self) -> &Path {
        &self.destination
    }

    /// Flushes, syncs and renames the file into place.
    pub fn commit(self) -> Result<(), SlipError> {
        self.finish(true)
    }

    /// Flushes and renames the file into place without waiting for the disk: a killed process
    /// still leaves the whole file or none, but a crash of the machine may leave it
    /// incomplete. For files that are checked when read back, such as resumable chunks, where a
    /// sync per file would cost more than the work it saves.
    pub fn commit_without_sync(self) -> Result<(), SlipError> {
        self.finish(false)
    }

    fn finish(mut self, sync: bool) -> Result<(), SlipError> {
        let writer = self.writer.take().expect("present until commit");
        let written = self.replace.as_ref().map_or(&self.destination, |(t, _)| t);
        let file = writer
            .into_inner()
            .map_err(|e| io_error(written, e.into_error()))?;
        let Some((temporary, path)) = &self.replace else {
            return Ok(());
        };
        if sync {
            file.sync_all().map_err(|e| io_error(temporary, e))?;
        }
        std::fs::rename(temporary, path).map_err(|e| io_error(&self.destination, e))
    }
}

/// `path` with the symbolic links it ends in followed, so that the rename replaces the file a
/// link points to and not the link.
pub(super) fn follow_links(given: &Path) -> Result<PathBuf, SlipError> {
    let mut path = given.to_path_buf();
    // Linux follows at most 40 links in one lookup.
    for _ in 0..=40 {
        match std::fs::symlink_metadata(&path) {
            Ok(m) if m.file_type().is_symlink() => {
                let target = std::fs::read_link(&path).map_err(|e| io_error(&path, e))?;
                path = path.parent().unwrap_or(Path::new("")).join(target);
            }
            _ => return Ok(path),
        }
    }
    Err(io_error(given, "too many levels of symbolic links"))
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.writer
            .as_mut()
            .expect("present until commit")
            .write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.writer.as_mut().expect("present until commit").flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if let (Some(_), Some((temporary, _))) = (self.writer.take(), &self.replace) {
            // Best effort: the temporary file is ours and incomplete.
            let _ = std::fs::remove_file(temporary);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn appears_only_on_commit() {
        let dir = tempfile::tempdir().unwrap();
        let dest = dir.path().join("out.csv");
        let mut f = AtomicFile::create(&dest).unwrap();
        f.write_all(b"a,b\n").unwrap();
        assert!(!dest.exists());
        f.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&dest).unwrap(), "a,b\n");
        let mut g = AtomicFile::create(dir.path().join("other.csv")).unwrap();
        g.write_all(b"x").unwrap();
        drop(g);
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "only out.csv remains");
    }

    #[test]
    fn a_link_is_kept_and_its_file_replaced() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("results.csv");
        std::fs::write(&file, "old").unwrap();
        let link = dir.path().join("latest.csv");
        std::os::unix::fs::symlink("results.csv", &link).unwrap();
        let mut f = AtomicFile::create(&link).unwrap();
        f.write_all(b"new").unwrap();
        f.commit().unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "new");
        // A link to a file not there yet makes the file.
        let dangling = dir.path().join("next.csv");
        std::os::unix::fs::symlink(dir.path().join("made.csv"), &dangling).unwrap();
        let mut g = AtomicFile::create(&dangling).unwrap();
        g.write_all(b"made").unwrap();
        g.commit().unwrap();
        assert_eq!(
            std::fs::read_to_string(dir.path().join("made.csv")).unwrap(),
            "made"
        );
        assert!(std::fs::symlink_metadata(&dangling)
            .unwrap()
            .file_type()
            .is_symlink());
        // Through a link, the temporary file goes beside the linked file (perhaps on another
        // file system), not into the directory asked for.
        let chunks = dir.path().join("chunks");
        std::fs::create_dir(&chunks).unwrap();
        let h = AtomicFile::create_in(&link, &chunks).unwrap();
        assert!(std::fs::read_dir(&chunks).unwrap().next().is_none());
        drop(h);
    }

    #[test]
    fn a_named_pipe_is_written_in_place() {
        use std::os::unix::fs::FileTypeExt;
        let dir = tempfile::tempdir().unwrap();
        let pipe = dir.path().join("pipe");
        let made = std::process::Command::new("mkfifo")
            .arg(&pipe)
            .status()
            .unwrap();
        assert!(made.success());
        // Opened for reading and writing, the pipe opens without waiting for a writer, and the
        // output's writes do not wait for a reader.
        let mut ends = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .open(&pipe)
            .unwrap();
        let mut f = AtomicFile::create(&pipe).unwrap();
        f.write_all(b"a,b\n").unwrap();
        f.commit().unwrap();
        let kind = std::fs::symlink_metadata(&pipe).unwrap().file_type();
        assert!(kind.is_fifo(), "the pipe is still a pipe");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "no temporary file was made");
        let mut read = [0; 4];
        std::io::Read::read_exact(&mut ends, &mut read).unwrap();
        assert_eq!(&read, b"a,b\n");
    }

    #[test]
    fn a_directory_is_refused_with_its_name() {
        let dir = tempfile::tempdir().unwrap();
        let Err(e) = AtomicFile::create(dir.path()) else {
            panic!("a directory opened as an output file");
        };
        assert!(
            e.to_string().contains(&dir.path().display().to_string()),
            "{e}"
        );
        assert!(dir.path().is_dir());
    }
}
