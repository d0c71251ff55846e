//! The corrected trace with bands (`napfld --covariance`): a csv trace
//! whose 16 columns are those of [`crate::trace`] (the nominal correction,
//! byte for byte what napfld writes without `--covariance`), followed by the
//! standard deviations of the nine quantities the coefficients' uncertainty
//! reaches, in the same units as their columns:
//!
//! ```text
//! time,wx,...,gdotz,sd_wx,sd_wy,sd_wz,sd_rx,sd_ry,sd_rz,sd_wdotx,sd_wdoty,sd_wdotz
//! ```
//!
//! `sd_w*` in rad/s, `sd_r*` in g, `sd_wdot*` in rad/s^2. The measured
//! columns (`q*`, `g*`) are the input and carry no band. Numbers in
//! shortest round-trip form. Only the csv layout: the report's layout has
//! no room for more columns.
//!
//! [`BandsReader`] reads such a file back (napplot draws the bands), and
//! reads a plain 16-column trace exactly as [`crate::trace::RawTraceReader`]
//! does, so that a tool can take either.
//!
//! With `--criteria FILE`, the criteria of the same draws ([`write_criteria`]):
//!
//! ```text
//! criterion,nominal,sd,draws
//! hic15,<value on the nominal correction>,<sd over the draws>,1000
//! ...                                     <- the 18 of napinj's summary, in its order
//! ```

use crate::error::{FormatError, ParseError};
use crate::numbers::{parse_row, LineReader};
use crate::trace::{
    check_labels, file_values, RawTraceReader, ReportHeader, TraceFormat, TraceWriter, TRACE_NAMES,
};
use nap_core::bands::{Band, QUANTITIES};
use nap_core::constants::G;
use std::io::{self, BufRead, Write};

/// The names of the standard-deviation columns, in file order after the
/// 16 trace columns.
pub const SD_NAMES: [&str; QUANTITIES] = [
    "sd_wx", "sd_wy", "sd_wz", "sd_rx", "sd_ry", "sd_rz", "sd_wdotx", "sd_wdoty", "sd_wdotz",
];

/// The header row of a trace with bands.
pub fn header() -> String {
    let mut names: Vec<&str> = TRACE_NAMES.to_vec();
    names.extend_from_slice(&SD_NAMES);
    names.join(",")
}

/// The columns of a trace with bands: the 16 of [`TRACE_NAMES`], then
/// [`SD_NAMES`].
pub const BAND_COLUMNS: usize = 16 + QUANTITIES;

/// The trace column (index into [`TRACE_NAMES`]) whose standard deviation
/// is `SD_NAMES[i]`: `sd_wx` is `wx`'s (column 1), ..., `sd_wdotz` is
/// `wdotz`'s (column 9). The file puts them in the trace's order.
pub const SD_COLUMN: [usize; QUANTITIES] = [1, 2, 3, 4, 5, 6, 7, 8, 9];

/// The index into [`SD_NAMES`] of the standard deviation of trace column
/// `name` (`"wdoty"` -> 7), if it has one (the measured `q*`, `g*` and the
/// time have none).
pub fn sd_index(name: &str) -> Option<usize> {
    let column = TRACE_NAMES.iter().position(|n| *n == name)?;
    SD_COLUMN.iter().position(|&c| c == column)
}

/// A band's standard deviations in file order and units ([`SD_NAMES`]):
/// the angular velocity, the linear accelerations in g, the angular ones.
pub fn sd_file_values(b: &Band) -> [f64; QUANTITIES] {
    let s = &b.sd;
    [
        s[6],
        s[7],
        s[8],
        s[3] / G,
        s[4] / G,
        s[5] / G,
        s[0],
        s[1],
        s[2],
    ]
}

