//! How a tool's run ends: the exit code and the `tool: ...` line of a
//! failure ([`main_with`]), a closed output pipe as success.

use anyhow::Result;
use std::process::ExitCode;

/// Runs a tool's body: prints `tool: <error chain>` on stderr and exits 1 on
/// failure; a closed output pipe ends the tool quietly with exit 0 (as
/// ripgrep and xsv do), so `napfld ... | head` is not an error. (A stdout
/// closed before the start, `tool >&-`, is an error: nothing can be written,
/// see `nap_io::output::temporaries`.) Running out of memory ends the tool
/// with exit 1 and a message too ([`crate::memory`]).
pub fn main_with(tool: &'static str, body: impl FnOnce() -> Result<()>) -> ExitCode {
    crate::memory::start(tool);
    match body() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{tool}: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// Whether an error chain holds a broken pipe.
fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}
