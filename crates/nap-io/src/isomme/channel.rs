//! One ISO-MME channel file (`Channel/<test>.001`, ...): a `Label :value`
//! header, then one sample per line.
//!
//! The header ends at the first line that is not `Label :value` (blank lines
//! inside it are skipped); every following line is a sample: a number
//! (`4.200000E+01`, `0.1`, `-1e-7`; FORTRAN's `D` exponent too) or
//! `NOVALUE`, a missing sample. `NaN` is read as missing too: pyisomme 1.1
//! writes a missing sample so (pandas prints NaN that way). Blank lines may
//! end the file but not sit between samples. The file must hold exactly
//! `Number of samples` samples.
//!
//! Required labels: `Channel code`, `Unit` (in the table of
//! [`Unit::parse`]; for a code of dimension `AC`, `AA`, `AV` or `TI` it
//! must measure that quantity) and `Number of samples`. The time base is one
//! of the format's two:
//!
//! * implicit: `Time of first sample` t0 and `Sampling interval` dt, sample
//!   i at t0 + i*dt;
//! * explicit: `Reference channel name` names a time channel of the same
//!   test, whose samples are the times.
//!
//! `Reference channel` (`implicit`/`explicit`) says which; when absent, the
//! labels present decide (both implicit labels: implicit; else a reference
//! name: explicit). A time channel itself needs no time base.
//!
//! NOVALUE samples are kept as `None` ([`ChannelFile::samples`]); a user of
//! the values chooses a [`Fill`]: the default refuses with an error naming
//! the file, the line, the channel and the sample.

use super::code::ChannelCode;
use super::error::{IsoError, IsoParseError};
use super::header::{split_line, Header};
use super::text::{decode, lines, TextEncoding};
use crate::error::quote;
use crate::numbers::{fmt_f64, parse_f64};
use crate::units::{Quantity, Unit};

/// Most samples a channel may announce (`Number of samples`): 2^26, over a
/// minute at 1 MHz, far beyond a head impact; more is refused before
/// anything is allocated for it.
pub const MAX_SAMPLES: u64 = 1 << 26;

/// Largest allocation made ahead for samples; beyond it the vector grows as
/// samples are actually read, so a header that lies costs nothing.
const PREALLOC: usize = 1 << 20;

/// Relative slack, in sample intervals, within which an explicit time
/// channel counts as equally spaced ([`IsoChannel::uniform`]). Time channels
/// are written to about 7 significant digits (`-5.000000E-4`): at t = 0.1 s
/// and 1 MHz sampling that rounds by 5e-3 of an interval; a dropped or
/// doubled sample is a whole interval off.
pub const UNIFORM_SLACK: f64 = 0.01;

/// The time base a channel file declares.
#[derive(Debug, Clone, PartialEq)]
pub enum DeclaredTime {
    /// `Time of first sample` and `Sampling interval`.
    Implicit {
        /// Time of sample 0, s.
        first: f64,
        /// Sampling interval, s (> 0).
        interval: f64,
    },
    /// `Reference channel name`: the code of the time channel.
    Explicit {
        /// The reference channel's code.
        reference: String,
    },
    /// Neither (a time channel, or a file that cannot be used as a signal).
    None,
}

/// A parsed channel file (before an explicit time base is looked up).
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelFile {
    /// Display name: the path, or `archive.zip!member`.
    pub name: String,
    /// The encoding the file was decoded from.
    pub encoding: TextEncoding,
    /// Every header line, in order.
    pub header: Header,
    /// `Channel code`, as written (trimmed).
    pub code: String,
    /// `Unit`, converted from [`ChannelFile::unit_text`].
    pub unit: Unit,
    /// `Unit` as written.
    pub unit_text: String,
    /// `Channel frequency class`, when given as a number.
    pub cfc: Option<f64>,
    /// The declared time base.
    pub time: DeclaredTime,
    /// The samples, in [`ChannelFile::unit`]; `None` is NOVALUE.
    pub samples: Vec<Option<f64>>,
    /// Line of sample 0 (sample i is on line `first_line + i`).
    pub first_line: u64,
    /// Line where the header ended (for messages about the whole header).
    pub header_end: u64,
}

