//! Output files checked before the work and written atomically after it.

use crate::error::{Result, SonineError};
use std::path::{Path, PathBuf};

/// A file written atomically: [`OutputFile::prepare`] creates a temporary file beside `path`
/// at once (so that a path that cannot be written fails before any work), the writers write
/// into it, and [`OutputFile::commit`] renames it over `path`; dropped uncommitted, it is
/// removed and `path` is untouched.
#[derive(Debug)]
pub struct OutputFile {
    path: PathBuf,
    temp: PathBuf,
    committed: bool,
}

fn io_error(path: &Path) -> impl Fn(std::io::Error) -> SonineError + '_ {
    move |source| SonineError::io(path.display().to_string(), source)
}

impl OutputFile {
    /// Check that `path` can be written by creating its temporary file now.
    ///
    /// # Errors
    /// [`crate::error::OutputError::Io`] naming `path` if it is a directory or its directory cannot be
    /// written.
    pub fn prepare(path: &Path) -> Result<Self> {
        let io = io_error(path);
        if path.is_dir() {
            return Err(io(std::io::Error::other("is a directory")));
        }
        let name = path
            .file_name()
            .ok_or_else(|| io(std::io::Error::other("not a file name")))?;
        let temp = path.with_file_name(format!(
            ".{}.sonine-{}.tmp",
            name.to_string_lossy(),
            std::process::id()
        ));
        std::fs::File::create(&temp).map_err(&io)?;
        Ok(OutputFile {
            path: path.to_path_buf(),
            temp,
            committed: false,
        })
    }

    /// The temporary file, opened for writing (truncated).
    pub fn file(&self) -> Result<std::fs::File> {
        std::fs::File::create(&self.temp).map_err(io_error(&self.path))
    }

    /// The temporary file's path (for writers that open the file themselves, like plots).
    pub fn temp_path(&self) -> &Path {
        &self.temp
    }

    /// Rename the temporary file over the target.
    pub fn commit(mut self) -> Result<()> {
        std::fs::rename(&self.temp, &self.path).map_err(io_error(&self.path))?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for OutputFile {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

/// Refuse two outputs that name the same file: `flags` are `(flag, path)` in order; the later
/// of two equal paths is named in the error.
pub fn distinct_outputs(flags: &[(&'static str, &Path)]) -> Result<()> {
    let absolute = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    for (i, (flag, path)) in flags.iter().enumerate() {
        if let Some((first, _)) = flags[..i]
            .iter()
            .find(|(_, other)| absolute(other) == absolute(path))
        {
            return Err(SonineError::invalid(
                flag,
                format!("{} is also the file of --{first}", path.display()),
            ));
        }
    }
    Ok(())
}

/// Write `path` atomically with `write`.
pub fn write_file(path: &Path, write: impl FnOnce(std::fs::File) -> Result<()>) -> Result<()> {
    let out = OutputFile::prepare(path)?;
    write(out.file()?)?;
    out.commit()
}

/// Draw `path` atomically with `draw` (given the temporary path).
pub fn plot_file(path: &Path, draw: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let out = OutputFile::prepare(path)?;
    draw(out.temp_path())?;
    out.commit()
}
