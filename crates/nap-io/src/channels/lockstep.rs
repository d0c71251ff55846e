//! Several channels streamed together on their common [`TimeBase`]: the
//! way expfile and nap9 read their inputs, in blocks of output samples, in
//! the toolchain's units, so that memory stays flat in the record's length
//! (a few blocks of [`super::CHUNK`] samples per channel).
//!
//! What is done to each channel on the way, in J211's order:
//!
//! 1. its unit converted ([`super::source_unit`]) and scaled;
//! 2. the zero-offset correction, `--zero T0,T1`: its mean over the
//!    pre-event window subtracted (`nap_core::filter::window_mean`). The
//!    samples up to T1 are read ahead and held to find the mean, then
//!    streamed on; memory is the window's samples, not the record's;
//! 3. the CFC filter, `--cfc N` (`nap_core::filter::CfcFilter`). A
//!    forward-backward filter needs the whole record (the backward pass
//!    starts at its end), so with a filter each channel is read whole
//!    into memory: 8 bytes a sample for the values, and the filter's
//!    working copy of the record and its end padding (another 8 bytes a
//!    sample), that is about 16 bytes a sample per channel while it is
//!    filtered, and 8 bytes a sample per channel after;
//! 4. the decimation of the time base (`every`).
//!
//! Time columns are checked sample by sample ([`ColumnCheck`]) in a first
//! pass over them when the stream is set up, so that a non-uniform or
//! disagreeing column is refused before anything is written.

use super::stream::{ChannelReader, StreamTiming, CHUNK};
use super::timebase::{ColumnCheck, TimeBase};
use super::{convert_into, source_unit, ChannelError, Quantity, Unit};
use nap_core::filter::{
    check_uniform, window_mean, CfcFilter, EndTreatment, FilterError, Standard,
};

/// One channel of a [`Lockstep`]: its role, its reader, and the unit its
/// values are converted from.
#[derive(Debug)]
pub struct Member {
    /// The role, for messages (`--a0x`).
    pub label: String,
    /// The channel.
    pub reader: ChannelReader,
    /// The unit of its values.
    pub unit: Unit,
    /// The factor after conversion (expfile's `--angular-scale`).
    pub scale: f64,
}

impl Member {
    /// The member for role `label` that wants `want`, taking a channel that
    /// states no unit in `ascii_unit` (see [`super::Channel::values_in`]).
    pub fn new(
        label: &str,
        reader: ChannelReader,
        want: Quantity,
        ascii_unit: Unit,
        ignore_units: bool,
        scale: f64,
    ) -> Result<Member, ChannelError> {
        let unit = source_unit(
            reader.source(),
            reader.name(),
            label,
            want,
            ascii_unit,
            ignore_units,
        )
        .map_err(|e| match e {
            // Already names the role.
            e @ ChannelError::WrongQuantity { .. } => e,
            e => ChannelError::Labelled {
                label: label.to_string(),
                error: Box::new(e),
            },
        })?;
        Ok(Member {
            label: label.to_string(),
            reader,
            unit,
            scale,
        })
    }
}

/// A CFC filter as asked for: the class, the standard whose design
/// frequency it uses, its end treatment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CfcSpec {
    /// The channel frequency class (Hz).
    pub cfc: f64,
    /// J211 or ISO 6487.
    pub standard: Standard,
    /// How the ends are started.
    pub ends: EndTreatment,
}

/// What is done to each channel before it is used (module docs).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Processing {
    /// Subtract each channel's mean over `[T0, T1]` (s).
    pub zero: Option<(f64, f64)>,
    /// Filter each channel.
    pub cfc: Option<CfcSpec>,
}

/// One block of output samples: their times, and each member's values (in
/// the toolchain's unit, processed), in member order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Block {
    /// The time of each sample.
    pub times: Vec<f64>,
    /// Each member's values, as many as `times`.
    pub values: Vec<Vec<f64>>,
}

#[derive(Debug)]
struct State {
    m: Member,
    /// Converted, processed values not yet used, from `pos`.
    buf: Vec<f64>,
    /// Their times (for a time column).
    tbuf: Vec<f64>,
    pos: usize,
    /// Samples read from the reader so far.
    read: usize,
    /// The zero offset to subtract from values read from now on.
    offset: f64,
    raw: Vec<f64>,
    raw_t: Vec<f64>,
}

impl State {
    fn available(&self) -> usize {
        self.buf.len() - self.pos
    }

