//! Trace files (DESIGN.md "Trace file"): naplab's and napfld's output,
//! napfld's and conv's input.
//!
//! A sample holds the report's 16 parameters (Table 1) in this file order:
//!
//! ```text
//! time  wx wy wz  rx ry rz  wdotx wdoty wdotz  qdotx qdoty qdotz  gdotx gdoty gdotz
//! ```
//!
//! Linear accelerations (`r*`, `q*`) are in g in the file, as the report
//! printed them (NAPLABG divides by GC before its WRITE), and in in/s^2 in a
//! [`TraceSample`]. Note the two orders: the file puts the linear `r*`
//! before the angular `wdot*`, while a [`TraceSample`]'s six-vectors are
//! angular first: `truth = [wdotx wdoty wdotz rx ry rz]` and
//! `measured = [gdotx gdoty gdotz qdotx qdoty qdotz]`.
//!
//! Two layouts, told apart by their first line:
//!
//! * [`TraceFormat::Csv`]: the header row `time,wx,...,gdotz`, then one
//!   comma-separated row per sample.
//! * [`TraceFormat::Report`]: NAPLABG's output (Appendix C): the label line
//!   `STIME DTIME FTIME R`, those four numbers, the nine error-term rows, a
//!   blank line and four label lines, then four lines per sample
//!   (`TIME` / `WX WY WZ` / `RX RY RZ WDOTX WDOTY WDOTZ` /
//!   `QDOTX QDOTY QDOTZ GDOTX GDOTY GDOTZ`), so that a reader of the report's
//!   files (NAPFLDEUL's "NAPLAB input", CONV) finds what it expects. Every
//!   line starts with one blank, FORTRAN's `1X` carriage control.
//!
//! Readers stream: they hold one line at a time, however long the file. They
//! skip blank lines and `#`/`*` comment lines anywhere, so that a tool may
//! put provenance in front of a trace.

use crate::error::{quote, FormatError, ParseError};
use crate::erterm::row_names;
use crate::input::InputText;
use crate::numbers::{non_finite, parse_numbers_into, parse_row, push_f64, LineReader};
use crate::pipeline::ParallelWrite;
use crate::rows::{RowText, Rows};
use nap_core::constants::G;
use nap_core::{Arms, ErrorTerms, TimeGrid, TraceSample, Vec3, Vec6};
use std::io::{self, BufRead, Write};
use std::sync::Arc;

/// The 16 parameter names in file order (the csv header, and conv's menu:
/// index `i + 1` is `TRACE_NAMES[i]`).
pub const TRACE_NAMES: [&str; 16] = [
    "time", "wx", "wy", "wz", "rx", "ry", "rz", "wdotx", "wdoty", "wdotz", "qdotx", "qdoty",
    "qdotz", "gdotx", "gdoty", "gdotz",
];

/// The report layout's four lines per sample, as ranges of [`TRACE_NAMES`]
/// (NAPLABG's four `WRITE(2,370)` of a sample; its labels are these names
/// in upper case).
const GROUPS: [(usize, usize); 4] = [(0, 1), (1, 4), (4, 10), (10, 16)];

/// True for the columns that hold a linear acceleration (in g in the file).
pub const fn is_linear(column: usize) -> bool {
    matches!(column, 4..=6 | 10..=12)
}

/// Which layout a trace file has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TraceFormat {
    /// A header row and one comma-separated row per sample.
    #[default]
    Csv,
    /// NAPLABG's layout of Appendix C.
    Report,
}

impl TraceFormat {
    /// Which layout a trace whose first non-comment line is `line` has:
    /// `Csv` if its first word is `time`, `Report` if it is `STIME` (either
    /// case). `None` means the line starts no trace (it may be a sample row
    /// of a 7-column experimental file).
    pub fn detect(line: &str) -> Option<TraceFormat> {
        let first = line
            .split(|c: char| c == ',' || c.is_ascii_whitespace())
            .find(|t| !t.is_empty())?;
        if first.eq_ignore_ascii_case("time") {
            Some(TraceFormat::Csv)
        } else if first.eq_ignore_ascii_case("stime") {
            Some(TraceFormat::Report)
        } else {
            None
        }
    }
}

/// What the report layout prints before the samples: the run's times, the
/// moment arm(s) and the error-term matrix (naplab's; napfld, which has no
/// error terms, leaves them out and zeros are printed, as the layout has no
/// way to say "none").
#[derive(Debug, Clone, PartialEq)]
pub struct ReportHeader {
    /// STIME (s).
    pub stime: f64,
    /// DTIME (s).
    pub dtime: f64,
    /// FTIME (s).
    pub ftime: f64,
    /// Moment arm(s) (inches): the report's R, or R1 R2 R3 when they differ.
    pub arms: Arms,
    /// The nine error-term rows, if known.
    pub rows: Option<[[f64; 7]; 9]>,
}

impl ReportHeader {
    /// A header without error terms.
    pub fn new(stime: f64, dtime: f64, ftime: f64, arms: Arms) -> ReportHeader {
        ReportHeader {
            stime,
            dtime,
            ftime,
            arms,
            rows: None,
        }
    }

