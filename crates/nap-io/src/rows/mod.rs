//! The sample rows of a csv trace or a 7-column file, parsed a chunk at a
//! time on worker threads ([`crate::pipeline::ParallelParse`]) for napfld's
//! `--input`: the same samples, errors and line numbers as the line-by-line
//! readers ([`crate::trace::RawTraceReader`],
//! [`crate::experimental::ExperimentalReader`]), at a fraction of the cost.
//!
//! Two things make it cheaper. Each field is read in one pass
//! ([`field::lex`]), and only the columns the field model reads are turned
//! into numbers (of a trace: time and the measured `q*`, `gdot*`; the
//! other nine are only checked to be numbers). And a row that is plain
//! (plain numbers separated by single commas, or by single blanks or commas
//! in a 7-column file) is split on its separators directly; any other line
//! (comments, blanks, tabs, `\r`, bytes that are not ASCII, a field that is
//! not plainly a number, a line over the length limit) takes the line
//! readers' own path, so that every message stays what it was.
//!
//! What the line readers check across rows (time increases) is applied by
//! the consumer, in order ([`crate::input::MeasuredInput`]): a chunk knows
//! neither the row before it nor its first line's number.
//!
//! The measured columns come out of napfld as they went in: napfld writes
//! the value it read, in shortest round-trip form. Where the input's text
//! of a value already is that form, the writer can copy the text instead of
//! formatting the number again. A row keeps the place of its time and
//! measured tokens ([`RowText`]) and marks each whose text is provably the
//! shortest form of the value napfld would write
//! ([`field::Field::is_shortest_of`]): what the writers print stays byte
//! for byte what it was.

mod field;

use crate::error::ParseError;
use crate::experimental::EXPERIMENTAL_NAMES;
use crate::numbers::{is_comment_or_blank, parse_row, MAX_LINE};
use crate::pipeline::{Chunk, ChunkEnd, Pool};
use crate::trace::TRACE_NAMES;
use field::{lex_number, lex_skip};
use nap_core::constants::G;
use nap_core::Vec6;

/// Which rows a chunk holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Layout {
    /// A csv trace's sample rows: 16 comma-separated numbers.
    Trace,
    /// A 7-column file's rows `t ax ay az wdotx wdoty wdotz`, the linear
    /// columns times `scale`.
    Seven {
        /// in/s^2 per unit of the linear columns.
        scale: f64,
    },
}

/// One sample: its line within the chunk (1-based), time and six values
/// (angular first, in/s^2 and rad/s^2), and where their text stands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Row {
    pub line: u32,
    pub t: f64,
    pub m: Vec6,
    pub text: RowText,
}

/// Set in [`RowText::keep`] when the six measured tokens are a csv trace's
/// `qdotx,qdoty,qdotz,gdotx,gdoty,gdotz`, every one kept: the writer copies
/// them in one piece.
pub(crate) const TAIL: u8 = 0x80;

/// The bits of [`RowText::keep`] of the six measured tokens.
const MEASURED: u8 = 0x7e;

/// Where a row's time and measured tokens stand in its chunk, and which of
/// them are the very text a writer prints for their values.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct RowText {
    /// Offset of the row's line in the chunk.
    pub start: u32,
    /// Offsets from `start` of the time's token (0) and of the tokens of
    /// the six measured values in the sample's order (1 + i for `m[i]`).
    pub off: [u16; 7],
    /// Their lengths.
    pub len: [u8; 7],
    /// Bit `k`: token `k` is the shortest round-trip form of the value a
    /// writer prints for it (the time; `m[i]`, or `m[i] / G` for a linear
    /// value, as a trace holds it). Plus [`TAIL`].
    pub keep: u8,
}