    /// Reads until `need` values are available or the channel's `len`
    /// samples are in; an error names the channel's role.
    fn fill(&mut self, need: usize, len: usize) -> Result<(), ChannelError> {
        self.fill_unlabelled(need, len)
            .map_err(|error| ChannelError::Labelled {
                label: self.m.label.clone(),
                error: Box::new(error),
            })
    }

    fn fill_unlabelled(&mut self, need: usize, len: usize) -> Result<(), ChannelError> {
        if self.pos > 0 && self.pos >= self.buf.len() / 2 {
            self.buf.drain(..self.pos);
            if !self.tbuf.is_empty() {
                self.tbuf.drain(..self.pos.min(self.tbuf.len()));
            }
            self.pos = 0;
        }
        while self.available() < need && self.read < len {
            self.raw.clear();
            self.raw_t.clear();
            let want = (need - self.available()).max(CHUNK).min(len - self.read);
            let n = self.m.reader.read(&mut self.raw, &mut self.raw_t, want)?;
            if n == 0 {
                return Err(ChannelError::Changed {
                    name: self.m.reader.name().to_string(),
                    before: self.m.reader.len(),
                    now: self.read,
                });
            }
            // Past the samples used: dropped.
            let keep = n.min(len - self.read);
            let start = self.buf.len();
            convert_into(
                &self.raw[..keep],
                self.m.unit,
                self.m.scale,
                self.m.reader.name(),
                self.read,
                &mut self.buf,
            )?;
            if self.offset != 0.0 {
                for v in &mut self.buf[start..] {
                    *v -= self.offset;
                }
            }
            self.tbuf
                .extend_from_slice(&self.raw_t[..keep.min(self.raw_t.len())]);
            self.read += keep;
        }
        Ok(())
    }
}

/// Channels streamed together (module docs).
#[derive(Debug)]
pub struct Lockstep {
    states: Vec<State>,
    tb: TimeBase,
    /// The member whose time column gives the times, if any.
    column: Option<usize>,
    /// Next channel sample index to use.
    index: usize,
}

fn filter_error(m: &Member, error: FilterError) -> ChannelError {
    ChannelError::Filter {
        label: m.label.clone(),
        name: m.reader.name().to_string(),
        error,
    }
}

impl Lockstep {
    /// Sets up the stream of `members` on `tb` (from [`super::time_base_of`]
    /// of their summaries), checking time columns and, as `processing`
    /// asks, reading ahead the zero-offset window or each channel whole
    /// for the filter.
    pub fn new(
        members: Vec<Member>,
        tb: TimeBase,
        processing: Processing,
    ) -> Result<Lockstep, ChannelError> {
        let column = members
            .iter()
            .position(|m| matches!(m.reader.timing(), StreamTiming::Column { .. }));
        let mut states: Vec<State> = members
            .into_iter()
            .map(|m| State {
                m,
                buf: Vec::new(),
                tbuf: Vec::new(),
                pos: 0,
                read: 0,
                offset: 0.0,
                raw: Vec::new(),
                raw_t: Vec::new(),
            })
            .collect();
        if column.is_some() {
            check_columns(&mut states, &tb)?;
        }
        let mut ls = Lockstep {
            states,
            tb,
            column,
            index: 0,
        };
        match processing {
            Processing { cfc: Some(f), zero } => ls.whole(f, zero)?,
            Processing {
                cfc: None,
                zero: Some((t0, t1)),
            } => ls.zero_ahead(t0, t1)?,
            _ => {}
        }
        Ok(ls)
    }

    /// The time base.
    pub fn time_base(&self) -> &TimeBase {
        &self.tb
    }

    /// The time of channel sample `i`, `buffered` being the samples of the
    /// reference column available from `self.index`.
    fn time_at(&self, i: usize) -> f64 {
        match self.column {
            Some(c) => {
                let s = &self.states[c];
                s.tbuf
                    .get(s.pos + (i - self.index))
                    .copied()
                    .unwrap_or_else(|| self.tb.index_time(i))
            }
            None => self.tb.index_time(i),
        }
    }

    /// The times of the samples buffered from `self.index`, `n` of them.
    fn times(&self, n: usize) -> Vec<f64> {
        (self.index..self.index + n)
            .map(|i| self.time_at(i))
            .collect()
    }