/// How NOVALUE samples are filled where values are required.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Fill {
    /// Refuse: a NOVALUE sample is an error naming the channel, the sample
    /// and its line. The default: a gap in a crash pulse is not ours to
    /// invent.
    #[default]
    Refuse,
    /// A straight line in time between the valid samples on either side;
    /// a run of NOVALUE at the start or end takes the nearest valid sample
    /// (there is nothing to interpolate towards).
    Linear,
    /// The previous valid sample; a run at the start takes the first valid
    /// sample.
    Hold,
}

fn header_number(h: &Header, key: &'static str, name: &str) -> Result<Option<f64>, IsoError> {
    let Some(e) = h.get(key) else { return Ok(None) };
    if super::header::is_novalue(&e.value) {
        return Ok(None);
    }
    parse_f64(&e.value).map(Some).map_err(|_| {
        IsoError::parse(
            name,
            e.line,
            IsoParseError::bad_value(key, "a finite number", &e.value),
        )
    })
}

fn required<'h>(
    h: &'h Header,
    key: &'static str,
    name: &str,
    end: u64,
) -> Result<&'h super::header::Entry, IsoError> {
    match h.get(key) {
        Some(e) if !super::header::is_novalue(&e.value) => Ok(e),
        _ => Err(IsoError::parse(
            name,
            end,
            IsoParseError::MissingKey {
                key,
                context: "in the channel header",
            },
        )),
    }
}

/// What a channel file's header says, read before its samples (so that a
/// reader can stream the samples: `channels` does).
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelHead {
    /// Every header line, in order.
    pub header: Header,
    /// `Channel code`, as written (trimmed).
    pub code: String,
    /// `Unit`, converted from [`ChannelHead::unit_text`].
    pub unit: Unit,
    /// `Unit` as written.
    pub unit_text: String,
    /// Line of the `Unit` label.
    pub unit_line: u64,
    /// `Channel frequency class`, when given as a number.
    pub cfc: Option<f64>,
    /// The declared time base.
    pub time: DeclaredTime,
    /// `Number of samples`.
    pub expected: u64,
    /// Line of `Number of samples`.
    pub count_line: u64,
    /// Line where the header ended.
    pub header_end: u64,
}

/// Checks a channel file's header (its `Label :value` lines, read up to
/// line `header_end`): the required labels, the unit and its agreement with
/// the code's dimension, the sample count and the time base.
pub fn parse_channel_head(
    header: Header,
    header_end: u64,
    name: &str,
) -> Result<ChannelHead, IsoError> {
    let code_e = required(&header, "Channel code", name, header_end)?;
    let code = code_e.value.clone();
    let unit_e = required(&header, "Unit", name, header_end)?;
    let unit_text = unit_e.value.clone();
    let unit_line = unit_e.line;
    let unit = Unit::parse(&unit_text).ok_or_else(|| {
        IsoError::parse(
            name,
            unit_line,
            IsoParseError::UnknownUnit {
                found: quote(&unit_text),
            },
        )
    })?;
    // A code that parses and has a known dimension must agree with the unit.
    if let Ok(c) = ChannelCode::parse(&code) {
        if let Some(want) = Quantity::of_dimension(c.dimension()) {
            if want != unit.quantity {
                return Err(IsoError::parse(
                    name,
                    unit_line,
                    IsoParseError::UnitQuantity {
                        unit: unit_text,
                        dimension: c.dimension().to_string(),
                        found: unit.quantity.describe(),
                        want: want.describe(),
                    },
                ));
            }
        }
    }
    let n_e = required(&header, "Number of samples", name, header_end)?;
    let count_line = n_e.line;
    let expected: u64 = match n_e.value.parse::<u64>() {
        Ok(n) if (1..=MAX_SAMPLES).contains(&n) => n,
        _ => {
            return Err(IsoError::parse(
                name,
                count_line,
                IsoParseError::bad_value(
                    "Number of samples",
                    "a whole number from 1 to 67108864",
                    &n_e.value,
                ),
            ))
        }
    };
    let cfc = header_number(&header, "Channel frequency class", name)?;
    let time = declared_time(&header, name, header_end)?;
    Ok(ChannelHead {
        header,
        code,
        unit,
        unit_text,
        unit_line,
        cfc,
        time,
        expected,
        count_line,
        header_end,
    })
}

