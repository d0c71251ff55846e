//! An ISO-MME channel file (`Channel/TEST.001`, or a test's channel by its
//! code) as a channel, read line by line so that memory stays flat in its
//! length. The header is read and checked first (by
//! [`crate::isomme::parse_channel_head`], as the test reader does), then
//! the samples stream through [`crate::isomme::SampleLines`] (the same
//! rules: exactly `Number of samples`, blank lines only at the end) and the
//! NOVALUE policy ([`Fill`]), each filled value computed as
//! [`crate::isomme::IsoChannel::values_raw`] computes it.
//!
//! Lines are decoded one at a time: UTF-8 when they are, else
//! Windows-1252 (which covers ISO-8859-1), a NUL refused. A file opening
//! with a UTF-16 byte-order mark, and a channel on an explicit time base
//! (whose times are another channel's samples), are read whole by
//! [`crate::isomme`] instead: the caller is told so.
//!
//! The bounds of the test reader hold here too: a header of at most
//! [`MAX_HEADER_BYTES`], lines of at most [`MAX_LINE`] bytes, at most
//! [`SLACK_LINES`] blank lines after the last sample.

use crate::channels::stream::Parse;
use crate::channels::ChannelError;
use crate::isomme::{
    is_novalue, parse_channel_head, split_line, ChannelHead, DeclaredTime, Fill, Header, IsoError,
    IsoParseError, SampleLines, MAX_HEADER_BYTES, SLACK_LINES,
};
use crate::numbers::{fmt_f64, MAX_LINE};
use nap_core::decimal::UniformTimes;
use std::io::{BufRead, Read};

/// What opening a channel file found.
pub(crate) enum IsoOpen<R> {
    /// The header read; the samples follow.
    Stream(Box<IsoParse<R>>),
    /// A UTF-16 file or an explicit time base: read it whole.
    Whole,
}

/// A channel file being read: its header, then one sample per line.
pub(crate) struct IsoParse<R> {
    r: R,
    name: String,
    line: u64,
    buf: Vec<u8>,
    pub(crate) head: ChannelHead,
    /// Time of sample 0 and the interval (the implicit base).
    pub(crate) first: f64,
    pub(crate) interval: f64,
    /// The times by the toolchain's one rule (`nap_core::decimal`), for
    /// messages.
    times: UniformTimes,
    samples: SampleLines,
    /// The first line after the header, read while looking for its end.
    pending: Option<(u64, String)>,
    fill: Fill,
    /// The last valid sample: index and value.
    last: Option<(u64, f64)>,
    /// First index of a run of NOVALUE not yet emitted.
    run_from: Option<u64>,
    /// A run being emitted: next index, end (exclusive), the values either
    /// side, and the valid value that ends it (pushed after the run).
    emitting: Option<Emit>,
    /// Index of the next sample read.
    index: u64,
    blank_tail: u64,
    ended: bool,
}

#[derive(Debug, Clone, Copy)]
struct Emit {
    next: u64,
    end: u64,
    before: Option<(u64, f64)>,
    after: Option<(u64, f64)>,
    then: Option<f64>,
}

/// Reads one line of `r` into `buf` (without its line ending), within the
/// line cap; `Ok(false)` at the end.
fn next_raw(
    r: &mut impl BufRead,
    buf: &mut Vec<u8>,
    name: &str,
    line: u64,
) -> Result<bool, IsoError> {
    buf.clear();
    let n = r
        .take(MAX_LINE as u64 + 1)
        .read_until(b'\n', buf)
        .map_err(|e| IsoError::io(name, e))?;
    if n == 0 {
        return Ok(false);
    }
    if buf.last() == Some(&b'\n') {
        buf.pop();
        if buf.last() == Some(&b'\r') {
            buf.pop();
        }
    } else if buf.len() > MAX_LINE {
        return Err(IsoError::TooLarge {
            name: name.to_string(),
            limit: MAX_LINE as u64,
            why: format!("line {} may have (a binary file?)", line),
        });
    }
    Ok(true)
}

/// A line as text: UTF-8 if it is, else Windows-1252; a NUL is refused.
fn text_of(bytes: &[u8], name: &str, line: u64) -> Result<String, IsoError> {
    if bytes.contains(&0) {
        return Err(IsoError::parse(name, line, IsoParseError::Nul));
    }
    Ok(match std::str::from_utf8(bytes) {
        Ok(s) => s.to_string(),
        Err(_) => encoding_rs::WINDOWS_1252
            .decode_without_bom_handling(bytes)
            .0
            .into_owned(),
    })
}

