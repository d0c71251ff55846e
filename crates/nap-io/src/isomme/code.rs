//! ISO/TS 13499 channel codes: 16 letters and digits naming what a channel
//! measures and where.
//!
//! | chars | part              | e.g.                                            |
//! |-------|-------------------|-------------------------------------------------|
//! | 0     | test object       | `1` vehicle 1, `D` dummy impactor, `0` other    |
//! | 1     | position          | `1` front left (driver), `0` not defined        |
//! | 2..6  | main location     | `HEAD`                                          |
//! | 6..8  | fine location 1   | `CG` centre of gravity, `FR` front, `LE` left, `TP` top, `00` |
//! | 8..10 | fine location 2   | `00`                                            |
//! | 10..12| fine location 3   | the dummy: `H3` Hybrid III 50th, `HF` 5th female, `TH` THOR |
//! | 12..14| physical dimension| `AC` acceleration, `AA` angular acceleration, `AV` angular velocity, `TI` time |
//! | 14    | direction         | `X`, `Y`, `Z`, `R` resultant, `0` other         |
//! | 15    | filter class      | `0` unfiltered, `A` CFC 1000, `B` CFC 600, `C` CFC 180, `D` CFC 60, `L` CFC 20, `P` prefiltered |
//!
//! The vocabulary is ISO/TS 13499's, as pyisomme's `channel_codes.xml`
//! carries it (docs/FORMATS.md, "Channel codes nap uses"). Codes are
//! stored in upper case; a pattern may hold `?` for "any character"
//! (pyisomme's patterns do too).

use std::fmt;
use thiserror::Error;

/// Length of a channel code.
pub const CODE_LEN: usize = 16;

/// A code that is not 16 letters and digits.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum CodeError {
    /// Not 16 characters.
    #[error("expected a 16-character channel code, found {found:?} ({len} characters)")]
    Length {
        /// The text (cut).
        found: String,
        /// Its length in characters.
        len: usize,
    },
    /// A character that is not an ASCII letter or digit.
    #[error("expected letters and digits in a channel code, found {ch:?} at position {pos} of {found:?}")]
    Char {
        /// The text.
        found: String,
        /// 1-based position.
        pos: usize,
        /// The character.
        ch: char,
    },
    /// A part of the wrong length given to [`ChannelCode::build`].
    #[error("{part}: expected {len} characters, found {found:?}")]
    Part {
        /// Which part.
        part: &'static str,
        /// Its required length.
        len: usize,
        /// What was given.
        found: String,
    },
}

/// A 16-character ISO-MME channel code (upper case).
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ChannelCode([u8; CODE_LEN]);

impl fmt::Debug for ChannelCode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "ChannelCode({})", self.as_str())
    }
}

impl fmt::Display for ChannelCode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Checks `text` as a code or (with `wild`) a pattern with `?`; returns the
/// upper-case bytes.
fn check(text: &str, wild: bool) -> Result<[u8; CODE_LEN], CodeError> {
    let len = text.chars().count();
    if len != CODE_LEN {
        return Err(CodeError::Length {
            found: crate::error::quote(text),
            len,
        });
    }
    let mut out = [0u8; CODE_LEN];
    for (i, ch) in text.chars().enumerate() {
        if !(ch.is_ascii_alphanumeric() || (wild && ch == '?')) {
            return Err(CodeError::Char {
                found: text.to_string(),
                pos: i + 1,
                ch,
            });
        }
        // ASCII, so one byte; `i` < 16 since there are 16 characters.
        out[i] = ch.to_ascii_uppercase() as u8;
    }
    Ok(out)
}

impl ChannelCode {
    /// Parses a code (letters are upper-cased).
    ///
    /// ```
    /// use nap_io::isomme::ChannelCode;
    /// let c = ChannelCode::parse("11head0000h3acxa").unwrap();
    /// assert_eq!(c.as_str(), "11HEAD0000H3ACXA");
    /// assert_eq!((c.main_location(), c.dimension(), c.direction()), ("HEAD", "AC", 'X'));
    /// assert!(ChannelCode::parse("11HEAD").is_err());
    /// ```
    pub fn parse(text: &str) -> Result<ChannelCode, CodeError> {
        check(text, false).map(ChannelCode)
    }

