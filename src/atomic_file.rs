//! Output files are written whole or not at all: through a temporary file in the same folder,
//! renamed over the final name only once the write succeeded, so a failed or interrupted write
//! (full disk, killed process, bad parameters found halfway) never leaves a partial file under
//! the name a user or a later run would trust.

use std::path::{Path, PathBuf};

/// A file that could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}: {reason}", path.display())]
pub struct WriteError {
    /// The file asked for.
    pub path: PathBuf,
    /// Why.
    pub reason: String,
}

/// The temporary `path` is written through: hidden, beside it, unique to this process, and
/// with the same extension (encoders such as `image` pick the format from it).
#[must_use]
pub fn temporary_for(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
    let ext = path
        .extension()
        .map_or_else(String::new, |e| format!(".{}", e.to_string_lossy()));
    path.with_file_name(format!(".{name}.{}.partial{ext}", std::process::id()))
}

/// Calls `write` with a temporary path, then renames it to `path`; on failure the temporary is
/// removed and `path` is left as it was.
pub fn write_atomically<E: std::fmt::Display>(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), WriteError> {
    let fail = |reason: String| WriteError {
        path: path.to_path_buf(),
        reason,
    };
    let tmp = temporary_for(path);
    if let Err(e) = write(&tmp) {
        let _ = std::fs::remove_file(&tmp);
        return Err(fail(e.to_string()));
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        fail(e.to_string())
    })
}

/// [`write_atomically`] for bytes already in memory.
pub fn write_bytes(path: &Path, bytes: impl AsRef<[u8]>) -> Result<(), WriteError> {
    write_atomically(path, |tmp| std::fs::write(tmp, bytes.as_ref()))
}