impl<R: BufRead> IsoParse<R> {
    /// Reads the header of the channel file `r` (called `name` in
    /// messages) and checks it.
    pub(crate) fn open(mut r: R, name: &str, fill: Fill) -> Result<IsoOpen<R>, ChannelError> {
        let peek = r.fill_buf().map_err(|e| IsoError::io(name, e))?;
        if peek.starts_with(b"\xff\xfe") || peek.starts_with(b"\xfe\xff") {
            return Ok(IsoOpen::Whole);
        }
        let mut header = Header::new();
        let mut header_end = 1;
        let mut line = 0;
        let mut buf = Vec::with_capacity(128);
        let mut bytes: u64 = 0;
        let mut pending = None;
        while next_raw(&mut r, &mut buf, name, line + 1)? {
            line += 1;
            bytes += buf.len() as u64 + 1;
            if bytes > MAX_HEADER_BYTES {
                return Err(IsoError::TooLarge {
                    name: name.to_string(),
                    limit: MAX_HEADER_BYTES,
                    why: "a channel header may take".into(),
                }
                .into());
            }
            if line == 1 && buf.starts_with(b"\xef\xbb\xbf") {
                buf.drain(..3);
            }
            let text = text_of(&buf, name, line)?;
            if text.trim().is_empty() {
                continue;
            }
            match split_line(&text) {
                Some((k, v)) => {
                    header.push_read(k, v, line);
                    header_end = line;
                }
                None => {
                    pending = Some((line, text));
                    break;
                }
            }
        }
        let head = parse_channel_head(header, header_end, name)?;
        let (first, interval) = match &head.time {
            DeclaredTime::Implicit { first, interval } => (*first, *interval),
            DeclaredTime::Explicit { .. } => return Ok(IsoOpen::Whole),
            DeclaredTime::None => {
                return Err(
                    IsoError::parse(name, head.header_end, IsoParseError::NoTimeBase).into(),
                )
            }
        };
        let samples = SampleLines::new(&head, name);
        Ok(IsoOpen::Stream(Box::new(IsoParse {
            r,
            name: name.to_string(),
            line,
            buf,
            head,
            first,
            interval,
            times: UniformTimes::new(first, interval),
            samples,
            pending,
            fill,
            last: None,
            run_from: None,
            emitting: None,
            index: 0,
            blank_tail: 0,
            ended: false,
        })))
    }

    /// Number of samples the header announces.
    pub(crate) fn len(&self) -> usize {
        self.head.expected as usize
    }

    /// The next line after the header, decoded.
    fn next_line(&mut self) -> Result<Option<(u64, String)>, ChannelError> {
        if let Some(p) = self.pending.take() {
            return Ok(Some(p));
        }
        if !next_raw(&mut self.r, &mut self.buf, &self.name, self.line + 1)? {
            return Ok(None);
        }
        self.line += 1;
        Ok(Some((
            self.line,
            text_of(&self.buf, &self.name, self.line)?,
        )))
    }

    /// The value at index `k` of a run between `before` and `after` (see
    /// [`Fill`]): a straight line by index (exact for an implicit time
    /// base), or the previous valid sample; the nearest at either end.
    fn filled(&self, e: &Emit, k: u64) -> f64 {
        match (self.fill, e.before, e.after) {
            (Fill::Linear, Some((a, va)), Some((b, vb))) => {
                va + (vb - va) * ((k - a) as f64 / (b - a) as f64)
            }
            (_, Some((_, va)), _) => va,
            (_, None, Some((_, vb))) => vb,
            (_, None, None) => 0.0,
        }
    }

    /// Emits what is due of a run, up to `want` values.
    fn drain(&mut self, values: &mut Vec<f64>, want: usize) -> usize {
        let mut n = 0;
        while let Some(mut e) = self.emitting {
            if n >= want {
                break;
            }
            if e.next < e.end {
                values.push(self.filled(&e, e.next));
                e.next += 1;
                n += 1;
                self.emitting = Some(e);
                continue;
            }
            if let Some(v) = e.then {
                values.push(v);
                n += 1;
            }
            self.emitting = None;
        }
        n
    }

    /// The error for NOVALUE at sample `k` under [`Fill::Refuse`].
    fn missing(&self, k: u64) -> ChannelError {
        IsoError::parse(
            &self.name,
            self.samples.first_line() + k,
            IsoParseError::Missing {
                code: self.head.code.clone(),
                index: k as usize,
                time: fmt_f64(self.times.at(k as i64)),
            },
        )
        .into()
    }
}

