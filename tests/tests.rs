//! The tools' tests: one test binary, one module per tool or concern, all on
//! the shared harness [`common`]. One binary because each is linked on its
//! own, and linking dozens of them was most of a cold `cargo test`.
//!
//! A test's name is its module path (`napfld::at_point::...`,
//! `hostile::output::...`); a module runs alone by that prefix:
//!
//! ```text
//! cargo test -p nap --test tests -- napfld::
//! ```
//!
//! The modules share one process, so none of them changes the process's
//! environment or working directory: every tool runs as a child, in a
//! directory of its own, under the file-size cap of [`common::spawn_in`].

mod common;

mod conv;
mod creatmat;
mod doc_outputs;
mod expfile;
mod hostile;
mod nap9;
mod napcal;
mod napcfc;
mod napfld;
mod napfld_bands;
mod napinj;
mod naplab;
mod napplot;
mod naprun;
mod naptol;
mod pipeline;
mod readme;
mod robustness;
mod series;
mod test_files;
mod uds2ascii;
