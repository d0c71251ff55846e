//! CFC filtering of a whole file, written back in its own format (napcfc):
//! a trace (either layout), a 7-column experimental file, or a channel file
//! of any kind [`crate::channels::read_channel`] reads (ASCII lists,
//! UDS-1992, and what it learns to read next).
//!
//! The math is `nap_core::filter` (SAE J211-1 Appendix C / ISO 6487, the
//! zero offset, the uniformity and sample-rate checks); this module reads
//! the file, picks its value columns, hands them to the filter and writes
//! the same file with only those values changed:
//!
//! * text files through [`crate::rewrite::TextNumbers`]: the header,
//!   comments, separators, line endings and every other number kept byte
//!   for byte, each filtered value in shortest round-trip form;
//! * a UDS-1992 channel through [`crate::uds::replace_y`]: every byte but
//!   the Y data kept, the values rounded to the file's single precision.
//!
//! The value columns of a trace are `wx ... gdotz` (every one of
//! [`crate::trace::TRACE_NAMES`] but `time`), of a 7-column file `ax ...
//! wdotz`; a channel file has one. Each filtered column is, in this order,
//! zeroed over the pre-event window (SAE J211 asks for the offset first),
//! then filtered forward and backward.
//!
//! Refused, with the file and the line of the sample concerned
//! ([`RecordError`]): fewer than two samples, time stamps that are not
//! uniform (`nap_core::filter::check_uniform`), a sample rate below 10 x the
//! CFC (`nap_core::filter::MIN_SAMPLES_PER_CFC`), a zero-offset window that
//! reaches outside the record or holds no sample. NaN and words are the
//! readers' to refuse, with their line.

use crate::channels::{read_channel, ChannelError, Timing};
use crate::detect::{detect, FileKind};
use crate::error::FormatError;
use crate::experimental::{ExperimentalReader, EXPERIMENTAL_NAMES};
use crate::numbers::fmt_f64;
use crate::record::RecordError;
use crate::rewrite::TextNumbers;
use crate::trace::{RawTraceReader, TRACE_NAMES};
use crate::uds::{replace_y, UdsError};
use nap_core::decimal::UniformTimes;
use nap_core::filter::{
    check_uniform, zero_offset, CfcFilter, EndTreatment, FilterError, Standard, UniformityError,
    WINDOW_SLACK,
};
use thiserror::Error;

/// What to do to a file.
#[derive(Debug, Clone, PartialEq)]
pub struct CfcOptions {
    /// The channel frequency class (Hz).
    pub cfc: f64,
    /// Whose design frequency.
    pub standard: Standard,
    /// How the filter starts at the ends.
    pub ends: EndTreatment,
    /// Pre-event window `[T0, T1]` (s) whose mean each filtered column loses
    /// first.
    pub zero: Option<(f64, f64)>,
    /// The columns to filter, by name (either case); empty: every value
    /// column.
    pub columns: Vec<String>,
    /// The sample interval (s) of a channel whose file states none (an
    /// ASCII list, whose first sample is then at t = 0).
    pub interval: Option<f64>,
}

impl CfcOptions {
    /// Class `cfc` with the defaults: J211, odd-reflection ends, no zero
    /// offset, every value column.
    pub fn new(cfc: f64) -> CfcOptions {
        CfcOptions {
            cfc,
            standard: Standard::default(),
            ends: EndTreatment::default(),
            zero: None,
            columns: Vec::new(),
            interval: None,
        }
    }
}

/// A filtered file.
#[derive(Debug, Clone, PartialEq)]
pub struct Filtered {
    /// The file's new bytes.
    pub bytes: Vec<u8>,
    /// What kind of file it is.
    pub kind: FileKind,
    /// The columns filtered, by name (`value` for a channel).
    pub columns: Vec<String>,
    /// The sample interval (s): the mean step of the time stamps.
    pub interval: f64,
    /// The mean subtracted from each filtered column (empty without a zero
    /// window), in the file's unit.
    pub offsets: Vec<f64>,
}

