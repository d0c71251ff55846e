//! The error type of the ISO-MME reader and writer.
//!
//! Every error names the file it concerns: a path on disk, or
//! `archive.zip!TEST/Channel/TEST.003` for a member of a zip. Errors about a
//! line of a file ([`IsoError::Parse`]) also name the 1-based line and read
//! `name:line: what was expected, what was found`, like the other readers of
//! this crate ([`crate::error`]); problems of a whole file are reported at
//! the line where the header ended or where the file ended, which is where an
//! editor should look.

use crate::error::quote;
use std::io;
use thiserror::Error;

/// An ISO-MME test, listing or channel that could not be read or written.
#[derive(Debug, Error)]
pub enum IsoError {
    /// A file could not be read or written at all.
    #[error("{name}: {error}")]
    Io {
        /// The file.
        name: String,
        /// What the operating system said. Named `error`, not `source`:
        /// thiserror takes a field named `source` as the error's source, and
        /// `{:#}` then printed the reason twice ("x: No such file or
        /// directory (os error 2): No such file or directory (os error 2)").
        error: io::Error,
    },
    /// A zip archive that the `zip` crate cannot read (or write).
    #[error("{name}: not a zip archive that can be read: {reason}")]
    Zip {
        /// The archive (or `archive!member`).
        name: String,
        /// What the zip reader said.
        reason: String,
    },
    /// A line of a file is not what the format requires.
    #[error("{name}:{line}: {kind}")]
    Parse {
        /// The file.
        name: String,
        /// 1-based line number.
        line: u64,
        /// What was expected and what was found (boxed: it is large, and
        /// errors travel up through every `Result` of the reader).
        kind: Box<IsoParseError>,
    },
    /// A test that is not laid out as ISO-MME, or lacks a part asked for.
    #[error("{name}: {kind}")]
    Test {
        /// The test (folder, `.mme`, `.chn`, zip) or file.
        name: String,
        /// What is wrong.
        kind: TestError,
    },
    /// A file longer than the reader accepts: the cap that keeps a hostile
    /// or corrupt file (or a zip bomb) from filling memory.
    #[error("{name}: the file is longer than {limit} bytes, the most {why}")]
    TooLarge {
        /// The file.
        name: String,
        /// The cap, in bytes.
        limit: u64,
        /// What the cap is derived from.
        why: String,
    },
    /// A channel reference (`PATH:CODE`) that names nothing.
    #[error("{spec}: {reason}")]
    Spec {
        /// The reference as given.
        spec: String,
        /// Why it cannot be used.
        reason: String,
    },
}

impl IsoError {
    /// A parse error of `name` at `line`.
    pub fn parse(name: &str, line: u64, kind: IsoParseError) -> IsoError {
        IsoError::Parse {
            name: name.to_string(),
            line: line.max(1),
            kind: Box::new(kind),
        }
    }

    /// An I/O error of `name`.
    pub fn io(name: &str, error: io::Error) -> IsoError {
        IsoError::Io {
            name: name.to_string(),
            error,
        }
    }

    /// A test-level error of `name`.
    pub fn test(name: &str, kind: TestError) -> IsoError {
        IsoError::Test {
            name: name.to_string(),
            kind,
        }
    }

    /// The line a parse error concerns.
    pub fn line(&self) -> Option<u64> {
        match self {
            IsoError::Parse { line, .. } => Some(*line),
            _ => None,
        }
    }

    /// The reason of a parse error.
    pub fn kind(&self) -> Option<&IsoParseError> {
        match self {
            IsoError::Parse { kind, .. } => Some(kind.as_ref()),
            _ => None,
        }
    }
}

