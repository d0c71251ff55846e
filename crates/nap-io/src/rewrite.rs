//! The numbers of a text file, each with its place, so that some can be
//! replaced and everything else kept byte for byte: napcfc's way of writing
//! a filtered file in the format it came in (the same header, comments,
//! separators and line endings; only the filtered values change).
//!
//! [`TextNumbers::scan`] splits the file as every text reader of this crate
//! does ([`crate::numbers::LineReader`] and [`crate::numbers::tokens`]):
//! lines end at `\n` (a `\r` before it belongs to the ending), a byte-order
//! mark opening the file is not data, blank lines and `#`/`*` comment lines
//! hold nothing, and a data line's tokens are separated by commas and/or
//! blanks. Every token of every data line is kept (label words too), with
//! its line number.
//!
//! Where a reader's values lie among the tokens: a table's samples (a trace,
//! a 7-column file) are its last `rows x columns` tokens, row by row, since
//! everything before them is header; a channel's values are found by
//! [`TextNumbers::locate`], which checks every candidate token against the
//! value read, bit for bit, so a rewrite never lands on the wrong number.
//!
//! [`TextNumbers::rewrite`] writes new values in shortest round-trip form.
//! A number after two or more blanks (a column aligned with spaces, as
//! uds2ascii writes) keeps its right edge where it was, as far as its blanks
//! allow (one at least stays); any other number is replaced where it stands.

use crate::numbers::{is_comment_or_blank, parse_f64};

/// One token: its byte range in the text and its 1-based line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Token {
    /// Offset of its first byte.
    pub start: usize,
    /// Offset just past its last byte.
    pub end: usize,
    /// 1-based line number.
    pub line: u64,
}

/// A token as stored: 16 bytes, as a long record has millions (a line is at
/// most `numbers::MAX_LINE` long, so its length fits; a line number beyond
/// u32 saturates).
#[derive(Debug, Clone, Copy)]
struct Packed {
    start: usize,
    len: u32,
    line: u32,
}

impl Packed {
    fn unpack(self) -> Token {
        Token {
            start: self.start,
            end: self.start + self.len as usize,
            line: u64::from(self.line),
        }
    }
}

/// The tokens of a text file's data lines, in order.
#[derive(Debug, Clone)]
pub struct TextNumbers<'a> {
    text: &'a str,
    tokens: Vec<Packed>,
}

/// Blanks as [`crate::numbers::tokens`] skips them.
fn is_blank(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\x0c' | b'\x0b')
}

/// A token separator: a blank or a comma.
fn is_separator(b: u8) -> bool {
    b == b',' || is_blank(b)
}

impl<'a> TextNumbers<'a> {
    /// Scans `text` (see the module docs).
    pub fn scan(text: &'a str) -> TextNumbers<'a> {
        let mut tokens = Vec::new();
        let mut pos = 0;
        let mut line = 0u64;
        while pos < text.len() {
            line += 1;
            let end = text[pos..].find('\n').map_or(text.len(), |i| pos + i);
            let mut start = pos;
            if line == 1 && text[pos..end].starts_with('\u{feff}') {
                start += '\u{feff}'.len_utf8();
            }
            let body = &text[start..end];
            if !is_comment_or_blank(body) {
                let b = body.as_bytes();
                let mut i = 0;
                while i < b.len() {
                    if is_separator(b[i]) {
                        i += 1;
                        continue;
                    }
                    let j = b[i..]
                        .iter()
                        .position(|&c| is_separator(c))
                        .map_or(b.len(), |k| i + k);
                    tokens.push(Packed {
                        start: start + i,
                        len: u32::try_from(j - i).unwrap_or(u32::MAX),
                        line: u32::try_from(line).unwrap_or(u32::MAX),
                    });
                    i = j;
                }
            }
            pos = end + 1;
        }
        TextNumbers { text, tokens }
    }

    /// Number of tokens.
    pub fn len(&self) -> usize {
        self.tokens.len()
    }

    /// Whether the file holds no token.
    pub fn is_empty(&self) -> bool {
        self.tokens.is_empty()
    }

    /// Token `i` (its range and line).
    pub fn token(&self, i: usize) -> Option<Token> {
        self.tokens.get(i).map(|t| t.unpack())
    }

    /// The text of token `i`.
    pub fn text(&self, i: usize) -> Option<&'a str> {
        self.token(i).map(|t| &self.text[t.start..t.end])
    }

