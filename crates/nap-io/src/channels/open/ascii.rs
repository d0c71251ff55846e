//! ASCII channels: one or more numbers per line, blank- and/or
//! comma-separated, as the report's UDS2ASCII wrote them
//! (`FORMAT(1X,6(G12.5,1X))`, six per line, the last line shorter) or one per
//! line as NHTSA's UDSConv and our `uds2ascii` write them. Blank lines and
//! `#`/`*` comment lines are skipped. The file carries no time and no unit:
//! the caller supplies both. Strict as every reader here: a word, NaN, an
//! infinity or `1e400` is an error naming `file:line`.

use crate::channels::stream::Parse;
use crate::channels::ChannelError;
use crate::error::{quote, FormatError, ParseError};
use crate::numbers::{parse_f64, tokens, LineReader};
use std::io::BufRead;

/// Reads the numbers of an ASCII channel (see the module docs); `name` is
/// for messages. A file without a single number is an error.
pub fn read_ascii<R: BufRead>(r: R, name: &str) -> Result<Vec<f64>, FormatError> {
    let mut p = AsciiParse::new(r, name);
    let mut values = Vec::new();
    while p.next_line(&mut values)? {}
    Ok(values)
}

/// An ASCII channel read line by line (the streaming form of
/// [`read_ascii`]).
pub(crate) struct AsciiParse<R> {
    lines: LineReader<R>,
    count: usize,
}

impl<R: BufRead> AsciiParse<R> {
    pub(crate) fn new(r: R, name: &str) -> AsciiParse<R> {
        AsciiParse {
            lines: LineReader::new(r, name),
            count: 0,
        }
    }

    /// Appends the numbers of the next data line; `Ok(false)` at the end
    /// (and an error if the file held no number at all).
    fn next_line(&mut self, values: &mut Vec<f64>) -> Result<bool, FormatError> {
        let lines = &mut self.lines;
        if !lines.next_data_line()? {
            if self.count == 0 {
                return Err(lines.error(ParseError::UnexpectedEof {
                    expected: "the numbers of a channel".into(),
                }));
            }
            return Ok(false);
        }
        let line = lines.text();
        for (i, tok) in tokens(line).enumerate() {
            let tok = tok.map_err(|field| lines.error(ParseError::EmptyField { field }))?;
            match parse_f64(tok) {
                Ok(v) => {
                    values.push(v);
                    self.count += 1;
                }
                // `uds2ascii --time` writes a `time,value` header: say it
                // is one, not only "not a number".
                Err(_) if self.count == 0 && i == 0 && tok.eq_ignore_ascii_case("time") => {
                    return Err(lines.error(ParseError::HeaderRow {
                        found: quote(line.trim()),
                    }));
                }
                Err(e) => return Err(lines.error(e.at(i + 1, tok))),
            }
        }
        Ok(true)
    }
}

impl<R: BufRead + Send> Parse for AsciiParse<R> {
    fn read(
        &mut self,
        values: &mut Vec<f64>,
        _times: &mut Vec<f64>,
        want: usize,
    ) -> Result<usize, ChannelError> {
        let before = values.len();
        while values.len() - before < want && self.next_line(values)? {}
        Ok(values.len() - before)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn ascii(text: &str) -> Result<Vec<f64>, FormatError> {
        read_ascii(text.as_bytes(), "ch.txt")
    }

    fn err(text: &str) -> String {
        ascii(text).unwrap_err().to_string()
    }

    #[test]
    fn ascii_reads_any_count_per_line_with_either_separator() {
        let t = "# uds2ascii\n* report\n\n  1.0000      2.5000     -3.0000      4.0000      5.0000      6.0000\n\
                 7,8\n9\n";
        assert_eq!(
            ascii(t).unwrap(),
            vec![1.0, 2.5, -3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
        );
        assert_eq!(ascii("1.5D+03\n.25\n").unwrap(), vec![1500.0, 0.25]);
    }

    #[test]
    fn ascii_errors_name_file_and_line() {
        assert_eq!(
            err("1 2\n3 NaN\n"),
            "ch.txt:2: field 2: expected a finite number, found \"NaN\""
        );
        assert_eq!(
            err("1\n\n1e400\n"),
            "ch.txt:3: field 1: expected a number within the range of f64, found \"1e400\""
        );
        assert_eq!(
            err("1 two\n"),
            "ch.txt:1: field 2: expected a number, found \"two\""
        );
        assert_eq!(
            err("1,,2\n"),
            "ch.txt:1: field 2: expected a number, found an empty field between separators"
        );
        assert_eq!(
            err("# only a comment\n"),
            "ch.txt:1: expected the numbers of a channel, found end of file"
        );
        assert_eq!(
            err(""),
            "ch.txt:1: expected the numbers of a channel, found end of file"
        );
        assert_eq!(
            err("time,value\n0,1\n"),
            "ch.txt:1: expected the numbers of one channel, found a header row \"time,value\""
        );
        assert!(read_ascii(&b"1\n\xff\n"[..], "b")
            .unwrap_err()
            .to_string()
            .starts_with("b:2: "));
    }

    proptest! {
        #[test]
        fn ascii_round_trips_bit_identical(xs in prop::collection::vec(
            any::<u64>().prop_map(f64::from_bits).prop_filter("finite", |v| v.is_finite()), 1..40),
            per_line in 1usize..7) {
            let text: String = xs.chunks(per_line)
                .map(|c| c.iter().map(|&x| crate::numbers::fmt_f64(x)).collect::<Vec<_>>().join(" ") + "\n")
                .collect();
            let back = ascii(&text).unwrap();
            prop_assert_eq!(back.len(), xs.len());
            for (a, b) in back.iter().zip(&xs) {
                prop_assert_eq!(a.to_bits(), b.to_bits());
            }
        }
    }
}