/// Why a line of an ISO-MME file was not accepted. Each message reads after
/// `name:line: `.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum IsoParseError {
    /// Text that decodes to a NUL character: a binary file, or UTF-16
    /// without the byte-order mark that would say so.
    #[error(
        "expected text, found a NUL byte (a binary file, or UTF-16 without a byte-order mark?)"
    )]
    Nul,
    /// A file opening with a UTF-16 byte-order mark whose bytes are not
    /// UTF-16.
    #[error("expected UTF-16 text after the byte-order mark, found bytes that are not")]
    BadUtf16,
    /// A line of a `.mme` or `.chn` file that is not `Label :value`.
    #[error("expected a `Label :value` line, found {found:?}")]
    NotKeyValue {
        /// The line (cut to [`crate::error::MAX_QUOTE`] characters).
        found: String,
    },
    /// A label the file must carry is absent (or NOVALUE, or empty).
    #[error("expected a `{key}` line {context}, found none")]
    MissingKey {
        /// The label.
        key: &'static str,
        /// Where it was looked for, e.g. `in the channel header`.
        context: &'static str,
    },
    /// A header value that is not what its label requires.
    #[error("`{key}`: expected {expected}, found {found:?}")]
    BadValue {
        /// The label.
        key: &'static str,
        /// What the value must be.
        expected: &'static str,
        /// The value (cut).
        found: String,
    },
    /// A `Unit` that is not in the table of [`crate::units::Unit::parse`].
    #[error(
        "`Unit`: {found:?} is not a unit this toolchain knows (g, m/s**2, mm/s**2, ft/s**2, \
         in/s**2, rad/s**2, deg/s**2, rad/s, deg/s, s, ms, and their spellings)"
    )]
    UnknownUnit {
        /// The unit text (cut).
        found: String,
    },
    /// A `Unit` of another quantity than the channel code's dimension.
    #[error("`Unit`: {unit} is {found}, but the channel code's dimension {dimension} is {want}")]
    UnitQuantity {
        /// The unit as written.
        unit: String,
        /// The channel code's dimension letters (`AC`, `AA`, `AV`, `TI`).
        dimension: String,
        /// What the unit measures.
        found: &'static str,
        /// What the dimension measures.
        want: &'static str,
    },
    /// A channel code that is not 16 letters and digits.
    #[error("`Channel code`: {0}")]
    BadCode(#[from] crate::isomme::CodeError),
    /// A sample line that is neither a number nor `NOVALUE`.
    #[error("sample {index}: expected a number or NOVALUE, found {found:?}")]
    BadSample {
        /// 0-based sample index.
        index: usize,
        /// The line (cut).
        found: String,
    },
    /// A blank line with samples after it.
    #[error("sample {index}: expected a number or NOVALUE, found a blank line")]
    BlankSample {
        /// 0-based index of the sample that should be there.
        index: usize,
    },
    /// Fewer samples than `Number of samples` announces.
    #[error(
        "expected {expected} samples (`Number of samples`, line {count_line}), found {found}: \
         the file is cut short"
    )]
    TooFewSamples {
        /// `Number of samples`.
        expected: u64,
        /// Samples found.
        found: u64,
        /// Line of `Number of samples`.
        count_line: u64,
    },
    /// More samples than `Number of samples` announces.
    #[error("expected {expected} samples (`Number of samples`, line {count_line}), found more")]
    TooManySamples {
        /// `Number of samples`.
        expected: u64,
        /// Line of `Number of samples`.
        count_line: u64,
    },
    /// More blank lines after the last sample than a channel file may end
    /// with (the cap that keeps endless blank lines from being read).
    #[error(
        "more than {limit} blank lines after the last sample, the most a channel file may end with"
    )]
    TooManyBlankLines {
        /// The most blank lines taken.
        limit: u64,
    },
    /// A NOVALUE sample where values are required and no fill policy is
    /// given.
    #[error(
        "channel {code}: sample {index} (t = {time} s) is NOVALUE; give a fill policy \
         (linear or hold) to fill it"
    )]
    Missing {
        /// The channel code.
        code: String,
        /// 0-based sample index.
        index: usize,
        /// Its time, in seconds (shortest form).
        time: String,
    },
    /// Every sample of a channel is NOVALUE: nothing to fill from.
    #[error("channel {code}: every sample is NOVALUE")]
    AllMissing {
        /// The channel code.
        code: String,
    },
    /// Neither time base of the format.
    #[error(
        "expected a time base: `Time of first sample` and `Sampling interval` (implicit), or \
         `Reference channel name` (explicit), found neither"
    )]
    NoTimeBase,
    /// A reference time channel that does not fit the channel.
    #[error("reference time channel {reference}: {what}")]
    Reference {
        /// The reference channel's code.
        reference: String,
        /// What does not fit.
        what: String,
    },
    /// An explicit time base that is not equally spaced, where a uniform
    /// one is required.
    #[error(
        "sample {index} (t = {time} s) is {off} intervals off the equally spaced time base \
         t0 + k*dt (t0 = {first} s, dt = {interval} s); the toolchain needs uniform sampling"
    )]
    NotUniform {
        /// 0-based sample index.
        index: usize,
        /// Its time.
        time: String,
        /// How far off, in intervals (shortest form).
        off: String,
        /// The first time.
        first: String,
        /// The interval.
        interval: String,
    },
    /// A `.chn` listing line that is not `<16-char code> / <text>`.
    #[error("expected `<channel code> / <name>`, found {found:?}")]
    BadListing {
        /// The value (cut).
        found: String,
    },
    /// A `.chn` whose `Number of channels` and listing disagree.
    #[error("`Number of channels` says {expected}, the listing has {found}")]
    ListingCount {
        /// `Number of channels`.
        expected: u64,
        /// Listing lines found.
        found: u64,
    },
}

