//! Opening a channel: a spec or a [`ChannelRef`] to the parser of the kind
//! the file's first bytes are ([`detect`], the one way in), one module per
//! kind below this one (`ascii`, `uds`, `iso`, `seven`, `column`), each a
//! [`Parse`] that knows its format only. The result is a
//! [`ChannelReader`] (see [`super::stream`] for its two passes).
//!
//! **One pass over a stream.** stdin, a pipe or a device cannot be read
//! twice: such a channel is read once, when it is opened, into memory (8
//! bytes a sample; a UDS stream no further than its header announces, a
//! text stream line by line within the line cap, so `/dev/zero` or a binary
//! stream is refused at its first record or line). stdin feeding several
//! columns (`-:ax -:ay`) is read into memory as bytes once and shared.
//!
//! An ISO-MME channel inside a zip is decompressed into memory as bytes
//! (within the test reader's caps); one on an explicit time base or in
//! UTF-16 is read whole by [`crate::isomme`].
//!
//! A file of a kind that is no channel (a trace, a coefficient file, a
//! 7-column file or a CSV named whole) is refused here with what it is.

mod ascii;
mod column;
mod iso;
mod seven;
mod uds;

pub use ascii::read_ascii;
pub use seven::{read_seven_column, seven_index};
pub use uds::uds_channel;

use super::spec::{column_spec, parse_spec, ChannelRef, SpecError, SpecErrorKind};
use super::stream::{surveyed, ChannelReader, Opener, Parse, ReadOptions, StreamTiming, CHUNK};
use super::{Channel, ChannelError, Source, Timing};
use crate::delimited::{ColumnReader, ColumnRef, DelimitedOptions};
use crate::detect::{detect, read_head_data, FileKind};
use crate::error::FormatError;
use crate::isomme::{Fill, IsoChannel, IsoError, IsoTest, MemberSource, TimeBase as IsoTime};
use crate::numbers::{is_comment_or_blank, parse_f64, tokens, MAX_LINE};
use crate::trace::{TraceFormat, TRACE_NAMES};
use crate::uds::read_uds_from;
use ascii::AsciiParse;
use column::CsvParse;
use iso::{looks_like_listing, IsoOpen, IsoParse};
use nap_core::decimal::UniformTimes;
use seven::{seven_name, value_column, SevenParse};
use std::fs::File;
use std::io::{self, BufRead, BufReader, Cursor, Read};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use uds::UdsParse;

/// Size of the read buffer of a channel file.
const READ_BUF: usize = 1 << 16;

/// Bytes shared between readers (stdin feeding several columns, a zip
/// member).
#[derive(Clone)]
struct Shared(Arc<Vec<u8>>);

impl AsRef<[u8]> for Shared {
    fn as_ref(&self) -> &[u8] {
        &self.0
    }
}

/// Where a channel's bytes are.
#[derive(Clone)]
enum Input {
    /// A file on disk: read twice (checked, then streamed).
    File(PathBuf),
    /// Bytes in memory: read twice too.
    Memory(Shared),
}

impl Input {
    fn reader(&self, name: &str) -> Result<Box<dyn BufRead + Send>, ChannelError> {
        match self {
            Input::File(p) => {
                let f = File::open(p).map_err(|error| ChannelError::Open {
                    name: name.to_string(),
                    error,
                })?;
                Ok(Box::new(BufReader::with_capacity(READ_BUF, f)))
            }
            Input::Memory(b) => Ok(Box::new(Cursor::new(b.clone()))),
        }
    }

    fn head(&self, name: &str) -> Result<Vec<u8>, ChannelError> {
        let mut r = self.reader(name)?;
        read_head_data(&mut r).map_err(|e| FormatError::io(name, e).into())
    }
}

/// Opens the channel a description's reference names. stdin (`-`) may be
/// read once only: [`open_refs`] shares it among columns.
pub fn open_ref(r: &ChannelRef, opts: &ReadOptions) -> Result<ChannelReader, ChannelError> {
    Opening::new(opts).open(r)
}