/// The sample lines of a channel file, one at a time: a number or
/// `NOVALUE` (`NaN` read as missing) per line, exactly `Number of samples`
/// of them, blank lines only at the end.
#[derive(Debug, Clone)]
pub struct SampleLines {
    name: String,
    expected: u64,
    count_line: u64,
    count: u64,
    first_line: Option<u64>,
    blank: Option<u64>,
    last_line: u64,
}

impl SampleLines {
    /// The samples after `head` of the file called `name`.
    pub fn new(head: &ChannelHead, name: &str) -> SampleLines {
        SampleLines {
            name: name.to_string(),
            expected: head.expected,
            count_line: head.count_line,
            count: 0,
            first_line: None,
            blank: None,
            last_line: head.header_end,
        }
    }

    /// Line `line` (text `text`) after the header: `Some(sample)` for a
    /// sample (`None` inside it for NOVALUE), `None` for a blank line.
    pub fn line(&mut self, line: u64, text: &str) -> Result<Option<Option<f64>>, IsoError> {
        self.last_line = line;
        self.first_line.get_or_insert(line);
        let t = text.trim();
        if t.is_empty() {
            self.blank.get_or_insert(line);
            return Ok(None);
        }
        let index = self.count as usize;
        if let Some(b) = self.blank {
            return Err(IsoError::parse(
                &self.name,
                b,
                IsoParseError::BlankSample { index },
            ));
        }
        if self.count == self.expected {
            return Err(IsoError::parse(
                &self.name,
                line,
                IsoParseError::TooManySamples {
                    expected: self.expected,
                    count_line: self.count_line,
                },
            ));
        }
        let v = if t.eq_ignore_ascii_case("NOVALUE") || t.eq_ignore_ascii_case("NaN") {
            None
        } else {
            Some(parse_f64(t).map_err(|_| {
                IsoError::parse(
                    &self.name,
                    line,
                    IsoParseError::BadSample {
                        index,
                        found: quote(t),
                    },
                )
            })?)
        };
        self.count += 1;
        Ok(Some(v))
    }

    /// At the end of the file: fewer samples than announced is an error.
    pub fn finish(&self) -> Result<(), IsoError> {
        if self.count < self.expected {
            return Err(IsoError::parse(
                &self.name,
                self.last_line,
                IsoParseError::TooFewSamples {
                    expected: self.expected,
                    found: self.count,
                    count_line: self.count_line,
                },
            ));
        }
        Ok(())
    }

    /// Samples read so far.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Whether every announced sample has been read.
    pub fn complete(&self) -> bool {
        self.count == self.expected
    }

    /// Line of sample 0 (sample i is on line `first_line + i`): the first
    /// line after the header.
    pub fn first_line(&self) -> u64 {
        self.first_line.unwrap_or(self.last_line + 1)
    }
}