impl RowText {
    /// Token `k` (see [`RowText::off`]) if it is kept, from the chunk's
    /// `bytes`.
    #[inline]
    pub fn token<'a>(&self, bytes: &'a [u8], k: usize) -> Option<&'a [u8]> {
        if self.keep & (1 << k) == 0 {
            return None;
        }
        let at = self.start as usize + usize::from(*self.off.get(k)?);
        bytes.get(at..at + usize::from(*self.len.get(k)?))
    }

    /// The csv trace's measured columns in one piece, if [`TAIL`].
    #[inline]
    pub fn tail<'a>(&self, bytes: &'a [u8]) -> Option<&'a [u8]> {
        if self.keep & TAIL == 0 {
            return None;
        }
        // qdotx (m[3], token 4) first, gdotz (m[2], token 3) last.
        let from = self.start as usize + usize::from(self.off[4]);
        let to = self.start as usize + usize::from(self.off[3]) + usize::from(self.len[3]);
        bytes.get(from..to)
    }

    /// Records token `k` at `start..end` of the chunk, kept if `kept`.
    /// `None` if it does not fit the compact layout (the row is then read
    /// the line readers' way, without text).
    #[inline]
    fn set(&mut self, k: usize, start: usize, end: usize, kept: bool) -> Option<()> {
        *self.off.get_mut(k)? = u16::try_from(start - self.start as usize).ok()?;
        *self.len.get_mut(k)? = u8::try_from(end - start).ok()?;
        if kept {
            self.keep |= 1 << k;
        }
        Some(())
    }
}

/// A chunk's samples and how it ended. Dropped, it hands its buffers back
/// to the stages that fill them ([`Pool`]).
#[derive(Default)]
pub(crate) struct Rows {
    /// The chunk's text, which [`RowText`] points into.
    pub bytes: Vec<u8>,
    /// The samples, up to the first error.
    pub rows: Vec<Row>,
    /// How many lines the chunk holds (up to the error, if any).
    pub lines: u64,
    /// The first error: its line within the chunk (1-based) and reason.
    pub error: Option<(u64, ParseError)>,
    recycle: Option<Recycle>,
}

/// Where a [`Rows`] hands its text and its rows back.
type Recycle = (Pool<Vec<u8>>, Pool<Vec<Row>>);

impl Drop for Rows {
    fn drop(&mut self) {
        if let Some((bytes, rows)) = self.recycle.take() {
            bytes.put(std::mem::take(&mut self.bytes));
            rows.put(std::mem::take(&mut self.rows));
        }
    }
}

/// Bytes a sample row is expected to take at least (a trace row of
/// shortest forms takes 100 to 300): the rows' first allocation.
const ROW_BYTES: usize = 128;

/// Parses the rows of `chunk` in `layout`; the chunk's text goes with them.
/// The rows' vector comes from `pool` (and goes back there with the
/// chunk's bytes when the rows are dropped).
pub(crate) fn parse_chunk(layout: Layout, chunk: Chunk, pool: &Pool<Vec<Row>>) -> Rows {
    let mut out = Rows {
        bytes: Vec::new(),
        rows: pool.vec(chunk.bytes.len() / ROW_BYTES),
        lines: 0,
        error: None,
        recycle: None,
    };
    parse_into(layout, &chunk.bytes, chunk.end, &mut out);
    out.bytes = chunk.bytes;
    out.recycle = Some((chunk.recycle, pool.clone()));
    out
}

/// [`parse_chunk`] of the text `bytes`.
fn parse_into(layout: Layout, bytes: &[u8], end: ChunkEnd, out: &mut Rows) {
    let last_ended = end == ChunkEnd::Newline;
    let mut at = 0;
    while at < bytes.len() {
        out.lines += 1;
        let line = u32::try_from(out.lines).unwrap_or(u32::MAX);
        let plain = match layout {
            Layout::Trace => plain_trace_row(bytes, at),
            Layout::Seven { scale } => plain_seven_row(bytes, at, scale),
        };
        if let Some((next, t, m, text)) = plain {
            out.rows.push(Row { line, t, m, text });
            at = next;
            continue;
        }
        let (end, next, ended) = match bytes[at..].iter().position(|&b| b == b'\n') {
            Some(i) => (at + i, at + i + 1, true),
            None => (bytes.len(), bytes.len(), last_ended),
        };
        match one_line(layout, &bytes[at..end], ended, out.lines) {
            Ok(Some(r)) => out.rows.push(r),
            Ok(None) => {}
            Err(e) => {
                out.error = Some((out.lines, e));
                return;
            }
        }
        at = next;
    }
}

