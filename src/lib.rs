//! The nap command-line tools' shared glue (see `cli`): the binaries in
//! `src/bin/` are thin wrappers over `nap-core` (the math) and `nap-io` (the
//! file formats); docs/ARCHITECTURE.md maps both.
#![deny(missing_docs)]

pub mod bands;
pub mod batch;
pub mod cli;
pub mod memory;
pub mod series;
pub mod tools;
