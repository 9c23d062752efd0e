//! Output files checked before the work and written atomically after it.
//!
//! A regular file (or a new one) is written into a hidden temporary file beside its target,
//! synced, given the mode of the file it replaces, and renamed over it; a symlink is followed
//! (the file it points to is replaced, the link stays), a read-only file is refused. A device,
//! a FIFO or a socket cannot be replaced: its content is written into a temporary file in the
//! system's temporary directory and copied into it in place at the end; `-` is the standard
//! output. Every temporary file lives in a registry that [`remove_temporaries`] empties, for a
//! program's signal handler (the command line removes them on SIGINT, SIGTERM and SIGHUP).
//! Written here because no crate does this whole set (`tempfile`'s `persist` renames over a
//! symlink and drops the mode).

use crate::error::{Result, SonineError};
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The temporary files of the outputs not yet committed or dropped.
static TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
/// A counter that makes every temporary name of this process distinct.
static NEXT: AtomicUsize = AtomicUsize::new(0);

/// Remove the temporary files of every output not yet committed (from a signal handler, before
/// the process exits: a drop does not run there).
pub fn remove_temporaries() {
    let temporaries = TEMPORARIES.lock().unwrap_or_else(|e| e.into_inner());
    for temp in temporaries.iter() {
        let _ = std::fs::remove_file(temp);
    }
}

fn register(temp: &Path) {
    TEMPORARIES
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .push(temp.to_path_buf());
}

fn unregister(temp: &Path) {
    TEMPORARIES
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .retain(|t| t != temp);
}

/// Where an output goes.
#[derive(Debug)]
enum Target {
    /// A regular file or a new one: the temporary file is renamed over `path` (resolved), with
    /// `mode` (the replaced file's permissions).
    Replace {
        path: PathBuf,
        mode: Option<std::fs::Permissions>,
    },
    /// A device, FIFO or socket: written in place.
    InPlace(PathBuf),
    /// The standard output (`-`).
    Stdout,
}

/// A file written atomically: [`OutputFile::prepare`] checks the target and creates the
/// temporary file at once (so that a path that cannot be written fails before any work), the
/// writers write into it ([`OutputFile::write`], [`OutputFile::draw`]), and
/// [`OutputFile::commit`] puts it in place; dropped uncommitted, it is removed and the target
/// is untouched.
#[derive(Debug)]
pub struct OutputFile {
    /// The path as the user gave it (every error names it).
    path: PathBuf,
    target: Target,
    temp: PathBuf,
    committed: bool,
}

fn io_error(path: &Path) -> impl Fn(std::io::Error) -> SonineError + '_ {
    move |source| SonineError::io(path.display().to_string(), source)
}

/// `path` with its directory resolved (links and `..` followed) and, where it exists, itself
/// (a symlink is followed to the file it points to).
pub(crate) fn resolve(path: &Path) -> std::io::Result<PathBuf> {
    if path.exists() {
        return std::fs::canonicalize(path);
    }
    let name = path
        .file_name()
        .ok_or_else(|| std::io::Error::other("not a file name"))?;
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    Ok(std::fs::canonicalize(parent)?.join(name))
}

#[cfg(unix)]
fn is_fifo(meta: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::FileTypeExt;
    meta.file_type().is_fifo()
}

#[cfg(not(unix))]
fn is_fifo(_: &std::fs::Metadata) -> bool {
    false
}