/// Writes a trace with bands: the header row, then one row per band. A
/// value that is not finite is refused (`InvalidData`).
pub fn write_bands(mut w: impl Write, bands: &[Band]) -> io::Result<()> {
    writeln!(w, "{}", header())?;
    let mut row = TraceWriter::body(Vec::with_capacity(512), TraceFormat::Csv);
    for b in bands {
        row.get_mut().clear();
        row.write_values(&file_values(&b.sample()))?;
        let line = row.get_mut();
        line.pop(); // the newline
        for (name, v) in SD_NAMES.iter().zip(sd_file_values(b)) {
            if !v.is_finite() {
                return Err(crate::numbers::non_finite(
                    &format!("{name} at time {}", b.time),
                    v,
                ));
            }
            line.push(b',');
            crate::numbers::push_f64(line, v);
        }
        line.push(b'\n');
        w.write_all(line)?;
    }
    w.flush()
}

/// Reads a trace that may carry bands: a [trace with bands](self) (the 25
/// columns of [`header`]) or a plain trace in either layout, which it hands
/// to [`RawTraceReader`] unchanged (same values, same checks, same
/// messages). It is told by its header row: a csv header whose 17th name
/// starts with `sd_` is one with bands, and must then be [`header`]'s
/// names exactly (any case).
///
/// Each row of a file with bands is checked as a trace's (finite numbers,
/// time strictly increasing) and each standard deviation must be at or
/// above zero; an error names the file and line. After an error it yields
/// nothing more.
pub struct BandsReader<R> {
    inner: Inner<R>,
}

enum Inner<R> {
    // Boxed: a report-layout header holds 63 error terms.
    Plain(Box<RawTraceReader<R>>),
    Bands {
        lines: LineReader<R>,
        prev: Option<f64>,
        sample_line: u64,
        done: bool,
    },
}

impl<R: BufRead> BandsReader<R> {
    /// Reads the header of the trace in `r` (called `name` in messages). A
    /// file with a header and no samples is fine.
    pub fn new(r: R, name: &str) -> Result<BandsReader<R>, FormatError> {
        let mut lines = LineReader::new(r, name);
        if lines.next_data_line()? && has_sd_columns(lines.text()) {
            check_labels(&lines, &header_names(), &header())?;
            return Ok(BandsReader {
                inner: Inner::Bands {
                    lines,
                    prev: None,
                    sample_line: 0,
                    done: false,
                },
            });
        }
        // Not a trace with bands (or nothing at all): the plain reader
        // sees the file from its first data line, as if it had opened it.
        lines.unread();
        Ok(BandsReader {
            inner: Inner::Plain(Box::new(RawTraceReader::from_lines(lines)?)),
        })
    }

    /// True if the file carries the [`SD_NAMES`] columns.
    pub fn has_bands(&self) -> bool {
        matches!(self.inner, Inner::Bands { .. })
    }

    /// The layout of the file (a file with bands is csv).
    pub fn format(&self) -> TraceFormat {
        match &self.inner {
            Inner::Plain(r) => r.format(),
            Inner::Bands { .. } => TraceFormat::Csv,
        }
    }

    /// The report layout's header block (`None` for csv).
    pub fn report_header(&self) -> Option<&ReportHeader> {
        match &self.inner {
            Inner::Plain(r) => r.report_header(),
            Inner::Bands { .. } => None,
        }
    }

    /// The 1-based line of the last sample read (0 before the first).
    pub fn sample_line(&self) -> u64 {
        match &self.inner {
            Inner::Plain(r) => r.sample_line(),
            Inner::Bands { sample_line, .. } => *sample_line,
        }
    }