    /// The header of a run of the package `e` on `grid` (naplab's, and a
    /// calibration campaign's records): the error-term matrix and arms, and
    /// the run's STIME, DTIME, FTIME (its first time, step and last time).
    /// The report's layout holds the nine rows of a 3-2-2-2 package; for
    /// another layout's package the rows are left out.
    pub fn of_run(e: &ErrorTerms, grid: &TimeGrid) -> ReportHeader {
        ReportHeader {
            stime: grid.start,
            dtime: grid.dt,
            ftime: grid.t(grid.steps),
            arms: e.arms,
            rows: e
                .rows
                .as_slice()
                .try_into()
                .ok()
                .filter(|_| e.layout.is_nap_3222()),
        }
    }
}

/// A sample's 16 values in file order and file units (linear in g).
#[inline]
pub fn file_values(s: &TraceSample) -> [f64; 16] {
    let (t, m) = (&s.truth, &s.measured);
    [
        s.time,
        s.w.x,
        s.w.y,
        s.w.z,
        t[3] / G,
        t[4] / G,
        t[5] / G,
        t[0],
        t[1],
        t[2],
        m[3] / G,
        m[4] / G,
        m[5] / G,
        m[0],
        m[1],
        m[2],
    ]
}

/// The sample of 16 values in file order and file units (inverse of
/// [`file_values`], up to the rounding of the g conversion).
#[inline]
pub fn sample_from_file_values(v: &[f64; 16]) -> TraceSample {
    TraceSample {
        time: v[0],
        w: Vec3::new(v[1], v[2], v[3]),
        truth: Vec6::new(v[7], v[8], v[9], v[4] * G, v[5] * G, v[6] * G),
        measured: Vec6::new(v[13], v[14], v[15], v[10] * G, v[11] * G, v[12] * G),
    }
}

/// Writes a trace, sample by sample, in either layout. Numbers are in
/// shortest round-trip form; nothing is allocated per sample. `W` should be
/// buffered ([`crate::output::Output`] is): each sample is one `write_all`.
pub struct TraceWriter<W: Write> {
    w: W,
    format: TraceFormat,
    line: Vec<u8>,
}

impl<W: Write> TraceWriter<W> {
    /// A writer of `format` that writes the layout's header at once (the csv
    /// header row, or the report's header block from `header`; csv ignores
    /// `header`), so that a run of zero samples still gives a readable file.
    pub fn new(mut w: W, format: TraceFormat, header: &ReportHeader) -> io::Result<TraceWriter<W>> {
        match format {
            TraceFormat::Csv => {
                w.write_all(TRACE_NAMES.join(",").as_bytes())?;
                w.write_all(b"\n")?;
            }
            TraceFormat::Report => write_report_header(&mut w, header)?,
        }
        Ok(TraceWriter {
            w,
            format,
            line: Vec::with_capacity(512),
        })
    }

    /// A writer of samples only, without the layout's header: for
    /// formatting batches of a trace on several threads into buffers that
    /// are written, in order, after a header written by [`TraceWriter::new`].
    pub fn body(w: W, format: TraceFormat) -> TraceWriter<W> {
        TraceWriter {
            w,
            format,
            line: Vec::with_capacity(512),
        }
    }

    /// The underlying writer (for a [`TraceWriter::body`] over a buffer).
    pub fn get_mut(&mut self) -> &mut W {
        &mut self.w
    }

    /// The layout being written.
    pub fn format(&self) -> TraceFormat {
        self.format
    }

    /// Writes one sample (linear accelerations converted to g).
    #[inline]
    pub fn write(&mut self, s: &TraceSample) -> io::Result<()> {
        self.write_values(&file_values(s))
    }

    /// Writes one sample given as its 16 values in file order and file
    /// units. A value that is not finite is refused (`InvalidData`): the
    /// readers would reject the file.
    pub fn write_values(&mut self, v: &[f64; 16]) -> io::Result<()> {
        self.line.clear();
        push_values(self.format, v, None, &mut self.line)?;
        self.w.write_all(&self.line)
    }

    /// Flushes and returns the underlying writer.
    pub fn finish(mut self) -> io::Result<W> {
        self.w.flush()?;
        Ok(self.w)
    }
}

/// Appends one sample given as its 16 values in file order and file units
/// to `out`, in `format`'s layout. Where `text` (a chunk of napfld's input
/// and a row of it) holds a kept token for a column, the token is copied:
/// it is the text the number would be formatted as ([`crate::rows`]). A
/// value that is not finite is refused (`InvalidData`): the readers would
/// reject the file.
#[inline]
fn push_values(
    format: TraceFormat,
    v: &[f64; 16],
    text: Option<(&[u8], &RowText)>,
    out: &mut Vec<u8>,
) -> io::Result<()> {
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(non_finite(
            &format!("{} at time {}", TRACE_NAMES[i], v[0]),
            v[i],
        ));
    }
    // The token of a file column: the time, then q* (m[3..6], tokens
    // 4..=6) and gdot* (m[0..3], tokens 1..=3).
    let cell = |out: &mut Vec<u8>, col: usize| {
        let k = match col {
            0 => Some(0),
            10..=12 => Some(col - 6),
            13..=15 => Some(col - 12),
            _ => None,
        };
        match k.zip(text).and_then(|(k, (b, t))| t.token(b, k)) {
            Some(token) => out.extend_from_slice(token),
            None => push_f64(out, v[col]),
        }
    };
    match format {
        TraceFormat::Csv => {
            cell(out, 0);
            for &x in &v[1..10] {
                out.push(b',');
                push_f64(out, x);
            }
            match text.and_then(|(b, t)| t.tail(b)) {
                Some(tail) => {
                    out.push(b',');
                    out.extend_from_slice(tail);
                }
                None => {
                    for col in 10..16 {
                        out.push(b',');
                        cell(out, col);
                    }
                }
            }
            out.push(b'\n');
        }
        TraceFormat::Report => {
            for (a, b) in GROUPS {
                for col in a..b {
                    out.push(b' ');
                    cell(out, col);
                }
                out.push(b'\n');
            }
        }
    }
    Ok(())
}