impl OutputFile {
    /// Check that `path` can be written and create its temporary file now.
    ///
    /// # Errors
    /// [`crate::error::OutputError::Io`] naming `path`: a directory, a read-only file, a
    /// directory that does not exist or cannot be written, a device that cannot be opened.
    pub fn prepare(path: &Path) -> Result<Self> {
        let io = io_error(path);
        let target = if path.as_os_str() == "-" {
            Target::Stdout
        } else {
            let resolved = resolve(path).map_err(&io)?;
            match std::fs::metadata(&resolved) {
                Ok(meta) if meta.is_dir() => {
                    return Err(io(std::io::Error::other("is a directory")));
                }
                Ok(meta) if meta.is_file() => {
                    if meta.permissions().readonly() {
                        return Err(io(std::io::Error::other(
                            "is read-only: it is not replaced (make it writable, or write elsewhere)",
                        )));
                    }
                    Target::Replace {
                        path: resolved,
                        mode: Some(meta.permissions()),
                    }
                }
                Ok(meta) => {
                    // a FIFO is opened at the end only: opening it now would wait for a reader
                    if !is_fifo(&meta) {
                        OpenOptions::new()
                            .write(true)
                            .open(&resolved)
                            .map_err(&io)?;
                    }
                    Target::InPlace(resolved)
                }
                Err(_) => Target::Replace {
                    path: resolved,
                    mode: None,
                },
            }
        };
        let name = path
            .file_name()
            .map_or_else(|| "stdout".into(), |n| n.to_string_lossy().into_owned());
        let dir = match &target {
            Target::Replace { path, .. } => path
                .parent()
                .map_or_else(|| PathBuf::from("."), Path::to_path_buf),
            _ => std::env::temp_dir(),
        };
        let temp = dir.join(format!(
            ".{name}.sonine-{}-{}.tmp",
            std::process::id(),
            NEXT.fetch_add(1, Ordering::Relaxed)
        ));
        File::create(&temp).map_err(&io)?;
        register(&temp);
        Ok(OutputFile {
            path: path.to_path_buf(),
            target,
            temp,
            committed: false,
        })
    }

    /// The path as given.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Write the content with `write` (into the temporary file); an I/O error names the path
    /// as given.
    ///
    /// # Errors
    /// `write`'s, with the output's path.
    pub fn write(&self, write: impl FnOnce(&mut File) -> Result<()>) -> Result<()> {
        let mut file = File::create(&self.temp).map_err(io_error(&self.path))?;
        write(&mut file)
            .and_then(|()| file.flush().map_err(io_error(&self.path)))
            .map_err(|e| e.at_path(&self.path.display().to_string()))
    }

    /// Draw the content with `draw`, given the temporary file's path (for writers that open
    /// the file themselves, like plots); an I/O error names the path as given.
    ///
    /// # Errors
    /// `draw`'s, with the output's path.
    pub fn draw(&self, draw: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
        draw(&self.temp).map_err(|e| e.at_path(&self.path.display().to_string()))
    }

    /// Put the content in place: sync the temporary file and rename it over the target (with
    /// the replaced file's mode), or copy it into a device, FIFO or the standard output.
    ///
    /// # Errors
    /// An I/O error naming the path as given.
    pub fn commit(mut self) -> Result<()> {
        let io = io_error(&self.path);
        match &self.target {
            Target::Replace { path, mode } => {
                let file = File::open(&self.temp).map_err(&io)?;
                if let Some(mode) = mode {
                    file.set_permissions(mode.clone()).map_err(&io)?;
                }
                file.sync_all().map_err(&io)?;
                std::fs::rename(&self.temp, path).map_err(&io)?;
                // the rename itself is durable once the directory is synced (best effort)
                if let Some(dir) = path.parent()
                    && let Ok(dir) = File::open(dir)
                {
                    let _ = dir.sync_all();
                }
            }
            Target::InPlace(path) => {
                let mut from = File::open(&self.temp).map_err(&io)?;
                let mut to = OpenOptions::new().write(true).open(path).map_err(&io)?;
                std::io::copy(&mut from, &mut to).map_err(&io)?;
                to.flush().map_err(&io)?;
                let _ = std::fs::remove_file(&self.temp);
            }
            Target::Stdout => {
                let mut from = File::open(&self.temp).map_err(&io)?;
                let mut out = std::io::stdout().lock();
                std::io::copy(&mut from, &mut out).map_err(&io)?;
                out.flush().map_err(&io)?;
                let _ = std::fs::remove_file(&self.temp);
            }
        }
        unregister(&self.temp);
        self.committed = true;
        Ok(())
    }
}

impl Drop for OutputFile {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_file(&self.temp);
            unregister(&self.temp);
        }
    }
}

/// A set of outputs committed together: each is written when it is ready, and none replaces
/// its target before [`OutputSet::commit`], so an interrupted or failed run leaves the previous
/// set whole (the `tables/` recipe).
#[derive(Debug, Default)]
pub struct OutputSet {
    files: Vec<OutputFile>,
}

