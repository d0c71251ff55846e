//! The streaming form of a channel: [`ChannelReader`], its length and
//! time base known when it is opened, its values read in chunks from a
//! format's parser ([`Parse`]). Which parser reads a file, and how a spec
//! or a [`ChannelRef`](super::ChannelRef) is opened, is
//! [`super::open`]'s.
//!
//! **Two passes over a file.** A file on disk (and bytes in memory) is
//! read twice: once when the channel is opened, to check every sample and
//! count them (so that every error in the file, a word on line 900 000 or
//! a NaN in the last UDS record, is reported before the tool writes
//! anything, and so that a format that does not state its length, ASCII,
//! a 7-column or CSV column, has one: [`surveyed`]), and once as the
//! caller reads the values. Nothing is kept between the passes but the
//! count and a time column's first and last times, so memory is flat in
//! the record's length. A channel already in memory (a stream read once)
//! is served from there ([`ChannelReader::from_channel`]).

use super::timebase::Summary;
use super::{Channel, ChannelError, Source, Timing};
use crate::delimited::DelimitedOptions;
use crate::isomme::Fill;
use nap_core::decimal::UniformTimes;
use std::sync::Arc;

/// Values a reader is asked for at a time by the tools (and read ahead of
/// each other by [`super::Lockstep`]): large enough that the per-chunk cost
/// vanishes, small enough that nine channels' chunks are a few hundred KB.
pub const CHUNK: usize = 4096;

/// A format's reader of one channel, value by value: what the two passes
/// of the module docs run.
pub(crate) trait Parse: Send {
    /// Appends the next values to `values` (about `want` of them; at least
    /// one, unless the channel has ended) and, for a channel timed by a
    /// time column, as many times to `times`. Returns how many.
    fn read(
        &mut self,
        values: &mut Vec<f64>,
        times: &mut Vec<f64>,
        want: usize,
    ) -> Result<usize, ChannelError>;
}

/// How the channels are read: the options of the formats that need them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReadOptions {
    /// How NOVALUE samples of ISO-MME channels are filled (default: they
    /// are refused).
    pub fill: Fill,
    /// How CSV columns are read (delimiter, time column and its unit,
    /// preamble). Its `unit` is not used: a CSV column is a channel without
    /// a unit, converted by the caller's unit as an ASCII channel is.
    pub delimited: DelimitedOptions,
    /// The number of samples the caller will use (its `--samples`), so that
    /// a time column's step is measured over them.
    pub samples: Option<usize>,
}

/// A channel's time base as known before its values are read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StreamTiming {
    /// The file says nothing (ASCII, a CSV column without a time column).
    Unstated,
    /// Uniformly, as the file states (UDS, ISO-MME implicit).
    Uniform(UniformTimes),
    /// Each sample at its time column's time: the first, and the time of
    /// the last sample used (of the first `samples` of
    /// [`ReadOptions::samples`], or of all).
    Column {
        /// Time of sample 0.
        first: f64,
        /// Time of the last sample used.
        end: f64,
    },
}

pub(crate) type Opener = Arc<dyn Fn() -> Result<Box<dyn Parse>, ChannelError> + Send + Sync>;

/// A channel opened for streaming: its name, format and unit, length and
/// time base known; its values read in chunks with
/// [`ChannelReader::read`].
pub struct ChannelReader {
    name: String,
    source: Source,
    timing: StreamTiming,
    len: usize,
    opener: Opener,
    parser: Option<Box<dyn Parse>>,
    delivered: usize,
}

impl std::fmt::Debug for ChannelReader {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ChannelReader")
            .field("name", &self.name)
            .field("source", &self.source)
            .field("timing", &self.timing)
            .field("len", &self.len)
            .finish()
    }
}

/// Values already in memory, served in chunks.
struct MemoryParse {
    values: Arc<Vec<f64>>,
    times: Option<Arc<Vec<f64>>>,
    at: usize,
}

impl Parse for MemoryParse {
    fn read(
        &mut self,
        values: &mut Vec<f64>,
        times: &mut Vec<f64>,
        want: usize,
    ) -> Result<usize, ChannelError> {
        let start = self.at;
        let end = start.saturating_add(want).min(self.values.len());
        values.extend_from_slice(&self.values[start..end]);
        if let Some(t) = &self.times {
            times.extend_from_slice(&t[start..end]);
        }
        self.at = end;
        Ok(end - start)
    }
}

impl ChannelReader {
    /// The channel's display name (`a0x.txt`, `log.csv:a0x`,
    /// `T/Channel/T.001`).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Its format and what the file says of its unit.
    pub fn source(&self) -> &Source {
        &self.source
    }

    /// Its time base.
    pub fn timing(&self) -> StreamTiming {
        self.timing
    }

