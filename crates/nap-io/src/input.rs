//! A model's sampled input, from whichever file holds it: napfld's
//! `--input` (what the package measured) and naplab's `--input` (the true
//! motion) take a trace or a 7-column experimental file.
//!
//! [`crate::detect()`] tells which from the first data line; the trace is
//! then read by [`crate::trace`], the 7-column file by
//! [`crate::experimental`], and either gives the model its `(t, Vec6)`
//! samples ([`measured_samples`], [`true_samples`]). napfld's input
//! ([`measured_samples_ahead`]) is read on helper threads, csv traces and
//! 7-column files a chunk at a time on several ([`crate::rows`]).

use crate::detect::{detect, FileKind};
use crate::error::{FormatError, ParseError};
use crate::experimental::ExperimentalReader;
use crate::numbers::{LineReader, MAX_LINE};
use crate::output::open_input;
use crate::pipeline::{ParallelParse, Pool, ReadAhead};
use crate::rows::{parse_chunk, Layout, Row, Rows};
use crate::trace::{sample_from_file_values, RawTraceReader, TraceFormat, TraceReader};
use nap_core::decimal::{tidy_step, Short, Spacing, UniformCheck};
use nap_core::Vec6;
use std::cell::RefCell;
use std::collections::VecDeque;
use std::io::BufRead;
use std::rc::Rc;
use std::sync::Arc;

/// A stream of `(t, [wdotx wdoty wdotz ax ay az])` samples, angular in
/// rad/s^2 and linear in in/s^2: what a model consumes.
pub type Samples<'a> = Box<dyn Iterator<Item = Result<(f64, Vec6), FormatError>> + 'a>;

/// Which group of a trace a model wants.
#[derive(Clone, Copy)]
enum Group {
    Measured,
    Truth,
}

/// The reader a model's input goes to, by its kind: a trace (its measured
/// or its true group) or a 7-column file.
enum Reader<R> {
    // Boxed: a trace reader holds the report header (error rows and all).
    Trace(Box<TraceReader<R>>, Group),
    Seven(ExperimentalReader<R>),
}

impl<R: BufRead> Reader<R> {
    /// The line of the last sample read.
    fn sample_line(&self) -> u64 {
        match self {
            Reader::Trace(t, _) => t.sample_line(),
            Reader::Seven(e) => e.sample_line(),
        }
    }
}

impl<R: BufRead> Iterator for Reader<R> {
    type Item = Result<(f64, Vec6), FormatError>;

    fn next(&mut self) -> Option<Self::Item> {
        match self {
            Reader::Trace(t, Group::Measured) => t.next().map(|s| s.map(|s| (s.time, s.measured))),
            Reader::Trace(t, Group::Truth) => t.next().map(|s| s.map(|s| (s.time, s.truth))),
            Reader::Seven(e) => e.next(),
        }
    }
}

/// What kind of file `lines` holds, told from its first data line, which is
/// handed back (unread) to the reader that understands it. An input with
/// no data line is an error.
fn first_kind<R: BufRead>(lines: &mut LineReader<R>) -> Result<FileKind, FormatError> {
    if !lines.next_data_line()? {
        return Err(lines.error(ParseError::UnexpectedEof {
            expected: NO_INPUT.into(),
        }));
    }
    let kind = detect(lines.text().as_bytes());
    lines.unread();
    Ok(kind)
}

/// The reader of `r` (called `name` in messages) and the kind of file it
/// was taken for.
fn reader<R: BufRead>(
    r: R,
    name: &str,
    linear_scale: f64,
    group: Group,
) -> Result<(FileKind, Reader<R>), FormatError> {
    let mut lines = LineReader::new(r, name);
    let kind = first_kind(&mut lines)?;
    let it = match kind {
        FileKind::Trace(_) => Reader::Trace(
            Box::new(TraceReader::from_raw(RawTraceReader::from_lines(lines)?)),
            group,
        ),
        // Anything else goes to the 7-column reader, which says precisely
        // what is wrong with a line that is not a row of seven numbers.
        _ => Reader::Seven(ExperimentalReader::from_lines(lines, linear_scale)),
    };
    Ok((kind, it))
}