/// Parses the bytes of a channel file called `name` in messages.
pub fn parse_channel_file(bytes: &[u8], name: &str) -> Result<ChannelFile, IsoError> {
    let (text, encoding) = decode(bytes, name)?;
    let mut header = Header::new();
    let mut it = lines(&text).peekable();
    let mut header_end = 1;
    // Header: `Label :value` lines, blank lines skipped.
    while let Some(&(line, l)) = it.peek() {
        if l.trim().is_empty() {
            it.next();
            continue;
        }
        match split_line(l) {
            Some((k, v)) => {
                header.push_read(k, v, line);
                header_end = line;
                it.next();
            }
            None => break,
        }
    }
    let head = parse_channel_head(header, header_end, name)?;
    let mut lines_of = SampleLines::new(&head, name);
    let mut samples: Vec<Option<f64>> = Vec::with_capacity((head.expected as usize).min(PREALLOC));
    for (line, l) in it {
        if let Some(v) = lines_of.line(line, l)? {
            samples.push(v);
        }
    }
    lines_of.finish()?;
    Ok(ChannelFile {
        name: name.to_string(),
        encoding,
        header: head.header,
        code: head.code,
        unit: head.unit,
        unit_text: head.unit_text,
        cfc: head.cfc,
        time: head.time,
        samples,
        first_line: lines_of.first_line(),
        header_end,
    })
}

fn declared_time(h: &Header, name: &str, end: u64) -> Result<DeclaredTime, IsoError> {
    let first = header_number(h, "Time of first sample", name)?;
    let interval = header_number(h, "Sampling interval", name)?;
    let reference = h.value("Reference channel name").map(str::to_string);
    let kind = h
        .get("Reference channel")
        .filter(|e| !super::header::is_novalue(&e.value));
    let implicit = |first: Option<f64>, interval: Option<f64>| -> Result<DeclaredTime, IsoError> {
        let first = first.ok_or_else(|| {
            IsoError::parse(
                name,
                end,
                IsoParseError::MissingKey {
                    key: "Time of first sample",
                    context: "for an implicit time base",
                },
            )
        })?;
        let interval = interval.ok_or_else(|| {
            IsoError::parse(
                name,
                end,
                IsoParseError::MissingKey {
                    key: "Sampling interval",
                    context: "for an implicit time base",
                },
            )
        })?;
        if interval <= 0.0 {
            let e = h.get("Sampling interval").map_or(end, |e| e.line);
            return Err(IsoError::parse(
                name,
                e,
                IsoParseError::bad_value(
                    "Sampling interval",
                    "a positive number of seconds",
                    &fmt_f64(interval),
                ),
            ));
        }
        Ok(DeclaredTime::Implicit { first, interval })
    };
    match kind {
        Some(e) if e.value.eq_ignore_ascii_case("implicit") => implicit(first, interval),
        Some(e) if e.value.eq_ignore_ascii_case("explicit") => match reference {
            Some(reference) => Ok(DeclaredTime::Explicit { reference }),
            None => Err(IsoError::parse(
                name,
                end,
                IsoParseError::MissingKey {
                    key: "Reference channel name",
                    context: "for an explicit time base",
                },
            )),
        },
        Some(e) => Err(IsoError::parse(
            name,
            e.line,
            IsoParseError::bad_value("Reference channel", "implicit or explicit", &e.value),
        )),
        None if interval.is_some() => implicit(first, interval),
        None => match reference {
            Some(reference) => Ok(DeclaredTime::Explicit { reference }),
            None if first.is_some() => implicit(first, interval),
            None => Ok(DeclaredTime::None),
        },
    }
}

/// The resolved time base of a channel.
#[derive(Debug, Clone, PartialEq)]
pub enum TimeBase {
    /// Sample i at `first + i * interval`.
    Implicit {
        /// Time of sample 0, s.
        first: f64,
        /// Sampling interval, s.
        interval: f64,
    },
    /// The times of a reference time channel, in s, strictly increasing.
    Explicit {
        /// The reference channel's code.
        reference: String,
        /// One time per sample.
        times: Vec<f64>,
        /// The reference channel's file (display name), for messages.
        file: String,
        /// Line of its sample 0.
        first_line: u64,
    },
}

/// A channel ready for use: its file and its time base.
#[derive(Debug, Clone, PartialEq)]
pub struct IsoChannel {
    /// The parsed file.
    pub file: ChannelFile,
    /// The time of every sample.
    pub time: TimeBase,
}

