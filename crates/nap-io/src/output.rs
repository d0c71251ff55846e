//! Opening inputs and outputs the way every tool does: `-` is stdin or
//! stdout, and an output file appears only when the run succeeded (it is
//! written to a temporary file `.nap-XXXXXX.tmp` in the target's directory
//! and renamed into place by [`Output::commit`]; dropping an uncommitted
//! output removes it, and so do SIGINT, SIGTERM and SIGHUP, see
//! [`temporaries`]).
//!
//! [`create_output`] is how a tool (or a writer of many files, such as a
//! calibration campaign) opens one: its errors name the output as the user
//! gave it, in one form, `cannot create NAME` and `cannot write NAME`,
//! `NAME` being the path or `<stdout>`; so do the write errors of a
//! [`NamedOutput`] (a full disk, `/dev/full`), whatever writer sits on it.
//!
//! What happens to an existing output (README "Output files"):
//! - a symbolic link is written through: the temporary file goes beside the
//!   link's final target and is renamed over that target (a dangling link's
//!   target is created), so the link stays a link;
//! - the replaced file's permission bits are kept (owner and group are the
//!   writer's, as for any new file);
//! - the rename gives the name a new file: other hard links to the old file
//!   keep the old contents (nothing is lost, nothing is half-written);
//! - a device or FIFO (`/dev/null`) is written directly, never replaced.
//!
//! [`RunFiles`] refuses, before anything is read, an output that is the
//! same file as an input or as another output (device and inode, so links
//! count).

use std::fs::File;
use std::io::{self, BufRead, BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use thiserror::Error;

mod same;
pub mod temporaries;

pub use same::{dev_ino, RunFiles, SameFileError};

/// Size of the read and write buffers.
const BUF: usize = 1 << 16;

/// The display name of an input or output: its path, or `<stdin>` /
/// `<stdout>` for `-`.
pub fn display_name(path: &str, stdin: bool) -> String {
    if path == "-" {
        if stdin { "<stdin>" } else { "<stdout>" }.to_string()
    } else {
        path.to_string()
    }
}

/// Opens `path` for reading (`-` is stdin). A directory is refused with a
/// clear message rather than a read error later. The reader is `Send`, so
/// that the channel readers, which may parse on another thread, take it.
pub fn open_input(path: &str) -> io::Result<Box<dyn BufRead + Send>> {
    if path == "-" {
        return Ok(Box::new(BufReader::with_capacity(BUF, io::stdin())));
    }
    let p = Path::new(path);
    if p.is_dir() {
        return Err(is_a_directory());
    }
    Ok(Box::new(BufReader::with_capacity(BUF, File::open(p)?)))
}

/// Reads a whole input (`-` is stdin) into memory.
pub fn read_input(path: &str) -> io::Result<Vec<u8>> {
    let mut r = open_input(path)?;
    let mut v = Vec::new();
    r.read_to_end(&mut v)?;
    Ok(v)
}

/// A tool's output: stdout, or a file that appears only on success.
pub struct Output {
    inner: Inner,
}

enum Inner {
    Stdout(BufWriter<io::Stdout>),
    File {
        tmp: BufWriter<tempfile::NamedTempFile>,
        /// The file the temporary one replaces: the path given, or the
        /// final target of the symbolic link it names.
        target: PathBuf,
        /// The temporary file's entry in the registry the signal handlers
        /// clean up; released after the file is renamed or removed (it is
        /// declared after `tmp`, so it is dropped after it).
        registered: temporaries::Registered,
    },
    /// An existing target that is not a regular file (`/dev/null`, a FIFO):
    /// renaming over it would replace the device, so it is written directly.
    Special(BufWriter<File>),
}

/// Most symbolic links followed to an output's final target (Linux's own
/// limit, after which `open` fails with ELOOP).
const MAX_LINKS: usize = 40;

/// The file `path` names once symbolic links are followed: the path itself
/// when it is not a link, the last link's target otherwise (which may not
/// exist yet: a dangling link's target is where the output goes). Each
/// relative link is read from its own link's directory, as the system does.
pub fn final_target(path: &Path) -> io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = std::fs::read_link(&p)?;
                p = match p.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            _ => return Ok(p),
        }
    }
    Err(io::Error::new(
        io::ErrorKind::InvalidInput,
        "too many levels of symbolic links",
    ))
}