/// One line (`raw`, without the newline; `ended`: it had one) at line `n`
/// of the chunk, as [`crate::numbers::LineReader`] and the row readers take
/// it: too long, not text, a comment, or a row.
fn one_line(layout: Layout, raw: &[u8], ended: bool, n: u64) -> Result<Option<Row>, ParseError> {
    // The line reader reads at most MAX_LINE + 1 bytes looking for the
    // newline: a longer line, its `\r` counted, is too long.
    if raw.len() > MAX_LINE {
        return Err(ParseError::LineTooLong { limit: MAX_LINE });
    }
    let text = std::str::from_utf8(raw).map_err(|_| ParseError::InvalidUtf8)?;
    let text = match text.strip_suffix('\r') {
        Some(t) if ended => t,
        _ => text,
    };
    if is_comment_or_blank(text) {
        return Ok(None);
    }
    let line = u32::try_from(n).unwrap_or(u32::MAX);
    let (t, m) = match layout {
        Layout::Trace => {
            let mut v = [0.0; 16];
            parse_row(text, &mut v, || TRACE_NAMES.join(","))?;
            // As `trace::sample_from_file_values`: gdot*, then q* in g.
            (
                v[0],
                Vec6::new(v[13], v[14], v[15], v[10] * G, v[11] * G, v[12] * G),
            )
        }
        Layout::Seven { scale } => {
            let mut v = [0.0; 7];
            parse_row(text, &mut v, || EXPERIMENTAL_NAMES.join(" "))?;
            // As `ExperimentalReader`: wdot*, then a* times the scale.
            let s = scale;
            (
                v[0],
                Vec6::new(v[4], v[5], v[6], v[1] * s, v[2] * s, v[3] * s),
            )
        }
    };
    // Read the line reader's way: no text is kept.
    Ok(Some(Row {
        line,
        t,
        m,
        text: RowText::default(),
    }))
}

/// True if `end` (just after a field of `b`) ends its line: a newline or
/// the chunk's end.
#[inline]
fn ends_line(b: &[u8], end: usize) -> bool {
    b.get(end).is_none_or(|&c| c == b'\n')
}

/// A csv trace row at byte `at` of `b`: 16 plain numbers separated by
/// single commas and ended by a newline (or the chunk's end). Gives the
/// start of the next line, the time and the measured six-vector and where
/// their text stands; the other nine columns are only checked to be
/// numbers. `None` for any other line (the caller then reads it the line
/// reader's way, which gives the same values or the precise error).
#[inline]
fn plain_trace_row(b: &[u8], at: usize) -> Option<(usize, f64, Vec6, RowText)> {
    let mut rt = RowText {
        start: u32::try_from(at).ok()?,
        ..RowText::default()
    };
    // Tokens 0..=6: t, then m[0..6] = gdotx gdoty gdotz qdotx qdoty qdotz.
    let mut v = [0.0; 7];
    let mut start = at;
    for col in 0..16 {
        // File columns 10..=12 are q* (in g: m[3..6]), 13..=15 gdot* (m[0..3]).
        let k = match col {
            0 => 0,
            10..=12 => col - 6,
            13..=15 => col - 12,
            _ => {
                let f = lex_skip(b, start, false)?;
                if ends_line(b, f.end) {
                    return None;
                }
                start = f.end + 1;
                continue;
            }
        };
        let f = lex_number(b, start, false)?;
        if ends_line(b, f.end) != (col == 15) {
            return None;
        }
        let (x, shortest) = f.value_and_shortest(b.get(start..f.end)?)?;
        v[k] = x;
        // A linear value is written as m / G, m = x G: kept only if that
        // round trip gives x back, bit for bit.
        let written_is_x = !(4..=6).contains(&k) || ((x * G) / G).to_bits() == x.to_bits();
        rt.set(k, start, f.end, written_is_x && shortest)?;
        start = f.end + 1;
    }
    let next = start.min(b.len());
    if next - at > MAX_LINE + 1 {
        return None;
    }
    if rt.keep & MEASURED == MEASURED {
        rt.keep |= TAIL;
    }
    Some((
        next,
        v[0],
        Vec6::new(v[1], v[2], v[3], v[4] * G, v[5] * G, v[6] * G),
        rt,
    ))
}