/// The samples of `r` (called `name` in messages) and the kind of file it
/// was taken for.
fn samples<'a, R: BufRead + 'a>(
    r: R,
    name: &str,
    linear_scale: f64,
    group: Group,
) -> Result<(FileKind, Samples<'a>), FormatError> {
    let (kind, it) = reader(r, name, linear_scale, group)?;
    Ok((kind, Box::new(it)))
}

/// Samples missing from a uniformly sampled record: a gap of a whole
/// number of intervals, accepted (the real times are used, the record is
/// interpolated across it) and reported to the caller's warning.
#[derive(Debug, Clone, PartialEq)]
pub struct Gap {
    /// The input's display name.
    pub name: String,
    /// The line of the sample after the gap.
    pub line: u64,
    /// That sample's time (s).
    pub time: f64,
    /// The previous sample's time (s).
    pub previous: f64,
    /// The record's interval (s).
    pub interval: f64,
    /// Samples missing in between.
    pub missing: u64,
}

impl std::fmt::Display for Gap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}:{}: {} sample{} missing between {} s and {} s (interval {} s); interpolated \
             across",
            self.name,
            self.line,
            self.missing,
            if self.missing == 1 { "" } else { "s" },
            Short(self.previous),
            Short(self.time),
            Short(self.interval)
        )
    }
}

/// The uniformity rule ([`UniformCheck`], docs/FORMATS.md "The uniformity
/// rule") applied to a record's time stamps in order: a stamp off the grid
/// is an error naming its line; whole missing samples are a [`Gap`] for
/// the caller's warning.
struct UniformRule {
    check: UniformCheck,
    name: String,
}

impl UniformRule {
    fn new(name: &str) -> UniformRule {
        UniformRule {
            check: UniformCheck::new(),
            name: name.to_string(),
        }
    }

    /// Checks the stamp `t` of the sample at `line`: the gap before it, if
    /// samples are missing there.
    fn stamp(&mut self, line: u64, t: f64) -> Result<Option<Gap>, FormatError> {
        let previous = self.check.previous().unwrap_or(t);
        match self.check.check(t) {
            Spacing::Next => Ok(None),
            Spacing::Gap { missing } => Ok(Some(Gap {
                name: self.name.clone(),
                line,
                time: t,
                previous,
                interval: self.check.interval().unwrap_or(f64::NAN),
                missing,
            })),
            Spacing::OffGrid { step } => {
                let interval = self.check.interval().unwrap_or(f64::NAN);
                Err(FormatError::parse(
                    &self.name,
                    line,
                    ParseError::OffGrid {
                        time: t,
                        previous,
                        interval,
                        // Rounding noise of the subtraction left out.
                        intervals: tidy_step(step / interval),
                    },
                ))
            }
        }
    }
}

/// A reader whose time stamps must lie on one uniform grid
/// ([`UniformRule`]).
struct Uniform<R, F> {
    inner: Reader<R>,
    rule: UniformRule,
    on_gap: F,
    done: bool,
}

impl<R: BufRead, F: FnMut(&Gap)> Iterator for Uniform<R, F> {
    type Item = Result<(f64, Vec6), FormatError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        let item = self.inner.next();
        let Some(Ok((t, _))) = &item else {
            self.done = true;
            return item;
        };
        match self.rule.stamp(self.inner.sample_line(), *t) {
            Ok(gap) => {
                if let Some(g) = gap {
                    (self.on_gap)(&g);
                }
                item
            }
            Err(e) => {
                self.done = true;
                Some(Err(e))
            }
        }
    }
}

/// The package's measured outputs for the field model (napfld `--input`):
/// of a trace its `gdot*` and `q*` columns (`[gdotx gdoty gdotz qdotx qdoty
/// qdotz]`, q converted from g to in/s^2), of a 7-column file its values
/// (linear columns times `linear_scale`, which does not apply to traces: they
/// are in g by definition).
pub fn measured_samples<'a, R: BufRead + 'a>(
    r: R,
    name: &str,
    linear_scale: f64,
) -> Result<(FileKind, Samples<'a>), FormatError> {
    samples(r, name, linear_scale, Group::Measured)
}

/// Threads that parse napfld's input, a chunk each: with the model's
/// thread and the formatters', enough to keep two cores busy.
pub const PARSE_THREADS: usize = 2;

