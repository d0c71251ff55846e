//! The temporary files of outputs not yet committed, and what removes them
//! when the run cannot: SIGINT (Ctrl-C), SIGTERM (`kill`, `timeout`),
//! SIGHUP (a closed terminal) and SIGXFSZ (a write past `ulimit -f`), and
//! the tools' out-of-memory exit.
//!
//! Every temporary output file is named `.nap-XXXXXX.tmp` ([`PREFIX`],
//! six random characters, [`SUFFIX`]) and lives in its target's directory.
//! While it exists its absolute path is in a fixed table of slots that a
//! signal handler can read without locks or allocation. The handler, which
//! is installed when the first temporary file is registered, unlinks every
//! path in the table and then ends the process by the same signal with its
//! default action, so the caller sees what it would have seen without us
//! (a shell's `$?` of 128 + the signal: 130, 143, 129; a script's loop stops
//! on Ctrl-C). A signal the process inherited as ignored (`nohup` ignores
//! SIGHUP) stays ignored.
//!
//! SIGKILL cannot be caught (nor can a power cut): it leaves the temporary
//! file, never a half-written target. Such leftovers are found with
//! `find DIR -name '.nap-*.tmp'` and can be deleted at any time no nap tool
//! is running there.
//!
//! Also here: whether the standard output was closed when the process
//! started (`tool >&-`). Rust's runtime puts `/dev/null` on a closed
//! standard descriptor before `main`, so a write to it would succeed and
//! the output would be lost with exit 0; the state is read before that, by
//! a function in the executable's `.init_array` (Linux), and
//! [`super::Output::create`] refuses to write to a stdout that was closed.

use std::ffi::{c_char, c_int, CString};
use std::io;
use std::path::Path;
use std::ptr;
use std::sync::atomic::{AtomicBool, AtomicPtr, Ordering};
use std::sync::Once;

/// The start of every temporary output file's name.
pub const PREFIX: &str = ".nap-";
/// The end of every temporary output file's name.
pub const SUFFIX: &str = ".tmp";

/// Temporary files that can be live at once and still be removed on a
/// signal. A tool has one or two (napcal fit: coefficients and report); a
/// file registered when every slot is taken is still removed on an error,
/// only not on a signal.
const SLOTS: usize = 64;

/// A table of paths, each slot null or a C string of an absolute path. A
/// string, once stored, is never freed (a handler on another thread may be
/// reading it); a run registers a few dozen at most (napcal plan's
/// records), a few kilobytes.
struct Table([AtomicPtr<c_char>; SLOTS]);

impl Table {
    const fn new() -> Table {
        Table([const { AtomicPtr::new(ptr::null_mut()) }; SLOTS])
    }

    /// Stores `path` in a free slot and returns it (`None`: all taken).
    fn insert(&self, path: CString) -> Option<usize> {
        let raw = path.into_raw();
        for (i, slot) in self.0.iter().enumerate() {
            if slot
                .compare_exchange(ptr::null_mut(), raw, Ordering::SeqCst, Ordering::SeqCst)
                .is_ok()
            {
                return Some(i);
            }
        }
        // SAFETY: `raw` came from `CString::into_raw` above and was stored
        // nowhere (every slot was taken).
        drop(unsafe { CString::from_raw(raw) });
        None
    }

    /// Empties slot `i` (its string is leaked, see above).
    fn clear(&self, i: usize) {
        if let Some(slot) = self.0.get(i) {
            slot.store(ptr::null_mut(), Ordering::SeqCst);
        }
    }

    /// Unlinks every path in the table, then removes those that are
    /// folders (a folder being built is emptied first; its `Channel/`
    /// before it): atomic loads, `unlink` and `rmdir` only (each fails
    /// harmlessly on the other kind).
    fn unlink_all(&self) {
        for slot in &self.0 {
            let p = slot.load(Ordering::SeqCst);
            if !p.is_null() {
                // SAFETY: a non-null slot holds a NUL-terminated string that
                // is never freed.
                #[cfg(unix)]
                unsafe {
                    libc::unlink(p);
                }
            }
        }
        // Twice: slots are taken first-free, so a folder inside another
        // may stand after it in the table.
        for _ in 0..2 {
            for slot in self.0.iter().rev() {
                let p = slot.load(Ordering::SeqCst);
                if !p.is_null() {
                    // SAFETY: as above.
                    #[cfg(unix)]
                    unsafe {
                        libc::rmdir(p);
                    }
                }
            }
        }
    }
}