/// Why a file cannot be filtered.
#[derive(Debug, Error)]
pub enum CfcError {
    /// A text file that does not read (names `file:line`).
    #[error(transparent)]
    Format(#[from] FormatError),
    /// A channel file that does not read.
    #[error(transparent)]
    Channel(#[from] ChannelError),
    /// A UDS-1992 file that does not read or cannot take the values.
    #[error(transparent)]
    Uds(#[from] UdsError),
    /// A record the filter refuses (names `file:line`).
    #[error(transparent)]
    Record(#[from] RecordError),
    /// A kind of file that holds no signal.
    #[error(
        "{name} is {kind}: a CFC filters channel files, 7-column experimental files and traces"
    )]
    NotFilterable {
        /// The file.
        name: String,
        /// What it is.
        kind: &'static str,
    },
    /// An ISO-MME channel file: its header says what was done to the data
    /// (`Channel frequency class`, the code's filter letter), which a
    /// rewrite of its values alone would leave saying "unfiltered".
    #[error(
        "{name} is an ISO-MME channel file: napcfc does not rewrite one (its `Channel frequency \
         class` and the filter letter of its code would go on saying what was there before); \
         filter its channels as they are read instead: nap9 or expfile --cfc N"
    )]
    IsoMmeChannel {
        /// The file.
        name: String,
    },
    /// A column name the file does not have.
    #[error("{name} is {kind}, whose value columns are {names}: it has no column `{column}`")]
    UnknownColumn {
        /// The file.
        name: String,
        /// What it is.
        kind: &'static str,
        /// The name asked for.
        column: String,
        /// Its value columns.
        names: String,
    },
    /// Column names for a file of one value column.
    #[error("{name} is {kind}: it has one value column, no column `{column}` to choose")]
    NoColumns {
        /// The file.
        name: String,
        /// What it is.
        kind: &'static str,
        /// The first name asked for.
        column: String,
    },
    /// A channel whose file states no sample interval, and none given.
    #[error("{name}: an ASCII channel states no sample interval")]
    NoInterval {
        /// The file.
        name: String,
    },
    /// An interval given for a file that states its own times.
    #[error("{name} states its own times ({stated}); a sample interval is given only for an ASCII channel")]
    IntervalStated {
        /// The file.
        name: String,
        /// How it states them.
        stated: String,
    },
    /// A channel's values that cannot be found among its file's numbers.
    #[error(
        "{name}: the {count} values read from it cannot be told among its numbers, so they \
         cannot be rewritten in place"
    )]
    Unlocated {
        /// The file.
        name: String,
        /// How many values it has.
        count: usize,
    },
    /// A filtered value that cannot be written (it overflowed).
    #[error("{name}:{line}: the filtered value is not a finite number")]
    Unwritable {
        /// The file.
        name: String,
        /// The line of the value.
        line: u64,
    },
}

/// Filters the file whose bytes are `bytes` (called `name` in messages).
pub fn filter_file(bytes: &[u8], name: &str, opts: &CfcOptions) -> Result<Filtered, CfcError> {
    let kind = detect(bytes);
    match kind {
        FileKind::Trace(_) => table(bytes, name, kind, &TRACE_NAMES, opts),
        FileKind::SevenColumn => table(bytes, name, kind, &EXPERIMENTAL_NAMES, opts),
        FileKind::Coefficients | FileKind::ErrorTerms => Err(CfcError::NotFilterable {
            name: name.to_string(),
            kind: kind.describe(),
        }),
        // The channel reader reads these now (for nap9 and expfile), but
        // rewriting only the values would leave the header lying.
        FileKind::IsoMme => Err(CfcError::IsoMmeChannel {
            name: name.to_string(),
        }),
        _ => channel(bytes, name, kind, opts),
    }
}

/// The indices of the value columns to filter (1.. of `names`; 0 is time).
fn pick(
    name: &str,
    kind: FileKind,
    names: &[&str],
    asked: &[String],
) -> Result<Vec<usize>, CfcError> {
    if asked.is_empty() {
        return Ok((1..names.len()).collect());
    }
    let mut out = Vec::new();
    for a in asked {
        let i = names[1..]
            .iter()
            .position(|n| n.eq_ignore_ascii_case(a.trim()))
            .ok_or_else(|| CfcError::UnknownColumn {
                name: name.to_string(),
                kind: kind.describe(),
                column: a.clone(),
                names: names[1..].join(", "),
            })?;
        if !out.contains(&(i + 1)) {
            out.push(i + 1);
        }
    }
    out.sort_unstable();
    Ok(out)
}

