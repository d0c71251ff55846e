//! Hostile inputs and a newcomer's slips, through the built tools.
//!
//! Every case asserts the exit code, that the message names the file (and
//! line, where the input has lines), that no temporary or output file is
//! left behind, and that the inputs are unchanged. One module per area, so
//! that each can grow on its own.

mod channels;
mod checks;
mod criteria;
mod input;
// Inodes, modes, signals and `ulimit`: Unix only.
#[cfg(unix)]
mod output;
