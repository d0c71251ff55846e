//! The error type of every reader in this crate.
//!
//! A parse error always knows the input's display name and the 1-based line
//! it concerns, and displays as `name:line: what was expected, what was
//! found`, so that a tool can print it as it is. Problems
//! of the whole file (no header, too few rows, a missing block) are reported
//! at the line where the input ended, which is where an editor should look.
//!
//! The reason is a separate enum, [`ParseError`], with structured fields, so
//! that tests and callers can match on it without parsing the message.

use nap_core::decimal::Short;
use std::io;
use thiserror::Error;

/// Longest piece of offending text quoted in a message. Longer text is cut
/// (on a character boundary) and marked with `...`: a megabyte-long line of
/// binary noise must not turn into a megabyte-long message.
pub const MAX_QUOTE: usize = 40;

/// An input that could not be read, or read but not understood.
#[derive(Debug, Error)]
pub enum FormatError {
    /// The input could not be read at all (missing file, permission, a
    /// failing pipe).
    #[error("{name}: {error}")]
    Io {
        /// Display name of the input.
        name: String,
        /// What the operating system said. Named `error`, not `source`:
        /// thiserror takes a field named `source` as the error's source, and
        /// `{:#}` then printed the reason twice ("x: No such file or
        /// directory (os error 2): No such file or directory (os error 2)").
        error: io::Error,
    },
    /// The input was read but a line of it is not what the format requires.
    #[error("{name}:{line}: {kind}")]
    Parse {
        /// Display name of the input.
        name: String,
        /// 1-based line number.
        line: u64,
        /// What was expected and what was found. Deliberately not marked as
        /// the error's source: it is already part of this message, and an
        /// `anyhow` chain would print it twice.
        kind: ParseError,
    },
}

impl FormatError {
    /// A parse error of input `name` at `line`.
    pub fn parse(name: &str, line: u64, kind: ParseError) -> FormatError {
        FormatError::Parse {
            name: name.to_string(),
            line,
            kind,
        }
    }

    /// An I/O error of input `name`.
    pub fn io(name: &str, error: io::Error) -> FormatError {
        FormatError::Io {
            name: name.to_string(),
            error,
        }
    }

    /// The line a parse error concerns (`None` for an I/O error).
    pub fn line(&self) -> Option<u64> {
        match self {
            FormatError::Parse { line, .. } => Some(*line),
            FormatError::Io { .. } => None,
        }
    }

    /// The reason of a parse error (`None` for an I/O error).
    pub fn kind(&self) -> Option<&ParseError> {
        match self {
            FormatError::Parse { kind, .. } => Some(kind),
            FormatError::Io { .. } => None,
        }
    }
}

