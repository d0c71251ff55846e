//! Numbers in and out, and the line reader every text format shares.
//!
//! Reading follows FORTRAN list-directed input (the report's `READ(1,*)`):
//! values separated by commas and/or blanks and tabs, with the FORTRAN
//! spellings `.25`, `-.09`, `1.`, `1.5E+03` and the double-precision exponent
//! `1.5D+03`. It is stricter than FORTRAN where FORTRAN would guess: an empty
//! field between two commas (a "null value" that keeps the variable's old
//! value) is an error, and so are NaN, infinities and numbers beyond the range
//! of f64.
//!
//! Writing uses the shortest text that reads back to the identical f64 (the
//! `ryu` algorithm), so a file written and read again loses nothing; the
//! report's `G12.4` output could not promise that.

use crate::error::{quote, FormatError, ParseError};
use std::io::{self, BufRead, Read, Write};

/// Longest line the readers accept, in bytes. A line of sixteen numbers is
/// under 400 bytes; the limit only keeps a binary file without newlines from
/// being read into memory whole.
pub const MAX_LINE: usize = 1 << 20;

/// Longest token that gets the `D` exponent rewritten on the stack; no
/// honest number is longer, and a longer token is simply not a number.
const MAX_D_TOKEN: usize = 64;

/// Why a single token is not an acceptable number (the field index is added
/// by the caller, which knows it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NumberError {
    /// Not a number at all.
    NotANumber,
    /// NaN or an infinity.
    NotFinite,
    /// Finite text whose value overflows f64.
    OutOfRange,
}

impl NumberError {
    /// The [`ParseError`] for this failure in field `field` (1-based) whose
    /// text is `token`.
    pub fn at(self, field: usize, token: &str) -> ParseError {
        let found = quote(token);
        match self {
            NumberError::NotANumber => ParseError::NotANumber { field, found },
            NumberError::NotFinite => ParseError::NotFinite { field, found },
            NumberError::OutOfRange => ParseError::OutOfRange { field, found },
        }
    }
}

/// Parses one number strictly: finite, within range, FORTRAN spellings
/// accepted (`.25`, `1.`, `1.5D+03`).
///
/// ```
/// use nap_io::numbers::{parse_f64, NumberError};
/// assert_eq!(parse_f64("-.09"), Ok(-0.09));
/// assert_eq!(parse_f64("1.5D+03"), Ok(1500.0));
/// assert_eq!(parse_f64("1e400"), Err(NumberError::OutOfRange));
/// assert_eq!(parse_f64("NaN"), Err(NumberError::NotFinite));
/// ```
#[inline]
pub fn parse_f64(token: &str) -> Result<f64, NumberError> {
    let v = match token.parse::<f64>() {
        Ok(v) => v,
        // Rust does not know FORTRAN's D exponent; rewrite it to E on the
        // stack and try once more. Kept off the fast path: it is rare.
        Err(_) => parse_d_exponent(token).ok_or(NumberError::NotANumber)?,
    };
    if v.is_finite() {
        Ok(v)
    } else if token.bytes().any(|b| b.is_ascii_digit()) {
        // Digits that overflowed (`1e400`), as opposed to `inf` or `NaN`.
        Err(NumberError::OutOfRange)
    } else {
        Err(NumberError::NotFinite)
    }
}

/// `token` with its single `d`/`D` replaced by `e`, parsed; `None` if that
/// does not make a number.
fn parse_d_exponent(token: &str) -> Option<f64> {
    let bytes = token.as_bytes();
    if bytes.len() > MAX_D_TOKEN {
        return None;
    }
    let pos = bytes.iter().position(|&b| b == b'd' || b == b'D')?;
    let mut buf = [0u8; MAX_D_TOKEN];
    buf[..bytes.len()].copy_from_slice(bytes);
    buf[pos] = b'e';
    // Replacing one ASCII byte by another keeps the text valid UTF-8.
    std::str::from_utf8(&buf[..bytes.len()])
        .ok()?
        .parse::<f64>()
        .ok()
}

