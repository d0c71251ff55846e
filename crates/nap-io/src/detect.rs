//! One way in: what kind of file a file is, told from its first bytes.
//!
//! Every reader that accepts more than one format (napfld's and naplab's
//! `--input`, a channel of expfile or nap9) asks [`detect`] once and hands
//! the file to the one module that reads that kind; no format's reader
//! calls back into another's. Each format knows its own mark (the UDS tag,
//! a trace's label line, a coefficient block's label); this module only
//! puts those marks in one order, the first that matches wins:
//!
//! | # | mark                                                        | kind                          | read by                  |
//! |---|-------------------------------------------------------------|-------------------------------|--------------------------|
//! | 1 | the bytes `UDS-1992` at the start                           | [`FileKind::Uds`]             | [`crate::uds`]           |
//! | 2 | a comment `# [A+I]` before any data                         | [`FileKind::Coefficients`]    | [`crate::coef`]          |
//! | 3 | first data line's first word `time` or `STIME` (any case)   | [`FileKind::Trace`]           | [`crate::trace`]         |
//! | 4 | first data line `Keyword:value` (a letter first)            | [`FileKind::IsoMme`]          | [`crate::isomme`]; a channel file as a channel by `crate::channels` |
//! | 5 | first data line of seven fields                             | [`FileKind::SevenColumn`]     | [`crate::experimental`]  |
//! | 6 | 4 or 6 numbers, then a line of 7                            | [`FileKind::ErrorTerms`]      | [`crate::erterm`]        |
//! | 7 | numbers only                                                | [`FileKind::AsciiChannel`]    | [`crate::channels`]      |
//! | 8 | a row of names (two or more fields, not all numbers)        | [`FileKind::DelimitedWithHeader`] | [`crate::delimited`], its columns as channels by `crate::channels` |
//!
//! Data lines are those that are neither blank nor `#`/`*` comments
//! ([`crate::numbers::is_comment_or_blank`]), as every text reader here
//! skips them. Rule 3 looks at the first word only, as the trace reader
//! does; that reader then checks the whole label line. Rule 5 counts fields
//! as the readers split them (blanks and/or commas), so a 7-column file
//! with a header row of seven names is recognised too.
//!
//! A new format is one more row here (and its kind), in the place where its
//! mark cannot be mistaken for an earlier one's, and one arm in the reader
//! that dispatches on it (`channels::open` for a channel format,
//! `input::samples` for a model's input).

use crate::numbers::{is_comment_or_blank, parse_f64, tokens};
use crate::trace::TraceFormat;
use std::io::{self, BufRead, Read};

/// How much of a file [`detect`] needs at most: the first data line of a
/// text format fits many times over.
pub const HEAD_LEN: usize = 1 << 16;

/// The tag a UDS-1992 file opens with.
const UDS_TAG: &[u8] = b"UDS-1992";

/// A coefficient file's first block label (`crate::coef`).
const COEF_LABEL: &str = "[A+I]";

/// Fields in a row of the 7-column experimental file.
const SEVEN: usize = crate::experimental::EXPERIMENTAL_NAMES.len();

/// What kind of file the toolchain takes a file to be.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum FileKind {
    /// An NHTSA UDS-1992 signal file.
    Uds,
    /// A coefficient file (creatmat's or napcal's output, napfld `--coef`).
    Coefficients,
    /// A trace file (naplab's and napfld's output) in the given layout.
    Trace(TraceFormat),
    /// The 7-column experimental input `t ax ay az wdotx wdoty wdotz`.
    SevenColumn,
    /// An ISO-MME (ISO/TS 13499) header file: a test's `.mme`, its channel
    /// list `.chn` or a channel file `.001` (read by [`crate::isomme`]; a
    /// channel file is a channel of expfile and nap9).
    IsoMme,
    /// An error-term file (Appendix E; creatmat's and naplab's input).
    ErrorTerms,
    /// An ASCII channel: numbers only, any count per line.
    AsciiChannel,
    /// Delimited columns under a header row of names (a logger's CSV),
    /// read by [`crate::delimited`]; each column a channel (`FILE:NAME`).
    DelimitedWithHeader,
    /// Nothing but blanks and comments.
    Empty,
    /// None of the above.
    Unknown,
}

