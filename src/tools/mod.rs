//! The tools behind the binaries in `src/bin/`: each module is one tool's
//! command line (its clap arguments, help and flag hints) and its run, which
//! makes one call per step into nap-core and nap-io; `src/bin/<tool>.rs`
//! only calls its `main`.

pub mod conv;
pub mod creatmat;
pub mod expfile;
pub mod nap9;
pub mod napcal;
pub mod napcfc;
pub mod napfld;
pub mod napinj;
pub mod naplab;
pub mod napplot;
pub mod naprun;
pub mod naptol;
pub mod uds2ascii;
