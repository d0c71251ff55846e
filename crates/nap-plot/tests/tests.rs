//! nap-plot's integration tests: one test binary (each is linked on its
//! own), one module per area. A test's name is its module path;
//! `cargo test -p nap-plot --test tests -- pixels::` runs one module.
//!
//! The browser test is a binary of its own, `browser` (it needs Chromium:
//! scripts/html-check.sh runs it).

mod errors;
mod html;
mod pixels;
