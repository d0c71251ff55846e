//! Lining channels up on one time base: the policy expfile (EXPERFILE) and
//! nap9 share.
//!
//! * The interval is the one the channels state (UDS DEL), which an
//!   interval given by the caller must match to [`DT_TOLERANCE`]; else the
//!   one given; else, when a channel is timed by a time column and none
//!   states an interval, that column's mean step.
//! * Channels that state a time base must agree on the interval and the
//!   first time; channels that state none (ASCII) share it, from 0 if no
//!   channel states one.
//! * Every channel must have the same length, unless the caller truncates
//!   them all to a count (more than a channel has is an error). With no
//!   channel, that count is the length.
//! * A time column (a 7-column file's `t`, a CSV's time column, an ISO-MME
//!   explicit time base) gives the output times. Every time column must be
//!   the same to [`TIME_SLACK`] of an interval, step by the interval to
//!   [`DT_TOLERANCE`] on average and each sample within
//!   [`UNIFORM_SLACK`](crate::isomme::UNIFORM_SLACK) intervals of the
//!   equally spaced times, and start where a stated time base starts.
//!
//! [`time_base_of`] decides from what is known before the values are read
//! (a [`Summary`] of each channel: for a time column, its first time and
//! the time of its last sample used); the sample-by-sample checks of time
//! columns are [`check_columns`]'s, run on channels in memory by
//! [`time_base`] and on streams by [`super::Lockstep`].
//!
//! Output times are by the rule of `nap_core::decimal`: `(NFP + k) * DEL`
//! formed exactly in decimal and rounded once.

use super::{Channel, ChannelError, Source, StreamTiming, Timing};
use crate::isomme::UNIFORM_SLACK;
use nap_core::constants::{DT_TOLERANCE, TIME_SLACK};
use nap_core::decimal::UniformTimes;
use std::fmt;

/// Where the interval a time column is checked against comes from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum IntervalFrom {
    /// The caller gave it.
    Given,
    /// Channels state it, e.g. `the UDS channels' DEL`.
    Stated(String),
}

impl fmt::Display for IntervalFrom {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IntervalFrom::Given => f.write_str("the sample interval given"),
            IntervalFrom::Stated(s) => f.write_str(s),
        }
    }
}

/// The common time base of a set of channels.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeBase {
    /// Sample interval of the channels, in seconds.
    pub dt: f64,
    /// Samples used of each channel (after truncation).
    pub len: usize,
    /// Keep every `every`-th sample (1: all).
    pub every: usize,
    /// Sample `i` of every channel at `times.at(i)`.
    times: UniformTimes,
    /// The time column that gives the times instead, if any (`len` long),
    /// for channels in memory.
    column: Option<Vec<f64>>,
    /// The first time of the time column, if one gives the times.
    column_first: Option<f64>,
}

impl TimeBase {
    /// Number of output samples: indices 0, every, 2*every, ... below `len`.
    pub fn count(&self) -> usize {
        self.len.div_ceil(self.every)
    }

    /// The channel index of output sample `k`.
    #[inline]
    pub fn index(&self, k: usize) -> usize {
        k * self.every
    }

    /// The output time step, `every * dt` (formed in decimal).
    pub fn step(&self) -> f64 {
        UniformTimes::new(0.0, self.dt).at(self.every as i64)
    }

    /// The time of output sample `k`: its row's time when a time column
    /// gives them, else `first + k * every * dt` by the rule of
    /// `nap_core::decimal` (never accumulated, so a long record does not
    /// drift).
    #[inline]
    pub fn time(&self, k: usize) -> f64 {
        let i = self.index(k);
        match self.column.as_ref().and_then(|c| c.get(i)) {
            Some(&t) => t,
            None => self.times.at(i as i64),
        }
    }

    /// The times of every output sample.
    pub fn times(&self) -> Vec<f64> {
        (0..self.count()).map(|k| self.time(k)).collect()
    }