/// A sample on its way to a formatter, with the input row whose text it
/// may copy: the chunk travels with the first row of a batch that uses it.
pub struct TraceRow {
    sample: TraceSample,
    text: Option<(Option<Arc<Rows>>, u32)>,
}

/// A trace writer whose samples are formatted on worker threads and
/// written in order ([`ParallelWrite`]): formatting a trace's numbers costs
/// more than computing them. With [`TraceSink::copy_text_of`] it copies
/// the text of napfld's input for the time and measured values a row
/// carries through unchanged.
pub struct TraceSink<W: Write + Send + 'static> {
    out: ParallelWrite<TraceRow, W>,
    text: Option<TextCursor>,
}

/// Where the writer stands in the input's chunks.
struct TextCursor {
    chunks: InputText,
    chunk: Option<Arc<Rows>>,
    next: usize,
    /// The current chunk travels with the current batch already.
    sent: bool,
}

impl TextCursor {
    /// The row of the input that `s` carries through unchanged (its time
    /// and measured values, bit for bit), if it has kept text; the chunk
    /// goes along when the batch does not have it yet.
    fn find(&mut self, s: &TraceSample, batch_start: bool) -> Option<(Option<Arc<Rows>>, u32)> {
        loop {
            if self.chunk.is_none() {
                self.chunk = Some(self.chunks.pop()?);
                self.next = 0;
                self.sent = false;
            }
            let c = self.chunk.as_ref()?;
            while c.rows.get(self.next).is_some_and(|r| r.t < s.time) {
                self.next += 1;
            }
            let Some(r) = c.rows.get(self.next) else {
                self.chunk = None;
                continue;
            };
            let same = r.t.to_bits() == s.time.to_bits()
                && r.m
                    .iter()
                    .zip(s.measured.iter())
                    .all(|(a, b)| a.to_bits() == b.to_bits());
            if !same || r.text.keep == 0 {
                return None;
            }
            let send = batch_start || !self.sent;
            self.sent = true;
            return Some((send.then(|| c.clone()), u32::try_from(self.next).ok()?));
        }
    }
}

impl<W: Write + Send + 'static> TraceSink<W> {
    /// Copies, from now on, the text of napfld's input `text` where a
    /// sample carries an input row through unchanged.
    pub fn copy_text_of(&mut self, text: InputText) {
        self.text = Some(TextCursor {
            chunks: text,
            chunk: None,
            next: 0,
            sent: false,
        });
    }

    /// Queues one sample.
    pub fn write(&mut self, sample: TraceSample) -> io::Result<()> {
        let batch_start = self.out.at_batch_start();
        let text = self
            .text
            .as_mut()
            .and_then(|t| t.find(&sample, batch_start));
        self.out.write(TraceRow { sample, text })
    }

    /// Formats and writes what is left; returns the output.
    pub fn finish(self) -> io::Result<W> {
        self.out.finish()
    }
}

/// A trace writer whose samples are formatted on `threads` worker threads
/// and written in order ([`TraceSink`]). The layout's header is written at
/// once.
pub fn parallel_trace_writer<W: Write + Send + 'static>(
    mut out: W,
    format: TraceFormat,
    header: &ReportHeader,
    threads: usize,
) -> io::Result<TraceSink<W>> {
    TraceWriter::new(&mut out, format, header)?;
    let out = ParallelWrite::spawn(
        out,
        threads,
        || (),
        move |_, batch: &[TraceRow], bytes| {
            // Straight into the batch's buffer.
            let mut chunk: Option<&Rows> = None;
            for row in batch {
                let text = row.text.as_ref().and_then(|(c, i)| {
                    if let Some(c) = c {
                        chunk = Some(c);
                    }
                    let c = chunk?;
                    Some((&c.bytes[..], &c.rows.get(*i as usize)?.text))
                });
                push_values(format, &file_values(&row.sample), text, bytes)?;
            }
            Ok(())
        },
    )?;
    Ok(TraceSink { out, text: None })
}

/// The report layout's header block (NAPLABG FORMATs 360-420).
fn write_report_header(w: &mut impl Write, h: &ReportHeader) -> io::Result<()> {
    let a = h.arms.0;
    let (label, values): (&str, Vec<f64>) = if h.arms.is_equal() {
        ("STIME DTIME FTIME R", vec![h.stime, h.dtime, h.ftime, a[0]])
    } else {
        (
            "STIME DTIME FTIME R1 R2 R3",
            vec![h.stime, h.dtime, h.ftime, a[0], a[1], a[2]],
        )
    };
    writeln!(w, " {label}")?;
    write_spaced(w, &values)?;
    for row in &h.rows.unwrap_or([[0.0; 7]; 9]) {
        write_spaced(w, row)?;
    }
    // FORMAT 380: the blank line, then 390-420: the four labels.
    writeln!(w)?;
    for (a, b) in GROUPS {
        let labels: Vec<String> = TRACE_NAMES[a..b]
            .iter()
            .map(|n| n.to_ascii_uppercase())
            .collect();
        writeln!(w, " {}", labels.join(" "))?;
    }
    Ok(())
}

