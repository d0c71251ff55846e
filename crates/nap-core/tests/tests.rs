//! nap-core's integration tests: one test binary (each is linked on its
//! own), one module per area, on the shared helpers of [`common`]. A test's
//! name is its module path; `cargo test -p nap-core --test tests --
//! appendix_a::` runs one module.

mod common;

mod appendix_a;
mod appendix_a2;
mod appendix_a_section4;
mod arms;
mod bands;
mod calib;
mod coefficients;
mod interp;
mod models;
mod nine;
mod sensors;
mod uncertainty;
