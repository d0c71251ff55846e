//! The floor napfld's text work is measured against: a minimal program that
//! parses every number of a 16-column csv trace and writes it back in
//! shortest round-trip form (ryu), one thread, nothing else.
//!
//! ```sh
//! cargo build --release -p nap-io --example csv_floor
//! target/release/examples/csv_floor < trace.csv > /dev/null
//! ```
//!
//! `scripts/bench-napfld.sh` runs it side by side with napfld on the same
//! record and prints the ratio of their CPU times (docs/PERFORMANCE.md). It
//! is deliberately plain: buffered reads into one reused line buffer, the
//! standard library's `f64` parser, ryu into one reused output line, no
//! checks beyond what a parse needs. A number that is not one ends it with
//! an error.
//!
//! `csv_floor zmij` formats with zmij instead, the formatter napfld uses
//! (the same text, faster): the floor of a program that formats as fast as
//! napfld does, printed beside the other.

use std::io::{self, BufRead, BufWriter, Write};

fn main() -> io::Result<()> {
    let stdin = io::stdin();
    let mut r = io::BufReader::with_capacity(1 << 16, stdin.lock());
    let stdout = io::stdout();
    let mut w = BufWriter::with_capacity(1 << 16, stdout.lock());
    let mut line = Vec::with_capacity(512);
    let mut out = Vec::with_capacity(512);
    let mut num = ryu::Buffer::new();
    let zmij = std::env::args().nth(1).as_deref() == Some("zmij");
    // The header row passes through as it is.
    r.read_until(b'\n', &mut line)?;
    w.write_all(&line)?;
    loop {
        line.clear();
        if r.read_until(b'\n', &mut line)? == 0 {
            break;
        }
        let text = std::str::from_utf8(&line)
            .map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e))?
            .trim_end();
        out.clear();
        for (i, field) in text.split(',').enumerate() {
            let x: f64 = field
                .parse()
                .map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e))?;
            if i > 0 {
                out.push(b',');
            }
            if zmij {
                out.extend_from_slice(zmij::Buffer::new().format(x).as_bytes());
            } else {
                out.extend_from_slice(num.format(x).as_bytes());
            }
        }
        out.push(b'\n');
        w.write_all(&out)?;
    }
    w.flush()
}