impl<R: BufRead + Send> Parse for IsoParse<R> {
    fn read(
        &mut self,
        values: &mut Vec<f64>,
        _times: &mut Vec<f64>,
        want: usize,
    ) -> Result<usize, ChannelError> {
        let mut n = self.drain(values, want);
        while n < want && !self.ended {
            let Some((line, text)) = self.next_line()? else {
                self.samples.finish()?;
                self.ended = true;
                if let Some(from) = self.run_from.take() {
                    // A run of NOVALUE at the end: the last valid sample.
                    let Some(last) = self.last else {
                        return Err(IsoError::parse(
                            &self.name,
                            self.samples.first_line(),
                            IsoParseError::AllMissing {
                                code: self.head.code.clone(),
                            },
                        )
                        .into());
                    };
                    self.emitting = Some(Emit {
                        next: from,
                        end: self.index,
                        before: Some(last),
                        after: None,
                        then: None,
                    });
                    n += self.drain(values, want - n);
                }
                break;
            };
            let sample = self.samples.line(line, &text)?;
            let Some(sample) = sample else {
                if self.samples.complete() {
                    self.blank_tail += 1;
                    if self.blank_tail > SLACK_LINES {
                        return Err(IsoError::parse(
                            &self.name,
                            line,
                            IsoParseError::TooManyBlankLines { limit: SLACK_LINES },
                        )
                        .into());
                    }
                }
                continue;
            };
            let k = self.index;
            self.index += 1;
            match sample {
                None if self.fill == Fill::Refuse => return Err(self.missing(k)),
                None => {
                    self.run_from.get_or_insert(k);
                }
                Some(v) => {
                    match self.run_from.take() {
                        Some(from) => {
                            self.emitting = Some(Emit {
                                next: from,
                                end: k,
                                before: self.last,
                                after: Some((k, v)),
                                then: Some(v),
                            });
                            n += self.drain(values, want - n);
                        }
                        None => {
                            values.push(v);
                            n += 1;
                        }
                    }
                    self.last = Some((k, v));
                }
            }
        }
        Ok(n)
    }
}