/// A header line of the report layout: each number after one blank.
fn write_spaced(w: &mut impl Write, values: &[f64]) -> io::Result<()> {
    for &v in values {
        if !v.is_finite() {
            return Err(non_finite("a report header value", v));
        }
        w.write_all(b" ")?;
        crate::numbers::write_f64(w, v)?;
    }
    w.write_all(b"\n")
}

/// Reads a trace as the raw 16 values of each sample, in file order and
/// file units, exactly as written (conv echoes a column through this without
/// a g -> in/s^2 -> g round trip). Checks the layout, the column counts, that
/// every value is a finite number and that time strictly increases. After an
/// error it yields nothing more.
pub struct RawTraceReader<R> {
    lines: LineReader<R>,
    format: TraceFormat,
    header: Option<ReportHeader>,
    prev: Option<f64>,
    sample_line: u64,
    done: bool,
}

impl<R: BufRead> RawTraceReader<R> {
    /// Reads the header of the trace in `r` (called `name` in messages) and
    /// detects its layout. A file with a header and no samples is fine.
    pub fn new(r: R, name: &str) -> Result<RawTraceReader<R>, FormatError> {
        RawTraceReader::from_lines(LineReader::new(r, name))
    }

    /// As [`RawTraceReader::new`], from a line reader that may have a line
    /// pushed back.
    pub fn from_lines(mut lines: LineReader<R>) -> Result<RawTraceReader<R>, FormatError> {
        if !lines.next_data_line()? {
            return Err(lines.error(ParseError::UnexpectedEof {
                expected: format!(
                    "a trace: the header row {} or the report's label line STIME DTIME FTIME R",
                    TRACE_NAMES.join(",")
                ),
            }));
        }
        let format = TraceFormat::detect(lines.text()).ok_or_else(|| {
            lines.error(ParseError::Unexpected {
                expected: format!(
                    "a trace: the header row {} or the report's label line STIME DTIME FTIME R",
                    TRACE_NAMES.join(",")
                ),
                found: format!("{:?}", quote(lines.text())),
            })
        })?;
        let header = match format {
            TraceFormat::Csv => {
                check_labels(&lines, &TRACE_NAMES, &TRACE_NAMES.join(","))?;
                None
            }
            TraceFormat::Report => Some(read_report_header(&mut lines)?),
        };
        Ok(RawTraceReader {
            lines,
            format,
            header,
            prev: None,
            sample_line: 0,
            done: false,
        })
    }

    /// The line reader, positioned after the header (or the last sample
    /// read): to read the samples another way ([`crate::rows`]).
    pub(crate) fn into_lines(self) -> LineReader<R> {
        self.lines
    }

    /// The layout of the file.
    pub fn format(&self) -> TraceFormat {
        self.format
    }

    /// The report layout's header block (`None` for csv).
    pub fn report_header(&self) -> Option<&ReportHeader> {
        self.header.as_ref()
    }

    /// The display name of the input.
    pub fn name(&self) -> &str {
        self.lines.name()
    }

    /// The 1-based line of the last sample read: its row, or in the report
    /// layout its TIME line (0 before the first sample).
    pub fn sample_line(&self) -> u64 {
        self.sample_line
    }

    /// Reads the next sample into `out`; `Ok(false)` at the end of the file
    /// (or after an error).
    pub fn read_values(&mut self, out: &mut [f64; 16]) -> Result<bool, FormatError> {
        if self.done {
            return Ok(false);
        }
        let r = self.read_inner(out);
        if !matches!(r, Ok(true)) {
            self.done = true;
        }
        r
    }

    fn read_inner(&mut self, out: &mut [f64; 16]) -> Result<bool, FormatError> {
        match self.format {
            TraceFormat::Csv => {
                if !self.lines.next_data_line()? {
                    return Ok(false);
                }
                parse_row(self.lines.text(), out, || TRACE_NAMES.join(","))
                    .map_err(|k| self.lines.error(k))?;
                self.sample_line = self.lines.line_number();
                self.check_time(out[0])?;
            }
            TraceFormat::Report => {
                for (g, (a, b)) in GROUPS.into_iter().enumerate() {
                    if !self.lines.next_data_line()? {
                        if g == 0 {
                            return Ok(false);
                        }
                        return Err(self.lines.error(ParseError::UnexpectedEof {
                            expected: format!(
                                "the {} line of the sample at time {}",
                                upper_labels(a, b),
                                out[0]
                            ),
                        }));
                    }
                    parse_row(self.lines.text(), &mut out[a..b], || upper_labels(a, b))
                        .map_err(|k| self.lines.error(k))?;
                    if g == 0 {
                        self.sample_line = self.lines.line_number();
                        // Checked on the TIME line, so the message names it.
                        self.check_time(out[0])?;
                    }
                }
            }
        }
        Ok(true)
    }

    fn check_time(&mut self, t: f64) -> Result<(), FormatError> {
        if let Some(previous) = self.prev {
            // Values are finite here, so `<=` is the exact negation of
            // "increases".
            if t <= previous {
                return Err(self
                    .lines
                    .error(ParseError::TimeNotIncreasing { time: t, previous }));
            }
        }
        self.prev = Some(t);
        Ok(())
    }
}