impl ChannelFile {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether there are no samples (never, for a parsed file).
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// The channel with its implicit time base; an explicit one needs the
    /// reference channel ([`ChannelFile::with_reference`]).
    pub fn into_implicit(self) -> Result<IsoChannel, IsoError> {
        match self.time.clone() {
            DeclaredTime::Implicit { first, interval } => Ok(IsoChannel {
                file: self,
                time: TimeBase::Implicit { first, interval },
            }),
            DeclaredTime::Explicit { reference } => Err(IsoError::test(
                &self.name,
                super::error::TestError::ExplicitAlone { reference },
            )),
            DeclaredTime::None => Err(IsoError::parse(
                &self.name,
                self.header_end,
                IsoParseError::NoTimeBase,
            )),
        }
    }

    /// The channel with the times of `reference` (a time channel of as many
    /// samples, none missing, strictly increasing).
    pub fn with_reference(self, reference: &ChannelFile) -> Result<IsoChannel, IsoError> {
        let code = reference.code.clone();
        let bad = |what: String| {
            IsoError::parse(
                &reference.name,
                reference.header_end,
                IsoParseError::Reference {
                    reference: code.clone(),
                    what,
                },
            )
        };
        if reference.unit.quantity != Quantity::Time {
            return Err(bad(format!(
                "its unit {} is not a time",
                reference.unit_text
            )));
        }
        if reference.len() != self.len() {
            return Err(bad(format!(
                "it has {} samples, the channel {} in {} has {}",
                reference.len(),
                self.code,
                self.name,
                self.len()
            )));
        }
        let mut times = Vec::with_capacity(reference.len());
        for (i, t) in reference.samples.iter().enumerate() {
            let line = reference.first_line + i as u64;
            let Some(t) = t else {
                return Err(IsoError::parse(
                    &reference.name,
                    line,
                    IsoParseError::Reference {
                        reference: code.clone(),
                        what: format!("sample {i} is NOVALUE"),
                    },
                ));
            };
            let t = reference.unit.to_toolchain(*t);
            if let Some(&prev) = times.last() {
                if t <= prev {
                    return Err(IsoError::parse(
                        &reference.name,
                        line,
                        IsoParseError::Reference {
                            reference: code.clone(),
                            what: format!(
                                "sample {i}: time {} s does not increase (previous {} s)",
                                fmt_f64(t),
                                fmt_f64(prev)
                            ),
                        },
                    ));
                }
            }
            times.push(t);
        }
        Ok(IsoChannel {
            file: self,
            time: TimeBase::Explicit {
                reference: code,
                times,
                file: reference.name.clone(),
                first_line: reference.first_line,
            },
        })
    }
}

impl IsoChannel {
    /// Display name of the file.
    pub fn name(&self) -> &str {
        &self.file.name
    }

    /// The channel code as written.
    pub fn code(&self) -> &str {
        &self.file.code
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.file.len()
    }

    /// Whether there are no samples (never, for a parsed file).
    pub fn is_empty(&self) -> bool {
        self.file.is_empty()
    }

    /// What the channel measures.
    pub fn quantity(&self) -> Quantity {
        self.file.unit.quantity
    }

    /// Time of sample `i`, s (`i` must be < `len()` for an explicit base).
    pub fn time(&self, i: usize) -> f64 {
        match &self.time {
            TimeBase::Implicit { first, interval } => first + i as f64 * interval,
            TimeBase::Explicit { times, .. } => times.get(i).copied().unwrap_or(f64::NAN),
        }
    }