    /// Reads every channel whole, zeroes and filters it.
    fn whole(&mut self, f: CfcSpec, zero: Option<(f64, f64)>) -> Result<(), ChannelError> {
        let len = self.tb.len;
        for s in &mut self.states {
            s.fill(len, len)?;
        }
        let times = self.times(len);
        if let Some(c) = self.column {
            let m = &self.states[c].m;
            check_uniform(&times).map_err(|e| filter_error(m, e.into()))?;
        }
        let filter = CfcFilter::new(f.cfc, self.tb.dt, f.standard)
            .map_err(|e| filter_error(&self.states[0].m, e))?
            .with_ends(f.ends);
        for s in &mut self.states {
            if let Some((t0, t1)) = zero {
                let mean =
                    window_mean(&times, &s.buf, t0, t1).map_err(|e| filter_error(&s.m, e))?;
                for v in &mut s.buf {
                    *v -= mean;
                }
            }
            s.buf = filter.apply(&s.buf).map_err(|e| filter_error(&s.m, e))?;
        }
        Ok(())
    }

    /// Reads ahead to the end of the zero-offset window and subtracts each
    /// channel's mean over it, from then on as values are read.
    fn zero_ahead(&mut self, t0: f64, t1: f64) -> Result<(), ChannelError> {
        let len = self.tb.len;
        // The window's samples and one more: read in chunks until a time
        // beyond T1 is in (or the record ends).
        let mut need = CHUNK.min(len);
        loop {
            for s in &mut self.states {
                s.fill(need, len)?;
            }
            let have = self.states.iter().map(State::available).min().unwrap_or(0);
            if have >= len || (have > 0 && self.time_at(self.index + have - 1) > t1) {
                break;
            }
            need = (need * 2).min(len);
        }
        let have = self.states.iter().map(State::available).min().unwrap_or(0);
        let times = self.times(have);
        for s in &mut self.states {
            let mean = window_mean(&times, &s.buf[s.pos..s.pos + have], t0, t1)
                .map_err(|e| filter_error(&s.m, e))?;
            for v in &mut s.buf[s.pos..] {
                *v -= mean;
            }
            s.offset = mean;
        }
        Ok(())
    }

    /// The next block of at most `max` output samples into `out`;
    /// `Ok(false)` when the record is done.
    pub fn next_block(&mut self, out: &mut Block, max: usize) -> Result<bool, ChannelError> {
        out.times.clear();
        out.values.resize_with(self.states.len(), Vec::new);
        for v in &mut out.values {
            v.clear();
        }
        let len = self.tb.len;
        if self.index >= len {
            return Ok(false);
        }
        let every = self.tb.every;
        let need = (max.max(1) * every).min(len - self.index);
        for s in &mut self.states {
            s.fill(need, len)?;
        }
        for k in 0..need {
            let i = self.index + k;
            if i.is_multiple_of(every) {
                out.times.push(self.time_at(i));
                for (s, v) in self.states.iter().zip(out.values.iter_mut()) {
                    v.push(s.buf[s.pos + k]);
                }
            }
        }
        for s in &mut self.states {
            s.pos += need;
        }
        self.index += need;
        Ok(true)
    }
}

/// The first pass over the time columns: each checked against the others
/// and the equally spaced times, then rewound.
fn check_columns(states: &mut [State], tb: &TimeBase) -> Result<(), ChannelError> {
    let cols: Vec<usize> = (0..states.len())
        .filter(|&i| matches!(states[i].m.reader.timing(), StreamTiming::Column { .. }))
        .collect();
    let mut check = ColumnCheck::new(tb);
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); cols.len()];
    let mut scratch = Vec::new();
    let mut done = 0;
    while done < tb.len {
        let want = CHUNK.min(tb.len - done);
        for (slot, &c) in cols.iter().enumerate() {
            let t = &mut times[slot];
            while t.len() < want {
                scratch.clear();
                if states[c].m.reader.read(&mut scratch, t, want - t.len())? == 0 {
                    break;
                }
            }
        }
        let n = times.iter().map(Vec::len).min().unwrap_or(0).min(want);
        if n == 0 {
            break;
        }
        let view: Vec<(&str, &str, &[f64])> = cols
            .iter()
            .zip(&times)
            .map(|(&c, t)| {
                let m = &states[c].m;
                (m.label.as_str(), m.reader.name(), &t[..n])
            })
            .collect();
        check.chunk(&view, done)?;
        for t in &mut times {
            t.drain(..n);
        }
        done += n;
    }
    for &c in &cols {
        states[c].m.reader.rewind();
    }
    Ok(())
}