/// [`measured_samples`] of the file at `path` (`-` is stdin, named `name`
/// in messages), read and parsed on threads of their own ahead of the
/// caller: napfld's input. The samples stream through [`MeasuredInput`],
/// checked to be uniformly sampled: a stamp off the grid ends them with an
/// error naming its line, whole missing samples are passed to `on_gap` (on
/// the caller's thread). Any error, opening the file and reading its header
/// included, is the stream's first item.
pub fn measured_samples_ahead<F>(path: &str, name: &str, on_gap: F) -> MeasuredInput
where
    F: FnMut(&Gap) + 'static,
{
    let source = measured_source(path, name).unwrap_or_else(|e| Source::Done(Some(Err(e))));
    MeasuredInput {
        name: name.to_string(),
        source,
        text: None,
        prev: None,
        rule: UniformRule::new(name),
        on_gap: Box::new(on_gap),
        gap: None,
        done: false,
    }
}

/// Opens napfld's input, reads its header and starts its readers.
fn measured_source(path: &str, name: &str) -> Result<Source, FormatError> {
    let r = open_input(path).map_err(|e| FormatError::io(name, e))?;
    let mut lines = LineReader::new(r, name);
    Ok(match first_kind(&mut lines)? {
        FileKind::Trace(TraceFormat::Csv) => {
            let lines = RawTraceReader::from_lines(lines)?.into_lines();
            Source::chunks(lines, Layout::Trace, None)?
        }
        FileKind::Trace(TraceFormat::Report) => {
            // Four lines a sample: read line by line, on a thread ahead.
            let mut raw = RawTraceReader::from_lines(lines)?;
            let mut v = [0.0; 16];
            let rows = std::iter::from_fn(move || match raw.read_values(&mut v) {
                Ok(true) => Some(Ok((
                    raw.sample_line(),
                    v[0],
                    sample_from_file_values(&v).measured,
                ))),
                Ok(false) => None,
                Err(e) => Some(Err(e)),
            });
            Source::Lines(ReadAhead::spawn(move || Ok(rows)))
        }
        // Anything else goes to the 7-column reader, which says precisely
        // what is wrong with a line that is not a row of seven numbers. The
        // first line, read already, is read its way; the rest in chunks.
        _ => {
            let mut seven = ExperimentalReader::from_lines(lines, 1.0);
            let first = seven
                .next()
                .map(|r| r.map(|(t, m)| (seven.sample_line(), t, m)));
            match first {
                Some(Ok(row)) => Source::chunks(
                    seven.into_lines(),
                    Layout::Seven { scale: 1.0 },
                    Some(Ok(row)),
                )?,
                // An error or no sample: nothing more is read.
                other => Source::Done(other),
            }
        }
    })
}

/// [`true_samples`] of the file at `path` (`-` is stdin, named `name` in
/// messages), checked to be uniformly sampled (a stamp off the grid is an
/// error naming its line; whole missing samples are passed to `on_gap`, on
/// the reader's thread) and read and parsed on a thread of their own ahead
/// of the caller ([`ReadAhead`]): naplab's input, in bounded memory.
pub fn true_samples_ahead<F>(
    path: &str,
    name: &str,
    on_gap: F,
) -> ReadAhead<(f64, Vec6), FormatError>
where
    F: FnMut(&Gap) + Send + 'static,
{
    let (path, name) = (path.to_string(), name.to_string());
    ReadAhead::spawn(move || {
        let r = open_input(&path).map_err(|e| FormatError::io(&name, e))?;
        let (_, inner) = reader(r, &name, 1.0, Group::Truth)?;
        Ok(Uniform {
            inner,
            rule: UniformRule::new(&name),
            on_gap,
            done: false,
        })
    })
}

/// What an empty input was expected to be.
const NO_INPUT: &str = "an input: a trace, or rows of 7 numbers (t ax ay az wdotx wdoty wdotz)";

/// A sample with the line of its time.
type Numbered = (u64, f64, Vec6);

/// Chunks of the record a writer may still copy text from: the oldest is
/// dropped beyond this many (the writer then formats those rows), so that a
/// caller that reads the record whole first does not keep its text too.
const MAX_TEXT_CHUNKS: usize = 64;