/// The live temporary files of this process.
static LIVE: Table = Table::new();

/// The signals whose default action ends the process and that a user or a
/// supervisor sends to stop a run, or the kernel sends for a write past the
/// file-size limit.
#[cfg(unix)]
const SIGNALS: [c_int; 4] = [libc::SIGINT, libc::SIGTERM, libc::SIGHUP, libc::SIGXFSZ];

/// A temporary file's slot in the table; [`Registered::release`] (or the
/// drop) empties it.
#[derive(Debug)]
pub struct Registered(Option<usize>);

/// Puts `path` (made absolute, so that a handler can unlink it wherever the
/// process stands) in the table, installing the signal handlers on first
/// use.
pub fn register(path: &Path) -> Registered {
    install_handlers();
    let slot = std::path::absolute(path)
        .ok()
        .and_then(|p| c_path(&p))
        .and_then(|c| LIVE.insert(c));
    Registered(slot)
}

#[cfg(unix)]
fn c_path(path: &Path) -> Option<CString> {
    use std::os::unix::ffi::OsStrExt;
    CString::new(path.as_os_str().as_bytes()).ok()
}

#[cfg(not(unix))]
fn c_path(path: &Path) -> Option<CString> {
    CString::new(path.to_str()?).ok()
}

impl Registered {
    /// Takes the file out of the table (it was renamed into place or
    /// removed).
    pub fn release(&mut self) {
        if let Some(i) = self.0.take() {
            LIVE.clear(i);
        }
    }
}

impl Drop for Registered {
    fn drop(&mut self) {
        self.release();
    }
}

/// Unlinks every live temporary file. Async-signal-safe (atomic loads and
/// `unlink` only, no lock, no allocation), so a signal handler and an
/// out-of-memory handler may call it.
pub fn remove_temporaries() {
    LIVE.unlink_all();
}

/// Installs, once, the handlers of [`SIGNALS`] that are not ignored.
fn install_handlers() {
    static ONCE: Once = Once::new();
    #[cfg(unix)]
    ONCE.call_once(|| {
        for sig in SIGNALS {
            if ignored(sig) {
                continue;
            }
            // SAFETY: the action is async-signal-safe (see `on_signal`).
            let installed =
                unsafe { signal_hook::low_level::register(sig, move || on_signal(sig)) };
            // Without a handler the temporary file is left on a signal, as
            // before; there is no one to tell.
            drop(installed);
        }
    });
    #[cfg(not(unix))]
    ONCE.call_once(|| {});
}

/// The handler: removes the live temporary files, then ends the process by
/// the signal itself, with its default action (signal-hook resets it,
/// unblocks it and raises it); if that cannot be done, exits with the
/// status a shell shows for the signal. Async-signal-safe: atomic loads,
/// `unlink`, `sigaction`, `raise`, `_exit`.
#[cfg(unix)]
fn on_signal(sig: c_int) {
    remove_temporaries();
    let _unused = signal_hook::low_level::emulate_default_handler(sig);
    // SAFETY: `_exit` ends the process without running anything else.
    unsafe { libc::_exit(128 + sig) }
}

/// Whether `sig` is ignored (inherited so: `nohup`, a background job).
#[cfg(unix)]
fn ignored(sig: c_int) -> bool {
    // SAFETY: a zeroed sigaction is a valid out-parameter; a null new action
    // only queries the current one.
    unsafe {
        let mut old: libc::sigaction = std::mem::zeroed();
        libc::sigaction(sig, ptr::null(), &mut old) == 0 && old.sa_sigaction == libc::SIG_IGN
    }
}