/// The file as text (its reader has read it whole, so it is UTF-8 but for
/// bytes no reader looks at).
fn as_text<'a>(bytes: &'a [u8], name: &str) -> Result<&'a str, CfcError> {
    std::str::from_utf8(bytes).map_err(|e| {
        let line = bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count() as u64
            + 1;
        CfcError::Format(FormatError::parse(
            name,
            line,
            crate::error::ParseError::InvalidUtf8,
        ))
    })
}

/// A trace or a 7-column file: read (the reader checks every line), find
/// its samples among the tokens (the last rows x columns), filter the
/// columns asked for, rewrite them.
fn table(
    bytes: &[u8],
    name: &str,
    kind: FileKind,
    names: &[&str],
    opts: &CfcOptions,
) -> Result<Filtered, CfcError> {
    if opts.interval.is_some() {
        return Err(CfcError::IntervalStated {
            name: name.to_string(),
            stated: format!("its {} column", names[0]),
        });
    }
    let cols = pick(name, kind, names, &opts.columns)?;
    // The reader is the judge of the file: counts, numbers, NaN, time order.
    let times: Vec<f64> = if names.len() == TRACE_NAMES.len() {
        RawTraceReader::new(bytes, name)?
            .map(|r| r.map(|v| v[0]))
            .collect::<Result<_, _>>()?
    } else {
        ExperimentalReader::new(bytes, name, 1.0)
            .map(|r| r.map(|(t, _)| t))
            .collect::<Result<_, _>>()?
    };
    let text = as_text(bytes, name)?;
    let numbers = TextNumbers::scan(text);
    let c = names.len();
    let n = times.len();
    let base = n
        .checked_mul(c)
        .and_then(|m| numbers.len().checked_sub(m))
        .ok_or(CfcError::Unlocated {
            name: name.to_string(),
            count: n * c,
        })?;
    // The samples are the last n rows of c tokens: each row's first is its
    // time as the reader read it.
    if (0..n).any(|i| numbers.value(base + i * c).map(f64::to_bits) != Some(times[i].to_bits())) {
        return Err(CfcError::Unlocated {
            name: name.to_string(),
            count: n * c,
        });
    }
    let line_of = |i: usize| numbers.line(base + i * c);
    let mut columns = Vec::with_capacity(cols.len());
    for &j in &cols {
        let col: Option<Vec<f64>> = (0..n).map(|i| numbers.value(base + i * c + j)).collect();
        columns.push(col.ok_or(CfcError::Unlocated {
            name: name.to_string(),
            count: n * c,
        })?);
    }
    let Columns {
        interval,
        offsets,
        filtered,
    } = filter_columns(name, &times, columns, &line_of, None, opts)?;
    // Row by row, so the edits come in the order of the tokens.
    let mut edits = Vec::with_capacity(n * cols.len());
    for i in 0..n {
        edits.extend(
            cols.iter()
                .zip(&filtered)
                .map(|(&j, col)| (base + i * c + j, col[i])),
        );
    }
    let out = numbers.rewrite(&edits).map_err(|t| CfcError::Unwritable {
        name: name.to_string(),
        line: numbers.line(t).unwrap_or(0),
    })?;
    Ok(Filtered {
        bytes: out.into_bytes(),
        kind,
        columns: cols.iter().map(|&j| names[j].to_string()).collect(),
        interval,
        offsets,
    })
}