impl<R: BufRead> Iterator for RawTraceReader<R> {
    type Item = Result<[f64; 16], FormatError>;

    fn next(&mut self) -> Option<Self::Item> {
        let mut v = [0.0; 16];
        self.read_values(&mut v)
            .map(|more| more.then_some(v))
            .transpose()
    }
}

/// `TRACE_NAMES[a..b]` in upper case, blank-separated (a report label line).
fn upper_labels(a: usize, b: usize) -> String {
    TRACE_NAMES[a..b]
        .iter()
        .map(|n| n.to_ascii_uppercase())
        .collect::<Vec<_>>()
        .join(" ")
}

/// Checks that the current line holds exactly the words `want` (either
/// case; separated by commas and/or blanks).
pub(crate) fn check_labels<R: BufRead>(
    lines: &LineReader<R>,
    want: &[&str],
    expected: &str,
) -> Result<(), FormatError> {
    let got: Vec<&str> = lines
        .text()
        .split(|c: char| c == ',' || c.is_ascii_whitespace())
        .filter(|t| !t.is_empty())
        .collect();
    // The message names the first column that differs, not the line's start:
    // a 16-name header cut to a quotable length would stop before it.
    let differs = want
        .iter()
        .zip(&got)
        .position(|(w, g)| !g.eq_ignore_ascii_case(w));
    // The names as the expected line spells them (upper case in the report
    // layout).
    let shown: Vec<&str> = expected
        .split(|c: char| c == ',' || c.is_ascii_whitespace())
        .filter(|t| !t.is_empty())
        .collect();
    let name = |i: usize| shown.get(i).copied().unwrap_or(want[i]);
    let found = match differs {
        Some(i) => format!(
            "{:?} as column {}, where {} belongs",
            quote(got[i]),
            i + 1,
            name(i)
        ),
        None if got.len() < want.len() => format!(
            "{:?}: {} columns of {}, without {}",
            quote(lines.text().trim()),
            got.len(),
            want.len(),
            name(got.len())
        ),
        None if got.len() > want.len() => format!(
            "{} columns of {}: {:?} after {}",
            got.len(),
            want.len(),
            quote(got[want.len()]),
            name(want.len() - 1)
        ),
        None => return Ok(()),
    };
    Err(lines.error(ParseError::Unexpected {
        expected: format!("the label line {expected}"),
        found,
    }))
}

/// The report layout's header block, after its `STIME ...` label line.
fn read_report_header<R: BufRead>(lines: &mut LineReader<R>) -> Result<ReportHeader, FormatError> {
    let eof = |lines: &LineReader<R>, what: &str| {
        lines.error(ParseError::UnexpectedEof {
            expected: what.to_string(),
        })
    };
    if !lines.next_data_line()? {
        return Err(eof(lines, "the values of STIME DTIME FTIME R"));
    }
    let mut h = [0.0; 6];
    let n = parse_numbers_into(lines.text(), &mut h).map_err(|k| lines.error(k))?;
    let arms = match n {
        4 => Arms::equal(h[3]),
        6 => Arms([h[3], h[4], h[5]]),
        found => return Err(lines.error(ParseError::HeaderCount { found })),
    };
    let mut rows = [[0.0; 7]; 9];
    for (row, sensor) in rows.iter_mut().zip(nap_core::Sensor::ALL) {
        if !lines.next_data_line()? {
            return Err(eof(
                lines,
                &format!(
                    "the error-term row {} of the header",
                    row_names(&sensor.label())
                ),
            ));
        }
        parse_row(lines.text(), row, || row_names(&sensor.label())).map_err(|k| lines.error(k))?;
    }
    for (a, b) in GROUPS {
        let label = upper_labels(a, b);
        if !lines.next_data_line()? {
            return Err(eof(lines, &format!("the label line {label}")));
        }
        check_labels(lines, &TRACE_NAMES[a..b], &label)?;
    }
    Ok(ReportHeader {
        stime: h[0],
        dtime: h[1],
        ftime: h[2],
        arms,
        rows: Some(rows),
    })
}

/// Reads a trace as [`TraceSample`]s (linear accelerations in in/s^2); see
/// [`RawTraceReader`] for the checks.
pub struct TraceReader<R> {
    raw: RawTraceReader<R>,
}

impl<R: BufRead> TraceReader<R> {
    /// Reads the header of the trace in `r` (called `name` in messages).
    pub fn new(r: R, name: &str) -> Result<TraceReader<R>, FormatError> {
        Ok(TraceReader {
            raw: RawTraceReader::new(r, name)?,
        })
    }

    /// A reader of samples over a raw reader.
    pub fn from_raw(raw: RawTraceReader<R>) -> TraceReader<R> {
        TraceReader { raw }
    }

    /// The layout of the file.
    pub fn format(&self) -> TraceFormat {
        self.raw.format()
    }

    /// The report layout's header block (`None` for csv).
    pub fn report_header(&self) -> Option<&ReportHeader> {
        self.raw.report_header()
    }

    /// The line of the last sample read ([`RawTraceReader::sample_line`]).
    pub fn sample_line(&self) -> u64 {
        self.raw.sample_line()
    }
}