/// The parsed chunks of napfld's input, in order, shared with the writer
/// that copies their measured text ([`crate::trace::TraceSink`]): see
/// [`MeasuredInput::text`]. Both ends live on the caller's thread.
#[derive(Clone, Default)]
pub struct InputText(Rc<RefCell<VecDeque<Arc<Rows>>>>);

impl InputText {
    fn push(&self, rows: &Arc<Rows>) {
        if Rc::strong_count(&self.0) == 1 {
            // The writer's end is gone (or never used): nobody copies.
            self.0.borrow_mut().clear();
            return;
        }
        let mut q = self.0.borrow_mut();
        if q.len() == MAX_TEXT_CHUNKS {
            q.pop_front();
        }
        q.push_back(rows.clone());
    }

    /// The oldest chunk not yet taken.
    pub(crate) fn pop(&self) -> Option<Arc<Rows>> {
        self.0.borrow_mut().pop_front()
    }
}

/// Where [`MeasuredInput`]'s samples come from.
enum Source {
    /// Chunks parsed on worker threads, in order: `first` before them, then
    /// the rows of the current chunk, then its error if it had one.
    Chunks {
        first: Option<Result<Numbered, FormatError>>,
        chunks: ParallelParse<Rows>,
        /// The current chunk and its next row.
        rows: Option<Arc<Rows>>,
        next: usize,
        /// Lines before the current chunk.
        base: u64,
        error: Option<(u64, ParseError)>,
    },
    /// The report layout, line by line on one thread.
    Lines(ReadAhead<Numbered, FormatError>),
    /// A record decided already: its one sample or error, or nothing.
    Done(Option<Result<Numbered, FormatError>>),
}

impl Source {
    /// The rest of `lines` (whose line `n` is the last one read) in chunks.
    fn chunks<R: BufRead + Send + 'static>(
        lines: LineReader<R>,
        layout: Layout,
        first: Option<Result<Numbered, FormatError>>,
    ) -> Result<Source, FormatError> {
        let base = lines.line_number();
        // The workers share one pool of row vectors (see `Rows`).
        let rows_pool: Pool<Vec<Row>> = Pool::default();
        let name = lines.name().to_string();
        let chunks = ParallelParse::spawn(
            lines.into_inner(),
            MAX_LINE,
            PARSE_THREADS,
            move || rows_pool.clone(),
            move |pool, chunk| parse_chunk(layout, chunk, pool),
        )
        .map_err(|e| FormatError::io(&name, e))?;
        Ok(Source::Chunks {
            first,
            chunks,
            rows: None,
            next: 0,
            base,
            error: None,
        })
    }

    /// The next sample; a chunk taken on the way goes to `text` too.
    fn next(
        &mut self,
        name: &str,
        text: Option<&InputText>,
    ) -> Option<Result<Numbered, FormatError>> {
        match self {
            Source::Lines(r) => r.next(),
            Source::Done(last) => last.take(),
            Source::Chunks {
                first,
                chunks,
                rows,
                next,
                base,
                error,
            } => {
                if let Some(f) = first.take() {
                    return Some(f);
                }
                loop {
                    if let Some(c) = rows {
                        if let Some(r) = c.rows.get(*next) {
                            *next += 1;
                            return Some(Ok((*base + u64::from(r.line), r.t, r.m)));
                        }
                        if let Some((line, kind)) = error.take() {
                            return Some(Err(FormatError::parse(name, *base + line, kind)));
                        }
                        *base += c.lines;
                    }
                    match chunks.next()? {
                        Err(e) => return Some(Err(FormatError::io(name, e))),
                        Ok(mut c) => {
                            *error = c.error.take();
                            let c = Arc::new(c);
                            if let Some(t) = text {
                                t.push(&c);
                            }
                            *rows = Some(c);
                            *next = 0;
                        }
                    }
                }
            }
        }
    }
}