/// The tokens of a line: runs of text separated by commas and/or blanks and
/// tabs. Yields `Err(field)` (1-based) for an empty field: two commas with
/// only blanks between them, or a comma at the start or end of the line.
#[derive(Debug, Clone)]
pub struct Tokens<'a> {
    s: &'a str,
    pos: usize,
    /// Index of the next field (1-based).
    field: usize,
    /// A comma was consumed since the last token (or the line began with
    /// one): another comma or the end of the line now means an empty field.
    after_comma: bool,
    /// Nothing but blanks seen yet.
    at_start: bool,
    done: bool,
}

/// Splits `line` into number tokens (see [`Tokens`]).
pub fn tokens(line: &str) -> Tokens<'_> {
    Tokens {
        s: line,
        pos: 0,
        field: 1,
        after_comma: false,
        at_start: true,
        done: false,
    }
}

#[inline]
fn is_blank(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\x0c' | b'\x0b')
}

impl<'a> Iterator for Tokens<'a> {
    type Item = Result<&'a str, usize>;

    #[inline]
    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        let b = self.s.as_bytes();
        loop {
            while self.pos < b.len() && is_blank(b[self.pos]) {
                self.pos += 1;
            }
            if self.pos == b.len() {
                self.done = true;
                // A trailing comma leaves an empty last field.
                return self.after_comma.then_some(Err(self.field));
            }
            if b[self.pos] == b',' {
                if self.at_start || self.after_comma {
                    self.done = true;
                    return Some(Err(self.field));
                }
                self.after_comma = true;
                self.pos += 1;
                continue;
            }
            let start = self.pos;
            while self.pos < b.len() && b[self.pos] != b',' && !is_blank(b[self.pos]) {
                self.pos += 1;
            }
            self.at_start = false;
            self.after_comma = false;
            self.field += 1;
            // Separators are ASCII, so these are char boundaries.
            return Some(Ok(&self.s[start..self.pos]));
        }
    }
}

/// Parses every number of `line` into `out`, in order, and returns how many
/// the line holds. Values beyond `out.len()` are still parsed (so that a
/// word anywhere is reported as such) but dropped; the caller compares the
/// count with what it needs.
#[inline]
pub fn parse_numbers_into(line: &str, out: &mut [f64]) -> Result<usize, ParseError> {
    let mut n = 0;
    for tok in tokens(line) {
        let tok = tok.map_err(|field| ParseError::EmptyField { field })?;
        let v = parse_f64(tok).map_err(|e| e.at(n + 1, tok))?;
        if let Some(slot) = out.get_mut(n) {
            *slot = v;
        }
        n += 1;
    }
    Ok(n)
}

/// Parses exactly `out.len()` numbers from `line`; `what` names them for the
/// message when the count is wrong (called only then, so it may allocate).
#[inline]
pub fn parse_row(
    line: &str,
    out: &mut [f64],
    what: impl FnOnce() -> String,
) -> Result<(), ParseError> {
    let n = parse_numbers_into(line, out)?;
    if n == out.len() {
        Ok(())
    } else {
        Err(ParseError::WrongCount {
            expected: out.len(),
            found: n,
            what: what(),
        })
    }
}

/// `x` in shortest round-trip form (`1.0`, `0.001`, `1e-7`, `-0.0`).
/// NaN and infinities come out as `NaN`, `inf`, `-inf`, which no reader of
/// this crate accepts; writers check for them first.
///
/// The text is ryu's (`ryu::Buffer::format`), byte for byte, the form every
/// file nap writes has had; it is made by zmij, which finds the same
/// shortest digits (Schubfach) and lays them out as ryu does except that it
/// writes a positive exponent as `e+16` where ryu writes `e16`, so the `+`
/// is taken out. zmij takes about 19 ns a number where ryu takes 33 (a
/// trace's numbers, `scripts/bench-napfld.sh`); the unit tests compare the
/// two over the special values and millions of random bit patterns.
pub fn fmt_f64(x: f64) -> String {
    let mut out = Vec::with_capacity(MAX_F64_LEN);
    push_f64(&mut out, x);
    // Only ASCII digits, `.`, `-`, `e`, `NaN` and `inf` are written.
    String::from_utf8(out).unwrap_or_default()
}