/// Whether the head of a file looks like an ISO-MME test file or channel
/// listing rather than a channel file (for the message when one is given
/// as a channel): it has `Number of channels`, or a `.mme`'s labels and no
/// `Channel code`.
pub(crate) fn looks_like_listing(head: &[u8]) -> Option<&'static str> {
    let text = String::from_utf8_lossy(head);
    let mut channel_code = false;
    let mut listing = false;
    let mut test = false;
    for l in text.lines() {
        if let Some((k, v)) = split_line(l) {
            let k = k.to_ascii_lowercase();
            if k.starts_with("channel code") && !is_novalue(v) {
                channel_code = true;
            }
            if k.starts_with("number of channels") || k.starts_with("name of channel") {
                listing = true;
            }
            if k.starts_with("data format edition number") || k.starts_with("laboratory test ref") {
                test = true;
            }
        }
    }
    match (channel_code, listing, test) {
        (true, _, _) => None,
        (false, true, _) => Some("an ISO-MME channel listing (.chn)"),
        (false, false, true) => Some("an ISO-MME test file (.mme)"),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn channel(samples: &[&str]) -> String {
        let mut s = String::from(
            "Channel code                :11HEADCG00H3ACX0\n\
             Unit                        :g\n\
             Time of first sample        :-0.001\n\
             Sampling interval           :0.0005\n",
        );
        s.push_str(&format!("Number of samples           :{}\n", samples.len()));
        for x in samples {
            s.push_str(x);
            s.push('\n');
        }
        s
    }

    fn read(text: &str, fill: Fill, want: usize) -> Result<Vec<f64>, ChannelError> {
        let IsoOpen::Stream(mut p) = IsoParse::open(text.as_bytes(), "c.001", fill)? else {
            panic!("streamed")
        };
        let (mut v, mut t) = (Vec::new(), Vec::new());
        while p.read(&mut v, &mut t, want)? > 0 {}
        Ok(v)
    }

    /// The test reader's values of the same text, for comparison.
    fn whole(text: &str, fill: Fill) -> Result<Vec<f64>, IsoError> {
        crate::isomme::parse_channel_file(text.as_bytes(), "c.001")?
            .into_implicit()?
            .values_raw(fill)
    }

    #[test]
    fn streams_as_the_test_reader_reads() {
        let cases: [&[&str]; 5] = [
            &["1", "2", "3.5", "-4e-1"],
            &["NOVALUE", "NOVALUE", "2", "NaN", "4", "NOVALUE"],
            &["1", "NOVALUE", "NOVALUE", "NOVALUE", "9"],
            &["5", "NOVALUE"],
            &["NOVALUE", "7"],
        ];
        for samples in cases {
            let text = channel(samples);
            for fill in [Fill::Linear, Fill::Hold] {
                for want in [1, 2, 1000] {
                    assert_eq!(
                        read(&text, fill, want).unwrap(),
                        whole(&text, fill).unwrap(),
                        "{samples:?} {fill:?} {want}"
                    );
                }
            }
        }
        // By hand, once: a straight line across the run, by index.
        assert_eq!(
            read(
                &channel(&["1", "NOVALUE", "NOVALUE", "NOVALUE", "9"]),
                Fill::Linear,
                3
            )
            .unwrap(),
            vec![1.0, 3.0, 5.0, 7.0, 9.0]
        );
    }

    #[test]
    fn novalue_is_an_error_naming_channel_sample_and_line_unless_filled() {
        let e = read(&channel(&["1", "2", "NOVALUE"]), Fill::Refuse, 10).unwrap_err();
        assert_eq!(
            e.to_string(),
            "c.001:8: channel 11HEADCG00H3ACX0: sample 2 (t = 0.0 s) is NOVALUE; give a fill \
             policy (linear or hold) to fill it"
        );
        let e = read(&channel(&["NOVALUE", "NaN"]), Fill::Hold, 10).unwrap_err();
        assert_eq!(
            e.to_string(),
            "c.001:6: channel 11HEADCG00H3ACX0: every sample is NOVALUE"
        );
    }

    #[test]
    fn the_sample_rules_of_the_test_reader() {
        for (samples, want) in [
            (
                &["1", "x"][..],
                "c.001:7: sample 1: expected a number or NOVALUE, found \"x\"",
            ),
            (
                &["1", "", "2"][..],
                "c.001:7: sample 1: expected a number or NOVALUE, found a blank line",
            ),
        ] {
            assert_eq!(
                read(&channel(samples), Fill::Refuse, 10)
                    .unwrap_err()
                    .to_string(),
                want
            );
            assert_eq!(
                whole(&channel(samples), Fill::Refuse)
                    .unwrap_err()
                    .to_string(),
                want
            );
        }
        let short = channel(&["1", "2"]).replace("samples           :2", "samples           :3");
        assert_eq!(
            read(&short, Fill::Refuse, 10).unwrap_err().to_string(),
            whole(&short, Fill::Refuse).unwrap_err().to_string()
        );
        let long = channel(&["1", "2"]).replace("samples           :2", "samples           :1");
        assert_eq!(
            read(&long, Fill::Refuse, 10).unwrap_err().to_string(),
            whole(&long, Fill::Refuse).unwrap_err().to_string()
        );
        // Trailing blank lines: a few pass, endless ones do not.
        let mut text = channel(&["1"]);
        text.push_str("\n\n\n");
        assert_eq!(read(&text, Fill::Refuse, 10).unwrap(), vec![1.0]);
        text.push_str(&"\n".repeat(SLACK_LINES as usize + 1));
        // The blank line past the cap is the file's line (lines of the
        // channel) + 1025.
        let past = channel(&["1"]).lines().count() as u64 + SLACK_LINES + 1;
        assert_eq!(
            read(&text, Fill::Refuse, 10).unwrap_err().to_string(),
            format!(
                "c.001:{past}: more than 1024 blank lines after the last sample, the most a \
                 channel file may end with"
            )
        );
        let nul = channel(&["1"]).replace("Unit", "Un\0it");
        assert_eq!(
            read(&nul, Fill::Refuse, 10).unwrap_err().to_string(),
            "c.001:2: expected text, found a NUL byte (a binary file, or UTF-16 without a \
             byte-order mark?)"
        );
    }

    #[test]
    fn what_is_read_whole_instead() {
        let utf16: Vec<u8> = [0xff, 0xfe]
            .into_iter()
            .chain(channel(&["1"]).encode_utf16().flat_map(|u| u.to_le_bytes()))
            .collect();
        assert!(matches!(
            IsoParse::open(&utf16[..], "u", Fill::Refuse).ok(),
            Some(IsoOpen::Whole)
        ));
        let explicit = "Channel code :11HEADCG00H3ACX0\nUnit :g\nReference channel name :T\n\
                        Number of samples :1\n1\n";
        assert!(matches!(
            IsoParse::open(explicit.as_bytes(), "e", Fill::Refuse).ok(),
            Some(IsoOpen::Whole)
        ));
    }

    #[test]
    fn a_listing_or_test_file_is_told_apart() {
        assert_eq!(
            looks_like_listing(b"Instrumentation standard :X\nNumber of channels :9\n"),
            Some("an ISO-MME channel listing (.chn)")
        );
        assert_eq!(
            looks_like_listing(b"Data format edition number :1.6\nLaboratory name :L\n"),
            Some("an ISO-MME test file (.mme)")
        );
        assert_eq!(looks_like_listing(channel(&["1"]).as_bytes()), None);
    }
}