/// Reads the channel a description's reference names, whole (the
/// in-memory form of [`open_ref`]).
pub fn read_ref(r: &ChannelRef, opts: &ReadOptions) -> Result<Channel, ChannelError> {
    open_ref(r, opts)?.into_channel()
}

/// Opens the channel `spec` names (see [`super::parse_spec`]).
pub fn open_spec(spec: &str, opts: &ReadOptions) -> Result<ChannelReader, ChannelError> {
    open_ref(&parse_spec(spec, None)?, opts)
}

/// Opens the channel of each `(label, reference)`, the label naming its
/// role in messages (`--a0x: ...`). stdin feeds at most one whole channel,
/// or any number of columns of one file.
pub fn open_refs(
    refs: &[(&str, ChannelRef)],
    opts: &ReadOptions,
) -> Result<Vec<ChannelReader>, ChannelError> {
    let mut o = Opening::new(opts);
    refs.iter()
        .map(|(label, r)| o.open(r).map_err(|e| labelled(label, e)))
        .collect()
}

/// Opens the channel of each `(label, spec)` (see [`open_refs`]).
pub fn open_specs(
    specs: &[(&str, &str)],
    opts: &ReadOptions,
) -> Result<Vec<ChannelReader>, ChannelError> {
    let mut o = Opening::new(opts);
    specs
        .iter()
        .map(|(label, spec)| {
            let r = parse_spec(spec, None).map_err(|e| spec_error(label, e))?;
            o.open(&r).map_err(|e| labelled(label, e))
        })
        .collect()
}

/// Reads the channel of each `(label, spec)` whole (the in-memory form of
/// [`open_specs`]).
pub fn read_specs(
    specs: &[(&str, &str)],
    opts: &ReadOptions,
) -> Result<Vec<Channel>, ChannelError> {
    open_specs(specs, opts)?
        .into_iter()
        .zip(specs)
        .map(|(r, (label, _))| r.into_channel().map_err(|e| labelled(label, e)))
        .collect()
}

fn labelled(label: &str, error: ChannelError) -> ChannelError {
    ChannelError::Labelled {
        label: label.to_string(),
        error: Box::new(error),
    }
}

/// A spec error under its role: a plain missing file as any unreadable
/// input (`--a0x: cannot read a0x.txt: No such file ...`).
fn spec_error(label: &str, e: SpecError) -> ChannelError {
    match e.kind {
        SpecErrorKind::NoSuchFile {
            path,
            error,
            colon: false,
        } => ChannelError::Read {
            label: label.to_string(),
            name: path.display().to_string(),
            error,
        },
        kind => labelled(label, ChannelError::Spec(SpecError { kind, ..e })),
    }
}

/// Opening channels, with stdin read at most once.
struct Opening<'a> {
    opts: &'a ReadOptions,
    stdin: Option<Shared>,
    stdin_whole: bool,
}

/// Whether `p` is a regular file (which can be read twice); stdin, pipes
/// and devices cannot.
fn is_regular(p: &Path) -> bool {
    std::fs::metadata(p).is_ok_and(|m| m.is_file())
}