    /// The value of token `i`, read as the readers read numbers (`None` if it
    /// is not a finite number).
    pub fn value(&self, i: usize) -> Option<f64> {
        parse_f64(self.text(i)?).ok()
    }

    /// The line of token `i`.
    pub fn line(&self, i: usize) -> Option<u64> {
        self.token(i).map(|t| t.line)
    }

    /// Whether tokens `first, first + stride, ...` (`values.len()` of them)
    /// read as exactly `values`, bit for bit.
    fn matches(&self, first: usize, stride: usize, values: &[f64]) -> bool {
        values.iter().enumerate().all(|(k, v)| {
            self.value(first + k * stride)
                .is_some_and(|x| x.to_bits() == v.to_bits())
        })
    }

    /// The tokens that hold a channel's `values`, in order, or `None` if they
    /// cannot be told. Tried in turn, each checked against every value bit
    /// for bit: the file's last `n` tokens (a list of numbers, or numbers
    /// after a header: ASCII lists, ISO-MME channel files); then one column
    /// of the last `n` rows of `k` tokens, `k` the number of tokens on the
    /// last data line, the last column first (a `time,value` file).
    pub fn locate(&self, values: &[f64]) -> Option<Vec<usize>> {
        let n = values.len();
        if n == 0 || n > self.len() {
            return None;
        }
        let seq = |first: usize, stride: usize| (0..n).map(|k| first + k * stride).collect();
        if self.matches(self.len() - n, 1, values) {
            return Some(seq(self.len() - n, 1));
        }
        let last_line = self.tokens.last()?.line;
        let k = self
            .tokens
            .iter()
            .rev()
            .take_while(|t| t.line == last_line)
            .count();
        if k < 2 || n.checked_mul(k)? > self.len() {
            return None;
        }
        let base = self.len() - n * k;
        (0..k)
            .rev()
            .find(|&o| self.matches(base + o, k, values))
            .map(|o| seq(base + o, k))
    }