/// An `f32` (a UDS field) in the shortest form that reads back to it as
/// an `f32`, laid out as [`fmt_f64`] lays out an `f64` (ryu's text).
pub fn fmt_f32(x: f32) -> String {
    // The only `+` zmij writes is a positive exponent's (for an f32 from
    // 1e9 or so up, not 1e16 as for an f64).
    zmij::Buffer::new().format(x).replacen('+', "", 1)
}

/// Writes `x` in shortest round-trip form (see [`fmt_f64`]) without
/// allocating.
pub fn write_f64(w: &mut impl Write, x: f64) -> io::Result<()> {
    let mut buf = zmij::Buffer::new();
    let text = buf.format(x).as_bytes();
    match plus_at(x, text) {
        None => w.write_all(text),
        Some(i) => {
            w.write_all(&text[..i])?;
            w.write_all(&text[i + 1..])
        }
    }
}

/// Most bytes a shortest round-trip f64 takes (`-2.2250738585072014e-308`).
const MAX_F64_LEN: usize = 24;

/// Where zmij's text of `x` has the `+` of a positive exponent, which ryu
/// does not write. Both write a decimal exponent only below 1e-5 and from
/// 1e16 up, so below 1e16 there is none to look for.
#[inline(always)]
fn plus_at(x: f64, text: &[u8]) -> Option<usize> {
    if x.abs() < 1e16 {
        return None;
    }
    text.iter().position(|&b| b == b'+')
}

/// Takes out of the text just appended to `out` (its last `n` bytes) the
/// `+` of its exponent: out of the inner loop, for the rare large value.
#[cold]
#[inline(never)]
fn drop_plus(out: &mut Vec<u8>, n: usize) {
    let start = out.len() - n;
    if let Some(i) = out[start..].iter().position(|&b| b == b'+') {
        out.remove(start + i);
    }
}

/// Appends `text` (at most 24 bytes) to `out` by two fixed-size copies that
/// overlap, as memcpy does inside: `extend_from_slice` of a short slice of
/// unknown length is a call to memcpy, which took 5 % of napfld's CPU.
#[inline(always)]
fn append_short(out: &mut Vec<u8>, text: &[u8]) {
    let start = out.len();
    if let (Some(head), Some(tail)) = (text.first_chunk::<16>(), text.last_chunk::<16>()) {
        out.extend_from_slice(head);
        out.truncate(start + text.len() - 16);
        out.extend_from_slice(tail);
    } else if let (Some(head), Some(tail)) = (text.first_chunk::<8>(), text.last_chunk::<8>()) {
        out.extend_from_slice(head);
        out.truncate(start + text.len() - 8);
        out.extend_from_slice(tail);
    } else {
        out.extend_from_slice(text);
    }
}

/// Appends `x` in shortest round-trip form (the text of [`fmt_f64`]) to
/// `out`: the writers' inner loop.
#[inline]
pub fn push_f64(out: &mut Vec<u8>, x: f64) {
    let mut buf = zmij::Buffer::new();
    let text = buf.format(x).as_bytes();
    append_short(out, text);
    if x.abs() >= 1e16 {
        drop_plus(out, text.len());
    }
}

/// Writes `values` separated by `sep` and ends the line.
pub(crate) fn write_row(w: &mut impl Write, values: &[f64], sep: &str) -> io::Result<()> {
    for (i, &v) in values.iter().enumerate() {
        if i > 0 {
            w.write_all(sep.as_bytes())?;
        }
        write_f64(w, v)?;
    }
    w.write_all(b"\n")
}

/// An I/O error for a value a writer refuses because its text could not be
/// read back (NaN or an infinity).
pub(crate) fn non_finite(what: &str, v: f64) -> io::Error {
    io::Error::new(
        io::ErrorKind::InvalidData,
        format!("cannot write {what}: {v} is not a finite number"),
    )
}

