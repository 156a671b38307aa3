//! Where the command line reads and writes: files and folders, a file written a
//! piece at a time, and stdout; every error names the path it is about.

use std::io::Write;
use std::path::{Path, PathBuf};

/// `why`, said of `path`.
pub fn about(path: &Path, why: impl std::fmt::Display) -> String {
    format!("{}: {why}", path.display())
}

pub fn create(dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))
}

pub fn read(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

pub fn read_bytes(path: &Path) -> Result<Vec<u8>, String> {
    std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

pub fn write(path: &Path, contents: &str) -> Result<(), String> {
    std::fs::write(path, contents).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Writes `text` to stdout. A reader that has gone (`els scenario | head -1`)
/// wants no more of it: the command goes on without printing and ends as it
/// would have.
pub fn say(text: &str) -> Result<(), String> {
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(format!("cannot write to stdout: {e}")),
        _ => Ok(()),
    }
}

/// A file written a piece at a time (a batch of grid lines, a run's band
/// signals), each piece flushed.
pub struct Appender(std::io::BufWriter<std::fs::File>, PathBuf);

impl Appender {
    pub fn create(path: PathBuf, header: &[u8]) -> Result<Self, String> {
        let file =
            std::fs::File::create(&path).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        let mut w = Appender(std::io::BufWriter::new(file), path);
        w.put(header)?;
        Ok(w)
    }

    pub fn put(&mut self, bytes: &[u8]) -> Result<(), String> {
        self.0
            .write_all(bytes)
            .and_then(|()| self.0.flush())
            .map_err(|e| format!("cannot write {}: {e}", self.1.display()))
    }
}