impl IsoParseError {
    /// A [`IsoParseError::BadValue`] quoting `found`.
    pub fn bad_value(key: &'static str, expected: &'static str, found: &str) -> IsoParseError {
        IsoParseError::BadValue {
            key,
            expected,
            found: quote(found),
        }
    }
}

/// Why a test (as a whole) cannot be used.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TestError {
    /// No `.mme` file where a test should be.
    #[error("expected an ISO-MME test (a `<test>.mme` file), found none")]
    NoMme,
    /// More than one `.mme` file: which test is meant?
    #[error("expected one `.mme` file, found {}: {}; name the `.mme` file", .0.len(), .0.join(", "))]
    ManyMme(Vec<String>),
    /// No channel listing.
    #[error("expected a channel listing `Channel/{test}.chn`, found none")]
    NoChn {
        /// The test name.
        test: String,
    },
    /// A listed channel whose file is absent.
    #[error(
        "channel {code} is listed as number {number}, but `Channel/{test}.{number}` is absent"
    )]
    NoChannelFile {
        /// The test name.
        test: String,
        /// The channel number (`003`).
        number: String,
        /// Its code.
        code: String,
    },
    /// No listed channel has the code asked for.
    #[error("no channel {code} in the listing; the test has: {listing}")]
    NoSuchCode {
        /// The code (or pattern) asked for.
        code: String,
        /// The listed codes, comma-separated (cut after 20).
        listing: String,
    },
    /// A code pattern (`?` wildcards) or a code listed twice, matching
    /// several channels.
    #[error("{code} matches several channels: {matches}; give the whole code or the channel file")]
    Ambiguous {
        /// The code or pattern.
        code: String,
        /// The matching codes with their numbers.
        matches: String,
    },
    /// A path that is none of the things a test can be given as.
    #[error(
        "expected an ISO-MME test folder, a `.mme`, `.chn` or `.zip` file, or a channel file \
         (`.001`, ...)"
    )]
    NotATest,
    /// A zip member that is encrypted or in a compression the reader lacks.
    #[error("member {member}: {reason}")]
    Member {
        /// The member.
        member: String,
        /// What the zip reader said.
        reason: String,
    },
    /// An explicit time base in a channel file read without its test.
    #[error(
        "the channel's time is the reference channel {reference}, but there is no channel \
         listing beside the file to find it in; give the test instead"
    )]
    ExplicitAlone {
        /// The reference channel's code.
        reference: String,
    },
    /// More channels than three-digit numbers can name.
    #[error("expected at most 999 channels, found {0}")]
    TooManyChannels(usize),
    /// A writer target that exists and is not a folder (or not a file).
    #[error("{0}")]
    Target(&'static str),
    /// An existing folder the writer would replace that holds something
    /// an ISO-MME test written here does not (`<name>.mme` files, and
    /// `Channel/` with files only): it is not the writer's to remove.
    #[error(
        "exists and holds {entry}, which is not part of an ISO-MME test (a `.mme` and \
         `Channel/`): the folder is not replaced (remove it yourself, or choose another)"
    )]
    NotATestFolder {
        /// The first such entry, relative to the folder.
        entry: String,
    },
    /// An existing ISO-MME test folder that nap did not write (its `.mme`
    /// has no `Comments :nap ...` line): a laboratory's raw test is not
    /// the writer's to replace.
    #[error(
        "exists and holds {what}, which nap did not write (no `Comments :nap ...` line): the \
         folder is not replaced (remove it yourself, or choose another)"
    )]
    NotWrittenByNap {
        /// The test's `.mme`, or what stands without one.
        what: String,
    },
}