    /// Reads the next sample: its 16 trace values (file order and units,
    /// as [`RawTraceReader::read_values`]) into `values` and, in a file
    /// with bands, its standard deviations ([`SD_NAMES`] order, file
    /// units) into `sd`; a plain trace leaves `sd` as it was. `Ok(false)`
    /// at the end of the file (or after an error).
    pub fn read_values(
        &mut self,
        values: &mut [f64; 16],
        sd: &mut [f64; QUANTITIES],
    ) -> Result<bool, FormatError> {
        let (lines, prev, sample_line, done) = match &mut self.inner {
            Inner::Plain(r) => return r.read_values(values),
            Inner::Bands {
                lines,
                prev,
                sample_line,
                done,
            } => (lines, prev, sample_line, done),
        };
        if *done {
            return Ok(false);
        }
        let r = read_band_row(lines, prev, values, sd);
        if matches!(r, Ok(true)) {
            *sample_line = lines.line_number();
        } else {
            *done = true;
        }
        r
    }
}

/// The 25 column names of [`header`].
fn header_names() -> [&'static str; BAND_COLUMNS] {
    let mut names = [""; BAND_COLUMNS];
    for (slot, name) in names.iter_mut().zip(TRACE_NAMES.iter().chain(&SD_NAMES)) {
        *slot = name;
    }
    names
}

/// True if `line` is a csv trace header with more than the 16 names, the
/// first of the extra ones an `sd_` column.
fn has_sd_columns(line: &str) -> bool {
    line.split(|c: char| c == ',' || c.is_ascii_whitespace())
        .filter(|t| !t.is_empty())
        .nth(TRACE_NAMES.len())
        .and_then(|t| t.get(..3))
        .is_some_and(|p| p.eq_ignore_ascii_case("sd_"))
}

/// One row of a file with bands, checked.
fn read_band_row<R: BufRead>(
    lines: &mut LineReader<R>,
    prev: &mut Option<f64>,
    values: &mut [f64; 16],
    sd: &mut [f64; QUANTITIES],
) -> Result<bool, FormatError> {
    if !lines.next_data_line()? {
        return Ok(false);
    }
    let mut row = [0.0; BAND_COLUMNS];
    parse_row(lines.text(), &mut row, header).map_err(|k| lines.error(k))?;
    let time = row[0];
    if let Some(previous) = *prev {
        // Finite here, so `<=` is the exact negation of "increases".
        if time <= previous {
            return Err(lines.error(ParseError::TimeNotIncreasing { time, previous }));
        }
    }
    *prev = Some(time);
    for (i, (name, &v)) in SD_NAMES.iter().zip(&row[16..]).enumerate() {
        // A standard deviation below zero is no standard deviation (NaN
        // and infinities were refused as numbers already).
        if v < 0.0 {
            return Err(lines.error(ParseError::Unexpected {
                expected: format!(
                    "field {} ({name}): a standard deviation at or above zero",
                    16 + i + 1
                ),
                found: crate::fmt_f64(v),
            }));
        }
    }
    values.copy_from_slice(&row[..16]);
    sd.copy_from_slice(&row[16..]);
    Ok(true)
}

/// The header of the criteria file (`napfld --covariance --criteria`).
pub const CRITERIA_HEADER: &str = "criterion,nominal,sd,draws";