/// A channel file: read by the channel reader, its time base from the file
/// (or the interval given for an ASCII list), its values found among its
/// numbers (text) or in its data records (UDS), filtered and written back.
fn channel(
    bytes: &[u8],
    name: &str,
    kind: FileKind,
    opts: &CfcOptions,
) -> Result<Filtered, CfcError> {
    let ch = read_channel(bytes, name)?;
    if let Some(column) = opts.columns.first() {
        return Err(CfcError::NoColumns {
            name: name.to_string(),
            kind: kind.describe(),
            column: column.clone(),
        });
    }
    let n = ch.values.len();
    let stated = |what: String| CfcError::IntervalStated {
        name: name.to_string(),
        stated: what,
    };
    let (times, interval_text): (Vec<f64>, Option<String>) = match (&ch.timing, opts.interval) {
        (Timing::Unstated, None) => {
            return Err(CfcError::NoInterval {
                name: name.to_string(),
            })
        }
        (Timing::Unstated, Some(dt)) => {
            let base = UniformTimes::new(0.0, dt);
            ((0..n).map(|i| base.at(i as i64)).collect(), None)
        }
        (Timing::Uniform(base), None) => (
            (0..n).map(|i| base.at(i as i64)).collect(),
            Some(ch.source.describe_interval(base.interval())),
        ),
        (Timing::Uniform(base), Some(_)) => {
            return Err(stated(ch.source.describe_interval(base.interval())))
        }
        (Timing::Column(t), None) => (t.clone(), None),
        (Timing::Column(_), Some(_)) => return Err(stated("a time column".to_string())),
    };
    if kind == FileKind::Uds {
        let Columns {
            interval,
            offsets,
            filtered,
        } = filter_columns(
            name,
            &times,
            vec![ch.values],
            &|_| None,
            interval_text,
            opts,
        )?;
        return Ok(Filtered {
            bytes: replace_y(bytes, name, &filtered[0])?,
            kind,
            columns: vec!["value".to_string()],
            interval,
            offsets,
        });
    }
    let text = as_text(bytes, name)?;
    let numbers = TextNumbers::scan(text);
    let idx = numbers.locate(&ch.values).ok_or(CfcError::Unlocated {
        name: name.to_string(),
        count: n,
    })?;
    let line_of = |i: usize| idx.get(i).and_then(|&t| numbers.line(t));
    let Columns {
        interval,
        offsets,
        filtered,
    } = filter_columns(name, &times, vec![ch.values], &line_of, None, opts)?;
    let edits: Vec<(usize, f64)> = idx
        .iter()
        .copied()
        .zip(filtered[0].iter().copied())
        .collect();
    let out = numbers.rewrite(&edits).map_err(|t| CfcError::Unwritable {
        name: name.to_string(),
        line: numbers.line(t).unwrap_or(0),
    })?;
    Ok(Filtered {
        bytes: out.into_bytes(),
        kind,
        columns: vec!["value".to_string()],
        interval,
        offsets,
    })
}

/// What [`filter_columns`] gives.
struct Columns {
    /// The record's interval (s).
    interval: f64,
    /// The mean subtracted from each column (empty without a window).
    offsets: Vec<f64>,
    /// The filtered columns.
    filtered: Vec<Vec<f64>>,
}