/// The operating system's own error inside one that tempfile wrapped with
/// its temporary path: the user never gave that name, and the caller names
/// the one they did. tempfile's wrapper shows `REASON at path "TMP"` and
/// hides the error code, so the reason is cut from its text (the kind is
/// kept, so a full disk is still one).
fn os_error(e: io::Error) -> io::Error {
    if e.raw_os_error().is_some() {
        return e;
    }
    let text = e.to_string();
    match text.find(" at path ") {
        Some(i) => io::Error::new(e.kind(), text[..i].to_string()),
        None => e,
    }
}

fn is_a_directory() -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, "is a directory, not a file")
}

impl Output {
    /// Stdout for `None` or `-`, else a temporary file beside `path`'s
    /// final target (see the module's notes on links and permissions).
    pub fn create(path: Option<&str>) -> io::Result<Output> {
        let Some(p) = path.filter(|p| *p != "-") else {
            if temporaries::stdout_was_closed() {
                return Err(temporaries::closed_stdout());
            }
            return Ok(Output {
                inner: Inner::Stdout(BufWriter::with_capacity(BUF, io::stdout())),
            });
        };
        let target = final_target(Path::new(p))?;
        let existing = match std::fs::metadata(&target) {
            Ok(meta) if meta.is_dir() => return Err(is_a_directory()),
            Ok(meta) if !meta.is_file() => {
                let f = std::fs::OpenOptions::new().write(true).open(&target)?;
                return Ok(Output {
                    inner: Inner::Special(BufWriter::with_capacity(BUF, f)),
                });
            }
            Ok(meta) => Some(meta.permissions()),
            Err(e) if e.kind() == io::ErrorKind::NotFound => None,
            Err(e) => return Err(e),
        };
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let mut builder = tempfile::Builder::new();
        builder
            .prefix(temporaries::PREFIX)
            .suffix(temporaries::SUFFIX);
        // The name goes in the signal handlers' table *before* the file is
        // made, so that no instant exists in which a signal could leave a
        // file the table does not know (tempfile_in then register had one:
        // a SIGTERM there left an empty `.nap-XXXXXX.tmp`). A name taken
        // by another file is released and tempfile tries the next one.
        let mut registered = None;
        let tmp = builder
            .make_in(&dir, |path| {
                let mut slot = temporaries::register(path);
                let mut options = std::fs::OpenOptions::new();
                options.write(true).create_new(true);
                // Ordinary file permissions (0666 less the umask), not a
                // temporary file's private 0600.
                #[cfg(unix)]
                {
                    use std::os::unix::fs::OpenOptionsExt;
                    options.mode(0o666);
                }
                match options.open(path) {
                    Ok(file) => {
                        registered = Some(slot);
                        Ok(file)
                    }
                    Err(e) => {
                        slot.release();
                        Err(e)
                    }
                }
            })
            // tempfile's error names its own temporary path; the user
            // should see the operating system's reason only (the caller
            // names the path the user gave).
            .map_err(os_error)?;
        let registered = registered.unwrap_or_else(|| temporaries::register(tmp.path()));
        if let Some(mode) = existing {
            // The replaced file's mode, exactly (the umask does not apply
            // to a chmod).
            tmp.as_file().set_permissions(mode)?;
        }
        Ok(Output {
            inner: Inner::File {
                tmp: BufWriter::with_capacity(BUF, tmp),
                target,
                registered,
            },
        })
    }

    /// Flushes and, for a file, renames the temporary file into place.
    pub fn commit(self) -> io::Result<()> {
        match self.inner {
            Inner::Stdout(mut w) => w.flush(),
            Inner::Special(mut w) => w.flush(),
            Inner::File {
                tmp,
                target,
                mut registered,
            } => {
                let tmp = tmp.into_inner().map_err(|e| e.into_error())?;
                // No fsync: the promise is that a failed run leaves no file, not
                // durability across a power cut, and fsync of a large trace costs
                // more than computing it.
                tmp.persist(&target).map_err(|e| os_error(e.error))?;
                registered.release();
                Ok(())
            }
        }
    }
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match &mut self.inner {
            Inner::Stdout(w) => w.write(buf),
            Inner::Special(w) => w.write(buf),
            Inner::File { tmp, .. } => tmp.write(buf),
        }
    }
    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        match &mut self.inner {
            Inner::Stdout(w) => w.write_all(buf),
            Inner::Special(w) => w.write_all(buf),
            Inner::File { tmp, .. } => tmp.write_all(buf),
        }
    }
    fn flush(&mut self) -> io::Result<()> {
        match &mut self.inner {
            Inner::Stdout(w) => w.flush(),
            Inner::Special(w) => w.flush(),
            Inner::File { tmp, .. } => tmp.flush(),
        }
    }
}