    /// Its number of samples.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether it has no samples (no reader yields one).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// What lining up needs to know of it ([`super::time_base_of`]).
    pub fn summary(&self) -> Summary<'_> {
        Summary {
            name: &self.name,
            source: &self.source,
            len: self.len,
            timing: self.timing,
        }
    }

    /// Appends the next values (about `want`; none at the end) to
    /// `values`, in the file's unit, and for a channel timed by a time
    /// column their times to `times`. Returns how many.
    pub fn read(
        &mut self,
        values: &mut Vec<f64>,
        times: &mut Vec<f64>,
        want: usize,
    ) -> Result<usize, ChannelError> {
        if self.parser.is_none() {
            self.parser = Some((self.opener)()?);
        }
        let Some(p) = self.parser.as_mut() else {
            return Ok(0);
        };
        let n = p.read(values, times, want.max(1))?;
        self.delivered += n;
        if self.delivered > self.len || (n == 0 && self.delivered < self.len) {
            return Err(ChannelError::Changed {
                name: self.name.clone(),
                before: self.len,
                now: self.delivered,
            });
        }
        Ok(n)
    }

    /// Starts again from the first sample.
    pub fn rewind(&mut self) {
        self.parser = None;
        self.delivered = 0;
    }

    /// The whole channel in memory.
    pub fn into_channel(mut self) -> Result<Channel, ChannelError> {
        self.rewind();
        let (mut values, mut times) = (Vec::new(), Vec::new());
        while self.read(&mut values, &mut times, CHUNK.max(self.len))? > 0 {}
        let timing = match self.timing {
            StreamTiming::Unstated => Timing::Unstated,
            StreamTiming::Uniform(t) => Timing::Uniform(t),
            StreamTiming::Column { .. } => Timing::Column(times),
        };
        Ok(Channel {
            name: self.name,
            values,
            timing,
            source: self.source,
        })
    }

    /// A channel in memory as a reader.
    pub fn from_channel(c: Channel) -> ChannelReader {
        let (timing, times) = match c.timing {
            Timing::Unstated => (StreamTiming::Unstated, None),
            Timing::Uniform(t) => (StreamTiming::Uniform(t), None),
            Timing::Column(t) => (
                StreamTiming::Column {
                    first: t.first().copied().unwrap_or(0.0),
                    end: t.last().copied().unwrap_or(0.0),
                },
                Some(Arc::new(t)),
            ),
        };
        let len = c.values.len();
        let values = Arc::new(c.values);
        let opener: Opener = Arc::new(move || {
            Ok(Box::new(MemoryParse {
                values: values.clone(),
                times: times.clone(),
                at: 0,
            }) as Box<dyn Parse>)
        });
        ChannelReader {
            name: c.name,
            source: c.source,
            timing,
            len,
            opener,
            parser: None,
            delivered: 0,
        }
    }

    /// Sets the end of a time column to the time of sample `samples - 1`
    /// (from a count given after the channel was opened): reads the times
    /// as far as that sample.
    pub(crate) fn column_end_at(&mut self, samples: usize) -> Result<(), ChannelError> {
        if !matches!(self.timing, StreamTiming::Column { .. }) || samples == 0 {
            return Ok(());
        }
        self.rewind();
        let (mut v, mut t) = (Vec::new(), Vec::new());
        let mut seen = 0;
        let mut end = None;
        while seen < samples {
            v.clear();
            t.clear();
            let n = self.read(&mut v, &mut t, CHUNK)?;
            if n == 0 {
                break;
            }
            if seen + n >= samples {
                end = t.get(samples - 1 - seen).copied();
            }
            seen += n;
        }
        self.rewind();
        if let (Some(e), StreamTiming::Column { first, .. }) = (end, self.timing) {
            self.timing = StreamTiming::Column { first, end: e };
        }
        Ok(())
    }
}

/// The reader after the first pass (see the module docs): every sample
/// read and checked, counted, and for a time column its first and last
/// times noted.
pub(crate) fn surveyed(
    name: String,
    source: Source,
    timing: StreamTiming,
    stated: Option<usize>,
    opener: Opener,
) -> Result<ChannelReader, ChannelError> {
    let mut p = opener()?;
    let (mut v, mut t) = (Vec::with_capacity(CHUNK), Vec::with_capacity(CHUNK));
    let mut len = 0usize;
    let (mut first, mut last) = (None, None);
    loop {
        v.clear();
        t.clear();
        let n = p.read(&mut v, &mut t, CHUNK)?;
        if n == 0 {
            break;
        }
        len += n;
        if first.is_none() {
            first = t.first().copied();
        }
        if let Some(&l) = t.last() {
            last = Some(l);
        }
    }
    if let Some(s) = stated {
        if s != len {
            return Err(ChannelError::Changed {
                name,
                before: s,
                now: len,
            });
        }
    }
    let timing = match (timing, first, last) {
        (StreamTiming::Column { .. }, Some(first), Some(end)) => {
            StreamTiming::Column { first, end }
        }
        (other, _, _) => other,
    };
    Ok(ChannelReader {
        name,
        source,
        timing,
        len,
        opener,
        parser: None,
        delivered: 0,
    })
}