impl Opening<'_> {
    fn new(opts: &ReadOptions) -> Opening<'_> {
        Opening {
            opts,
            stdin: None,
            stdin_whole: false,
        }
    }

    fn open(&mut self, r: &ChannelRef) -> Result<ChannelReader, ChannelError> {
        let mut reader = match r {
            ChannelRef::File(p) => {
                let name = display(p);
                if is_dash(p) || !is_regular(p) {
                    if is_dash(p) {
                        if self.stdin_whole || self.stdin.is_some() {
                            return Err(ChannelError::StdinTwice);
                        }
                        self.stdin_whole = true;
                    }
                    let r = open_stream(p, &name)?;
                    let mut r = r;
                    let head = read_head_data(&mut r).map_err(|e| FormatError::io(&name, e))?;
                    let rest: Box<dyn BufRead + Send> =
                        Box::new(Cursor::new(head.clone()).chain(r));
                    ChannelReader::from_channel(read_once(rest, &head, &name, self.opts)?)
                } else {
                    self.whole(Input::File(p.clone()), name, Some(p))?
                }
            }
            ChannelRef::Column { file, column } => {
                let name = display(file);
                let input = if is_dash(file) {
                    if self.stdin_whole {
                        return Err(ChannelError::StdinTwice);
                    }
                    match &self.stdin {
                        Some(b) => Input::Memory(b.clone()),
                        None => {
                            let stdin = open_stream(file, &name)?;
                            let b = Shared(Arc::new(read_text_capped(stdin, &name)?));
                            self.stdin = Some(b.clone());
                            Input::Memory(b)
                        }
                    }
                } else if is_regular(file) {
                    Input::File(file.clone())
                } else {
                    let r = open_stream(file, &name)?;
                    Input::Memory(Shared(Arc::new(read_text_capped(r, &name)?)))
                };
                self.column(input, name, column)?
            }
            ChannelRef::IsoMme { test, code } => self.coded(test, code)?,
        };
        if let Some(n) = self.opts.samples {
            if n < reader.len() {
                reader.column_end_at(n)?;
            }
        }
        Ok(reader)
    }

    /// A whole file as a channel, of the kind its first bytes say.
    fn whole(
        &self,
        input: Input,
        name: String,
        path: Option<&Path>,
    ) -> Result<ChannelReader, ChannelError> {
        let head = input.head(&name)?;
        let kind = detect(&head);
        match kind {
            FileKind::Uds => match (&input, path) {
                (Input::File(p), _) => {
                    let len = std::fs::metadata(p)
                        .map_err(|error| ChannelError::Open {
                            name: name.clone(),
                            error,
                        })?
                        .len();
                    let path = p.clone();
                    let n2 = name.clone();
                    let opener: Opener = Arc::new(move || {
                        let f = File::open(&path).map_err(|error| ChannelError::Open {
                            name: n2.clone(),
                            error,
                        })?;
                        let (_, _, _, p) =
                            UdsParse::open(BufReader::with_capacity(READ_BUF, f), &n2, len)?;
                        Ok(Box::new(p) as Box<dyn Parse>)
                    });
                    let f = File::open(p).map_err(|error| ChannelError::Open {
                        name: name.clone(),
                        error,
                    })?;
                    let (source, times, n, _) =
                        UdsParse::open(BufReader::with_capacity(READ_BUF, f), &name, len)?;
                    surveyed(name, source, StreamTiming::Uniform(times), Some(n), opener)
                }
                (Input::Memory(b), _) => Ok(ChannelReader::from_channel(uds_channel(
                    read_uds_from(&b.0[..], &name)?,
                    &name,
                )?)),
            },
            FileKind::IsoMme => {
                if let Some(what) = looks_like_listing(&head) {
                    return Err(ChannelError::IsoNotChannel { name, what });
                }
                self.iso(input, name, None, || match path {
                    Some(p) => crate::isomme::read_channel_file(p),
                    None => Err(IsoError::test(
                        "<stdin>",
                        crate::isomme::TestError::NotATest,
                    )),
                })
            }
            _ => {
                if let Some(e) = refused(kind, &head, &name) {
                    return Err(e);
                }
                let n2 = name.clone();
                let inp = input.clone();
                let opener: Opener = Arc::new(move || {
                    Ok(Box::new(AsciiParse::new(inp.reader(&n2)?, &n2)) as Box<dyn Parse>)
                });
                surveyed(name, Source::Ascii, StreamTiming::Unstated, None, opener)
            }
        }
    }

    /// A column of a file, of the kind its first bytes say.
    fn column(
        &self,
        input: Input,
        name: String,
        column: &ColumnRef,
    ) -> Result<ChannelReader, ChannelError> {
        let head = input.head(&name)?;
        let kind = detect(&head);
        let numeric_row = numbers_only(&first_data_line(&head));
        match kind {
            FileKind::SevenColumn if numeric_row => {
                let c = value_column(&name, column)?;
                let n2 = name.clone();
                let inp = input.clone();
                let opener: Opener = Arc::new(move || {
                    Ok(Box::new(SevenParse::new(inp.reader(&n2)?, &n2, c)?) as Box<dyn Parse>)
                });
                surveyed(
                    seven_name(&name, c),
                    Source::SevenColumn { column: c },
                    StreamTiming::Column {
                        first: 0.0,
                        end: 0.0,
                    },
                    None,
                    opener,
                )
            }
            FileKind::Uds | FileKind::IsoMme | FileKind::AsciiChannel => {
                Err(ChannelError::NoColumns {
                    name,
                    kind: match kind {
                        FileKind::AsciiChannel => "an ASCII channel (numbers, no header row)",
                        other => other.describe(),
                    },
                    column: match column {
                        ColumnRef::Name(n) => n.clone(),
                        ColumnRef::Index(k) => format!("#{k}"),
                    },
                })
            }
            _ => {
                let opts = DelimitedOptions {
                    unit: None,
                    ..self.opts.delimited.clone()
                };
                let first = ColumnReader::new(input.reader(&name)?, &name, column, &opts)?;
                let header = first.header().to_string();
                let index = first.index();
                let timed = first.time_column().is_some();
                drop(first);
                let n2 = name.clone();
                let inp = input.clone();
                let col = column.clone();
                let opener: Opener = Arc::new(move || {
                    Ok(Box::new(CsvParse {
                        rows: ColumnReader::new(inp.reader(&n2)?, &n2, &col, &opts)?,
                    }) as Box<dyn Parse>)
                });
                let shown = column_spec(Path::new(&name), column);
                let timing = if timed {
                    StreamTiming::Column {
                        first: 0.0,
                        end: 0.0,
                    }
                } else {
                    StreamTiming::Unstated
                };
                surveyed(
                    shown,
                    Source::Delimited { header, index },
                    timing,
                    None,
                    opener,
                )
            }
        }
    }

    /// The channel of an ISO-MME test by its code.
    fn coded(&self, test: &Path, code: &str) -> Result<ChannelReader, ChannelError> {
        let mut t = IsoTest::open(test)?;
        let listed = t.find(code)?.clone();
        let (name, src) = t.channel_source(&listed.number)?;
        let input = match src {
            MemberSource::Path(p) => Input::File(p),
            MemberSource::Bytes(b) => Input::Memory(Shared(Arc::new(b))),
        };
        self.iso(input, name, Some(listed), || t.read_channel(code))
    }

    /// An ISO-MME channel file, streamed, or read whole by `whole` when
    /// it cannot be (UTF-16, an explicit time base).
    fn iso(
        &self,
        input: Input,
        name: String,
        listed: Option<crate::isomme::Listed>,
        whole: impl FnOnce() -> Result<IsoChannel, IsoError>,
    ) -> Result<ChannelReader, ChannelError> {
        let fill = self.opts.fill;
        let first = IsoParse::open(input.reader(&name)?, &name, fill)?;
        let p = match first {
            IsoOpen::Whole => return iso_whole(whole()?, fill),
            IsoOpen::Stream(p) => p,
        };
        if let Some(l) = &listed {
            l.check_code(&p.head.header, &p.head.code, &name)?;
        }
        let source = Source::IsoMme {
            code: p.head.code.clone(),
            unit: p.head.unit,
            unit_text: p.head.unit_text.clone(),
        };
        let times = UniformTimes::new(p.first, p.interval);
        let n = p.len();
        drop(p);
        let n2 = name.clone();
        let opener: Opener =
            Arc::new(
                move || match IsoParse::open(input.reader(&n2)?, &n2, fill)? {
                    IsoOpen::Stream(p) => Ok(p as Box<dyn Parse>),
                    IsoOpen::Whole => Err(ChannelError::Changed {
                        name: n2.clone(),
                        before: n,
                        now: 0,
                    }),
                },
            );
        surveyed(name, source, StreamTiming::Uniform(times), Some(n), opener)
    }
}