impl<R: BufRead> Iterator for TraceReader<R> {
    type Item = Result<TraceSample, FormatError>;

    fn next(&mut self) -> Option<Self::Item> {
        let mut v = [0.0; 16];
        match self.raw.read_values(&mut v) {
            Ok(true) => Some(Ok(sample_from_file_values(&v))),
            Ok(false) => None,
            Err(e) => Some(Err(e)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numbers::tokens;
    use crate::testing::finite;
    use proptest::prelude::*;

    fn count_tokens(line: &str) -> usize {
        tokens(line).count()
    }

    fn sample(t: f64) -> TraceSample {
        TraceSample {
            time: t,
            w: Vec3::new(0.5, -1.0, 2.0),
            truth: Vec6::new(100.0, 200.0, 300.0, G, 2.0 * G, -G),
            measured: Vec6::new(101.0, 199.0, 300.5, 1.5 * G, 0.0, -0.25 * G),
        }
    }

    fn header() -> ReportHeader {
        let mut rows = [[0.0; 7]; 9];
        rows[1][0] = 386.089;
        rows[8][5] = -0.025;
        ReportHeader {
            stime: 0.0,
            dtime: 0.001,
            ftime: 0.1,
            arms: Arms::equal(1.5),
            rows: Some(rows),
        }
    }

    fn write(format: TraceFormat, samples: &[TraceSample]) -> String {
        let mut w = TraceWriter::new(Vec::new(), format, &header()).unwrap();
        for s in samples {
            w.write(s).unwrap();
        }
        String::from_utf8(w.finish().unwrap()).unwrap()
    }

    fn read_all(text: &str) -> Result<Vec<TraceSample>, FormatError> {
        TraceReader::new(text.as_bytes(), "t.csv")?.collect()
    }

    fn err(text: &str) -> String {
        read_all(text).unwrap_err().to_string()
    }

    const CSV_HEADER: &str =
        "time,wx,wy,wz,rx,ry,rz,wdotx,wdoty,wdotz,qdotx,qdoty,qdotz,gdotx,gdoty,gdotz";

    #[test]
    fn csv_layout() {
        let t = write(TraceFormat::Csv, &[sample(0.0), sample(0.001)]);
        assert_eq!(
            t,
            format!(
                "{CSV_HEADER}\n\
                 0.0,0.5,-1.0,2.0,1.0,2.0,-1.0,100.0,200.0,300.0,1.5,0.0,-0.25,101.0,199.0,300.5\n\
                 0.001,0.5,-1.0,2.0,1.0,2.0,-1.0,100.0,200.0,300.0,1.5,0.0,-0.25,101.0,199.0,300.5\n"
            )
        );
    }

    #[test]
    fn report_layout() {
        let t = write(TraceFormat::Report, &[sample(0.0)]);
        let want = " STIME DTIME FTIME R\n \
                    0.0 0.001 0.1 1.5\n \
                    0.0 0.0 0.0 0.0 0.0 0.0 0.0\n \
                    386.089 0.0 0.0 0.0 0.0 0.0 0.0\n"
            .to_string()
            + &" 0.0 0.0 0.0 0.0 0.0 0.0 0.0\n".repeat(6)
            + " 0.0 0.0 0.0 0.0 0.0 -0.025 0.0\n\
               \n TIME\n WX WY WZ\n RX RY RZ WDOTX WDOTY WDOTZ\n \
               QDOTX QDOTY QDOTZ GDOTX GDOTY GDOTZ\n \
               0.0\n 0.5 -1.0 2.0\n 1.0 2.0 -1.0 100.0 200.0 300.0\n \
               1.5 0.0 -0.25 101.0 199.0 300.5\n";
        assert_eq!(t, want);
        // Line counts NAPFLDEUL's reader relies on: 1 + 10 + 5 header lines,
        // four per sample, with 1, 3, 6, 6 numbers.
        let l: Vec<&str> = t.lines().collect();
        assert_eq!(l.len(), 20);
        assert_eq!(
            l[16..].iter().map(|x| count_tokens(x)).collect::<Vec<_>>(),
            [1, 3, 6, 6]
        );
    }

    #[test]
    fn unequal_arms_and_no_error_rows_in_report_header() {
        let h = ReportHeader::new(0.0, 0.001, 0.1, Arms([1.0, 2.0, 3.0]));
        let w = TraceWriter::new(Vec::new(), TraceFormat::Report, &h).unwrap();
        let t = String::from_utf8(w.finish().unwrap()).unwrap();
        assert!(t.starts_with(" STIME DTIME FTIME R1 R2 R3\n 0.0 0.001 0.1 1.0 2.0 3.0\n"));
        let r = TraceReader::new(t.as_bytes(), "x").unwrap();
        assert_eq!(r.format(), TraceFormat::Report);
        let back = r.report_header().unwrap();
        assert_eq!(back.arms, Arms([1.0, 2.0, 3.0]));
        assert_eq!(back.rows, Some([[0.0; 7]; 9]));
    }

    #[test]
    fn both_layouts_read_back() {
        let samples = [sample(0.0), sample(0.001), sample(0.002)];
        for f in [TraceFormat::Csv, TraceFormat::Report] {
            let t = write(f, &samples);
            let r = TraceReader::new(t.as_bytes(), "x").unwrap();
            assert_eq!(r.format(), f);
            let back: Vec<TraceSample> = r.collect::<Result<_, _>>().unwrap();
            assert_eq!(back.len(), 3);
            for (a, b) in back.iter().zip(&samples) {
                // Linear values went through /G and *G: equal to rounding.
                for i in 0..6 {
                    approx::assert_relative_eq!(a.truth[i], b.truth[i], max_relative = 1e-15);
                    approx::assert_relative_eq!(a.measured[i], b.measured[i], max_relative = 1e-15);
                }
                assert_eq!((a.time, a.w), (b.time, b.w));
            }
        }
        let t = write(TraceFormat::Report, &samples);
        let r = TraceReader::new(t.as_bytes(), "x").unwrap();
        assert_eq!(r.report_header(), Some(&header()));
    }

    #[test]
    fn raw_values_are_the_file_text() {
        let t = format!("{CSV_HEADER}\n0,1,2,3,0.1,0.2,0.3,7,8,9,1e-7,-0.0,5,6,7,8\n");
        let v: Vec<[f64; 16]> = RawTraceReader::new(t.as_bytes(), "x")
            .unwrap()
            .collect::<Result<_, _>>()
            .unwrap();
        assert_eq!(
            v,
            [
                [
                    0.0, 1.0, 2.0, 3.0, 0.1, 0.2, 0.3, 7.0, 8.0, 9.0, 1e-7, -0.0, 5.0, 6.0, 7.0,
                    8.0
                ]
            ]
        );
        assert_eq!(v[0][11].to_bits(), (-0.0f64).to_bits());
    }

    #[test]
    fn sample_vectors_are_angular_first() {
        let t = format!("{CSV_HEADER}\n0,1,2,3,1,2,3,10,20,30,4,5,6,40,50,60\n");
        let s = read_all(&t).unwrap()[0];
        assert_eq!(s.w, Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(s.truth, Vec6::new(10.0, 20.0, 30.0, G, 2.0 * G, 3.0 * G));
        assert_eq!(
            s.measured,
            Vec6::new(40.0, 50.0, 60.0, 4.0 * G, 5.0 * G, 6.0 * G)
        );
        assert_eq!(
            file_values(&s),
            [
                0.0, 1.0, 2.0, 3.0, 1.0, 2.0, 3.0, 10.0, 20.0, 30.0, 4.0, 5.0, 6.0, 40.0, 50.0,
                60.0
            ]
        );
        assert!(is_linear(4) && is_linear(12) && !is_linear(7) && !is_linear(13));
    }

    #[test]
    fn header_only_is_zero_samples() {
        assert!(read_all(&format!("{CSV_HEADER}\n")).unwrap().is_empty());
        assert!(read_all(&write(TraceFormat::Report, &[]))
            .unwrap()
            .is_empty());
    }

    #[test]
    fn header_is_case_insensitive_and_comments_are_skipped() {
        let t = format!(
            "# napfld run\n\n{}\n0,1,2,3,1,2,3,10,20,30,4,5,6,40,50,60\n\n* end\n",
            CSV_HEADER.to_uppercase()
        );
        assert_eq!(read_all(&t).unwrap().len(), 1);
    }

    #[test]
    fn csv_errors() {
        let h = CSV_HEADER;
        assert_eq!(
            err(&format!("{h}\n0,1,2,3,1,2,3,10,20,30,4,5,6,40,50\n")),
            format!("t.csv:2: expected 16 numbers ({h}), found 15")
        );
        assert_eq!(
            err(&format!("{h}\n0,1,2,3,1,2,3,10,20,30,4,5,6,40,50,x\n")),
            "t.csv:2: field 16: expected a number, found \"x\""
        );
        assert!(
            err(&format!("{h}\n0,1,2,3,1,2,3,10,20,30,4,5,6,40,50,nan\n"))
                .starts_with("t.csv:2: field 16: expected a finite number")
        );
        let row = "1,2,3,1,2,3,10,20,30,4,5,6,40,50,60";
        assert_eq!(
            err(&format!("{h}\n0.001,{row}\n0.002,{row}\n0.002,{row}\n")),
            "t.csv:4: time 0.002 does not increase (previous 0.002)"
        );
        assert_eq!(
            err(&format!("{h}\n0.002,{row}\n0.001,{row}\n")),
            "t.csv:3: time 0.001 does not increase (previous 0.002)"
        );
        assert_eq!(
            err("time,wx,wy\n"),
            format!("t.csv:1: expected the label line {h}, found \"time,wx,wy\": 3 columns of 16, without wz")
        );
        // Columns out of order: the message reaches the first that differs,
        // however far along the header it lies.
        let swapped = h.replace("qdotx,qdoty", "qdoty,qdotx");
        assert_eq!(
            err(&format!("{swapped}\n")),
            format!("t.csv:1: expected the label line {h}, found \"qdoty\" as column 11, where qdotx belongs")
        );
        assert_eq!(
            err(&format!("{h},extra\n")),
            format!("t.csv:1: expected the label line {h}, found 17 columns of 16: \"extra\" after gdotz")
        );
        assert_eq!(
            err("1,2,3\n"),
            format!(
                "t.csv:1: expected a trace: the header row {h} or the report's label line \
                 STIME DTIME FTIME R, found \"1,2,3\""
            )
        );
        assert!(err("").starts_with("t.csv:1: expected a trace: the header row"));
        assert!(err("# only a comment\n").starts_with("t.csv:1: expected a trace"));
    }

    #[test]
    fn report_errors() {
        let t = write(TraceFormat::Report, &[sample(0.0), sample(0.001)]);
        let lines: Vec<&str> = t.lines().collect();
        let with = |n: usize, s: &str| {
            let mut l = lines.clone();
            l[n - 1] = s;
            l.join("\n") + "\n"
        };
        assert_eq!(
            err(&with(18, " 0.5 -1.0")),
            "t.csv:18: expected 3 numbers (WX WY WZ), found 2"
        );
        assert_eq!(
            err(&with(2, " 0 0.001 0.1")),
            "t.csv:2: expected 4 numbers (STIME, DTIME, FTIME, R) or 6 (STIME, DTIME, FTIME, \
             R1, R2, R3), found 3"
        );
        assert_eq!(
            err(&with(3, " 0 0 0 0 0 0")),
            "t.csv:3: expected 7 numbers (E010 E011 E012 E013 S011 S012 S013), found 6"
        );
        assert_eq!(
            err(&with(14, " WX WY")),
            "t.csv:14: expected the label line WX WY WZ, found \"WX WY\": 2 columns of 3, without WZ"
        );
        assert_eq!(
            err(&with(21, " 0.0")),
            "t.csv:21: time 0 does not increase (previous 0)"
        );
        // A sample cut short.
        let cut = lines[..22].join("\n") + "\n";
        assert_eq!(
            err(&cut),
            "t.csv:22: expected the RX RY RZ WDOTX WDOTY WDOTZ line of the sample at time \
             0.001, found end of file"
        );
        let cut = lines[..8].join("\n");
        assert!(err(&cut).starts_with("t.csv:8: expected the error-term row E230"));
    }

    #[test]
    fn writer_refuses_non_finite_values() {
        let mut w = TraceWriter::new(Vec::new(), TraceFormat::Csv, &header()).unwrap();
        let mut s = sample(0.5);
        s.truth[4] = f64::INFINITY;
        let e = w.write(&s).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidData);
        assert_eq!(
            e.to_string(),
            "cannot write ry at time 0.5: inf is not a finite number"
        );
    }

    #[test]
    fn garbage_is_an_error_with_a_line() {
        let e = read_all("\u{0}\u{1}garbage\n").unwrap_err();
        assert!(e.to_string().starts_with("t.csv:1: "), "{e}");
        let e = TraceReader::new(&b"time\xff\n"[..], "b").err().unwrap();
        assert!(e.to_string().starts_with("b:1: "), "{e}");
    }

    #[test]
    fn layouts_are_detected_by_the_first_word() {
        assert_eq!(
            TraceFormat::detect(" STIME DTIME"),
            Some(TraceFormat::Report)
        );
        assert_eq!(
            TraceFormat::detect("stime,dtime"),
            Some(TraceFormat::Report)
        );
        assert_eq!(TraceFormat::detect("Time,wx"), Some(TraceFormat::Csv));
        assert_eq!(TraceFormat::detect("0 1 2 3 4 5 6"), None);
        assert_eq!(TraceFormat::detect(""), None);
    }

    proptest! {
        #[test]
        fn raw_values_round_trip_bit_identical(
            rows in prop::collection::vec(prop::array::uniform16(finite()), 1..5),
            report in any::<bool>(),
        ) {
            let format = if report { TraceFormat::Report } else { TraceFormat::Csv };
            let mut rows = rows;
            // Make time strictly increasing.
            for (i, r) in rows.iter_mut().enumerate() {
                r[0] = i as f64 * 0.001;
            }
            let mut w = TraceWriter::new(Vec::new(), format, &header()).unwrap();
            for r in &rows {
                w.write_values(r).unwrap();
            }
            let out = w.finish().unwrap();
            let back: Vec<[f64; 16]> = RawTraceReader::new(&out[..], "rt").unwrap()
                .collect::<Result<_, _>>().unwrap();
            prop_assert_eq!(back.len(), rows.len());
            for (a, b) in back.iter().zip(&rows) {
                for (x, y) in a.iter().zip(b) {
                    prop_assert_eq!(x.to_bits(), y.to_bits());
                }
            }
        }

        #[test]
        fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
            if let Ok(r) = RawTraceReader::new(&bytes[..], "fuzz") {
                for s in r {
                    std::hint::black_box(s).ok();
                }
            }
        }

        #[test]
        fn near_valid_files_never_panic(
            report in any::<bool>(),
            line in 0usize..24,
            junk in prop_oneof![Just(""), Just(" 0.0"), Just("1 2 3"), Just(" TIME"),
                                Just("x"), Just("1e999"), Just(",,"), Just("STIME"), Just("time")],
        ) {
            let format = if report { TraceFormat::Report } else { TraceFormat::Csv };
            let t = write(format, &[sample(0.0), sample(0.001)]);
            let mut l: Vec<&str> = t.lines().collect();
            let n = line % l.len();
            l[n] = junk;
            let t = l.join("\n");
            match TraceReader::new(t.as_bytes(), "n") {
                Err(e) => prop_assert!(e.to_string().starts_with("n:"), "{}", e),
                Ok(r) => {
                    for s in r {
                        if let Err(e) = s {
                            prop_assert!(e.to_string().starts_with("n:"), "{}", e);
                        }
                    }
                }
            }
        }
    }
}