    /// The time of the first sample, exactly (a time column's own).
    pub fn first_time(&self) -> f64 {
        self.column_first.unwrap_or_else(|| self.times.at(0))
    }

    /// The uniform time of channel sample `i` (not of output sample `k`:
    /// see [`TimeBase::time`]).
    pub fn index_time(&self, i: usize) -> f64 {
        self.times.at(i as i64)
    }
}

/// What lining up needs to know of a channel, known before its values are
/// read: [`Channel::summary`], [`super::ChannelReader::summary`].
#[derive(Debug, Clone, Copy)]
pub struct Summary<'a> {
    /// Display name of the file.
    pub name: &'a str,
    /// Its format and unit.
    pub source: &'a Source,
    /// Its number of samples.
    pub len: usize,
    /// Its time base.
    pub timing: StreamTiming,
}

/// Lines up `channels` (each with the label of its role, e.g. `--qdotx`) on
/// one time base, by the rules of the module docs: `dt` is the interval
/// given (if any), `samples` the count to truncate to, `every` the
/// decimation. Channels in memory: the time columns are checked sample by
/// sample ([`check_columns`]) and give the output times.
pub fn time_base(
    channels: &[(&str, &Channel)],
    dt: Option<f64>,
    samples: Option<usize>,
    every: usize,
) -> Result<TimeBase, ChannelError> {
    let summaries: Vec<(&str, Summary)> = channels
        .iter()
        .map(|&(l, c)| (l, c.summary(samples)))
        .collect();
    let mut tb = time_base_of(&summaries, dt, samples, every)?;
    let columns: Vec<(&str, &str, &[f64])> = channels
        .iter()
        .filter_map(|&(l, c)| match &c.timing {
            Timing::Column(t) => Some((l, c.name.as_str(), &t[..tb.len.min(t.len())])),
            _ => None,
        })
        .collect();
    if let Some(&(_, _, first)) = columns.first() {
        let mut check = ColumnCheck::new(&tb);
        check.chunk(&columns, 0)?;
        tb.column = Some(first.to_vec());
    }
    Ok(tb)
}

/// The sample-by-sample checks of time columns against each other and
/// against the equally spaced times of a [`TimeBase`] (module docs), chunk
/// by chunk so that streams need not be held.
#[derive(Debug, Clone)]
pub struct ColumnCheck {
    first: f64,
    dt: f64,
}

impl ColumnCheck {
    /// The checks for the time columns of `tb`.
    pub fn new(tb: &TimeBase) -> ColumnCheck {
        ColumnCheck {
            first: tb.first_time(),
            dt: tb.dt,
        }
    }

    /// Checks one chunk of every time column (`(label, name, times)`, the
    /// same samples of each, from sample `offset`): the first column is
    /// the reference the others must agree with, and must itself be
    /// equally spaced.
    pub fn chunk(
        &mut self,
        columns: &[(&str, &str, &[f64])],
        offset: usize,
    ) -> Result<(), ChannelError> {
        let Some(&(label, name, first)) = columns.first() else {
            return Ok(());
        };
        let dt = self.dt;
        for &(other, o, t) in &columns[1..] {
            let differ = t
                .iter()
                .zip(first)
                .position(|(a, b)| (a - b).abs() > TIME_SLACK * dt);
            if let Some(i) = differ {
                return Err(ChannelError::TimeColumnsDiffer {
                    a_label: other.to_string(),
                    a_name: o.to_string(),
                    b_label: label.to_string(),
                    b_name: name.to_string(),
                    index: offset + i,
                    a_time: t[i],
                    b_time: first[i],
                });
            }
        }
        let grid = UniformTimes::new(self.first, dt);
        for (i, &t) in first.iter().enumerate() {
            let k = offset + i;
            let off = (t - grid.at(k as i64)) / dt;
            if off.abs() > UNIFORM_SLACK {
                return Err(ChannelError::ColumnNotUniform {
                    label: label.to_string(),
                    name: name.to_string(),
                    index: k,
                    time: t,
                    off: format!("{off:.3}"),
                    first: self.first,
                    interval: dt,
                });
            }
        }
        Ok(())
    }
}