    /// Builds a code from its parts (see the module table).
    #[allow(clippy::too_many_arguments)]
    pub fn build(
        test_object: char,
        position: char,
        main_location: &str,
        fine_1: &str,
        fine_2: &str,
        fine_3: &str,
        dimension: &str,
        direction: char,
        filter: FilterClass,
    ) -> Result<ChannelCode, CodeError> {
        let parts: [(&'static str, String, usize); 9] = [
            ("test object", test_object.to_string(), 1),
            ("position", position.to_string(), 1),
            ("main location", main_location.to_string(), 4),
            ("fine location 1", fine_1.to_string(), 2),
            ("fine location 2", fine_2.to_string(), 2),
            ("fine location 3", fine_3.to_string(), 2),
            ("dimension", dimension.to_string(), 2),
            ("direction", direction.to_string(), 1),
            ("filter class", filter.letter().to_string(), 1),
        ];
        let mut text = String::with_capacity(CODE_LEN);
        for (part, s, len) in parts {
            if s.chars().count() != len {
                return Err(CodeError::Part {
                    part,
                    len,
                    found: s,
                });
            }
            text.push_str(&s);
        }
        ChannelCode::parse(&text)
    }

    /// The code as text.
    pub fn as_str(&self) -> &str {
        // Only ASCII letters and digits are ever stored.
        std::str::from_utf8(&self.0).unwrap_or("????????????????")
    }

    fn part(&self, r: std::ops::Range<usize>) -> &str {
        self.as_str().get(r).unwrap_or("")
    }

    /// Character 0: the test object.
    pub fn test_object(&self) -> char {
        self.0[0] as char
    }
    /// Character 1: the position.
    pub fn position(&self) -> char {
        self.0[1] as char
    }
    /// Characters 2..6: the main location (`HEAD`).
    pub fn main_location(&self) -> &str {
        self.part(2..6)
    }
    /// Characters 6..8: fine location 1.
    pub fn fine_location_1(&self) -> &str {
        self.part(6..8)
    }
    /// Characters 8..10: fine location 2.
    pub fn fine_location_2(&self) -> &str {
        self.part(8..10)
    }
    /// Characters 10..12: fine location 3 (often the dummy type).
    pub fn fine_location_3(&self) -> &str {
        self.part(10..12)
    }
    /// Characters 12..14: the physical dimension (`AC`, `AA`, `AV`, ...).
    pub fn dimension(&self) -> &str {
        self.part(12..14)
    }
    /// Character 14: the direction (`X`, `Y`, `Z`, `R`, `0`).
    pub fn direction(&self) -> char {
        self.0[14] as char
    }
    /// Character 15: the filter class.
    pub fn filter_class(&self) -> FilterClass {
        FilterClass::from_letter(self.0[15] as char)
    }

    /// The same code with another filter class letter.
    pub fn with_filter(mut self, filter: FilterClass) -> ChannelCode {
        self.0[15] = filter.letter() as u8;
        self
    }

    /// Whether the code matches `pattern`: 16 characters where `?` matches
    /// any one, compared ignoring case. A pattern of the wrong length
    /// matches nothing.
    pub fn matches(&self, pattern: &str) -> bool {
        matches_pattern(self.as_str(), pattern)
    }
}

/// Whether `code` matches `pattern` (see [`ChannelCode::matches`]); works on
/// codes that do not parse, as listings in the wild may hold.
pub fn matches_pattern(code: &str, pattern: &str) -> bool {
    code.chars().count() == pattern.chars().count()
        && code
            .chars()
            .zip(pattern.chars())
            .all(|(c, p)| p == '?' || c.eq_ignore_ascii_case(&p))
}

/// Checks a code pattern: 16 letters, digits or `?`.
pub fn check_pattern(text: &str) -> Result<String, CodeError> {
    check(text, true).map(|b| b.iter().map(|&c| c as char).collect())
}

/// The filter class letter of a channel code (ISO/TS 13499; the CFCs are
/// ISO 6487 / SAE J211's channel frequency classes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FilterClass {
    /// `0`: unfiltered.
    Unfiltered,
    /// `A`: CFC 1000.
    Cfc1000,
    /// `B`: CFC 600.
    Cfc600,
    /// `C`: CFC 180.
    Cfc180,
    /// `D`: CFC 60.
    Cfc60,
    /// `L`: CFC 20 (meant for angular velocity).
    Cfc20,
    /// `P`: prefiltered above CFC 1000 (described in the channel file).
    Prefiltered,
    /// Any other letter (`E`-`H` the 1987 CFCs, `S` special, `X`, ...).
    Other(char),
}

impl FilterClass {
    /// The class of CFC `cfc`, or `None` for a CFC without a letter (the
    /// classes are 1000, 600, 180, 60 and 20 only).
    pub fn from_cfc(cfc: u32) -> Option<FilterClass> {
        Some(match cfc {
            1000 => FilterClass::Cfc1000,
            600 => FilterClass::Cfc600,
            180 => FilterClass::Cfc180,
            60 => FilterClass::Cfc60,
            20 => FilterClass::Cfc20,
            _ => return None,
        })
    }

