//! napfld's `--reference`: the report's verification measure, the largest
//! |corrected - true| per channel and when it occurred.

use anyhow::{bail, Result};
use nap_core::constants::G;
use nap_core::TraceSample;
use nap_io::trace::TraceReader;
use std::fmt::Write as _;
use std::io::BufRead;

/// Names of the six compared channels, in the crate's six-vector order.
const CHANNELS: [&str; 6] = ["wdotx", "wdoty", "wdotz", "rx", "ry", "rz"];
/// Relative tolerance on matching times of the run and the reference.
const TIME_MATCH: f64 = 1e-9;

/// Running maxima of |corrected - true| against a reference trace read in
/// step with the run.
pub struct Residuals<R: BufRead> {
    reader: TraceReader<R>,
    name: String,
    max: [(f64, f64); 6],
    count: u64,
}

impl<R: BufRead> Residuals<R> {
    /// Compares against the true columns (r*, wdot*) of `reader`.
    pub fn new(reader: TraceReader<R>, name: String) -> Self {
        Residuals {
            reader,
            name,
            max: [(0.0, f64::NAN); 6],
            count: 0,
        }
    }

    /// Takes one corrected sample; the reference's next sample must have the
    /// same time.
    pub fn compare(&mut self, s: &TraceSample) -> Result<()> {
        let Some(r) = self.reader.next().transpose()? else {
            bail!(
                "{}: the reference ends before the run (at t = {} s)",
                self.name,
                s.time
            );
        };
        let scale = s.time.abs().max(r.time.abs()).max(f64::MIN_POSITIVE);
        if (r.time - s.time).abs() > TIME_MATCH * scale.max(1.0) {
            bail!(
                "{}: reference sample {} is at t = {} s, the run at t = {} s; give napfld the \
                 reference's --dt and --start",
                self.name,
                self.count + 1,
                r.time,
                s.time
            );
        }
        for (c, m) in self.max.iter_mut().enumerate() {
            let d = (s.truth[c] - r.truth[c]).abs();
            if d > m.0 || m.1.is_nan() {
                *m = (d, s.time);
            }
        }
        self.count += 1;
        Ok(())
    }

    /// The residual table (angular rad/s^2, linear g).
    pub fn finish(self) -> Result<String> {
        let mut t = String::new();
        writeln!(
            t,
            "residual against {} ({} samples):",
            self.name, self.count
        )?;
        writeln!(
            t,
            "{:<8} {:>24} {:>12}",
            "channel", "max |corrected - true|", "at t (s)"
        )?;
        for (c, (d, at)) in self.max.iter().enumerate() {
            let (v, unit) = if c < 3 { (*d, "rad/s^2") } else { (d / G, "g") };
            writeln!(t, "{:<8} {:>16.6e} {:<7} {:>12}", CHANNELS[c], v, unit, at)?;
        }
        Ok(t)
    }
}