/// True for a line that carries nothing: blank, or a comment starting with
/// `*` or `#` after optional leading blanks.
#[inline]
pub fn is_comment_or_blank(line: &str) -> bool {
    match line.trim_start().as_bytes().first() {
        None => true,
        Some(b'*' | b'#') => true,
        Some(_) => false,
    }
}

/// Reads text line by line with the guarantees every reader needs: bounded
/// memory per line ([`MAX_LINE`]), invalid UTF-8 as an error naming the line,
/// 1-based line numbers for messages, one reused buffer (no allocation per
/// line), and one line of push-back so that a caller can look at the first
/// data line and hand the reader on without losing it.
#[derive(Debug)]
pub struct LineReader<R> {
    r: R,
    name: String,
    buf: String,
    line: u64,
    replay: bool,
}

impl<R: BufRead> LineReader<R> {
    /// A reader of `r`, called `name` in messages.
    pub fn new(r: R, name: &str) -> LineReader<R> {
        LineReader {
            r,
            name: name.to_string(),
            buf: String::with_capacity(256),
            line: 0,
            replay: false,
        }
    }

    /// The display name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of the current line (the last one read); 0 before the first.
    pub fn line_number(&self) -> u64 {
        self.line
    }

    /// The current line, without its line ending.
    pub fn text(&self) -> &str {
        &self.buf
    }

    /// A parse error at the current line (line 1 if nothing was read, as for
    /// an empty file).
    pub fn error(&self, kind: ParseError) -> FormatError {
        FormatError::parse(&self.name, self.line.max(1), kind)
    }

    /// The underlying reader, positioned just after the current line (any
    /// pushed-back line is lost): to read the rest of the input another way.
    pub fn into_inner(self) -> R {
        self.r
    }

    /// Makes the next [`LineReader::next_line`] return the current line
    /// again.
    pub fn unread(&mut self) {
        self.replay = true;
    }

    /// Advances to the next line; `Ok(false)` at the end of the input.
    pub fn next_line(&mut self) -> Result<bool, FormatError> {
        if self.replay {
            self.replay = false;
            return Ok(true);
        }
        // Take the String's bytes (no copy) so that `read_until` can fill
        // them, then validate them back into the String (no copy either).
        let mut bytes = std::mem::take(&mut self.buf).into_bytes();
        bytes.clear();
        let limit = MAX_LINE as u64 + 1;
        let n = match (&mut self.r).take(limit).read_until(b'\n', &mut bytes) {
            Ok(n) => n,
            Err(e) => {
                self.buf = String::from_utf8(bytes).unwrap_or_default();
                return Err(FormatError::io(&self.name, e));
            }
        };
        if n == 0 {
            // Nothing was read, so `bytes` is empty (and valid UTF-8).
            self.buf = String::from_utf8(bytes).unwrap_or_default();
            return Ok(false);
        }
        self.line += 1;
        if bytes.last() == Some(&b'\n') {
            bytes.pop();
            if bytes.last() == Some(&b'\r') {
                bytes.pop();
            }
        } else if bytes.len() > MAX_LINE {
            return Err(self.error(ParseError::LineTooLong { limit: MAX_LINE }));
        }
        match String::from_utf8(bytes) {
            Ok(s) => self.buf = s,
            Err(e) => {
                let mut v = e.into_bytes();
                v.clear();
                // An empty Vec is valid UTF-8: keep its capacity.
                self.buf = String::from_utf8(v).unwrap_or_default();
                return Err(self.error(ParseError::InvalidUtf8));
            }
        }
        if self.line == 1 {
            // A byte-order mark some editors put first is not data.
            if let Some(rest) = self.buf.strip_prefix('\u{feff}') {
                self.buf = rest.to_string();
            }
        }
        Ok(true)
    }