/// The checks and the filter, over columns sampled at `times`: the record's
/// interval, the offsets subtracted and the filtered columns. `line_of`
/// gives a sample's line (`None` in a binary file); `interval_text` says how
/// a binary file states its interval (`DEL 0.001 s`), for the rate message.
fn filter_columns(
    name: &str,
    times: &[f64],
    mut columns: Vec<Vec<f64>>,
    line_of: &dyn Fn(usize) -> Option<u64>,
    interval_text: Option<String>,
    opts: &CfcOptions,
) -> Result<Columns, CfcError> {
    let n = times.len();
    let dt = check_uniform(times).map_err(|e| match e {
        // The one sample is the line to look at.
        UniformityError::TooFew(_) => RecordError::new(name, line_of(0), e.to_string()),
        e => RecordError::located(name, e.index(), line_of, &e),
    })?;
    let filter = CfcFilter::new(opts.cfc, dt, opts.standard)
        .map_err(|e| match (&e, &interval_text) {
            // The rate shows at the second sample, or in the stated interval.
            (FilterError::RateTooLow { .. }, None) => {
                RecordError::new(name, line_of(1), e.to_string())
            }
            (FilterError::RateTooLow { .. }, Some(t)) => {
                RecordError::new(name, None, format!("{t}: {e}"))
            }
            _ => RecordError::new(name, None, e.to_string()),
        })?
        .with_ends(opts.ends);
    let mut offsets = Vec::new();
    if let Some((t0, t1)) = opts.zero {
        let (first, last) = (times[0], times[n - 1]);
        let slack = WINDOW_SLACK * dt;
        let window = format!(
            "the zero-offset window {} .. {} s",
            fmt_f64(t0),
            fmt_f64(t1)
        );
        if t0 < first - slack {
            return Err(RecordError::new(
                name,
                line_of(0),
                format!(
                    "{window} starts before the record's first sample, at {} s",
                    fmt_f64(first)
                ),
            )
            .into());
        }
        if t1 > last + slack {
            return Err(RecordError::new(
                name,
                line_of(n - 1),
                format!(
                    "{window} ends after the record's last sample, at {} s",
                    fmt_f64(last)
                ),
            )
            .into());
        }
        for col in &mut columns {
            let mean = zero_offset(times, col, t0, t1).map_err(|e| {
                // No sample between two stamps: name the one after T0.
                let after = times.partition_point(|&t| t < t0);
                RecordError::new(name, line_of(after.min(n - 1)), e.to_string())
            })?;
            offsets.push(mean);
        }
    }
    let filtered = columns
        .iter()
        .map(|col| {
            filter
                .apply(col)
                .map_err(|e| RecordError::located(name, e.index(), line_of, &e))
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Columns {
        interval: dt,
        offsets,
        filtered,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `n` samples every `dt` of `f(t)` as an ASCII list, one per line.
    fn ascii(n: usize, dt: f64, f: impl Fn(f64) -> f64) -> String {
        (0..n)
            .map(|i| format!("{}\n", fmt_f64(f(i as f64 * dt))))
            .collect()
    }

    fn err(bytes: &[u8], opts: &CfcOptions) -> String {
        filter_file(bytes, "f", opts).unwrap_err().to_string()
    }

    #[test]
    fn an_ascii_channel_is_filtered_as_the_library_filters_it() {
        let dt = 1e-4;
        let x = |t: f64| (2.0 * std::f64::consts::PI * 50.0 * t).sin() + (7000.0 * t).cos();
        let text = format!("# a comment\n{}", ascii(400, dt, x));
        let mut o = CfcOptions::new(180.0);
        o.interval = Some(dt);
        let f = filter_file(text.as_bytes(), "f", &o).unwrap();
        let values: Vec<f64> = (0..400).map(|i| x(i as f64 * dt)).collect();
        // The filter of the record's interval: the mean step of its stamps
        // (the decimal times 0, 0.0001, ...), as check_uniform gives it.
        let base = UniformTimes::new(0.0, dt);
        let times: Vec<f64> = (0..400).map(|i| base.at(i)).collect();
        let mean = check_uniform(&times).unwrap();
        assert!((mean - dt).abs() < 1e-12 * dt);
        assert_eq!(f.interval, mean);
        let want = CfcFilter::new(180.0, mean, Standard::J211)
            .unwrap()
            .apply(&values)
            .unwrap();
        let got = String::from_utf8(f.bytes).unwrap();
        assert!(got.starts_with("# a comment\n"));
        let back: Vec<f64> = got.lines().skip(1).map(|l| l.parse().unwrap()).collect();
        assert_eq!(back, want);
        assert_eq!(
            (f.kind, f.columns),
            (FileKind::AsciiChannel, vec!["value".to_string()])
        );
    }

    #[test]
    fn refusals_name_the_file_and_line() {
        let mut o = CfcOptions::new(60.0);
        // No interval for an ASCII list.
        assert_eq!(
            err(b"1\n2\n3\n", &o),
            "f: an ASCII channel states no sample interval"
        );
        o.interval = Some(1e-3);
        // One sample.
        assert_eq!(
            err(b"# c\n5\n", &o),
            "f:2: 1 time stamp(s): a sampled record needs at least two"
        );
        // 1 kHz cannot carry CFC 180: named at the second sample.
        o.cfc = 180.0;
        assert!(err(b"1\n2\n3\n", &o)
            .starts_with("f:2: a sample rate of 1000 Hz is too low for CFC 180"));
        // A window outside the record (0 .. 2 ms).
        o.cfc = 60.0;
        o.zero = Some((-0.001, 0.001));
        assert_eq!(
            err(b"1\n2\n3\n", &o),
            "f:1: the zero-offset window -0.001 .. 0.001 s starts before the record's first \
             sample, at 0.0 s"
        );
        o.zero = Some((0.0, 0.003));
        assert_eq!(
            err(b"1\n2\n3\n", &o),
            "f:3: the zero-offset window 0.0 .. 0.003 s ends after the record's last sample, at \
             0.002 s"
        );
        o.zero = Some((0.0004, 0.0006));
        assert!(err(b"1\n2\n3\n", &o).starts_with("f:2: no sample lies in the zero-offset window"));
        // Column names for a channel.
        o.zero = None;
        o.columns = vec!["ax".into()];
        assert_eq!(
            err(b"1\n2\n3\n", &o),
            "f is an ASCII channel: it has one value column, no column `ax` to choose"
        );
        // Files that hold no signal.
        assert!(err(b"0,0.001,0.1,1.5\n0,0,0,0,0,0,0\n", &o).starts_with("f is an error-term file"));
        // An ISO-MME channel file, which the channel reader would read: its
        // header would go on saying it is unfiltered.
        o.columns.clear();
        let iso = "Channel code                :11HEADCG00H3ACX0\n\
                   Channel frequency class     :NOVALUE\n\
                   Unit                        :g\n\
                   Time of first sample        :0\n\
                   Sampling interval           :0.001\n\
                   Number of samples           :3\n\
                   1\n2\n3\n";
        assert!(err(iso.as_bytes(), &o)
            .starts_with("f is an ISO-MME channel file: napcfc does not rewrite one"));
    }

    #[test]
    fn a_7_column_file_filters_the_columns_named_and_keeps_the_rest() {
        let rows: String = (0..300)
            .map(|i| {
                let t = i as f64 * 1e-4;
                format!(
                    "{} {} 2 3 4 5 {}\n",
                    fmt_f64(t),
                    fmt_f64((900.0 * t).sin()),
                    fmt_f64(t * t)
                )
            })
            .collect();
        let text = format!("# t ax ay az wdotx wdoty wdotz\n{rows}");
        let mut o = CfcOptions::new(100.0);
        o.columns = vec!["WDOTZ".into(), "ax".into()];
        let f = filter_file(text.as_bytes(), "e.dat", &o).unwrap();
        assert_eq!(f.columns, ["ax", "wdotz"]);
        let out = String::from_utf8(f.bytes).unwrap();
        let lines: Vec<&str> = out.lines().collect();
        assert_eq!(lines[0], "# t ax ay az wdotx wdoty wdotz");
        for (i, l) in lines[1..].iter().enumerate() {
            let v: Vec<&str> = l.split(' ').collect();
            assert_eq!(v[0], fmt_f64(i as f64 * 1e-4));
            assert_eq!(&v[2..6], ["2", "3", "4", "5"]);
        }
        // Time is not a value column; an unknown name lists the good ones.
        o.columns = vec!["t".into()];
        assert_eq!(
            err(text.as_bytes(), &o),
            "f is a 7-column experimental file, whose value columns are ax, ay, az, wdotx, \
             wdoty, wdotz: it has no column `t`"
        );
        o.columns.clear();
        o.interval = Some(1e-4);
        assert!(err(text.as_bytes(), &o).starts_with("f states its own times"));
    }

    #[test]
    fn a_non_uniform_record_names_the_line_of_the_bad_sample() {
        let mut rows: Vec<String> = (0..50)
            .map(|i| format!("{} 1 2 3 4 5 6", fmt_f64(i as f64 * 1e-4)))
            .collect();
        rows[20] = "0.00205 1 2 3 4 5 6".to_string();
        let text = format!("# head\n{}\n", rows.join("\n"));
        let e = err(text.as_bytes(), &CfcOptions::new(60.0));
        // Sample 20 is on line 22.
        assert!(e.starts_with("f:22: the time step"), "{e}");
    }
}