/// napfld's measured record as `(t, [gdotx gdoty gdotz qdotx qdoty qdotz])`
/// samples (see [`measured_samples`]), read ahead on helper threads
/// ([`measured_samples_ahead`]). The checks across rows are applied here,
/// in order (a chunk knows nothing of the row before it): time increases,
/// as the line readers check, and the uniformity rule ([`UniformRule`]). A
/// gap is warned about when the caller asks for the sample after the one it
/// precedes, that is once the caller has taken that one: a sample the
/// caller refuses (napfld's bound on the samples a run writes, a stray time
/// of 1e9 s) gets its refusal, not a warning that it will be interpolated
/// across first. (A caller that stops reading right after such a sample,
/// as linear interpolation does when `--end` falls inside the gap, leaves
/// that one gap unreported; the values are right either way.)
pub struct MeasuredInput {
    name: String,
    source: Source,
    text: Option<InputText>,
    prev: Option<f64>,
    rule: UniformRule,
    on_gap: Box<dyn FnMut(&Gap)>,
    /// The gap before the sample last given.
    gap: Option<Gap>,
    done: bool,
}

impl MeasuredInput {
    /// The record's text as it is read, for a writer that copies the
    /// measured values' text where it is what it would print
    /// ([`crate::trace::TraceSink::copy_text_of`]). Only the chunked
    /// layouts (csv traces, 7-column files) give any. Not asked for, no
    /// text is kept.
    pub fn text(&mut self) -> InputText {
        self.text.get_or_insert_with(InputText::default).clone()
    }

    /// Applies the checks across rows to the sample at `line`.
    fn check(&mut self, line: u64, t: f64) -> Result<(), FormatError> {
        if let Some(previous) = self.prev {
            // Values are finite here, so `<=` is the exact negation of
            // "increases".
            if t <= previous {
                return Err(FormatError::parse(
                    &self.name,
                    line,
                    ParseError::TimeNotIncreasing { time: t, previous },
                ));
            }
        }
        self.prev = Some(t);
        self.gap = self.rule.stamp(line, t)?;
        Ok(())
    }
}

impl Iterator for MeasuredInput {
    type Item = Result<(f64, Vec6), FormatError>;

    fn next(&mut self) -> Option<Self::Item> {
        if let Some(g) = self.gap.take() {
            (self.on_gap)(&g);
        }
        if self.done {
            return None;
        }
        let item = match self.source.next(&self.name, self.text.as_ref()) {
            None => None,
            Some(Err(e)) => Some(Err(e)),
            Some(Ok((line, t, m))) => Some(self.check(line, t).map(|()| (t, m))),
        };
        if !matches!(item, Some(Ok(_))) {
            self.done = true;
        }
        item
    }
}

