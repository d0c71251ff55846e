//! ISO-MME (ISO/TS 13499) crash-test data: reading a test's channels and
//! writing nap's results as a test.
//!
//! A test is a folder holding `<test>.mme` (the test's description) and
//! `Channel/` with the listing `<test>.chn` and one text file per channel,
//! `<test>.001`, `<test>.002`, ... Each file is `Label :value` lines; a
//! channel file then has one sample per line. The layout is ISO/TS
//! 13499's, as pyisomme's fixtures and code tables show it; docs/FORMATS.md,
//! "ISO-MME", says what nap accepts and writes.
//!
//! * Reading: [`IsoTest::open`] takes a test folder, its `.mme`, its
//!   `.chn`, a `.zip` of it or a channel file; [`IsoTest::read_channel`]
//!   reads one channel by code (`?` matches any character);
//!   [`read_spec`] does both for a tool's argument `TEST.mme:CODE` or
//!   `Channel/TEST.003`. An [`IsoChannel`] has its time base
//!   ([`IsoChannel::uniform`] for first time and interval) and its values
//!   in the toolchain's units ([`IsoChannel::values`], NOVALUE filled per
//!   [`Fill`]).
//! * Writing: [`write_test`] writes an [`OutTest`] of [`OutChannel`]s as a
//!   folder or zip; [`CodeMap`] holds the codes nap uses, overridable.
//!
//! Every error is an [`IsoError`] naming the file (`archive.zip!member`
//! inside a zip) and, for a line, `file:line`.

mod channel;
mod code;
mod error;
mod header;
mod map;
mod read;
mod text;
mod write;

/// The unit vocabulary ([`crate::units`]), under the names ISO-MME code
/// has used.
pub use crate::units::{Quantity, Unit as IsoUnit};
pub use channel::{
    parse_channel_file, parse_channel_head, ChannelFile, ChannelHead, DeclaredTime, Fill,
    IsoChannel, SampleLines, TimeBase, MAX_SAMPLES, UNIFORM_SLACK,
};
pub use code::{check_pattern, matches_pattern, ChannelCode, CodeError, FilterClass, CODE_LEN};
pub use error::{IsoError, IsoParseError, TestError};
pub use header::{is_novalue, same_key, split_line, Entry, Header, LABEL_WIDTH};
pub use map::{CodeMap, MapError, OUTPUT_NAMES, RAW_NAMES};
pub use read::{
    is_channel_file_name, is_test_path, read_channel_bytes, read_channel_file, read_spec, IsoRef,
    IsoTest, Listed, MemberSource, TestPath, MAX_HEADER_BYTES, PROBE_BYTES, SAMPLE_LINE_BYTES,
    SLACK_LINES,
};
pub use text::{decode, TextEncoding};
pub use write::{
    check_target, mme_for_output, write_channel, write_chn, write_test, write_test_folder,
    write_test_zip, OutChannel, OutTest, EDITION,
};