    /// The CFC of the class, if it is one.
    pub fn cfc(self) -> Option<u32> {
        match self {
            FilterClass::Cfc1000 => Some(1000),
            FilterClass::Cfc600 => Some(600),
            FilterClass::Cfc180 => Some(180),
            FilterClass::Cfc60 => Some(60),
            FilterClass::Cfc20 => Some(20),
            _ => None,
        }
    }

    /// The class of a code's last character.
    pub fn from_letter(c: char) -> FilterClass {
        match c.to_ascii_uppercase() {
            '0' => FilterClass::Unfiltered,
            'A' => FilterClass::Cfc1000,
            'B' => FilterClass::Cfc600,
            'C' => FilterClass::Cfc180,
            'D' => FilterClass::Cfc60,
            'L' => FilterClass::Cfc20,
            'P' => FilterClass::Prefiltered,
            other => FilterClass::Other(other),
        }
    }

    /// The letter written in a code.
    pub fn letter(self) -> char {
        match self {
            FilterClass::Unfiltered => '0',
            FilterClass::Cfc1000 => 'A',
            FilterClass::Cfc600 => 'B',
            FilterClass::Cfc180 => 'C',
            FilterClass::Cfc60 => 'D',
            FilterClass::Cfc20 => 'L',
            FilterClass::Prefiltered => 'P',
            FilterClass::Other(c) => c,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parts_of_the_example_code() {
        let c = ChannelCode::parse("11HEAD0000H3ACXA").unwrap();
        assert_eq!(c.test_object(), '1');
        assert_eq!(c.position(), '1');
        assert_eq!(c.main_location(), "HEAD");
        assert_eq!(c.fine_location_1(), "00");
        assert_eq!(c.fine_location_2(), "00");
        assert_eq!(c.fine_location_3(), "H3");
        assert_eq!(c.dimension(), "AC");
        assert_eq!(c.direction(), 'X');
        assert_eq!(c.filter_class(), FilterClass::Cfc1000);
        assert_eq!(c.filter_class().cfc(), Some(1000));
    }

    #[test]
    fn build_puts_parts_in_place() {
        let c = ChannelCode::build(
            '1',
            '1',
            "HEAD",
            "CG",
            "00",
            "H3",
            "AA",
            'Y',
            FilterClass::Cfc180,
        )
        .unwrap();
        assert_eq!(c.as_str(), "11HEADCG00H3AAYC");
        assert_eq!(
            c.with_filter(FilterClass::Unfiltered).as_str(),
            "11HEADCG00H3AAY0"
        );
        let e = ChannelCode::build(
            '1',
            '1',
            "HED",
            "CG",
            "00",
            "H3",
            "AA",
            'Y',
            FilterClass::Cfc180,
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "main location: expected 4 characters, found \"HED\""
        );
    }

    #[test]
    fn bad_codes_say_why() {
        let e = ChannelCode::parse("11HEAD0000H3AC-A").unwrap_err();
        assert_eq!(
            e.to_string(),
            "expected letters and digits in a channel code, found '-' at position 15 of \"11HEAD0000H3AC-A\""
        );
        assert!(matches!(
            ChannelCode::parse("é"),
            Err(CodeError::Length { len: 1, .. })
        ));
        assert!(ChannelCode::parse("11HEAD0000H3ACX?").is_err());
        assert_eq!(
            check_pattern("11head0000h3acx?").unwrap(),
            "11HEAD0000H3ACX?"
        );
    }

    #[test]
    fn cfc_letters_both_ways() {
        for cfc in [1000, 600, 180, 60, 20] {
            let f = FilterClass::from_cfc(cfc).unwrap();
            assert_eq!(FilterClass::from_letter(f.letter()), f);
            assert_eq!(f.cfc(), Some(cfc));
        }
        assert_eq!(FilterClass::from_cfc(100), None);
        assert_eq!(FilterClass::from_letter('p'), FilterClass::Prefiltered);
        assert_eq!(FilterClass::from_letter('S'), FilterClass::Other('S'));
    }

    #[test]
    fn patterns() {
        let c = ChannelCode::parse("11HEADCG00H3ACXP").unwrap();
        assert!(c.matches("11HEADCG00H3ACX?"));
        assert!(c.matches("11headcg00h3acxp"));
        assert!(!c.matches("11HEADCG00H3ACY?"));
        assert!(!c.matches("11HEADCG00H3ACX"));
    }
}