/// Why a line was not accepted. Each message reads after `name:line: `.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ParseError {
    /// The line holds bytes that are not UTF-8 text.
    #[error("expected text, found bytes that are not valid UTF-8 (a binary file?)")]
    InvalidUtf8,
    /// The line is longer than the readers accept.
    #[error("expected a line of at most {limit} bytes, found a longer one (a binary file?)")]
    LineTooLong {
        /// The limit, in bytes.
        limit: usize,
    },
    /// Two separating commas with nothing between them (or a comma at the
    /// start or end of the line). List-directed FORTRAN would read a null
    /// value there and keep the previous value; we refuse to guess.
    #[error("field {field}: expected a number, found an empty field between separators")]
    EmptyField {
        /// 1-based index of the empty field.
        field: usize,
    },
    /// A field that is not a number at all.
    #[error("field {field}: expected a number, found {found:?}")]
    NotANumber {
        /// 1-based field index.
        field: usize,
        /// The field's text (cut to [`MAX_QUOTE`] characters).
        found: String,
    },
    /// `NaN`, `inf` or `infinity` in any spelling.
    #[error("field {field}: expected a finite number, found {found:?}")]
    NotFinite {
        /// 1-based field index.
        field: usize,
        /// The field's text (cut to [`MAX_QUOTE`] characters).
        found: String,
    },
    /// A number whose magnitude exceeds the largest f64 (e.g. `1e400`).
    #[error("field {field}: expected a number within the range of f64, found {found:?}")]
    OutOfRange {
        /// 1-based field index.
        field: usize,
        /// The field's text (cut to [`MAX_QUOTE`] characters).
        found: String,
    },
    /// A row with the wrong number of values.
    #[error(
        "expected {expected} {} ({what}), found {found}",
        if *.expected == 1 { "number" } else { "numbers" }
    )]
    WrongCount {
        /// How many the format requires.
        expected: usize,
        /// How many the line holds.
        found: usize,
        /// What the values are, e.g. `E120 E121 E122 E123 S121 S122 S123`.
        what: String,
    },
    /// The error-term header with neither 4 nor 6 values.
    #[error(
        "expected 4 numbers (STIME, DTIME, FTIME, R) or 6 (STIME, DTIME, FTIME, R1, R2, R3), \
         found {found}"
    )]
    HeaderCount {
        /// How many the line holds.
        found: usize,
    },
    /// The error-term header of another layout with the wrong count.
    #[error("expected {expected} for layout {layout}, found {found} numbers")]
    LayoutHeaderCount {
        /// The layout's name.
        layout: String,
        /// What its header holds (`4 numbers (STIME, DTIME, FTIME, R)`).
        expected: String,
        /// How many the line holds.
        found: usize,
    },
    /// A value that must be positive is not.
    #[error("expected {what} > 0, found {}", Short(*value))]
    NotPositive {
        /// Which value (`R`, `R2`, `DTIME`, ...).
        what: &'static str,
        /// The value found.
        value: f64,
    },
    /// An error-term header whose FTIME lies before its STIME: the run it
    /// describes would end before it starts.
    #[error("expected FTIME >= STIME, found FTIME {} before STIME {}", Short(*ftime), Short(*stime))]
    EndBeforeStart {
        /// STIME.
        stime: f64,
        /// FTIME.
        ftime: f64,
    },
    /// A time stamp that is not a whole number of sample intervals after
    /// the previous one: the record is not uniformly sampled
    /// (`nap_core::decimal::UniformCheck`, docs/FORMATS-UNIFORMITY.md).
    #[error(
        "time {} s is {} sample intervals after the previous sample at {} s, not a whole number \
         (the interval is {} s, from the first two samples): the record is not uniformly sampled",
        Short(*time), Short(*intervals), Short(*previous), Short(*interval)
    )]
    OffGrid {
        /// This sample's time.
        time: f64,
        /// The previous sample's time.
        previous: f64,
        /// The record's interval.
        interval: f64,
        /// The step from the previous sample, in intervals.
        intervals: f64,
    },
    /// The input ended before something the format requires.
    #[error("expected {expected}, found end of file")]
    UnexpectedEof {
        /// What was still required.
        expected: String,
    },
    /// A line of the wrong kind: a label where numbers belong, a tenth error
    /// row, a row of numbers outside any block, ...
    #[error("expected {expected}, found {found}")]
    Unexpected {
        /// What the format requires here.
        expected: String,
        /// What the line is.
        found: String,
    },
    /// A header row where a channel's numbers belong (the `time,value`
    /// row of a two-column CSV).
    #[error("expected the numbers of one channel, found a header row {found:?}")]
    HeaderRow {
        /// The row's text (cut to [`MAX_QUOTE`] characters).
        found: String,
    },
    /// An error-term file with fewer than nine rows.
    #[error("expected {expected} error rows, found {found}")]
    MissingRows {
        /// Rows required (9).
        expected: usize,
        /// Rows found.
        found: usize,
    },
    /// A sample whose time is not after the previous sample's.
    #[error("time {} does not increase (previous {})", Short(*time), Short(*previous))]
    TimeNotIncreasing {
        /// This sample's time.
        time: f64,
        /// The previous sample's time.
        previous: f64,
    },
    /// A coefficient block label that is not one of the six.
    #[error("expected one of the block labels [A+I] [B] [BI] [C] [D] [E], found {found:?}")]
    UnknownBlock {
        /// The label line's text after `#` (cut to [`MAX_QUOTE`] characters).
        found: String,
    },
    /// A `[C]`, `[D]` or `[E]` block that is not what `[A+I]`, `[B]` and `[BI]` give.
    #[error(
        "{block} disagrees with the {block} recomputed from {from} by {by:.1e} \
         (largest difference relative to the block's largest entry)"
    )]
    BlockMismatch {
        /// The block label, e.g. `[D]`.
        block: &'static str,
        /// The blocks it is recomputed from, e.g. `[A+I] and [B]`.
        from: &'static str,
        /// The relative difference found.
        by: f64,
    },
}

/// `text` cut to [`MAX_QUOTE`] characters for a message.
pub(crate) fn quote(text: &str) -> String {
    match text.char_indices().nth(MAX_QUOTE) {
        None => text.to_string(),
        Some((i, _)) => format!("{}...", &text[..i]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_error_displays_name_line_and_reason() {
        let e = FormatError::parse(
            "erterm.dat",
            12,
            ParseError::WrongCount {
                expected: 7,
                found: 6,
                what: "E120 E121 E122 E123 S121 S122 S123".into(),
            },
        );
        assert_eq!(
            e.to_string(),
            "erterm.dat:12: expected 7 numbers (E120 E121 E122 E123 S121 S122 S123), found 6"
        );
        assert_eq!(e.line(), Some(12));
    }

    #[test]
    fn io_error_displays_name() {
        let e = FormatError::io("x.dat", io::Error::new(io::ErrorKind::NotFound, "gone"));
        assert_eq!(e.to_string(), "x.dat: gone");
        // Once: the OS's text is the message, not also its source.
        assert!(std::error::Error::source(&e).is_none());
        assert_eq!(e.line(), None);
        assert!(e.kind().is_none());
    }

    #[test]
    fn quote_cuts_long_text_on_a_char_boundary() {
        let long = "é".repeat(100);
        let q = quote(&long);
        assert_eq!(q.chars().count(), MAX_QUOTE + 3);
        assert!(q.ends_with("..."));
        assert_eq!(quote("abc"), "abc");
    }

    #[test]
    fn mismatch_prints_short_relative_difference() {
        let k = ParseError::BlockMismatch {
            block: "[D]",
            from: "[A+I] and [B]",
            by: 3.2e-4,
        };
        assert!(k
            .to_string()
            .starts_with("[D] disagrees with the [D] recomputed from [A+I] and [B] by 3.2e-4"));
    }
}
