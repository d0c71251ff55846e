//! nap-io's integration tests: one test binary (each is linked on its own),
//! one module per area. A test's name is its module path;
//! `cargo test -p nap-io --test tests -- isomme::` runs one module.
//!
//! The pyisomme interop is a binary of its own, `pyisomme` (it needs a
//! Python with pyisomme: scripts/pyisomme-interop.sh runs it). The
//! temporaries test runs its body in a process of its own (see there).

mod description;
mod isomme;
mod temporaries;
mod throughput;