/// An ISO-MME channel read whole by the test reader, as a reader.
fn iso_whole(c: IsoChannel, fill: Fill) -> Result<ChannelReader, ChannelError> {
    let values = c.values_raw(fill)?;
    let timing = match &c.time {
        IsoTime::Implicit { first, interval } => {
            Timing::Uniform(UniformTimes::new(*first, *interval))
        }
        IsoTime::Explicit { times, .. } => {
            // The toolchain samples uniformly: checked as the test reader
            // checks it, then each sample at its reference time.
            c.uniform()?;
            Timing::Column(times.clone())
        }
    };
    Ok(ChannelReader::from_channel(Channel {
        name: c.file.name.clone(),
        values,
        timing,
        source: Source::IsoMme {
            code: c.file.code.clone(),
            unit: c.file.unit,
            unit_text: c.file.unit_text.clone(),
        },
    }))
}

/// Reads a channel from a stream that can be read once (stdin, a pipe, a
/// device, bytes in hand), whose first bytes are `head` (and which starts
/// with them): into memory.
pub(crate) fn read_once<'a>(
    r: Box<dyn BufRead + Send + 'a>,
    head: &[u8],
    name: &str,
    opts: &ReadOptions,
) -> Result<Channel, ChannelError> {
    let kind = detect(head);
    let once = |mut p: Box<dyn Parse + 'a>, source: Source, timing: StreamTiming| {
        let (mut values, mut times) = (Vec::new(), Vec::new());
        while p.read(&mut values, &mut times, CHUNK)? > 0 {}
        Ok::<_, ChannelError>(Channel {
            name: name.to_string(),
            values,
            timing: match timing {
                StreamTiming::Column { .. } => Timing::Column(times),
                StreamTiming::Uniform(t) => Timing::Uniform(t),
                StreamTiming::Unstated => Timing::Unstated,
            },
            source,
        })
    };
    match kind {
        FileKind::Uds => uds_channel(read_uds_from(r, name)?, name),
        FileKind::IsoMme => {
            if let Some(what) = looks_like_listing(head) {
                return Err(ChannelError::IsoNotChannel {
                    name: name.to_string(),
                    what,
                });
            }
            match IsoParse::open(r, name, opts.fill)? {
                IsoOpen::Stream(p) => {
                    let source = Source::IsoMme {
                        code: p.head.code.clone(),
                        unit: p.head.unit,
                        unit_text: p.head.unit_text.clone(),
                    };
                    let times = UniformTimes::new(p.first, p.interval);
                    once(p, source, StreamTiming::Uniform(times))
                }
                // UTF-16 or explicit: a stream has no test to look in, and
                // a UTF-16 one is read whole by the test reader's rules.
                IsoOpen::Whole => {
                    Err(IsoError::test(name, crate::isomme::TestError::NotATest).into())
                }
            }
        }
        _ => match refused(kind, head, name) {
            Some(e) => Err(e),
            None => once(
                Box::new(AsciiParse::new(r, name)),
                Source::Ascii,
                StreamTiming::Unstated,
            ),
        },
    }
}