/// A 7-column row at byte `at` of `b`: plain numbers separated by single
/// blanks or commas, ended by a newline; as [`plain_trace_row`]. The linear
/// columns are never kept: a trace holds them in g.
#[inline]
fn plain_seven_row(b: &[u8], at: usize, scale: f64) -> Option<(usize, f64, Vec6, RowText)> {
    let mut rt = RowText {
        start: u32::try_from(at).ok()?,
        ..RowText::default()
    };
    let mut v = [0.0; 7];
    let mut start = at;
    for (col, slot) in v.iter_mut().enumerate() {
        let f = lex_number(b, start, true)?;
        if ends_line(b, f.end) != (col == 6) {
            return None;
        }
        // Columns t ax ay az wdotx wdoty wdotz: tokens 0, and 1..=3 for
        // the angular m[0..3]; the linear ones are never kept.
        let token = b.get(start..f.end)?;
        *slot = match col {
            0 | 4..=6 => {
                let (x, shortest) = f.value_and_shortest(token)?;
                rt.set(col.saturating_sub(3), start, f.end, shortest)?;
                x
            }
            _ => f.value(token)?,
        };
        start = f.end + 1;
    }
    let next = start.min(b.len());
    if next - at > MAX_LINE + 1 {
        return None;
    }
    let s = scale;
    Some((
        next,
        v[0],
        Vec6::new(v[4], v[5], v[6], v[1] * s, v[2] * s, v[3] * s),
        rt,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numbers::{fmt_f64, LineReader};
    use crate::testing::finite;
    use crate::trace::RawTraceReader;
    use proptest::prelude::*;

    fn chunk(text: &str, end: ChunkEnd) -> Chunk {
        chunk_of(text.as_bytes().to_vec(), end)
    }

    fn chunk_of(bytes: Vec<u8>, end: ChunkEnd) -> Chunk {
        Chunk {
            bytes,
            end,
            recycle: Pool::default(),
        }
    }

    /// The trace rows of the chunk `bytes`.
    pub(super) fn trace_rows(bytes: Vec<u8>, end: ChunkEnd) -> Rows {
        parse_chunk(Layout::Trace, chunk_of(bytes, end), &Pool::default())
    }

    /// What the line readers give for the same rows: samples with their
    /// lines, and the first error with its line.
    /// Samples with their lines, and the first error with its line.
    type Read = (Vec<(u64, f64, Vec6)>, Option<(u64, String)>);

    fn by_lines(layout: Layout, text: &str) -> Read {
        let mut got = Vec::new();
        match layout {
            Layout::Trace => {
                let head = format!("{}\n", TRACE_NAMES.join(","));
                let all = head + text;
                let mut r = RawTraceReader::new(all.as_bytes(), "x").unwrap();
                let mut v = [0.0; 16];
                loop {
                    match r.read_values(&mut v) {
                        Ok(true) => {
                            let s = crate::trace::sample_from_file_values(&v);
                            got.push((r.sample_line() - 1, s.time, s.measured));
                        }
                        Ok(false) => return (got, None),
                        Err(e) => {
                            let line = e.line().unwrap() - 1;
                            return (got, Some((line, e.kind().unwrap().to_string())));
                        }
                    }
                }
            }
            Layout::Seven { scale } => {
                let mut r = crate::experimental::ExperimentalReader::from_lines(
                    LineReader::new(text.as_bytes(), "x"),
                    scale,
                );
                loop {
                    match r.next() {
                        Some(Ok((t, m))) => got.push((r.sample_line(), t, m)),
                        None => return (got, None),
                        Some(Err(e)) => {
                            return (
                                got,
                                Some((e.line().unwrap(), e.kind().unwrap().to_string())),
                            )
                        }
                    }
                }
            }
        }
    }

    /// The chunk parser's answer in the same terms. The line readers check
    /// that time increases; here the consumer does, so it is done after.
    fn by_chunk(layout: Layout, text: &str) -> Read {
        let r = parse_chunk(layout, chunk(text, ChunkEnd::Eof), &Pool::default());
        let mut got = Vec::new();
        let mut prev: Option<f64> = None;
        for row in &r.rows {
            if let Some(p) = prev {
                if row.t <= p {
                    let e = ParseError::TimeNotIncreasing {
                        time: row.t,
                        previous: p,
                    };
                    return (got, Some((u64::from(row.line), e.to_string())));
                }
            }
            prev = Some(row.t);
            got.push((u64::from(row.line), row.t, row.m));
        }
        (got, r.error.as_ref().map(|(l, e)| (*l, e.to_string())))
    }

    fn same(layout: Layout, text: &str) {
        let (a, b) = (by_lines(layout, text), by_chunk(layout, text));
        assert_eq!(a.1, b.1, "errors of {text:?}");
        assert_eq!(a.0.len(), b.0.len(), "rows of {text:?}");
        for (x, y) in a.0.iter().zip(&b.0) {
            assert_eq!(x.0, y.0, "line of {text:?}");
            assert_eq!(x.1.to_bits(), y.1.to_bits());
            for i in 0..6 {
                assert_eq!(x.2[i].to_bits(), y.2[i].to_bits(), "{text:?}");
            }
        }
    }

    const ROW: &str =
        "0.001,0.5,-1.0,2.0,1.0,2.0,-1.0,100.0,200.0,300.0,1.5,0.0,-0.25,101.0,199.0,300.5";

    #[test]
    fn plain_rows_are_the_line_readers_rows() {
        let t = format!("{ROW}\n{}\n", ROW.replacen("0.001", "0.002", 1));
        same(Layout::Trace, &t);
        let r = parse_chunk(
            Layout::Trace,
            chunk(&t, ChunkEnd::Newline),
            &Pool::default(),
        );
        assert_eq!(r.rows.len(), 2);
        assert_eq!(r.lines, 2);
        assert_eq!(r.rows[0].t, 0.001);
        assert_eq!(
            r.rows[0].m,
            Vec6::new(101.0, 199.0, 300.5, 1.5 * G, 0.0, -0.25 * G)
        );
        let seven = "0 1 2 3 4 5 6\n1,1,2,3,4,5,6\n2 1e3 -.5 3 4 5 6.\n";
        same(Layout::Seven { scale: 2.0 }, seven);
        let r = parse_chunk(
            Layout::Seven { scale: 2.0 },
            chunk(seven, ChunkEnd::Eof),
            &Pool::default(),
        );
        assert_eq!(r.rows[2].m, Vec6::new(4.0, 5.0, 6.0, 2000.0, -1.0, 6.0));
    }

    #[test]
    fn other_lines_take_the_line_readers_path() {
        let odd = [
            "# a comment\n\n   \n* star\n",
            " 0.001, 0.5,-1.0,2.0,1.0,2.0,-1.0,100.0,200.0,300.0,1.5,0.0,-0.25,101.0,199.0,300.5\n",
            "0.001\t0.5 -1.0 2.0 1.0 2.0 -1.0 100.0 200.0 300.0 1.5 0.0 -0.25 101.0 199.0 300.5\r\n",
            "0.001,0.5,-1.0,2.0,1.0,2.0,-1.0,100.0,200.0,300.0,1.5,0.0,-0.25,101.0,199.0,300.5\r\r\n",
            "0.001,+0.5,1D2,2.0,1.0,2.0,-1.0,100.0,200.0,300.0,1.5,0.0,-0.25,101.0,199.0,3E+2\n",
        ];
        for t in odd {
            same(Layout::Trace, t);
        }
        same(
            Layout::Seven { scale: 1.0 },
            "0  1 2 3 4 5 6\n1, 1 2 3 4 5 6\n# x\n2 1 2 3 4 5 6",
        );
    }

    #[test]
    fn errors_are_the_line_readers_errors() {
        let bad = [
            format!("{ROW}\n{}\n", ROW.replace("0.5", "x")),
            format!("{ROW}\n{}\n", ROW.replace("0.5", "nan")),
            format!("{ROW}\n{}\n", ROW.replace("0.5", "1e400")),
            format!("{ROW}\n{}\n", ROW.replace("0.5", "")),
            format!("{ROW}\n{},7\n", ROW),
            format!("{ROW}\n{}\n", &ROW[..ROW.len() - 6]),
            format!("{ROW}\n{ROW}\n"),
            format!("{ROW}\n{}\n", ROW.replace("300.5", "300.5 ")),
            format!("{ROW}\n{}\n", ROW.replace("1.5", "1.5\u{e9}")),
            format!("{}\n", ROW.replace("0.5", "1e307")),
            format!("{}\n", ROW.replace("0.5", "9e307")),
        ];
        for t in &bad {
            same(Layout::Trace, t);
        }
        for t in [
            "0 1 2 3 4 5\n",
            "0 1 2 3 4 5 6 7\n",
            "0 1 2 3 4 5 x\n",
            "1 1 2 3 4 5 6\n0 1 2 3 4 5 6\n",
        ] {
            same(Layout::Seven { scale: 1.0 }, t);
        }
    }

    #[test]
    fn bytes_that_are_not_text_name_their_line() {
        let mut b = format!("{ROW}\n").into_bytes();
        b.extend_from_slice(b"\xff\xfe\n");
        let r = trace_rows(b, ChunkEnd::Newline);
        assert_eq!(r.rows.len(), 1);
        assert_eq!(r.error, Some((2, ParseError::InvalidUtf8)));
    }

    #[test]
    fn a_line_beyond_the_limit_is_too_long() {
        let mut b = vec![b'1'; MAX_LINE + 1];
        let r = trace_rows(b.clone(), ChunkEnd::Overlong);
        assert_eq!(
            r.error,
            Some((1, ParseError::LineTooLong { limit: MAX_LINE }))
        );
        // Exactly the limit is a line like any other (here: one number
        // with a million digits).
        b.truncate(MAX_LINE);
        b.push(b'\n');
        let r = trace_rows(b, ChunkEnd::Newline);
        assert!(matches!(r.error, Some((1, ParseError::OutOfRange { .. }))));
    }

    proptest! {
        #[test]
        fn any_row_reads_as_the_line_readers_read_it(
            rows in prop::collection::vec(prop::collection::vec(
                prop_oneof![
                    4 => finite().prop_map(fmt_f64),
                    1 => Just("".to_string()), 1 => Just(" 1".to_string()),
                    1 => Just("x".to_string()), 1 => Just("1D2".to_string()),
                    1 => Just("1e999".to_string()), 1 => Just("#".to_string()),
                    1 => Just("\u{e9}".to_string()), 1 => Just("1\r".to_string()),
                ], 14..18), 1..6),
            seps in prop::collection::vec(prop_oneof![Just(","), Just(" "), Just(", ")], 1..6),
            increasing in any::<bool>(),
        ) {
            let text: String = rows.iter().enumerate().map(|(i, r)| {
                let mut r = r.clone();
                if increasing {
                    r[0] = fmt_f64(i as f64);
                }
                r.join(seps[i % seps.len()]) + "\n"
            }).collect();
            same(Layout::Trace, &text);
            let seven: String = rows.iter().enumerate().map(|(i, r)| {
                let mut r = r[..7].to_vec();
                if increasing {
                    r[0] = fmt_f64(i as f64);
                }
                r.join(seps[i % seps.len()]) + "\n"
            }).collect();
            same(Layout::Seven { scale: G }, &seven);
        }
    }
}

#[cfg(test)]
mod timing {
    use super::*;
    use crate::numbers::fmt_f64;
    use std::time::Instant;

    /// Rows per second of the chunk parser on a trace of shortest forms.
    /// Not a timed assertion; run by hand:
    /// `cargo test --release -p nap-io --lib rows::timing -- --ignored --nocapture`
    #[test]
    #[ignore]
    fn chunk_parse_throughput() {
        let n = 400_000;
        let mut text = String::new();
        for i in 0..n {
            let t = i as f64 * 1e-5;
            let row: Vec<String> = (0..16)
                .map(|c| {
                    if c == 0 {
                        fmt_f64(t)
                    } else {
                        fmt_f64((t * (c as f64 + 0.5)).sin() * 1000.0 / c as f64)
                    }
                })
                .collect();
            text.push_str(&row.join(","));
            text.push('\n');
        }
        let bytes = text.into_bytes();
        let chunks: Vec<Vec<u8>> = {
            let mut v = Vec::new();
            let mut at = 0;
            while at < bytes.len() {
                let mut end = (at + crate::pipeline::CHUNK).min(bytes.len());
                while end < bytes.len() && bytes[end - 1] != b'\n' {
                    end += 1;
                }
                v.push(bytes[at..end].to_vec());
                at = end;
            }
            v
        };
        // CPU time of this thread (Linux), not wall time: the machine is shared.
        let cpu = || -> f64 {
            std::fs::read_to_string("/proc/thread-self/schedstat")
                .ok()
                .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
                .map_or(f64::NAN, |ns| ns * 1e-9)
        };
        for _ in 0..3 {
            let start = Instant::now();
            let c0 = cpu();
            let mut rows = 0;
            let mut kept = 0;
            for c in &chunks {
                let r = super::tests::trace_rows(c.clone(), ChunkEnd::Newline);
                rows += r.rows.len();
                kept += r.rows.iter().filter(|r| r.text.keep & TAIL != 0).count();
            }
            let s = start.elapsed().as_secs_f64();
            let c = cpu() - c0;
            eprintln!("{rows} rows in {s:.3} s wall, {c:.3} s CPU: {:.2} M rows/s of CPU, {kept} with the tail kept", rows as f64 / c / 1e6);
        }
    }
}