    /// The text with token `i` replaced by `v` for each `(i, v)` of `edits`
    /// (in increasing `i`, each once), in shortest round-trip form (see the
    /// module docs for the spacing). `Err(i)` for a value that is not finite
    /// (it would not read back) or an edit out of order or range.
    pub fn rewrite(&self, edits: &[(usize, f64)]) -> Result<String, usize> {
        let mut out = String::with_capacity(self.text.len() + self.text.len() / 4);
        let mut copied = 0;
        let mut last: Option<usize> = None;
        for &(i, v) in edits {
            if last.is_some_and(|l| i <= l) || !v.is_finite() {
                return Err(i);
            }
            let t = self.token(i).ok_or(i)?;
            last = Some(i);
            let new = crate::numbers::fmt_f64(v);
            // The spaces just before the token, on its line.
            let before = &self.text.as_bytes()[copied..t.start];
            let run = before.iter().rev().take_while(|&&b| b == b' ').count();
            out.push_str(&self.text[copied..t.start - run]);
            let old = t.end - t.start;
            let spaces = if run >= 2 {
                (run + old).saturating_sub(new.len()).max(1)
            } else {
                run
            };
            for _ in 0..spaces {
                out.push(' ');
            }
            out.push_str(&new);
            copied = t.end;
        }
        out.push_str(&self.text[copied..]);
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(t: &TextNumbers) -> Vec<(String, u64)> {
        (0..t.len())
            .map(|i| (t.text(i).unwrap().to_string(), t.line(i).unwrap()))
            .collect()
    }

    #[test]
    fn scans_data_lines_as_the_readers_split_them() {
        let text = "\u{feff}# comment 1 2\n* 3\n\ntime,wx\r\n 0.5, 1\t2 ,3\r\n  # 9\n4";
        let t = TextNumbers::scan(text);
        // Lines 1-3 and 6 are a comment (after the BOM), a comment, a
        // blank line and an indented comment.
        let want: Vec<(String, u64)> = [
            ("time", 4),
            ("wx", 4),
            ("0.5", 5),
            ("1", 5),
            ("2", 5),
            ("3", 5),
            ("4", 7),
        ]
        .iter()
        .map(|(s, l)| (s.to_string(), *l))
        .collect();
        assert_eq!(texts(&t), want);
        assert_eq!(t.value(2), Some(0.5));
        assert_eq!(t.value(0), None);
        // A BOM before data is not part of the first token.
        let t = TextNumbers::scan("\u{feff}1.5 2\n");
        assert_eq!(t.text(0), Some("1.5"));
    }

    #[test]
    fn rewrite_changes_only_the_numbers_asked() {
        let text = "# keep me\ntime,a,b\r\n0,1.5,2\r\n0.001,-3,4e-3\r\n";
        let t = TextNumbers::scan(text);
        // Tokens: time a b | 0 1.5 2 | 0.001 -3 4e-3.
        let out = t.rewrite(&[(4, 0.1), (7, 1.0 / 3.0)]).unwrap();
        assert_eq!(
            out,
            "# keep me\ntime,a,b\r\n0,0.1,2\r\n0.001,0.3333333333333333,4e-3\r\n"
        );
        assert_eq!(t.rewrite(&[]).unwrap(), text);
        assert_eq!(t.rewrite(&[(4, f64::NAN)]), Err(4));
        assert_eq!(t.rewrite(&[(5, 1.0), (4, 1.0)]), Err(4));
        assert_eq!(t.rewrite(&[(99, 1.0)]), Err(99));
    }

    #[test]
    fn aligned_columns_keep_their_right_edge() {
        let text = "      1.0000      2.5000\n 0.5 -1.0\n";
        let t = TextNumbers::scan(text);
        let out = t
            .rewrite(&[(0, 1.25), (1, -2.0009765625), (2, 0.25), (3, -1.125)])
            .unwrap();
        // Aligned (two or more blanks): right edges at columns 12 and 24,
        // a longer number eats blanks down to one. Single blanks (the
        // report layout) stay single.
        assert_eq!(out, "        1.25 -2.0009765625\n 0.25 -1.125\n");
    }

    #[test]
    fn locate_finds_a_channel_after_a_header_or_in_a_column() {
        let iso = "Name of the channel :HEAD ACC\nNumber of samples :3\nSampling interval :1e-4\n0.5\n1.5\n2\n";
        let t = TextNumbers::scan(iso);
        let idx = t.locate(&[0.5, 1.5, 2.0]).unwrap();
        assert_eq!(
            idx.iter().map(|&i| t.line(i).unwrap()).collect::<Vec<_>>(),
            [4, 5, 6]
        );
        let two = "time,value\n0,5\n0.1,6\n0.2,7\n";
        let t = TextNumbers::scan(two);
        let idx = t.locate(&[5.0, 6.0, 7.0]).unwrap();
        assert_eq!(
            idx.iter().map(|&i| t.text(i).unwrap()).collect::<String>(),
            "567"
        );
        // Values that are not in the file are not found anywhere.
        assert_eq!(t.locate(&[5.0, 6.0, 7.5]), None);
        assert_eq!(t.locate(&[]), None);
        assert_eq!(TextNumbers::scan("1\n").locate(&[1.0, 2.0]), None);
        // Bit for bit: -0 is not 0.
        assert_eq!(TextNumbers::scan("-0.0\n").locate(&[0.0]), None);
    }
}
