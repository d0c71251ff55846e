//! Writes a synthetic batch for `scripts/bench-batch.sh`: one ISO-MME test
//! of SAMPLES samples (the motion of the example series' T01 through the
//! shipped package, with its noise and offsets, over a longer record) and N
//! test descriptions that all read it, the first K of them with a csv
//! output. Not shipped: the script writes it to a scratch directory.
//!
//! ```text
//! cargo run --release --example bench_series -- OUT_DIR N SAMPLES K PACKAGE.dat
//! ```

use anyhow::{bail, Context, Result};
use nap_io::isomme::write_test;
use nap_io::read_error_terms_path;
use nap_series::{iso_test, series, simulate};
use std::path::Path;

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [out, n, samples, k, package] = args.as_slice() else {
        bail!("usage: bench_series OUT_DIR N SAMPLES K PACKAGE.dat");
    };
    let n: usize = n.parse().context("N")?;
    let samples: usize = samples.parse().context("SAMPLES")?;
    let k: usize = k.parse().context("K")?;
    let package = std::fs::canonicalize(package).context("PACKAGE.dat")?;
    let terms = read_error_terms_path(package.to_str().context("UTF-8")?)?;
    let mut test = series()
        .into_iter()
        .next()
        .context("the series has a first test")?;
    test.name = "B";
    test.last = test.first + (samples - 1) as f64 * test.dt;
    let sim = simulate(&test, &terms, true)?;
    let dir = Path::new(out);
    std::fs::create_dir_all(dir)?;
    write_test(&dir.join("B"), &iso_test(&test, &sim)?)?;
    for i in 0..n {
        let csv = if i < k {
            format!("csv = \"out/B{i:04}.csv\"\n")
        } else {
            String::new()
        };
        let d = format!(
            "name = \"B{i:04}\"\n\n[channels]\nisomme = \"B\"\n\n[package]\n\
             arms = [1.2, 1.9, 2.4]\narms_unit = \"in\"\nerrors = {:?}\n\n\
             [processing]\nzero = [-0.02, -0.002]\ncfc = 1000\n\n\
             [outputs]\n{csv}\n[outputs.cfc]\nangular_velocity = 60\n",
            package.display().to_string()
        );
        std::fs::write(dir.join(format!("B{i:04}.toml")), d)?;
    }
    eprintln!("bench_series: {n} descriptions of one {samples}-sample test in {out}");
    Ok(())
}
