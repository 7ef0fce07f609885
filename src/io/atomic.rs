use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::error::SlipError;

/// An output file written under a temporary name beside its destination and renamed into
/// place by [`AtomicFile::commit`]: readers never see a half-written file, and an interrupted
/// or failed run leaves no file at the destination.
///
/// Dropping it without committing removes the temporary file.
pub struct AtomicFile {
    destination: PathBuf,
    temporary: PathBuf,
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
        let destination = destination.as_ref();
        let directory = destination.parent().unwrap_or(Path::new(""));
        Self::create_in(destination, directory)
    }

    /// Opens a temporary file for `destination` in `directory`, which must be on the same file
    /// system: a directory that a killed run's leftovers are cleared from (a chunk directory),
    /// so that they do not stay beside the outputs.
    pub fn create_in(destination: impl AsRef<Path>, directory: &Path) -> Result<Self, SlipError> {
        let destination = destination.as_ref().to_path_buf();
        let name = destination
            .file_name()
            .ok_or_else(|| io_error(&destination, "not a file name"))?
            .to_string_lossy();
        let temporary = directory.join(format!(".{name}.partial-{}", std::process::id()));
        let file = File::create(&temporary).map_err(|e| io_error(&temporary, e))?;
        Ok(AtomicFile {
            destination,
            temporary,
            writer: Some(BufWriter::new(file)),
        })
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
        let file = writer
            .into_inner()
            .map_err(|e| io_error(&self.temporary, e.into_error()))?;
        if sync {
            file.sync_all().map_err(|e| io_error(&self.temporary, e))?;
        }
        std::fs::rename(&self.temporary, &self.destination)
            .map_err(|e| io_error(&self.destination, e))
    }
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
        if self.writer.take().is_some() {
            // Best effort: the temporary file is ours and incomplete.
            let _ = std::fs::remove_file(&self.temporary);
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
}