/// Lines up channels known by their [`Summary`] on one time base (the
/// rules of the module docs, all but the sample-by-sample checks of time
/// columns: [`ColumnCheck`]).
pub fn time_base_of(
    channels: &[(&str, Summary)],
    dt: Option<f64>,
    samples: Option<usize>,
    every: usize,
) -> Result<TimeBase, ChannelError> {
    let every = every.max(1);
    let stated: Vec<(&str, &Summary, &UniformTimes)> = channels
        .iter()
        .filter_map(|(l, c)| match &c.timing {
            StreamTiming::Uniform(t) => Some((*l, c, t)),
            _ => None,
        })
        .collect();
    let columns: Vec<(&str, &Summary, f64, f64)> = channels
        .iter()
        .filter_map(|(l, c)| match c.timing {
            StreamTiming::Column { first, end } => Some((*l, c, first, end)),
            _ => None,
        })
        .collect();
    let len_of = |c: &Summary| samples.map_or(c.len, |n| n.min(c.len));
    // Mean step of a time column over the samples used (1 for a single
    // sample, which has none).
    let mean_step = |c: &Summary, first: f64, end: f64| match len_of(c) {
        n if n > 1 => (end - first) / (n - 1) as f64,
        _ => 1.0,
    };
    // A time column gives the interval when nothing else does.
    let dt = match (dt, columns.first()) {
        (None, Some(&(_, c, first, end))) if stated.is_empty() => Some(mean_step(c, first, end)),
        (dt, _) => dt,
    };
    let times = match stated.first() {
        Some(&(a_label, a, at)) => {
            let a_del = at.interval();
            for &(b_label, b, bt) in &stated[1..] {
                let disagree = |what, a: String, b: String| ChannelError::Disagree {
                    a_label: a_label.to_string(),
                    b_label: b_label.to_string(),
                    what,
                    a,
                    b,
                };
                if bt.interval() != a_del {
                    return Err(disagree(
                        "are sampled differently",
                        format!("{}: {}", a.name, a.source.describe_interval(a_del)),
                        format!("{}: {}", b.name, b.source.describe_interval(bt.interval())),
                    ));
                }
                if bt.first() != at.first() {
                    return Err(disagree(
                        "start at different times",
                        format!("{}: {}", a.name, a.source.describe_start(at.first())),
                        format!("{}: {}", b.name, b.source.describe_start(bt.first())),
                    ));
                }
            }
            if let Some(given) = dt {
                if (given - a_del).abs() > DT_TOLERANCE * a_del {
                    return Err(ChannelError::IntervalDisagrees {
                        given,
                        label: a_label.to_string(),
                        name: a.name.to_string(),
                        stated: a.source.describe_interval(a_del),
                    });
                }
            }
            *at
        }
        None => {
            let first = columns.first().map_or(0.0, |&(_, _, f, _)| f);
            UniformTimes::new(first, dt.ok_or(ChannelError::NoInterval)?)
        }
    };
    let dt = times.interval();
    let len = match (samples, channels.first()) {
        (Some(want), _) => {
            if let Some((label, c)) = channels.iter().find(|(_, c)| c.len < want) {
                return Err(ChannelError::TooShort {
                    label: label.to_string(),
                    name: c.name.to_string(),
                    len: c.len,
                    want,
                });
            }
            want
        }
        (None, None) => return Err(ChannelError::NoLength),
        (None, Some((_, first))) => {
            let n = first.len;
            if channels.iter().any(|(_, c)| c.len != n) {
                let list = channels
                    .iter()
                    .map(|(label, c)| format!("{label} ({}): {}", c.name, c.len))
                    .collect::<Vec<_>>()
                    .join(", ");
                return Err(ChannelError::LengthMismatch { list });
            }
            n
        }
    };
    let column_first = match columns.first() {
        None => None,
        Some(&(label, c, first, end)) => {
            let step = mean_step(c, first, end);
            if len > 1 && (step - dt).abs() > DT_TOLERANCE * dt {
                return Err(ChannelError::ColumnStep {
                    label: label.to_string(),
                    name: c.name.to_string(),
                    step,
                    interval: dt,
                    from: match stated.first() {
                        Some((_, s, _)) => IntervalFrom::Stated(format!(
                            "the {} channels' {}",
                            s.source.kind(),
                            s.source.interval_field()
                        )),
                        None => IntervalFrom::Given,
                    },
                });
            }
            if let Some((_, s, _)) = stated.first() {
                if (first - times.at(0)).abs() > TIME_SLACK * dt {
                    return Err(ChannelError::ColumnStart {
                        label: label.to_string(),
                        name: c.name.to_string(),
                        start: first,
                        kind: s.source.kind(),
                        base: times.at(0),
                    });
                }
            }
            Some(first)
        }
    };
    // With a stated base, a time column's times are checked against it;
    // without, against its own first time and mean step.
    let times = match (column_first, stated.is_empty()) {
        (Some(first), true) => UniformTimes::new(first, dt),
        _ => times,
    };
    Ok(TimeBase {
        dt,
        len,
        every,
        times,
        column: None,
        column_first,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::channels::Source;
    use nap_core::decimal::Decimal;

    fn ch(values: usize, uds: Option<(f64, i64)>) -> Channel {
        Channel {
            name: format!("f{values}"),
            values: vec![0.0; values],
            timing: match uds {
                Some((dt, nfp)) => {
                    Timing::Uniform(UniformTimes::from_index(nfp, Decimal::of_f64(dt).unwrap()))
                }
                None => Timing::Unstated,
            },
            source: match uds {
                Some((_, nfp)) => Source::Uds {
                    yunits: "G'S".into(),
                    nfp,
                },
                None => Source::Ascii,
            },
        }
    }

    fn column(name: &str, times: &[f64]) -> Channel {
        Channel {
            name: name.into(),
            values: vec![0.0; times.len()],
            timing: Timing::Column(times.to_vec()),
            source: Source::SevenColumn { column: 1 },
        }
    }

    #[test]
    fn time_base_rules() {
        let (a, b) = (ch(10, None), ch(9, None));
        let tb = time_base(&[("--qdotx", &a)], Some(0.001), None, 3).unwrap();
        assert_eq!((tb.count(), tb.index(3), tb.time(3)), (4, 9, 0.009));
        assert_eq!(tb.step(), 0.003);
        assert_eq!(
            time_base(&[("--qdotx", &a), ("--gdotz", &b)], Some(0.001), None, 1)
                .unwrap_err()
                .to_string(),
            "the channels differ in length: --qdotx (f10): 10, --gdotz (f9): 9"
        );
        let tb = time_base(&[("--qdotx", &a), ("--gdotz", &b)], Some(0.001), Some(9), 1).unwrap();
        assert_eq!(tb.len, 9);
        assert_eq!(
            time_base(
                &[("--qdotx", &a), ("--gdotz", &b)],
                Some(0.001),
                Some(10),
                1
            )
            .unwrap_err()
            .to_string(),
            "--gdotz: f9 has only 9 samples, fewer than the 10 asked for"
        );
        assert!(matches!(
            time_base(&[("--qdotx", &a)], None, None, 1),
            Err(ChannelError::NoInterval)
        ));
        assert!(matches!(
            time_base(&[], Some(0.1), None, 1),
            Err(ChannelError::NoLength)
        ));
        assert_eq!(time_base(&[], Some(0.1), Some(4), 1).unwrap().count(), 4);

        let u = ch(10, Some((0.0001, -5)));
        let tb = time_base(&[("--qdotx", &u), ("--qdoty", &a)], None, None, 2).unwrap();
        assert_eq!((tb.dt, tb.time(0), tb.time(1)), (0.0001, -0.0005, -0.0003));
        assert!(time_base(&[("--qdotx", &u)], Some(0.0001), None, 1).is_ok());
        assert_eq!(
            time_base(&[("--qdotx", &u)], Some(0.001), None, 1)
                .unwrap_err()
                .to_string(),
            "the sample interval given, 0.001 s, disagrees with --qdotx: f10: DEL 0.0001 s"
        );
        let v = ch(10, Some((0.0002, -5)));
        assert!(
            time_base(&[("--qdotx", &u), ("--qdoty", &v)], None, None, 1)
                .unwrap_err()
                .to_string()
                .starts_with("--qdotx and --qdoty are sampled differently")
        );
        let w = ch(10, Some((0.0001, 0)));
        assert_eq!(
            time_base(&[("--qdotx", &u), ("--gdotx", &w)], None, None, 1)
                .unwrap_err()
                .to_string(),
            "--qdotx and --gdotx start at different times: f10: NFP -5 (-0.0005 s), f10: NFP 0 (0 s)"
        );
    }

    #[test]
    fn a_time_column_gives_the_times() {
        let t = [0.5, 0.5025, 0.505, 0.5075];
        let (c, d) = (column("a.dat:ax", &t), column("a.dat:ay", &t));
        let ascii = ch(4, None);
        // No interval anywhere else: the column's mean step.
        let tb = time_base(
            &[("--a0x", &c), ("--a0y", &d), ("--a1y", &ascii)],
            None,
            None,
            1,
        )
        .unwrap();
        assert_eq!(tb.times(), t);
        assert_eq!(tb.dt, (0.5075 - 0.5) / 3.0);
        // An interval given must be its step.
        assert!(time_base(&[("--a0x", &c)], Some(0.0025), None, 1).is_ok());
        assert_eq!(
            time_base(&[("--a0x", &c)], Some(0.005), None, 1)
                .unwrap_err()
                .to_string(),
            format!(
                "--a0x: a.dat:ax: the time column steps {} s, but the sample interval given is \
                 0.005 s",
                nap_io_fmt((0.5075 - 0.5) / 3.0)
            )
        );
        // Columns must agree.
        let late = column("b.dat:az", &[0.5, 0.5025, 0.5051, 0.5075]);
        assert_eq!(
            time_base(&[("--a0x", &c), ("--a0z", &late)], None, None, 1)
                .unwrap_err()
                .to_string(),
            "--a0z and --a0x have different time columns: b.dat:az: sample 2 at 0.5051 s, \
             a.dat:ax: at 0.505 s"
        );
        // A stated time base gives the interval and the start.
        let u = ch(4, Some((0.0025, 0)));
        assert_eq!(
            time_base(&[("--a0x", &c), ("--a1z", &u)], None, None, 1)
                .unwrap_err()
                .to_string(),
            "--a0x: a.dat:ax: the time column starts at 0.5 s, the UDS channels at 0.0 s"
        );
        let u = ch(4, Some((0.001, 500)));
        assert_eq!(
            time_base(&[("--a0x", &c), ("--a1z", &u)], None, None, 1)
                .unwrap_err()
                .to_string(),
            format!(
                "--a0x: a.dat:ax: the time column steps {} s, but the UDS channels' DEL is \
                 0.001 s",
                nap_io_fmt((0.5075 - 0.5) / 3.0)
            )
        );
        let u = ch(4, Some((0.0025, 200)));
        let tb = time_base(&[("--a0x", &c), ("--a1z", &u)], None, None, 1).unwrap();
        assert_eq!(tb.times(), t);
    }

    fn nap_io_fmt(x: f64) -> String {
        crate::numbers::fmt_f64(x)
    }
}
