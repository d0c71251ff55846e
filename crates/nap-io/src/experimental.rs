//! The 7-column experimental input (docs/FORMATS.md, "7-column experimental
//! file"):
//! expfile's output, naplab's and napfld's `--input`.
//!
//! ```text
//! # comments (`#` or `*`) and blank lines anywhere
//! t  ax ay az  wdotx wdoty wdotz       <- s, in/s^2, rad/s^2
//! ```
//!
//! This is the report's EXPERFILE output (Appendix J), read by NAPLABG with
//! `FORMAT(1X,7G12.5)`: linear accelerations in in/s^2, angular in rad/s^2.
//! Columns are separated by blanks and/or commas; time strictly increases.
//! Which reader an `--input` goes to is [`crate::input`]'s choice.

use crate::error::{FormatError, ParseError};
use crate::numbers::{non_finite, parse_row, LineReader};
use nap_core::Vec6;
use std::io::{self, BufRead, Write};

/// The seven column names in file order.
pub const EXPERIMENTAL_NAMES: [&str; 7] = ["t", "ax", "ay", "az", "wdotx", "wdoty", "wdotz"];

/// Reads a 7-column file as `(t, Vec6)` with the six-vector in the crate's
/// order (angular first): `[wdotx, wdoty, wdotz, ax, ay, az]`, the linear
/// columns multiplied by `linear_scale` to give in/s^2. Streams; stops after
/// the first error.
pub struct ExperimentalReader<R> {
    lines: LineReader<R>,
    scale: f64,
    prev: Option<f64>,
    done: bool,
}

impl<R: BufRead> ExperimentalReader<R> {
    /// A reader of `r` (called `name` in messages) whose linear columns are
    /// in units of `linear_scale` in/s^2 (1.0 for in/s^2, `G` for g). The
    /// scale is the caller's constant and should be finite and non-zero.
    pub fn new(r: R, name: &str, linear_scale: f64) -> ExperimentalReader<R> {
        ExperimentalReader::from_lines(LineReader::new(r, name), linear_scale)
    }

    /// As [`ExperimentalReader::new`], from a line reader that may have a
    /// line pushed back.
    pub fn from_lines(lines: LineReader<R>, linear_scale: f64) -> ExperimentalReader<R> {
        ExperimentalReader {
            lines,
            scale: linear_scale,
            prev: None,
            done: false,
        }
    }

    /// The line reader, positioned after the last sample read: to read the
    /// rest another way ([`crate::rows`]).
    pub(crate) fn into_lines(self) -> LineReader<R> {
        self.lines
    }

    /// The 1-based line of the last sample read (0 before the first).
    pub fn sample_line(&self) -> u64 {
        self.lines.line_number()
    }

    fn read(&mut self) -> Result<Option<(f64, Vec6)>, FormatError> {
        if !self.lines.next_data_line()? {
            return Ok(None);
        }
        let mut v = [0.0; 7];
        parse_row(self.lines.text(), &mut v, || EXPERIMENTAL_NAMES.join(" "))
            .map_err(|k| self.lines.error(k))?;
        let t = v[0];
        if let Some(previous) = self.prev {
            if t <= previous {
                return Err(self
                    .lines
                    .error(ParseError::TimeNotIncreasing { time: t, previous }));
            }
        }
        self.prev = Some(t);
        let s = self.scale;
        Ok(Some((
            t,
            Vec6::new(v[4], v[5], v[6], v[1] * s, v[2] * s, v[3] * s),
        )))
    }
}

impl<R: BufRead> Iterator for ExperimentalReader<R> {
    type Item = Result<(f64, Vec6), FormatError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        let r = self.read();
        if !matches!(r, Ok(Some(_))) {
            self.done = true;
        }
        r.transpose()
    }
}

/// Writes a 7-column file, one sample per line, single blanks between
/// shortest round-trip numbers; no allocation per sample.
pub struct ExperimentalWriter<W: Write> {
    w: W,
    line: Vec<u8>,
}

impl<W: Write> ExperimentalWriter<W> {
    /// A writer on `w` (which should be buffered).
    pub fn new(w: W) -> ExperimentalWriter<W> {
        ExperimentalWriter {
            w,
            line: Vec::with_capacity(256),
        }
    }

    /// Writes `text` as `# ` comment lines (provenance before the data).
    pub fn comment(&mut self, text: &str) -> io::Result<()> {
        for line in text.lines() {
            writeln!(self.w, "# {line}")?;
        }
        Ok(())
    }

    /// Writes one sample; `x` is `[wdotx wdoty wdotz ax ay az]` (rad/s^2,
    /// in/s^2), written as `t ax ay az wdotx wdoty wdotz`. A value that is not
    /// finite is refused (`InvalidData`).
    pub fn write(&mut self, t: f64, x: &Vec6) -> io::Result<()> {
        let v = [t, x[3], x[4], x[5], x[0], x[1], x[2]];
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(non_finite(
                &format!("{} at time {t}", EXPERIMENTAL_NAMES[i]),
                v[i],
            ));
        }
        self.line.clear();
        for (i, &x) in v.iter().enumerate() {
            if i > 0 {
                self.line.push(b' ');
            }
            crate::numbers::push_f64(&mut self.line, x);
        }
        self.line.push(b'\n');
        self.w.write_all(&self.line)
    }

    /// Flushes and returns the underlying writer.
    pub fn finish(mut self) -> io::Result<W> {
        self.w.flush()?;
        Ok(self.w)
    }
}