impl FileKind {
    /// The kind in words, for messages: `a coefficient file`.
    pub fn describe(self) -> &'static str {
        match self {
            FileKind::Uds => "a UDS-1992 file",
            FileKind::Coefficients => "a coefficient file",
            FileKind::Trace(TraceFormat::Csv) => "a trace (csv layout)",
            FileKind::Trace(TraceFormat::Report) => "a trace (report layout)",
            FileKind::SevenColumn => "a 7-column experimental file",
            FileKind::IsoMme => "an ISO-MME file",
            FileKind::ErrorTerms => "an error-term file",
            FileKind::AsciiChannel => "an ASCII channel",
            FileKind::DelimitedWithHeader => "delimited columns with a header row",
            FileKind::Empty => "an empty file",
            FileKind::Unknown => "a file of unknown kind",
        }
    }
}

impl FileKind {
    /// Which tools read a file of this kind, and by which flag: the text a
    /// tool adds when it is handed a file it does not read (see
    /// [`FileKind::wrong_tool_hint`], and a channel's "not a channel"
    /// message). One text per kind, so that every tool handed the wrong
    /// file says the same. `None` for kinds that tell nothing (empty,
    /// unknown).
    pub fn read_by(self) -> Option<&'static str> {
        Some(match self {
            FileKind::Uds => "uds2ascii reads it, and expfile and nap9 take it as a channel",
            FileKind::Coefficients => "napfld --coef reads it (creatmat and napcal fit write it)",
            FileKind::Trace(_) => {
                "conv, napfld --input, naplab --input and napcal fit read it, and napfld \
                 --reference compares with it"
            }
            FileKind::SevenColumn => {
                "napfld --input and naplab --input read it (expfile and nap9 write it, and take \
                 its columns as FILE:ax ... FILE:wdotz)"
            }
            FileKind::ErrorTerms => "creatmat, naplab --errors and napcal plan read it",
            FileKind::AsciiChannel => {
                "expfile and nap9 read it, one channel a flag (expfile --qdotx FILE ...)"
            }
            FileKind::IsoMme => {
                "expfile and nap9 read its channels (the channel file `Channel/TEST.001`, or \
                 TEST.mme:CODE)"
            }
            FileKind::DelimitedWithHeader => {
                "expfile and nap9 read its columns as FILE:NAME or FILE:#K"
            }
            FileKind::Empty | FileKind::Unknown => return None,
        })
    }

    /// `this looks like a coefficient file; napfld --coef reads it ...`:
    /// what a tool adds to its error when the file it could not read is of
    /// another kind than it takes.
    pub fn wrong_tool_hint(self) -> Option<String> {
        self.read_by()
            .map(|tools| format!("this looks like {}; {tools}", self.describe()))
    }
}

/// The kind of the file whose first bytes are `head` (the whole file, its
/// first [`HEAD_LEN`] bytes, or a single line of it); see the module docs
/// for the rules. Text is read leniently here (invalid UTF-8 replaced):
/// the reader the file is handed to reports it where it stands.
pub fn detect(head: &[u8]) -> FileKind {
    if head.starts_with(UDS_TAG) {
        return FileKind::Uds;
    }
    let head = &head[..head.len().min(HEAD_LEN)];
    let text = String::from_utf8_lossy(head);
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let mut lines = text.lines();
    let mut first = None;
    for line in lines.by_ref() {
        if !is_comment_or_blank(line) {
            first = Some(line);
            break;
        }
        if comment_text(line) == Some(COEF_LABEL) {
            return FileKind::Coefficients;
        }
    }
    let Some(first) = first else {
        return FileKind::Empty;
    };
    if let Some(layout) = TraceFormat::detect(first) {
        return FileKind::Trace(layout);
    }
    // A `Label :value` line first: an ISO-MME header line may have seven
    // blank-separated words (`Instrumentation standard :ISO 6487 / SAE
    // J211`), and no 7-column row or header holds a colon after a word.
    if is_keyword_line(first) {
        return FileKind::IsoMme;
    }
    let fields = tokens(first).count();
    if fields == SEVEN {
        return FileKind::SevenColumn;
    }
    match numbers_in(first) {
        Some(4 | 6) => {
            let second = lines.find(|l| !is_comment_or_blank(l));
            if second.and_then(numbers_in) == Some(SEVEN) {
                FileKind::ErrorTerms
            } else {
                FileKind::AsciiChannel
            }
        }
        Some(_) => FileKind::AsciiChannel,
        None if fields >= 2 => FileKind::DelimitedWithHeader,
        None => FileKind::Unknown,
    }
}