    /// Advances to the next line that is neither blank nor a comment (see
    /// [`is_comment_or_blank`]); `Ok(false)` at the end of the input.
    pub fn next_data_line(&mut self) -> Result<bool, FormatError> {
        while self.next_line()? {
            if !is_comment_or_blank(&self.buf) {
                return Ok(true);
            }
        }
        Ok(false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The three ways out (`push_f64`, `fmt_f64`, `write_f64`) of `x`,
    /// checked to agree, and ryu's text of it.
    fn ours_and_ryus(x: f64) -> (String, String) {
        let mut pushed = b"x,".to_vec();
        push_f64(&mut pushed, x);
        let mut written = Vec::new();
        write_f64(&mut written, x).unwrap();
        let formatted = fmt_f64(x);
        assert_eq!(&pushed[2..], formatted.as_bytes(), "push_f64 of {x:e}");
        assert_eq!(written, formatted.as_bytes(), "write_f64 of {x:e}");
        (formatted, ryu::Buffer::new().format(x).to_string())
    }

    #[test]
    fn numbers_are_written_as_ryu_writes_them() {
        let mut special = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            0.3,
            1e-5,
            1.2345e-5,
            9.999999999999999e-6,
            1e-6,
            1e-7,
            123456.0,
            1e15,
            9999999999999998.0,
            1e16,
            -1e16,
            1.2345678901234568e16,
            123456789012345680000.0,
            1e21,
            1e22,
            1e100,
            -1e300,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            f64::MIN_POSITIVE / 2.0,
            f64::from_bits(1),
            -f64::from_bits(1),
            f64::EPSILON,
            std::f64::consts::PI,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        // Every power of ten and its neighbours, where the layouts switch.
        for k in -325..=308 {
            let p: f64 = format!("1e{k}").parse().unwrap();
            special.extend([
                p,
                f64::from_bits(p.to_bits() + 1),
                -f64::from_bits(p.to_bits().saturating_sub(1)),
            ]);
        }
        for x in special {
            let (ours, ryus) = ours_and_ryus(x);
            assert_eq!(ours, ryus, "{x:e}");
        }
    }

    #[test]
    fn f32_values_are_written_as_ryu_writes_them() {
        let mut bits: u32 = 0x7f4a_7c15;
        let special = [
            0.0,
            -0.0,
            1.0,
            0.1,
            1e-5,
            1e-6,
            1e16,
            3.4e38,
            1e-45,
            f32::NAN,
            f32::INFINITY,
        ];
        let random = (0..1_000_000).map(|_| {
            bits ^= bits << 13;
            bits ^= bits >> 17;
            bits ^= bits << 5;
            f32::from_bits(bits)
        });
        for x in special.into_iter().chain(random) {
            assert_eq!(fmt_f32(x), ryu::Buffer::new().format(x), "{x:e}");
        }
    }

    #[test]
    fn random_bit_patterns_are_written_as_ryu_writes_them() {
        // xorshift64: two million doubles of every exponent and sign.
        let mut bits: u64 = 0x9e37_79b9_7f4a_7c15;
        for _ in 0..2_000_000 {
            bits ^= bits << 13;
            bits ^= bits >> 7;
            bits ^= bits << 17;
            let x = f64::from_bits(bits);
            let (ours, ryus) = ours_and_ryus(x);
            assert_eq!(ours, ryus, "bits {bits:#x}");
        }
    }

    fn nums(line: &str) -> Result<Vec<f64>, ParseError> {
        let mut out = [0.0; 32];
        let n = parse_numbers_into(line, &mut out)?;
        Ok(out[..n.min(32)].to_vec())
    }

    #[test]
    fn separators_commas_blanks_and_tabs() {
        assert_eq!(nums("1,2, 3").unwrap(), vec![1.0, 2.0, 3.0]);
        assert_eq!(nums("1 2 3").unwrap(), vec![1.0, 2.0, 3.0]);
        assert_eq!(nums(" 1\t2 ,  3  ").unwrap(), vec![1.0, 2.0, 3.0]);
        assert_eq!(nums("1 ,2").unwrap(), vec![1.0, 2.0]);
        assert_eq!(nums("").unwrap(), Vec::<f64>::new());
        assert_eq!(nums("   ").unwrap(), Vec::<f64>::new());
    }

    #[test]
    fn empty_fields_are_errors() {
        assert_eq!(nums("1,,2"), Err(ParseError::EmptyField { field: 2 }));
        assert_eq!(nums("1, ,2"), Err(ParseError::EmptyField { field: 2 }));
        assert_eq!(nums(",1"), Err(ParseError::EmptyField { field: 1 }));
        assert_eq!(nums("1,2,"), Err(ParseError::EmptyField { field: 3 }));
        assert_eq!(nums(","), Err(ParseError::EmptyField { field: 1 }));
    }

    #[test]
    fn fortran_spellings() {
        assert_eq!(
            nums(".25,-.09,1.,1.5E+03,1.5D+03,2d-1,+3").unwrap(),
            vec![0.25, -0.09, 1.0, 1500.0, 1500.0, 0.2, 3.0]
        );
    }

    #[test]
    fn words_nan_inf_and_overflow_are_refused() {
        assert_eq!(
            nums("1 abc"),
            Err(ParseError::NotANumber {
                field: 2,
                found: "abc".into()
            })
        );
        for t in ["NaN", "nan", "inf", "-inf", "Infinity", "+INF"] {
            assert_eq!(
                nums(t),
                Err(ParseError::NotFinite {
                    field: 1,
                    found: t.into()
                }),
                "{t}"
            );
        }
        assert_eq!(
            nums("0 1e400"),
            Err(ParseError::OutOfRange {
                field: 2,
                found: "1e400".into()
            })
        );
        assert_eq!(parse_f64("-1D400"), Err(NumberError::OutOfRange));
        assert_eq!(parse_f64("1.2.3"), Err(NumberError::NotANumber));
        assert_eq!(parse_f64("d"), Err(NumberError::NotANumber));
        assert_eq!(parse_f64("1dd3"), Err(NumberError::NotANumber));
        // Underflow is not an error: the value is simply that small.
        assert_eq!(parse_f64("1e-400"), Ok(0.0));
    }

    #[test]
    fn row_counts() {
        let mut out = [0.0; 3];
        assert!(parse_row("1 2 3", &mut out, || unreachable!()).is_ok());
        assert_eq!(out, [1.0, 2.0, 3.0]);
        assert_eq!(
            parse_row("1 2 3 4", &mut out, || "a b c".into()),
            Err(ParseError::WrongCount {
                expected: 3,
                found: 4,
                what: "a b c".into()
            })
        );
    }

    #[test]
    fn shortest_forms() {
        assert_eq!(fmt_f64(1.0), "1.0");
        assert_eq!(fmt_f64(1e-7), "1e-7");
        assert_eq!(fmt_f64(-0.0), "-0.0");
        assert_eq!(fmt_f64(0.001), "0.001");
        assert_eq!(fmt_f64(386.089), "386.089");
        let mut v = Vec::new();
        write_f64(&mut v, 0.1).unwrap();
        assert_eq!(v, b"0.1");
    }

    #[test]
    fn numbers_pushed_in_place_are_the_shortest_forms() {
        let mut v = b"x".to_vec();
        for x in [
            1.0,
            -0.0,
            1e-7,
            -2.2250738585072014e-308,
            1.7976931348623157e308,
            0.1,
        ] {
            v.clear();
            push_f64(&mut v, x);
            assert_eq!(v, fmt_f64(x).as_bytes());
        }
        v.clear();
        push_f64(&mut v, f64::NAN);
        assert_eq!(v, b"NaN");
    }

    #[test]
    fn comments() {
        assert!(is_comment_or_blank(""));
        assert!(is_comment_or_blank("  \t"));
        assert!(is_comment_or_blank("* x"));
        assert!(is_comment_or_blank("  # x"));
        assert!(!is_comment_or_blank(" 1, 2"));
    }

    #[test]
    fn line_reader_numbers_lines_and_strips_endings() {
        let mut r = LineReader::new("\u{feff}a\r\nb\n\nc".as_bytes(), "f");
        let mut got = Vec::new();
        while r.next_line().unwrap() {
            got.push((r.line_number(), r.text().to_string()));
        }
        assert_eq!(
            got,
            vec![
                (1, "a".to_string()),
                (2, "b".to_string()),
                (3, String::new()),
                (4, "c".to_string())
            ]
        );
    }

    #[test]
    fn line_reader_unread_replays_the_line() {
        let mut r = LineReader::new("# c\n1 2\n3\n".as_bytes(), "f");
        assert!(r.next_data_line().unwrap());
        assert_eq!(r.text(), "1 2");
        r.unread();
        assert!(r.next_data_line().unwrap());
        assert_eq!((r.line_number(), r.text()), (2, "1 2"));
        assert!(r.next_data_line().unwrap());
        assert_eq!(r.text(), "3");
        assert!(!r.next_data_line().unwrap());
    }

    #[test]
    fn line_reader_invalid_utf8_names_the_line() {
        let mut r = LineReader::new(&b"ok\n\xff\xfe\n"[..], "bin");
        assert!(r.next_line().unwrap());
        let e = r.next_line().unwrap_err();
        assert!(e.to_string().starts_with("bin:2: "), "{e}");
        assert_eq!(e.kind(), Some(&ParseError::InvalidUtf8));
    }

    #[test]
    fn line_reader_refuses_overlong_lines() {
        let long = vec![b'1'; MAX_LINE + 10];
        let mut r = LineReader::new(&long[..], "big");
        let e = r.next_line().unwrap_err();
        assert!(e.to_string().starts_with("big:1: "), "{e}");
        // A line of exactly the limit is fine.
        let mut ok = vec![b'1'; MAX_LINE];
        ok.push(b'\n');
        let mut r = LineReader::new(&ok[..], "ok");
        assert!(r.next_line().unwrap());
        assert_eq!(r.text().len(), MAX_LINE);
    }

    fn finite_f64() -> impl Strategy<Value = f64> {
        prop_oneof![
            any::<u64>().prop_map(f64::from_bits),
            prop::num::f64::SUBNORMAL | prop::num::f64::ZERO | prop::num::f64::NEGATIVE,
            prop::num::f64::NORMAL,
        ]
        .prop_filter("finite", |v| v.is_finite())
    }

    proptest! {
        #[test]
        fn shortest_form_reads_back_bit_identical(x in finite_f64()) {
            let s = fmt_f64(x);
            let y = parse_f64(&s).unwrap();
            prop_assert_eq!(x.to_bits(), y.to_bits(), "{}", s);
        }

        #[test]
        fn pushed_numbers_are_the_shortest_forms(xs in prop::collection::vec(finite_f64(), 1..8)) {
            let mut v = Vec::new();
            let mut want = String::new();
            for &x in &xs {
                push_f64(&mut v, x);
                want.push_str(&fmt_f64(x));
            }
            prop_assert_eq!(v, want.into_bytes());
        }

        #[test]
        fn tokens_never_panic(s in "\\PC*") {
            let mut out = [0.0; 4];
            // Either answer is fine; the property is that there is one.
            std::hint::black_box(parse_numbers_into(&s, &mut out)).ok();
        }

        #[test]
        fn separated_rows_read_back(xs in prop::collection::vec(finite_f64(), 0..10),
                                    sep in prop_oneof![Just(" "), Just(","), Just(", "), Just("\t")]) {
            let line = xs.iter().map(|&x| fmt_f64(x)).collect::<Vec<_>>().join(sep);
            let mut out = vec![0.0; xs.len()];
            let n = parse_numbers_into(&line, &mut out).unwrap();
            prop_assert_eq!(n, xs.len());
            for (a, b) in xs.iter().zip(&out) {
                prop_assert_eq!(a.to_bits(), b.to_bits());
            }
        }
    }
}