/// Writes the criteria file: one row per criterion of
/// `nap_core::criteria::SUMMARY_FIELDS` (after `record`): its name, its
/// value on the nominal correction, its sample standard deviation over the
/// draws, and the number of draws.
pub fn write_criteria(
    mut w: impl Write,
    nominal: &nap_core::criteria::Summary,
    draws: &[nap_core::criteria::Summary],
) -> io::Result<()> {
    use nap_core::criteria::SUMMARY_FIELDS;
    writeln!(w, "{CRITERIA_HEADER}")?;
    let values: Vec<[f64; nap_core::criteria::VALUES]> = draws.iter().map(|d| d.values()).collect();
    for (i, (name, v)) in SUMMARY_FIELDS[1..].iter().zip(nominal.values()).enumerate() {
        let column: Vec<f64> = values.iter().map(|d| d[i]).collect();
        let sd = nap_core::bands::sample_sd(&column);
        for x in [v, sd] {
            if !x.is_finite() {
                return Err(crate::numbers::non_finite(name, x));
            }
        }
        writeln!(
            w,
            "{name},{},{},{}",
            crate::fmt_f64(v),
            crate::fmt_f64(sd),
            draws.len()
        )?;
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nap_core::Vec6;

    #[test]
    fn a_row_is_the_trace_row_then_the_sds_in_file_units() {
        let b = Band {
            time: 0.5,
            nominal: [1.0, 2.0, 3.0, G, 2.0 * G, -G, 0.1, 0.2, 0.3],
            sd: [10.0, 20.0, 30.0, 0.5 * G, G, 2.0 * G, 0.01, 0.02, 0.03],
            measured: Vec6::new(4.0, 5.0, 6.0, G, 0.0, 0.0),
        };
        let mut out = Vec::new();
        write_bands(&mut out, &[b]).unwrap();
        let text = String::from_utf8(out).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next().unwrap(),
            "time,wx,wy,wz,rx,ry,rz,wdotx,wdoty,wdotz,qdotx,qdoty,qdotz,gdotx,gdoty,gdotz,\
             sd_wx,sd_wy,sd_wz,sd_rx,sd_ry,sd_rz,sd_wdotx,sd_wdoty,sd_wdotz"
        );
        // File order: time, w, linear (g), angular, then the measured
        // linear (qdot, g: AL..CL of `measured` over G) and angular (gdot).
        assert_eq!(
            lines.next().unwrap(),
            "0.5,0.1,0.2,0.3,1.0,2.0,-1.0,1.0,2.0,3.0,1.0,0.0,0.0,4.0,5.0,6.0,\
             0.01,0.02,0.03,0.5,1.0,2.0,10.0,20.0,30.0"
        );
        assert_eq!(lines.next(), None);
    }

    /// A file with bands, its rows as given.
    fn banded(rows: &[&str]) -> String {
        let mut s = header();
        s.push('\n');
        for r in rows {
            s.push_str(r);
            s.push('\n');
        }
        s
    }

    const ROW0: &str = "0.0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,\
                        0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9";
    const ROW1: &str = "0.001,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,0,0,0,0,0,0,0,0,0";

    #[test]
    fn a_written_trace_with_bands_reads_back_as_written() {
        let b = Band {
            time: 0.5,
            nominal: [1.0, 2.0, 3.0, G, 2.0 * G, -G, 0.1, 0.2, 0.3],
            sd: [10.0, 20.0, 30.0, 0.5 * G, G, 2.0 * G, 0.01, 0.02, 0.03],
            measured: Vec6::new(4.0, 5.0, 6.0, G, 0.0, 0.0),
        };
        let mut out = Vec::new();
        write_bands(&mut out, std::slice::from_ref(&b)).unwrap();
        let mut r = BandsReader::new(&out[..], "b.csv").unwrap();
        assert!(r.has_bands());
        let (mut v, mut sd) = ([0.0; 16], [0.0; QUANTITIES]);
        assert!(r.read_values(&mut v, &mut sd).unwrap());
        assert_eq!(r.sample_line(), 2);
        assert_eq!(v, file_values(&b.sample()));
        assert_eq!(sd, sd_file_values(&b));
        assert!(!r.read_values(&mut v, &mut sd).unwrap());
    }

    #[test]
    fn a_plain_trace_reads_as_the_trace_reader_reads_it() {
        let text = format!(
            "# note\n{}\n0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15\n",
            TRACE_NAMES.join(",")
        );
        let mut r = BandsReader::new(text.as_bytes(), "p.csv").unwrap();
        assert!(!r.has_bands());
        let (mut v, mut sd) = ([0.0; 16], [-1.0; QUANTITIES]);
        assert!(r.read_values(&mut v, &mut sd).unwrap());
        let expected: Vec<f64> = (0..16).map(f64::from).collect();
        assert_eq!(v.to_vec(), expected);
        assert_eq!(sd, [-1.0; QUANTITIES], "a plain trace leaves sd alone");
        assert_eq!(r.sample_line(), 3);
        // And its errors are the trace reader's, word for word.
        let bad = format!("{}\n0,1,2\n", TRACE_NAMES.join(","));
        let mine = BandsReader::new(bad.as_bytes(), "p.csv")
            .unwrap()
            .read_values(&mut v, &mut sd)
            .unwrap_err();
        let theirs = RawTraceReader::new(bad.as_bytes(), "p.csv")
            .unwrap()
            .read_values(&mut v)
            .unwrap_err();
        assert_eq!(mine.to_string(), theirs.to_string());
        let e = BandsReader::new(&b"time,wx\n"[..], "h.csv").err().unwrap();
        let f = RawTraceReader::new(&b"time,wx\n"[..], "h.csv")
            .err()
            .unwrap();
        assert_eq!(e.to_string(), f.to_string());
    }

    #[test]
    fn a_negative_or_nan_sd_and_a_wrong_header_are_refused_at_their_line() {
        let (mut v, mut sd) = ([0.0; 16], [0.0; QUANTITIES]);
        let neg = ROW1.replace(",0,0,0,0,0,0,0,0,0", ",0,-0.5,0,0,0,0,0,0,0");
        let text = banded(&[ROW0, &neg]);
        let mut r = BandsReader::new(text.as_bytes(), "n.csv").unwrap();
        assert!(r.read_values(&mut v, &mut sd).unwrap());
        let e = r.read_values(&mut v, &mut sd).unwrap_err();
        assert_eq!(
            e.to_string(),
            "n.csv:3: expected field 18 (sd_wy): a standard deviation at or above zero, \
             found -0.5"
        );
        assert!(
            !r.read_values(&mut v, &mut sd).unwrap(),
            "nothing after an error"
        );
        let nan = ROW1.replace(",0,0,0,0,0,0,0,0,0", ",0,0,0,0,0,0,0,0,NaN");
        let text = banded(&[&nan]);
        let e = BandsReader::new(text.as_bytes(), "n.csv")
            .unwrap()
            .read_values(&mut v, &mut sd)
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "n.csv:2: field 25: expected a finite number, found \"NaN\""
        );
        let short = banded(&["0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15"]);
        let e = BandsReader::new(short.as_bytes(), "s.csv")
            .unwrap()
            .read_values(&mut v, &mut sd)
            .unwrap_err();
        assert!(
            e.to_string().starts_with("s.csv:2: expected 25 numbers"),
            "{e}"
        );
        let back = banded(&[ROW1, ROW0]);
        let mut r = BandsReader::new(back.as_bytes(), "t.csv").unwrap();
        assert!(r.read_values(&mut v, &mut sd).unwrap());
        let e = r.read_values(&mut v, &mut sd).unwrap_err();
        assert!(e.to_string().starts_with("t.csv:3: time 0"), "{e}");
        let wrong = header().replace("sd_wz", "sd_zz");
        let e = BandsReader::new(format!("{wrong}\n").as_bytes(), "w.csv")
            .err()
            .unwrap();
        assert!(e.to_string().contains("\"sd_zz\" as column 19"), "{e}");
    }

    #[test]
    fn each_sd_belongs_to_its_column() {
        for (i, name) in SD_NAMES.iter().enumerate() {
            let column = TRACE_NAMES[SD_COLUMN[i]];
            assert_eq!(*name, format!("sd_{column}"));
            assert_eq!(sd_index(column), Some(i));
        }
        for none in ["time", "qdotx", "gdotz", "sd_wx"] {
            assert_eq!(sd_index(none), None, "{none}");
        }
    }

    #[test]
    fn a_non_finite_sd_is_an_error() {
        let b = Band {
            time: 0.0,
            nominal: [0.0; QUANTITIES],
            sd: [f64::NAN; QUANTITIES],
            measured: Vec6::zeros(),
        };
        let e = write_bands(Vec::new(), &[b]).unwrap_err();
        assert!(e.to_string().contains("sd_wx"), "{e}");
    }
}