/// Writes all of `samples` (see [`ExperimentalWriter::write`]) and flushes.
pub fn write_experimental(
    w: impl Write,
    samples: impl IntoIterator<Item = (f64, Vec6)>,
) -> io::Result<()> {
    let mut out = ExperimentalWriter::new(w);
    for (t, x) in samples {
        out.write(t, &x)?;
    }
    out.finish().map(drop)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nap_core::constants::G;
    use proptest::prelude::*;

    fn read(text: &str, scale: f64) -> Result<Vec<(f64, Vec6)>, FormatError> {
        ExperimentalReader::new(text.as_bytes(), "exp.dat", scale).collect()
    }

    fn err(text: &str) -> String {
        read(text, 1.0).unwrap_err().to_string()
    }

    #[test]
    fn reads_columns_into_angular_first_vectors() {
        let t = "# expfile\n* report comment\n\n0 1 2 3 4 5 6\n0.001, 10, 20, 30, 40, 50, 60\n";
        let v = read(t, 1.0).unwrap();
        assert_eq!(
            v,
            vec![
                (0.0, Vec6::new(4.0, 5.0, 6.0, 1.0, 2.0, 3.0)),
                (0.001, Vec6::new(40.0, 50.0, 60.0, 10.0, 20.0, 30.0))
            ]
        );
        let g = read("0 1 2 3 4 5 6\n", G).unwrap();
        assert_eq!(g[0].1, Vec6::new(4.0, 5.0, 6.0, G, 2.0 * G, 3.0 * G));
    }

    #[test]
    fn empty_file_is_zero_samples() {
        assert!(read("", 1.0).unwrap().is_empty());
        assert!(read("# nothing\n", 1.0).unwrap().is_empty());
    }

    #[test]
    fn errors_name_the_line() {
        assert_eq!(
            err("0 1 2 3 4 5 6\n0.001 1 2 3 4 5\n"),
            "exp.dat:2: expected 7 numbers (t ax ay az wdotx wdoty wdotz), found 6"
        );
        assert_eq!(
            err("\n0 1 2 3 4 NaN 6\n"),
            "exp.dat:2: field 6: expected a finite number, found \"NaN\""
        );
        assert_eq!(
            err("0 1 2 3 4 five 6\n"),
            "exp.dat:1: field 6: expected a number, found \"five\""
        );
        assert_eq!(
            err("0.1 1 2 3 4 5 6\n0.1 1 2 3 4 5 6\n"),
            "exp.dat:2: time 0.1 does not increase (previous 0.1)"
        );
        let mut r =
            ExperimentalReader::new(&b"0 1 2 3 4 5 6\n\xff\n0.1 1 2 3 4 5 6\n"[..], "b", 1.0);
        assert!(r.next().unwrap().is_ok());
        assert!(r
            .next()
            .unwrap()
            .unwrap_err()
            .to_string()
            .starts_with("b:2: "));
        assert!(r.next().is_none(), "stops after an error");
    }

    #[test]
    fn writes_shortest_blank_separated() {
        let mut out = Vec::new();
        write_experimental(
            &mut out,
            [
                (0.0, Vec6::new(4.0, 5.0, 6.0, 1.0, 2.0, 3.0)),
                (1e-3, Vec6::new(0.1, -0.0, 1e-7, 386.089, 0.0, 0.5)),
            ],
        )
        .unwrap();
        assert_eq!(
            String::from_utf8(out).unwrap(),
            "0.0 1.0 2.0 3.0 4.0 5.0 6.0\n0.001 386.089 0.0 0.5 0.1 -0.0 1e-7\n"
        );
        let mut w = ExperimentalWriter::new(Vec::new());
        w.comment("made by\nexpfile").unwrap();
        let e = w.write(0.5, &Vec6::new(f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0));
        assert_eq!(
            e.unwrap_err().to_string(),
            "cannot write wdotx at time 0.5: NaN is not a finite number"
        );
        assert_eq!(w.finish().unwrap(), b"# made by\n# expfile\n");
    }

    proptest! {
        #[test]
        fn round_trip_bit_identical(
            rows in prop::collection::vec(prop::array::uniform6(
                any::<u64>().prop_map(f64::from_bits).prop_filter("finite", |v| v.is_finite())), 0..6),
        ) {
            let samples: Vec<(f64, Vec6)> = rows.iter().enumerate()
                .map(|(i, r)| (i as f64 * 0.5 - 1.0, Vec6::from_column_slice(r))).collect();
            let mut out = Vec::new();
            write_experimental(&mut out, samples.clone()).unwrap();
            let back = ExperimentalReader::new(&out[..], "rt", 1.0).collect::<Result<Vec<_>, _>>().unwrap();
            prop_assert_eq!(back.len(), samples.len());
            for ((t1, a), (t2, b)) in back.iter().zip(&samples) {
                prop_assert_eq!(t1.to_bits(), t2.to_bits());
                for (x, y) in a.iter().zip(b.iter()) {
                    prop_assert_eq!(x.to_bits(), y.to_bits());
                }
            }
        }

        #[test]
        fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
            for s in ExperimentalReader::new(&bytes[..], "fuzz", 1.0) {
                std::hint::black_box(s).ok();
            }
        }
    }
}