/// The run's inputs as a tool named them, for a message written where
/// nothing may be allocated (the out-of-memory exit).
static RUN_INPUTS: std::sync::OnceLock<String> = std::sync::OnceLock::new();

/// Records the run's inputs (`a.csv, <stdin>`); the first call wins.
/// [`super::RunFiles::check`] calls it.
pub fn set_run_inputs(names: String) {
    let _first = RUN_INPUTS.set(names);
}

/// The run's inputs as recorded by [`set_run_inputs`] (empty if none):
/// reading it allocates nothing.
pub fn run_inputs() -> &'static str {
    RUN_INPUTS.get().map_or("", String::as_str)
}

/// Whether the standard output was closed when the process started.
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Reads the state of descriptor 1 before Rust's runtime replaces a closed
/// one with `/dev/null`. glibc and musl call the functions of
/// `.init_array` with (argc, argv, envp) before `main`.
#[cfg(target_os = "linux")]
extern "C" fn record_stdout(_argc: c_int, _argv: *const *const c_char, _env: *const *const c_char) {
    // SAFETY: F_GETFD reads the descriptor's flags and touches nothing.
    if unsafe { libc::fcntl(1, libc::F_GETFD) } == -1 {
        STDOUT_CLOSED.store(true, Ordering::SeqCst);
    }
}

#[cfg(target_os = "linux")]
#[used]
#[link_section = ".init_array"]
static RECORD_STDOUT: extern "C" fn(c_int, *const *const c_char, *const *const c_char) =
    record_stdout;

/// Whether the standard output was closed when the process started (always
/// `false` where that cannot be known).
pub fn stdout_was_closed() -> bool {
    STDOUT_CLOSED.load(Ordering::SeqCst)
}

/// Why a closed stdout cannot be written.
#[derive(Debug)]
struct ClosedStdout;

impl std::fmt::Display for ClosedStdout {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the standard output is closed: {}",
            io::Error::from_raw_os_error(EBADF)
        )
    }
}

impl std::error::Error for ClosedStdout {}

#[cfg(unix)]
const EBADF: i32 = libc::EBADF;
#[cfg(not(unix))]
const EBADF: i32 = 9;

/// The error of writing to a stdout that was closed.
pub(super) fn closed_stdout() -> io::Error {
    io::Error::other(ClosedStdout)
}

/// Whether `e` is [`closed_stdout`]'s error.
pub(super) fn is_closed_stdout(e: &io::Error) -> bool {
    e.get_ref().is_some_and(|inner| inner.is::<ClosedStdout>())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cleanup_unlinks_what_is_registered_and_nothing_released() {
        // A table of its own: the process's table holds other tests' live
        // outputs.
        let table = Table::new();
        let dir = tempfile::tempdir().unwrap();
        let live = dir.path().join(".nap-live.tmp");
        let done = dir.path().join(".nap-done.tmp");
        std::fs::write(&live, b"partial").unwrap();
        std::fs::write(&done, b"renamed away").unwrap();
        let a = table.insert(c_path(&live).unwrap()).unwrap();
        let b = table.insert(c_path(&done).unwrap()).unwrap();
        assert_ne!(a, b);
        table.clear(b);
        table.unlink_all();
        assert!(!live.exists(), "a live temporary file is unlinked");
        assert!(done.exists(), "a released one is left alone");
        // Every slot taken: the next path is refused, not stored.
        let full = Table::new();
        for _ in 0..SLOTS {
            assert!(full.insert(c_path(&live).unwrap()).is_some());
        }
        assert_eq!(full.insert(c_path(&live).unwrap()), None);
    }

    #[test]
    fn registering_makes_the_path_absolute() {
        let reg = register(Path::new("relative.tmp"));
        let i = reg.0.expect("a free slot");
        let p = LIVE.0[i].load(Ordering::SeqCst);
        // SAFETY: the slot holds a string registered just above, never freed.
        let s = unsafe { std::ffi::CStr::from_ptr(p) }.to_str().unwrap();
        assert!(Path::new(s).is_absolute() && s.ends_with("relative.tmp"));
    }
}
