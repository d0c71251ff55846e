//! The nap command-line tools: each is a module of `tools` (the binaries in
//! `src/bin/` only call its `main`), over `nap-core` (the math), `nap-io`
//! (the file formats) and `nap-plot` (the pictures); what they share is
//! `cli`, naprun's engine `batch`; docs/ARCHITECTURE.md maps them all.
#![deny(missing_docs)]
// Unsafe only where the allocator needs it (`memory`: the GlobalAlloc impl,
// libc's mallopt, write and _exit).
#![deny(unsafe_code)]

pub mod bands;
pub mod batch;
pub mod cli;
#[allow(unsafe_code)]
pub mod memory;
pub mod tools;
