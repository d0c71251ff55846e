//! The file formats of the nap toolchain (DESIGN.md "File formats"): the
//! error-term file of Appendix E, the coefficient file written by creatmat,
//! trace files (csv and the report's NAPLABG layout), the 7-column
//! experimental input, NHTSA UDS-1992 files, and the shared plumbing: `-` for
//! stdin/stdout, atomic output files and `path:line` errors.
//!
//! Readers take `impl BufRead` and a display name for messages; writers take
//! `impl Write`. Every number is written in shortest round-trip form, so it
//! reads back to the identical f64.
#![deny(missing_docs)]

pub mod output;
pub mod uds;
