//! Running out of memory: exit 1 with a message, never an abort.
//!
//! Rust's standard library aborts the process (SIGABRT, a shell's 134) when
//! an allocation fails, and stable Rust offers no hook to do otherwise. The
//! tools therefore allocate through [`ExitOnOom`], the system allocator
//! with one difference: when the system refuses memory (`ulimit -v`, a
//! container's limit, a hostile input that asks for more than there is),
//! it removes the run's temporary output files
//! ([`nap_io::output::temporaries::remove_temporaries`]), writes
//! `tool: out of memory (could not allocate N bytes) reading INPUTS: ...` on
//! stderr with a bare `write` (nothing allocated; the inputs are those the
//! tool's `RunFiles` check named), and ends the process with `_exit(1)`.
//!
//! The cost: an allocation that the caller meant as fallible
//! (`Vec::try_reserve`, `read_to_end`'s growth) also ends the run, rather
//! than returning an error. The readers bound what they read instead, so
//! no input should reach this; it is the last line, not the first.
//!
//! [`start`], called by `main_with`, records the tool's name for the
//! message and keeps glibc from reserving an arena of 64 MB of address
//! space for every thread that allocates (a memory limit counts reserved
//! space as used).
//!
//! The allocator is each binary's choice, not the library's: every
//! `src/bin/<tool>.rs` names it with [`exit_on_oom!`](crate::exit_on_oom)
//! (a program has one global allocator, and a library that set it would
//! impose it on every program linking it). The library's own tests and the
//! integration tests use the system allocator; the out-of-memory tests run
//! the binaries under `ulimit -v`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::OnceLock;

/// The system allocator, ending the process with exit 1 and a message
/// when it fails (see the module's notes).
pub struct ExitOnOom;

/// Makes [`ExitOnOom`] the program's global allocator: the first item of
/// every tool's `src/bin/<tool>.rs`, `nap::exit_on_oom!();`.
#[macro_export]
macro_rules! exit_on_oom {
    () => {
        #[global_allocator]
        static ALLOCATOR: $crate::memory::ExitOnOom = $crate::memory::ExitOnOom;
    };
}

// SAFETY: every call is passed to `System` unchanged; only a null result
// is acted upon, by ending the process.
unsafe impl GlobalAlloc for ExitOnOom {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: the caller's contract is System's.
        let p = unsafe { System.alloc(layout) };
        if p.is_null() {
            out_of_memory(layout.size());
        }
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: as `alloc`.
        let p = unsafe { System.alloc_zeroed(layout) };
        if p.is_null() {
            out_of_memory(layout.size());
        }
        p
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: as `alloc`.
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if p.is_null() {
            out_of_memory(new_size);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: as `alloc`.
        unsafe { System.dealloc(ptr, layout) }
    }
}

/// The running tool's name, for the message.
static TOOL: OnceLock<&'static str> = OnceLock::new();

/// glibc's arenas: by default each thread that allocates gets one, which
/// reserves 64 MB of address space (128 MB while it is made): napfld's four
/// threads took 137 MB of a 200 MB `ulimit -v` before reading any data.
/// One arena serves them all: the pipeline allocates once per batch of
/// 2048 samples, so its threads hardly ever meet on the arena's lock.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
const ARENAS: libc::c_int = 1;

/// Records the tool's name for the out-of-memory message and bounds the
/// allocator's arenas. Called once, first thing, by `main_with`.
pub fn start(tool: &'static str) {
    // A second call keeps the first name.
    let _unused = TOOL.set(tool);
    // A user's own MALLOC_ARENA_MAX (read by glibc itself) wins.
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    if std::env::var_os("MALLOC_ARENA_MAX").is_none() {
        // SAFETY: mallopt only sets a tuning parameter of the allocator.
        unsafe {
            libc::mallopt(libc::M_ARENA_MAX, ARENAS);
        }
    }
}

/// The message's last part.
const TAIL: &[u8] = b": the run needs more memory than this process may use (`ulimit -v`, a \
container's limit); no unfinished output file is left\n";

/// Removes the temporary files, says why on stderr and exits 1, all
/// without allocating.
fn out_of_memory(size: usize) -> ! {
    nap_io::output::temporaries::remove_temporaries();
    let tool = TOOL.get().copied().unwrap_or("nap");
    let mut digits = [0u8; 20];
    let mut n = size;
    let mut i = digits.len();
    loop {
        i -= 1;
        digits[i] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 || i == 0 {
            break;
        }
    }
    let inputs = nap_io::output::temporaries::run_inputs();
    let reading: [&[u8]; 2] = match inputs {
        "" => [b"", b""],
        names => [b" reading ", names.as_bytes()],
    };
    for part in [
        tool.as_bytes(),
        b": out of memory (could not allocate ",
        &digits[i..],
        b" bytes)",
        reading[0],
        reading[1],
        TAIL,
    ] {
        write_stderr(part);
    }
    // SAFETY: `_exit` ends the process at once, running nothing that could
    // allocate.
    unsafe { libc::_exit(1) }
}

/// Writes all of `bytes` to descriptor 2, giving up on an error.
fn write_stderr(mut bytes: &[u8]) {
    while !bytes.is_empty() {
        // SAFETY: the pointer and length are those of a live slice.
        let n = unsafe { libc::write(2, bytes.as_ptr().cast(), bytes.len()) };
        if n <= 0 {
            return;
        }
        bytes = bytes.get(n as usize..).unwrap_or(&[]);
    }
}