/// Reads the first bytes of `r` for [`detect`]: up to the end of its first
/// line, at most [`HEAD_LEN`]. The caller reads on with `head.chain(r)`.
pub fn read_head(r: &mut impl BufRead) -> io::Result<Vec<u8>> {
    let mut head = Vec::with_capacity(256);
    // The tag holds no newline, so a UDS file's head is at least the tag.
    r.take(HEAD_LEN as u64).read_until(b'\n', &mut head)?;
    Ok(head)
}

/// Reads the first bytes of `r` for [`detect`], up to the end of its
/// second data line (rule 6 looks at two): the first line as [`read_head`]
/// does, and then line by line past blank and comment lines (a 7-column
/// file's `# t ax ...` heading, an error-term file's `*` notes) until two
/// data lines are in, at most [`HEAD_LEN`] bytes in all. The caller reads
/// on with `head.chain(r)`.
pub fn read_head_data(r: &mut impl BufRead) -> io::Result<Vec<u8>> {
    const DATA_LINES: usize = 2;
    let mut head = read_head(r)?;
    if head.starts_with(UDS_TAG) {
        return Ok(head);
    }
    loop {
        let text = String::from_utf8_lossy(&head);
        let data = text.lines().filter(|l| !is_comment_or_blank(l)).count();
        let room = HEAD_LEN.saturating_sub(head.len()) as u64;
        if data >= DATA_LINES || room == 0 || !head.ends_with(b"\n") {
            return Ok(head);
        }
        if r.take(room).read_until(b'\n', &mut head)? == 0 {
            return Ok(head);
        }
    }
}

/// The text of a `#` comment line, trimmed (`None` for other lines).
fn comment_text(line: &str) -> Option<&str> {
    line.trim_start().strip_prefix('#').map(str::trim)
}

/// How many numbers `line` holds, if it holds nothing else.
fn numbers_in(line: &str) -> Option<usize> {
    let mut n = 0;
    for t in tokens(line) {
        parse_f64(t.ok()?).ok()?;
        n += 1;
    }
    Some(n)
}