/// An output that cannot be created or written, named as the user gave it.
/// The operating system's reason is the error's `source` (an error chain
/// prints it after the name, and a closed pipe can be told from a failure).
#[derive(Debug, Error)]
pub enum OutputError {
    /// The output cannot be created (a missing directory, a directory).
    #[error("cannot create {name}")]
    Create {
        /// The path, or `<stdout>`.
        name: String,
        /// What the operating system said.
        #[source]
        error: io::Error,
    },
    /// The output cannot be written or moved into place.
    #[error("cannot write {name}")]
    Write {
        /// The path, or `<stdout>`.
        name: String,
        /// What the operating system said.
        #[source]
        error: io::Error,
    },
}

/// An [`Output`] with the name its messages give it.
pub struct NamedOutput {
    out: Output,
    name: String,
}

/// Opens the output at `path` (`None` or `-`: stdout; a file appears only on
/// [`NamedOutput::commit`]).
pub fn create_output(path: Option<&str>) -> Result<NamedOutput, OutputError> {
    let name = display_name(path.unwrap_or("-"), false);
    match Output::create(path) {
        Ok(out) => Ok(NamedOutput { out, name }),
        // A closed stdout cannot be written: say so in those words.
        Err(error) if temporaries::is_closed_stdout(&error) => {
            Err(OutputError::Write { name, error })
        }
        Err(error) => Err(OutputError::Create { name, error }),
    }
}

/// `error` as a write error of output `name`, unless it is one already
/// (a writer's error that a [`NamedOutput`] named on its way out).
fn write_error(name: &str, error: io::Error) -> OutputError {
    match error.downcast::<OutputError>() {
        Ok(named) => named,
        Err(error) => OutputError::Write {
            name: name.to_string(),
            error,
        },
    }
}

/// An I/O error that carries [`OutputError::Write`] for `name`: its kind
/// is the original's (a broken pipe stays one), its message names the
/// output, its source is what the system said.
fn named_io(name: &str, error: io::Error) -> io::Error {
    if error.get_ref().is_some_and(|e| e.is::<OutputError>()) {
        return error;
    }
    let kind = error.kind();
    io::Error::new(kind, write_error(name, error))
}

impl NamedOutput {
    /// The output's name in messages: the path, or `<stdout>`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Flushes and, for a file, moves it into place.
    pub fn commit(self) -> Result<(), OutputError> {
        let NamedOutput { out, name } = self;
        out.commit().map_err(|error| write_error(&name, error))
    }

    /// Runs `write` on the output, then commits it; a failure of either is
    /// [`OutputError::Write`].
    pub fn write_and_commit(
        mut self,
        write: impl FnOnce(&mut Output) -> io::Result<()>,
    ) -> Result<(), OutputError> {
        match write(&mut self.out) {
            Ok(()) => self.commit(),
            Err(error) => Err(write_error(&self.name, error)),
        }
    }

    /// A write error of this output, named (for writers that fail midway).
    pub fn error(&self, error: io::Error) -> OutputError {
        write_error(&self.name, error)
    }
}

/// Its errors name the output (`cannot write NAME: why`), so that a writer
/// on top of it (a trace writer, the pipeline's writer thread) passes on a
/// message that says which output failed.
impl Write for NamedOutput {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.out.write(buf).map_err(|e| named_io(&self.name, e))
    }
    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.out.write_all(buf).map_err(|e| named_io(&self.name, e))
    }
    fn flush(&mut self) -> io::Result<()> {
        self.out.flush().map_err(|e| named_io(&self.name, e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_name_the_output_as_the_user_gave_it() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("no/such/dir/out.txt");
        let missing = missing.to_str().unwrap();
        let e = create_output(Some(missing)).err().unwrap();
        assert_eq!(e.to_string(), format!("cannot create {missing}"));
        assert!(std::error::Error::source(&e).is_some());
        let out = create_output(None).unwrap();
        assert_eq!(out.name(), "<stdout>");
        assert_eq!(create_output(Some("-")).unwrap().name(), "<stdout>");
        let path = dir.path().join("x.txt");
        let out = create_output(Some(path.to_str().unwrap())).unwrap();
        let e = out
            .write_and_commit(|_| Err(io::Error::other("disk full")))
            .unwrap_err();
        assert_eq!(e.to_string(), format!("cannot write {}", path.display()));
        assert!(!path.exists(), "a failed output leaves no file");
        let mut out = create_output(Some(path.to_str().unwrap())).unwrap();
        out.write_all(b"ok\n").unwrap();
        out.commit().unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"ok\n");
    }
}