/// Why a whole file of kind `kind` (first bytes `head`) is not a channel,
/// if it is not: a 7-column file, a CSV with a header row, a trace, a
/// coefficient or error-term file. Everything else goes to the ASCII
/// reader, which says precisely what is not a number (`1,,2`, a word, a
/// binary file).
fn refused(kind: FileKind, head: &[u8], name: &str) -> Option<ChannelError> {
    let name = name.to_string();
    let first = first_data_line(head);
    Some(match kind {
        FileKind::SevenColumn => ChannelError::SevenColumnFile { name },
        FileKind::DelimitedWithHeader if has_word(&first) => ChannelError::NeedsColumn {
            name,
            columns: first,
        },
        // `time,value` (uds2ascii --time) is a CSV with a time column, not
        // a trace: every name of a trace's header is a trace name.
        FileKind::Trace(TraceFormat::Csv) if !is_trace_header(&first) => {
            ChannelError::NeedsColumn {
                name,
                columns: first,
            }
        }
        FileKind::Trace(_) | FileKind::Coefficients | FileKind::ErrorTerms => {
            ChannelError::WrongKind { name, kind }
        }
        _ => return None,
    })
}

/// Whether a line holds a field that is a word (not a number, not empty).
fn has_word(line: &str) -> bool {
    tokens(line).any(|t| matches!(t, Ok(t) if parse_f64(t).is_err()))
}