/// The true motion for the laboratory model (naplab `--input`): of a
/// 7-column file its values, of a trace its `wdot*` and `r*` columns
/// (`[wdotx wdoty wdotz rx ry rz]`, r converted from g to in/s^2).
pub fn true_samples<'a, R: BufRead + 'a>(
    r: R,
    name: &str,
    linear_scale: f64,
) -> Result<(FileKind, Samples<'a>), FormatError> {
    samples(r, name, linear_scale, Group::Truth)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::{ReportHeader, TraceFormat, TraceWriter, TRACE_NAMES};
    use nap_core::constants::G;
    use nap_core::{Arms, TraceSample, Vec3};
    use proptest::prelude::*;

    fn trace(format: TraceFormat) -> Vec<u8> {
        let h = ReportHeader::new(0.0, 0.001, 0.002, Arms::equal(1.5));
        let mut w = TraceWriter::new(Vec::new(), format, &h).unwrap();
        for i in 0..3 {
            let t = i as f64 * 0.001;
            w.write(&TraceSample {
                time: t,
                w: Vec3::zeros(),
                truth: Vec6::new(1.0, 2.0, 3.0, G, 2.0 * G, 3.0 * G),
                measured: Vec6::new(10.0, 20.0, 30.0, 4.0 * G, 5.0 * G, 6.0 * G),
            })
            .unwrap();
        }
        w.finish().unwrap()
    }

    #[test]
    fn measured_and_true_samples_of_a_trace() {
        for f in [TraceFormat::Csv, TraceFormat::Report] {
            let t = trace(f);
            let (kind, it) = measured_samples(&t[..], "tr", 1.0).unwrap();
            assert_eq!(kind, FileKind::Trace(f));
            let v: Vec<(f64, Vec6)> = it.collect::<Result<_, _>>().unwrap();
            assert_eq!(v.len(), 3);
            assert_eq!(v[2].0, 0.002);
            assert_eq!(
                v[0].1,
                Vec6::new(10.0, 20.0, 30.0, 4.0 * G, 5.0 * G, 6.0 * G)
            );
            let (_, it) = true_samples(&t[..], "tr", 99.0).unwrap();
            let v: Vec<(f64, Vec6)> = it.collect::<Result<_, _>>().unwrap();
            assert_eq!(v[1].1, Vec6::new(1.0, 2.0, 3.0, G, 2.0 * G, 3.0 * G));
        }
    }

    #[test]
    fn samples_of_a_seven_column_file_keep_the_first_line() {
        let t = "# x\n0 1 2 3 4 5 6\n1 1 2 3 4 5 6\n";
        let (kind, it) = measured_samples(t.as_bytes(), "e", 2.0).unwrap();
        assert_eq!(kind, FileKind::SevenColumn);
        let v: Vec<(f64, Vec6)> = it.collect::<Result<_, _>>().unwrap();
        assert_eq!(v[0], (0.0, Vec6::new(4.0, 5.0, 6.0, 2.0, 4.0, 6.0)));
        assert_eq!(v.len(), 2);
        let (_, it) = true_samples(t.as_bytes(), "e", 1.0).unwrap();
        assert_eq!(it.count(), 2);
    }

    #[test]
    fn samples_errors() {
        let e = measured_samples("".as_bytes(), "e", 1.0).err().unwrap();
        assert_eq!(
            e.to_string(),
            "e:1: expected an input: a trace, or rows of 7 numbers (t ax ay az wdotx wdoty \
             wdotz), found end of file"
        );
        let (_, mut it) = measured_samples("0 1 2\n".as_bytes(), "e", 1.0).unwrap();
        assert_eq!(
            it.next().unwrap().unwrap_err().to_string(),
            "e:1: expected 7 numbers (t ax ay az wdotx wdoty wdotz), found 3"
        );
        let e = measured_samples("\ntime,wx\n".as_bytes(), "e", 1.0)
            .err()
            .unwrap();
        assert!(
            e.to_string()
                .starts_with("e:2: expected the label line time,wx,"),
            "{e}"
        );
    }

    /// A sample as the readers give it.
    type Item = Result<(f64, Vec6), FormatError>;

    /// The uniformity-checked samples of `text` and the gaps reported.
    fn uniform(text: &str) -> (Vec<Item>, Vec<Gap>) {
        let (_, inner) = reader(text.as_bytes(), "u", 1.0, Group::Truth).unwrap();
        let mut gaps = Vec::new();
        let it = Uniform {
            inner,
            rule: UniformRule::new("u"),
            on_gap: |g: &Gap| gaps.push(g.clone()),
            done: false,
        };
        let v: Vec<_> = it.collect();
        (v, gaps)
    }

    /// napfld's input `text` read line by line and checked as naplab's is:
    /// the samples (values and errors as text) and the gaps.
    /// Samples (errors as text) and the gaps reported.
    type Read = (Vec<Result<(f64, Vec6), String>>, Vec<Gap>);

    fn measured_by_lines(text: &[u8]) -> Read {
        let mut gaps = Vec::new();
        let v = match reader(text, "u", 1.0, Group::Measured) {
            Err(e) => vec![Err(e.to_string())],
            Ok((_, inner)) => Uniform {
                inner,
                rule: UniformRule::new("u"),
                on_gap: |g: &Gap| gaps.push(g.clone()),
                done: false,
            }
            .map(|s| s.map_err(|e| e.to_string()))
            .collect(),
        };
        (v, gaps)
    }

    /// The same through [`measured_samples_ahead`] (chunks on threads).
    fn measured_ahead(text: &[u8]) -> Read {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("u");
        std::fs::write(&path, text).unwrap();
        let gaps = std::rc::Rc::new(RefCell::new(Vec::new()));
        let seen = gaps.clone();
        let it = measured_samples_ahead(path.to_str().unwrap(), "u", move |g: &Gap| {
            seen.borrow_mut().push(g.clone());
        });
        let v = it.map(|s| s.map_err(|e| e.to_string())).collect();
        let gaps = gaps.borrow().clone();
        (v, gaps)
    }

    #[track_caller]
    fn same_ahead(text: &[u8]) {
        let (a, ga) = measured_by_lines(text);
        let (b, gb) = measured_ahead(text);
        assert_eq!(ga, gb, "gaps");
        assert_eq!(a.len(), b.len(), "samples");
        for (i, (x, y)) in a.iter().zip(&b).enumerate() {
            match (x, y) {
                (Ok(x), Ok(y)) => {
                    assert_eq!(x.0.to_bits(), y.0.to_bits(), "time of sample {i}");
                    for k in 0..6 {
                        assert_eq!(x.1[k].to_bits(), y.1[k].to_bits(), "sample {i}");
                    }
                }
                _ => assert_eq!(x, y, "sample {i}"),
            }
        }
    }

    /// A long csv trace (several chunks): row `i` at `i / 10000` s, with
    /// values of every length.
    fn long_trace(rows: usize) -> String {
        let mut text = format!("# made by a test\n{}\n", TRACE_NAMES.join(","));
        for i in 0..rows {
            let t = i as f64 / 10000.0;
            let row: Vec<String> = (0..16)
                .map(|c| match c {
                    0 => crate::numbers::fmt_f64(t),
                    c if c % 5 == 0 => "0.0".to_string(),
                    c => crate::numbers::fmt_f64((t * c as f64).sin() * 10f64.powi(c - 8)),
                })
                .collect();
            text += &row.join(",");
            text.push('\n');
            if i % 1000 == 999 {
                text += "# a comment between rows\n\n";
            }
        }
        text
    }

    #[test]
    fn read_ahead_in_chunks_is_read_as_line_by_line() {
        let text = long_trace(5000);
        assert!(text.len() > 3 * crate::pipeline::CHUNK);
        same_ahead(text.as_bytes());
        // An error deep in a later chunk names its line.
        let bad = text.replacen("\n0.4321,", "\n0.4321,x", 1);
        same_ahead(bad.as_bytes());
        let (v, _) = measured_ahead(bad.as_bytes());
        let e = v.last().unwrap().as_ref().unwrap_err();
        let line = bad.lines().position(|l| l.starts_with("0.4321,")).unwrap() + 1;
        assert!(e.starts_with(&format!("u:{line}: ")), "{e}");
        // A stamp off the grid, a gap, and a row that is not plain.
        let moved = text.replacen("\n0.2,", "\n0.20003,", 1);
        same_ahead(moved.as_bytes());
        let gap = text.replacen("\n0.3001,", "\n# 0.3001 dropped,", 1);
        let (v, gaps) = measured_ahead(gap.as_bytes());
        assert!(v.iter().all(Result::is_ok));
        assert_eq!(gaps.len(), 1);
        same_ahead(gap.as_bytes());
        same_ahead(text.replacen("\n0.1,", "\n0.1 ,", 1).as_bytes());
        // No newline at the end.
        same_ahead(text.trim_end().as_bytes());
    }

    #[test]
    fn read_ahead_reads_every_layout() {
        for f in [TraceFormat::Csv, TraceFormat::Report] {
            same_ahead(&trace(f));
        }
        same_ahead(b"0 1 2 3 4 5 6\n0.001 1 2 3 4 5 6\n0.002 1e3 2 3 4 5 6.5\n");
        same_ahead(b"0 1 2 3 4 5 6\n0.001 1 2 3 4 5 6\n0.0025 1 2 3 4 5 6\n");
        same_ahead(b"0 1 2 3 4 5\n");
        same_ahead(b"");
        same_ahead(b"# only a comment\n");
        let (v, _) = measured_ahead(b"");
        assert_eq!(v.len(), 1);
        assert!(v[0].as_ref().unwrap_err().starts_with("u:1: "), "{v:?}");
    }

    #[test]
    fn a_stamp_off_the_grid_names_its_line() {
        // Issue 11: 0.019 moved to 0.0193, on line 21 (a comment first).
        let mut text = String::from("# t ax ay az wdotx wdoty wdotz\n");
        for i in 0..40 {
            let t = if i == 19 { 0.0193 } else { i as f64 / 1000.0 };
            text += &format!("{t} 0 0 0 0 0 0\n");
        }
        let (v, gaps) = uniform(&text);
        assert!(gaps.is_empty());
        assert_eq!(v.len(), 20, "the error ends the stream");
        assert_eq!(
            v[19].as_ref().unwrap_err().to_string(),
            "u:21: time 0.0193 s is 1.3 sample intervals after the previous sample at 0.018 s, \
             not a whole number (the interval is 0.001 s, from the first two samples): the \
             record is not uniformly sampled"
        );
    }

    #[test]
    fn whole_missing_samples_are_reported_and_kept() {
        let text = "0 0 0 0 0 0 0\n0.001 0 0 0 0 0 0\n0.004 0 0 0 0 0 0\n0.005 0 0 0 0 0 0\n";
        let (v, gaps) = uniform(text);
        assert_eq!(v.len(), 4);
        assert!(v.iter().all(|s| s.is_ok()));
        assert_eq!(gaps.len(), 1);
        assert_eq!(
            gaps[0].to_string(),
            "u:3: 2 samples missing between 0.001 s and 0.004 s (interval 0.001 s); \
             interpolated across"
        );
    }

    #[test]
    fn in_the_report_layout_the_line_is_the_sample_time_line() {
        let h = ReportHeader::new(0.0, 0.001, 0.003, Arms::equal(1.5));
        let mut w = TraceWriter::new(Vec::new(), TraceFormat::Report, &h).unwrap();
        for t in [0.0, 0.001, 0.0025] {
            w.write(&TraceSample {
                time: t,
                w: Vec3::zeros(),
                truth: Vec6::zeros(),
                measured: Vec6::zeros(),
            })
            .unwrap();
        }
        let text = String::from_utf8(w.finish().unwrap()).unwrap();
        let line = text.lines().position(|l| l.trim() == "0.0025").unwrap() + 1;
        let (v, _) = uniform(&text);
        let e = v.last().unwrap().as_ref().unwrap_err();
        assert_eq!(e.line(), Some(line as u64), "{e}");
    }

    proptest! {
        #[test]
        fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
            if let Ok((_, it)) = measured_samples(&bytes[..], "fuzz", 1.0) {
                for s in it {
                    std::hint::black_box(s).ok();
                }
            }
        }

        #[test]
        fn read_ahead_gives_what_the_line_readers_give(
            rows in prop::collection::vec(
                prop::collection::vec(prop_oneof![
                    6 => (-1e3..1e3f64).prop_map(crate::numbers::fmt_f64),
                    1 => Just("1e999".to_string()), 1 => Just("x".to_string()),
                    1 => Just(" 2".to_string()), 1 => Just("1D2".to_string()),
                ], 7..8),
                1..30),
            seven in any::<bool>(),
            step in prop_oneof![Just(1u32), Just(2), Just(3)],
        ) {
            // Times mostly on a 1 ms grid (gaps where step > 1).
            let mut text = if seven { String::new() } else { TRACE_NAMES.join(",") + "\n" };
            for (i, r) in rows.iter().enumerate() {
                let t = crate::numbers::fmt_f64(f64::from(i as u32 * step) / 1000.0);
                let mut cols = vec![t];
                cols.extend(r[1..].iter().cloned());
                if !seven {
                    cols.extend(r[1..].iter().cloned());
                    cols.extend(r[1..4].iter().cloned());
                }
                text += &cols.join(if seven { " " } else { "," });
                text.push('\n');
            }
            same_ahead(text.as_bytes());
        }

        #[test]
        fn near_valid_files_never_panic(
            line in 0usize..4,
            junk in prop_oneof![Just(""), Just("1 2 3 4 5 6"), Just("time"), Just("STIME"),
                                Just("x"), Just("1e999"), Just("1,,2"), Just("0 0 0 0 0 0 0")],
        ) {
            let mut l = ["0 1 2 3 4 5 6", "1 1 2 3 4 5 6", "2 1 2 3 4 5 6", "3 1 2 3 4 5 6"];
            l[line] = junk;
            let t = l.join("\n");
            match measured_samples(t.as_bytes(), "n", 1.0) {
                Err(e) => prop_assert!(e.to_string().starts_with("n:"), "{}", e),
                Ok((_, it)) => {
                    for s in it {
                        if let Err(e) = s {
                            prop_assert!(e.to_string().starts_with("n:"), "{}", e);
                        }
                    }
                }
            };
        }
    }
}
