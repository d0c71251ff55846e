//! naprun's engine: test descriptions (`nap_io::description`) run through
//! the libraries in one process, one test at a time ([`test`]) or many in
//! parallel with a summary written as they end ([`run`]).
//!
//! The steps of one test are those of the shell pipeline of the separate
//! tools, in the order of docs/FORMATS.md ("What naprun does with a
//! description"), and give the same numbers bit for bit (tests/naprun.rs
//! runs both):
//!
//! ```text
//! napcfc --zero T0,T1 --cfc N CHANNEL    (each raw channel, in its file's unit)
//! nap9 --a0x ... --arms ...              (units converted, A1-17..A1-19)
//! creatmat ERRFILE                       (or the coefficient file; zeroed at omega0)
//! napfld --coef - --input - --omega0 ... --at X,Y,Z
//! napcfc --cfc N --param wx ...          (the outputs' CFCs, in the trace's units)
//! napinj --frame ... --bric-set ...
//! ```
//!
//! No text file is written between the steps: each step hands its values
//! to the next, in the units the intermediate file would have held, so
//! that a shortest round-trip number written and read back (what the
//! pipeline does) changes nothing.
//!
//! Errors are `anyhow` chains, as in the rest of this crate's glue: each
//! names the file (and line) it comes from, through the libraries' typed
//! errors.

pub mod files;
pub mod run;
pub mod test;

pub use run::{run_batch, BatchOptions, BatchReport, Outcome, Status};
pub use test::{
    iso_channels, output_channels, process, run_test, write_outputs, write_trace_csv, Corrected,
};