/// Whether every field of a header row is a trace column's name.
fn is_trace_header(line: &str) -> bool {
    tokens(line)
        .all(|t| t.is_ok_and(|t| TRACE_NAMES.iter().any(|n| n.eq_ignore_ascii_case(t.trim()))))
}

/// Reads a text stream whole, refusing a line longer than [`MAX_LINE`]
/// (so that a binary stream without newlines is not read into memory).
fn read_text_capped(mut r: Box<dyn BufRead + Send>, name: &str) -> Result<Vec<u8>, ChannelError> {
    let mut out = Vec::new();
    loop {
        let start = out.len();
        let n = (&mut r)
            .take(MAX_LINE as u64 + 1)
            .read_until(b'\n', &mut out)
            .map_err(|e| FormatError::io(name, e))?;
        if n == 0 {
            return Ok(out);
        }
        if out.last() != Some(&b'\n') && out.len() - start > MAX_LINE {
            let line = 1 + out[..start].iter().filter(|&&b| b == b'\n').count() as u64;
            return Err(FormatError::parse(
                name,
                line,
                crate::error::ParseError::LineTooLong { limit: MAX_LINE },
            )
            .into());
        }
    }
}

fn is_dash(p: &Path) -> bool {
    p.as_os_str() == "-"
}

/// The display name of a path (`<stdin>` for `-`).
fn display(p: &Path) -> String {
    if is_dash(p) {
        "<stdin>".to_string()
    } else {
        p.display().to_string()
    }
}

/// Opens stdin, or a path that is not a regular file (a pipe, a device).
fn open_stream(p: &Path, name: &str) -> Result<Box<dyn BufRead + Send>, ChannelError> {
    if is_dash(p) {
        return Ok(Box::new(BufReader::with_capacity(READ_BUF, io::stdin())));
    }
    let f = File::open(p).map_err(|error| ChannelError::Open {
        name: name.to_string(),
        error,
    })?;
    Ok(Box::new(BufReader::with_capacity(READ_BUF, f)))
}

/// The first line of `head` that is neither blank nor a comment, cut to a
/// length fit for a message.
fn first_data_line(head: &[u8]) -> String {
    const SHOWN: usize = 120;
    let text = String::from_utf8_lossy(head);
    let line = text
        .lines()
        .find(|l| !is_comment_or_blank(l))
        .unwrap_or("")
        .trim();
    match line.char_indices().nth(SHOWN) {
        Some((i, _)) => format!("{} ...", &line[..i]),
        None => line.to_string(),
    }
}