impl OutputSet {
    /// Stage `path`, written by `write`.
    ///
    /// # Errors
    /// [`OutputFile::prepare`]'s and `write`'s.
    pub fn write(
        &mut self,
        path: &Path,
        write: impl FnOnce(&mut File) -> Result<()>,
    ) -> Result<()> {
        let file = OutputFile::prepare(path)?;
        file.write(write)?;
        self.files.push(file);
        Ok(())
    }

    /// Stage `path`, drawn by `draw` (given the temporary path).
    ///
    /// # Errors
    /// [`OutputFile::prepare`]'s and `draw`'s.
    pub fn draw(&mut self, path: &Path, draw: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
        let file = OutputFile::prepare(path)?;
        file.draw(draw)?;
        self.files.push(file);
        Ok(())
    }

    /// Put every staged file in place; the paths as given, in the order staged.
    ///
    /// # Errors
    /// The first [`OutputFile::commit`] that fails (the files before it are in place, the
    /// rest are removed).
    pub fn commit(self) -> Result<Vec<PathBuf>> {
        let mut written = Vec::new();
        for file in self.files {
            written.push(file.path().to_path_buf());
            file.commit()?;
        }
        Ok(written)
    }
}

/// Refuse two outputs that name the same file (after links and `..` are resolved): `flags` are
/// `(flag, path)` in order; the later of two equal paths is named in the error.
pub fn distinct_outputs(flags: &[(&'static str, &Path)]) -> Result<()> {
    let resolved = |p: &Path| {
        resolve(p).unwrap_or_else(|_| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf()))
    };
    for (i, (flag, path)) in flags.iter().enumerate() {
        if let Some((first, _)) = flags[..i]
            .iter()
            .find(|(_, other)| resolved(other) == resolved(path))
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
///
/// # Errors
/// [`OutputFile`]'s, and `write`'s with the path.
pub fn write_file(path: &Path, write: impl FnOnce(&mut File) -> Result<()>) -> Result<()> {
    let out = OutputFile::prepare(path)?;
    out.write(write)?;
    out.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("sonine-file-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    /// A set replaces nothing until it is committed: dropped half-written (a failure, or a
    /// signal's `remove_temporaries`), the previous files stay whole and no temporary is left.
    #[test]
    fn a_set_is_committed_whole_or_not_at_all() {
        let dir = scratch("set");
        let (a, b) = (dir.join("a.csv"), dir.join("b.csv"));
        std::fs::write(&a, "old a").unwrap();
        std::fs::write(&b, "old b").unwrap();
        // a set of the given files, each written "new" with its name
        let staged = |paths: &[&PathBuf]| {
            let mut set = OutputSet::default();
            for path in paths {
                let name = path.file_stem().unwrap().to_string_lossy().into_owned();
                set.write(path, |f| {
                    f.write_all(format!("new {name}").as_bytes()).unwrap();
                    Ok(())
                })
                .unwrap();
            }
            set
        };
        let set = staged(&[&a]);
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "old a");
        drop(set);
        assert_eq!(names(&dir), ["a.csv", "b.csv"]);
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "old a");
        let set = staged(&[&a, &b]);
        remove_temporaries();
        assert_eq!(names(&dir), ["a.csv", "b.csv"], "the signal's cleanup");
        drop(set);
        let set = staged(&[&a, &b]);
        assert_eq!(set.commit().unwrap(), [a.clone(), b.clone()]);
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "new a");
        assert_eq!(std::fs::read_to_string(&b).unwrap(), "new b");
        assert_eq!(names(&dir), ["a.csv", "b.csv"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A writer's error names the file the user asked for, not the writer's label or the
    /// temporary path.
    #[test]
    fn a_write_error_names_the_output() {
        let dir = scratch("error");
        let path = dir.join("x.csv");
        let file = OutputFile::prepare(&path).unwrap();
        let err = file
            .write(|_| {
                Err(SonineError::io(
                    "<convergence>",
                    std::io::Error::other("disk full"),
                ))
            })
            .unwrap_err()
            .to_string();
        assert_eq!(err, format!("I/O error on {}: disk full", path.display()));
        let err = file
            .draw(|temp| {
                Err(SonineError::io(
                    temp.display().to_string(),
                    std::io::Error::other("no"),
                ))
            })
            .unwrap_err()
            .to_string();
        assert!(err.contains("x.csv:") && !err.contains(".tmp"), "{err}");
        drop(file);
        assert!(names(&dir).is_empty());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
