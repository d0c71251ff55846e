//! Writes the simulated example test series (`testdata/series`, see its
//! README.md): five head impacts as ISO-MME tests, each with its test
//! description and its true motion.
//!
//! ```text
//! cargo run --release --example simulate_series -- testdata/series [testdata/nap9/package.dat]
//! ```
//!
//! The series is `nap_series`; the test `tests/series.rs` checks that this
//! writes the shipped files byte for byte.

use anyhow::{bail, Context, Result};
use nap_io::read_error_terms_path;
use std::path::Path;

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (out, package) = match args.as_slice() {
        [out] => (out.as_str(), "testdata/nap9/package.dat"),
        [out, package] => (out.as_str(), package.as_str()),
        _ => bail!("usage: simulate_series OUT_DIR [PACKAGE.dat]"),
    };
    let terms = read_error_terms_path(package).with_context(|| format!("reading {package}"))?;
    nap_series::write_series(Path::new(out), &terms)?;
    eprintln!("simulate_series: wrote {out}");
    Ok(())
}