/// Whether a line holds numbers only.
fn numbers_only(line: &str) -> bool {
    let mut any = false;
    for t in tokens(line) {
        match t {
            Ok(t) if parse_f64(t).is_ok() => any = true,
            _ => return false,
        }
    }
    any
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::channels::{time_base_of, Block, Lockstep, Member, Processing, Quantity, Unit};
    use nap_core::constants::G;

    fn testdata(rel: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../testdata")
            .join(rel)
    }

    /// The samples of an ISO-MME channel file as written (its header
    /// lines hold a colon).
    fn samples(path: &Path) -> Vec<f64> {
        std::fs::read_to_string(path)
            .unwrap()
            .lines()
            .filter(|l| !l.contains(':') && !l.trim().is_empty())
            .map(|l| l.trim().parse().unwrap())
            .collect()
    }

    #[test]
    fn a_reader_streams_what_the_channel_holds() {
        let path = testdata("series/T01/Channel/T01.004");
        let want = samples(&path);
        let r = ChannelRef::File(path.clone());
        let mut reader = open_ref(&r, &ReadOptions::default()).unwrap();
        assert_eq!(reader.len(), 701);
        assert_eq!(reader.source().kind(), "ISO-MME");
        let (mut v, mut t) = (Vec::new(), Vec::new());
        let mut sizes = Vec::new();
        loop {
            let n = reader.read(&mut v, &mut t, 100).unwrap();
            if n == 0 {
                break;
            }
            sizes.push(n);
        }
        assert_eq!(v, want);
        assert!(t.is_empty());
        assert!(sizes.iter().all(|&n| n == 100 || n == 1), "{sizes:?}");
        // Read again from the start.
        reader.rewind();
        let mut again = Vec::new();
        while reader.read(&mut again, &mut t, 1000).unwrap() > 0 {}
        assert_eq!(again, want);
        assert_eq!(reader.into_channel().unwrap().values, want);
    }

    #[test]
    fn a_file_that_changes_between_the_passes_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.txt");
        std::fs::write(&p, "1\n2\n3\n").unwrap();
        let mut r = open_ref(&ChannelRef::File(p.clone()), &ReadOptions::default()).unwrap();
        std::fs::write(&p, "1\n2\n").unwrap();
        let (mut v, mut t) = (Vec::new(), Vec::new());
        let e = loop {
            match r.read(&mut v, &mut t, 10) {
                Ok(_) => {}
                Err(e) => break e,
            }
        };
        assert_eq!(
            e.to_string(),
            format!(
                "{} changed while it was read: it had 3 samples, now 2",
                p.display()
            )
        );
    }

    /// Lockstep across chunk boundaries: decimation, and a zero-offset
    /// window longer than one chunk.
    #[test]
    fn lockstep_decimates_and_zeroes_across_chunks() {
        let dir = tempfile::tempdir().unwrap();
        let n = 3 * CHUNK + 17;
        let text: String = (0..n).map(|k| format!("{}\n", k as f64)).collect();
        let p = dir.path().join("ramp.txt");
        std::fs::write(&p, text).unwrap();
        let open = || open_ref(&ChannelRef::File(p.clone()), &ReadOptions::default()).unwrap();
        let (a, b) = (open(), open());
        let tb = time_base_of(
            &[("--a", a.summary()), ("--b", b.summary())],
            Some(0.001),
            None,
            7,
        )
        .unwrap();
        let members = vec![
            Member::new("--a", a, Quantity::Linear, Unit::IN_S2, false, 1.0).unwrap(),
            Member::new("--b", b, Quantity::Linear, Unit::G, false, 1.0).unwrap(),
        ];
        let mut ls = Lockstep::new(members, tb, Processing::default()).unwrap();
        let mut block = Block::default();
        let mut got = Vec::new();
        while ls.next_block(&mut block, 100).unwrap() {
            for (k, t) in block.times.iter().enumerate() {
                got.push((*t, block.values[0][k], block.values[1][k]));
            }
        }
        assert_eq!(got.len(), n.div_ceil(7));
        for (k, (t, a, b)) in got.iter().enumerate() {
            let i = 7 * k;
            assert_eq!(*t, i as f64 / 1000.0);
            assert_eq!((*a, *b), (i as f64, i as f64 * G));
        }
        // A window over the first 2 x CHUNK samples: the mean of 0 ..= m.
        let m = 2 * CHUNK;
        let c = open();
        let tb = time_base_of(&[("--c", c.summary())], Some(1.0), None, 1).unwrap();
        let members =
            vec![Member::new("--c", c, Quantity::Linear, Unit::IN_S2, false, 1.0).unwrap()];
        let zero = Processing {
            zero: Some((0.0, m as f64)),
            cfc: None,
        };
        let mut ls = Lockstep::new(members, tb, zero).unwrap();
        let mean = m as f64 / 2.0;
        let mut k = 0;
        while ls.next_block(&mut block, 1000).unwrap() {
            for v in &block.values[0] {
                assert_eq!(*v, k as f64 - mean, "sample {k}");
                k += 1;
            }
        }
        assert_eq!(k, n);
    }
}