    /// The time base as first time and interval: the implicit one as it
    /// is, an explicit one checked to be equally spaced within
    /// [`UNIFORM_SLACK`] intervals (the toolchain's channels are uniformly
    /// sampled), with dt = (t_last - t_0) / (n - 1).
    pub fn uniform(&self) -> Result<(f64, f64), IsoError> {
        let (times, file, first_line) = match &self.time {
            TimeBase::Implicit { first, interval } => return Ok((*first, *interval)),
            TimeBase::Explicit {
                times,
                file,
                first_line,
                ..
            } => (times, file, *first_line),
        };
        let (Some(&t0), Some(&tn)) = (times.first(), times.last()) else {
            return Err(IsoError::parse(
                self.name(),
                self.file.header_end,
                IsoParseError::NoTimeBase,
            ));
        };
        if times.len() < 2 {
            return Err(IsoError::parse(
                file,
                first_line,
                IsoParseError::Reference {
                    reference: self.code().to_string(),
                    what: "one sample gives no sampling interval".into(),
                },
            ));
        }
        let dt = (tn - t0) / (times.len() - 1) as f64;
        for (i, &t) in times.iter().enumerate() {
            let off = (t - (t0 + i as f64 * dt)) / dt;
            if off.abs() > UNIFORM_SLACK {
                return Err(IsoError::parse(
                    file,
                    first_line + i as u64,
                    IsoParseError::NotUniform {
                        index: i,
                        time: fmt_f64(t),
                        off: format!("{off:.3}"),
                        first: fmt_f64(t0),
                        interval: fmt_f64(dt),
                    },
                ));
            }
        }
        Ok((t0, dt))
    }

    /// Where sample `k` lies between samples `a` and `b` in time (0 at a,
    /// 1 at b): by index for an implicit base, where that is exact, else by
    /// the explicit times.
    fn fraction(&self, a: usize, b: usize, k: usize) -> f64 {
        match &self.time {
            TimeBase::Implicit { .. } => (k - a) as f64 / (b - a) as f64,
            TimeBase::Explicit { .. } => {
                let (ta, tb, tk) = (self.time(a), self.time(b), self.time(k));
                (tk - ta) / (tb - ta)
            }
        }
    }

    /// The samples in the file's unit, NOVALUE filled by `fill`.
    pub fn values_raw(&self, fill: Fill) -> Result<Vec<f64>, IsoError> {
        let s = &self.file.samples;
        let Some(first_valid) = s.iter().position(Option::is_some) else {
            return Err(IsoError::parse(
                self.name(),
                self.file.first_line,
                IsoParseError::AllMissing {
                    code: self.code().to_string(),
                },
            ));
        };
        let mut out = Vec::with_capacity(s.len());
        let mut i = 0;
        while i < s.len() {
            if let Some(v) = s[i] {
                out.push(v);
                i += 1;
                continue;
            }
            // A run of NOVALUE from i to j (exclusive).
            let j = s[i..]
                .iter()
                .position(Option::is_some)
                .map_or(s.len(), |k| i + k);
            match fill {
                Fill::Refuse => {
                    return Err(IsoError::parse(
                        self.name(),
                        self.file.first_line + i as u64,
                        IsoParseError::Missing {
                            code: self.code().to_string(),
                            index: i,
                            time: fmt_f64(self.time(i)),
                        },
                    ))
                }
                Fill::Hold => {
                    let v = if i == 0 { s[first_valid] } else { s[i - 1] };
                    let v = v.unwrap_or(0.0);
                    out.extend(std::iter::repeat_n(v, j - i));
                }
                Fill::Linear => {
                    let before = i.checked_sub(1).and_then(|k| s[k].map(|v| (k, v)));
                    let after = s.get(j).copied().flatten().map(|v| (j, v));
                    for k in i..j {
                        let v = match (before, after) {
                            (Some((a, va)), Some((b, vb))) => {
                                va + (vb - va) * self.fraction(a, b, k)
                            }
                            (Some((_, va)), None) => va,
                            (None, Some((_, vb))) => vb,
                            (None, None) => 0.0,
                        };
                        out.push(v);
                    }
                }
            }
            i = j;
        }
        Ok(out)
    }

    /// The samples in the toolchain's unit (in/s^2, rad/s^2, rad/s, s),
    /// NOVALUE filled by `fill`.
    pub fn values(&self, fill: Fill) -> Result<Vec<f64>, IsoError> {
        let unit = self.file.unit;
        let mut v = self.values_raw(fill)?;
        for x in &mut v {
            *x = unit.to_toolchain(*x);
        }
        Ok(v)
    }
}