/// Whether `line` reads `Keyword:value` with a keyword that starts with a
/// letter (ISO-MME's header lines: `Data format edition number :1.6`).
fn is_keyword_line(line: &str) -> bool {
    line.split_once(':').is_some_and(|(key, _)| {
        let key = key.trim();
        key.starts_with(|c: char| c.is_ascii_alphabetic()) && !key.contains(',')
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_known_format_is_told_apart() {
        let cases: [(&[u8], FileKind); 17] = [
            (b"UDS-1992    \0\0\0\x01", FileKind::Uds),
            (
                b"# nap coefficient file\n# [A+I]\n1 0 0 0 0 0\n",
                FileKind::Coefficients,
            ),
            (b"time,wx,wy\n", FileKind::Trace(TraceFormat::Csv)),
            (
                b"# made by naplab\nTime,wx\n",
                FileKind::Trace(TraceFormat::Csv),
            ),
            (
                b" STIME DTIME FTIME R\n",
                FileKind::Trace(TraceFormat::Report),
            ),
            (b"stime,dtime\n", FileKind::Trace(TraceFormat::Report)),
            (b"# t ax ay az\n0 1 2 3 4 5 6\n", FileKind::SevenColumn),
            (b"0,1,2,3,4,5,6\n", FileKind::SevenColumn),
            (
                b"Data format edition number  :1.6\nLaboratory name:X\n",
                FileKind::IsoMme,
            ),
            (
                b"Instrumentation standard    :ISO 6487 / SAE J211\nNumber of channels :9\n",
                FileKind::IsoMme,
            ),
            (
                b"* ERTERM\n0,0.001,0.1,1.5\n0,0,0,0,-.025,-.025,0\n",
                FileKind::ErrorTerms,
            ),
            (b"0 0.001 0.1 1 2 3\n0 0 0 0 0 0 0\n", FileKind::ErrorTerms),
            (b"1.5\n2.5\n", FileKind::AsciiChannel),
            (b"1 2 3 4 5 6\n7 8 9 10 11 12\n", FileKind::AsciiChannel),
            (b"t,ax,ay\n0,1,2\n", FileKind::DelimitedWithHeader),
            (b"# only a comment\n\n", FileKind::Empty),
            (b"hello\n", FileKind::Unknown),
        ];
        for (head, kind) in cases {
            assert_eq!(detect(head), kind, "{:?}", String::from_utf8_lossy(head));
        }
        assert_eq!(detect(b""), FileKind::Empty);
        // The first data line alone, as `input` asks.
        assert_eq!(detect(b"0 1 2 3 4 5 6"), FileKind::SevenColumn);
        assert_eq!(detect(b"time,wx"), FileKind::Trace(TraceFormat::Csv));
        // A byte-order mark is not data; invalid UTF-8 is the reader's to
        // report, not a reason to guess another kind.
        assert_eq!(
            detect(b"\xef\xbb\xbftime,wx\n"),
            FileKind::Trace(TraceFormat::Csv)
        );
        assert_eq!(detect(b"1 2 3 4 5 6 \xff\n"), FileKind::SevenColumn);
    }

    #[test]
    fn the_head_is_the_first_line_or_more() {
        let mut r = &b"UDS-1992    rest of a binary file"[..];
        let head = read_head(&mut r).unwrap();
        assert_eq!(detect(&head), FileKind::Uds);
        let mut r = &b"1\n2\n"[..];
        assert_eq!(read_head(&mut r).unwrap(), b"1\n");
        assert_eq!(r, b"2\n");
        let long = vec![b'7'; HEAD_LEN + 10];
        let mut r = &long[..];
        assert_eq!(read_head(&mut r).unwrap().len(), HEAD_LEN);
    }

    #[test]
    fn the_data_head_reads_past_comments_to_the_first_data_line() {
        let mut r = &b"# t ax ay az wdotx wdoty wdotz\n\n0 1 2 3 4 5 6\n1 1 2 3 4 5 6\n2 0\n"[..];
        let head = read_head_data(&mut r).unwrap();
        assert_eq!(
            head,
            b"# t ax ay az wdotx wdoty wdotz\n\n0 1 2 3 4 5 6\n1 1 2 3 4 5 6\n"
        );
        assert_eq!(detect(&head), FileKind::SevenColumn);
        assert_eq!(r, b"2 0\n");
        let mut r = &b"1\n2\n3\n"[..];
        assert_eq!(read_head_data(&mut r).unwrap(), b"1\n2\n");
        // An error-term file: its second data line tells it from a channel.
        let mut r = &b"* ERTERM\n0,0.001,0.1,1.5\n0,0,0,0,-.025,-.025,0\n0 0 0 0 0 0 0\n"[..];
        assert_eq!(
            detect(&read_head_data(&mut r).unwrap()),
            FileKind::ErrorTerms
        );
        let mut r = &b"# only\n# comments"[..];
        assert_eq!(read_head_data(&mut r).unwrap(), b"# only\n# comments");
        let endless = b"#\n".repeat(HEAD_LEN);
        let mut r = &endless[..];
        assert_eq!(read_head_data(&mut r).unwrap().len(), HEAD_LEN);
    }

    #[test]
    fn every_kind_says_what_it_is() {
        assert_eq!(FileKind::Coefficients.describe(), "a coefficient file");
        assert_eq!(FileKind::ErrorTerms.describe(), "an error-term file");
        assert_eq!(
            FileKind::ErrorTerms.read_by(),
            Some("creatmat, naplab --errors and napcal plan read it")
        );
        assert_eq!(
            FileKind::DelimitedWithHeader.read_by(),
            Some("expfile and nap9 read its columns as FILE:NAME or FILE:#K")
        );
    }

    #[test]
    fn every_kind_a_tool_reads_says_which_tool() {
        assert_eq!(
            FileKind::Coefficients.wrong_tool_hint().as_deref(),
            Some(
                "this looks like a coefficient file; napfld --coef reads it (creatmat and \
                 napcal fit write it)"
            )
        );
        for kind in [
            FileKind::Uds,
            FileKind::Trace(TraceFormat::Csv),
            FileKind::Trace(TraceFormat::Report),
            FileKind::SevenColumn,
            FileKind::ErrorTerms,
            FileKind::AsciiChannel,
            FileKind::IsoMme,
            FileKind::DelimitedWithHeader,
        ] {
            let hint = kind.wrong_tool_hint().unwrap();
            assert!(hint.starts_with(&format!("this looks like {}; ", kind.describe())));
        }
        assert_eq!(FileKind::Empty.wrong_tool_hint(), None);
        assert_eq!(FileKind::Unknown.wrong_tool_hint(), None);
    }
}
