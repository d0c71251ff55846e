//! Channel files: one measured signal per file (or per column), the inputs
//! of expfile (the report's EXPERFILE, Appendix J), nap9 and napcfc.
//!
//! A channel is named by a spec ([`parse_spec`], the one parser of the
//! syntax; `docs/FORMATS.md`, "Channel specs", is its page): `FILE`, `-`,
//! `TEST:CODE`, `FILE:NAME` or `FILE:#K`. What a `FILE` is comes from its
//! first bytes ([`crate::detect()`]), and `open` hands it to the parser of
//! that kind, one module each below it (the streaming reader that serves
//! their values, [`ChannelReader`], knows none of them):
//!
//! * **ASCII** (`open::ascii`): numbers, one or more per line. No time, no
//!   unit: the caller supplies both.
//! * **UDS-1992** (`open::uds`, over [`crate::uds`]): values, the time base
//!   `(NFP + k) * DEL` and the unit YUNITS from the file.
//! * **ISO-MME** (`open::iso`, over [`crate::isomme`]): a channel file
//!   (`Channel/TEST.001`) or a test's channel by its code; values, the
//!   implicit time base (`Time of first sample`, `Sampling interval`) or an
//!   explicit one, the unit `Unit`; NOVALUE samples filled per
//!   [`Fill`](crate::isomme::Fill) or refused.
//! * **a column of a 7-column file** (`open::seven`, `FILE:ax`): in/s^2
//!   (ax ay az) or rad/s^2 (wdotx wdoty wdotz), each sample at its row's
//!   `t`.
//! * **a column of a delimited file with a header row** (`open::column`,
//!   over [`crate::delimited`], `log.csv:a0x`): no unit (the caller's, as
//!   for ASCII), timed by its time column if it has one.
//!
//! Two forms of a channel: [`ChannelReader`], the streaming form (its time
//! base and length known when it is opened, its values read in chunks, so
//! memory stays flat in the record's length), and [`Channel`], the values
//! in memory (for small uses; [`ChannelReader::into_channel`]). A parsed
//! spec, a [`ChannelRef`] (what a test description's channels are), opens
//! with [`open_ref`] / [`read_ref`]; a tool's spec strings with
//! [`open_specs`] / [`read_specs`].
//!
//! [`Unit`] converts units to the toolchain's in/s^2 and rad/s^2, and
//! [`time_base`] / [`time_base_of`] line several channels up on one
//! [`TimeBase`] (equal lengths, equal intervals and first times, optional
//! truncation and decimation), each output time by the rule of
//! `nap_core::decimal`, so that sample 3 of a 0.0001 s record is at
//! 0.0003 s, not 0.00030000000000000003. [`Lockstep`] streams several
//! channels on their time base together, with the zero-offset correction
//! and the CFC filter when asked.
//!
//! The messages say what is wrong with the files; which command-line flag
//! mends it (`--dt`, `--samples`, `--ignore-yunits`, `--fill`) is the
//! tool's to add.

mod lockstep;
mod open;
mod spec;
mod stream;
mod timebase;

pub use crate::units::{Quantity, Unit};
pub use lockstep::{Block, CfcSpec, Lockstep, Member, Processing};
pub use open::{
    open_ref, open_refs, open_spec, open_specs, read_ascii, read_ref, read_seven_column,
    read_specs, seven_index, uds_channel,
};
pub use spec::{column_spec, parse_spec, spec_files, ChannelRef, SpecError, SpecErrorKind};
pub use stream::{ChannelReader, ReadOptions, StreamTiming, CHUNK};
pub use timebase::{time_base, time_base_of, ColumnCheck, IntervalFrom, Summary, TimeBase};

use crate::delimited::DelimitedError;
use crate::detect::{read_head_data, FileKind};
use crate::error::FormatError;
use crate::isomme::IsoError;
use crate::numbers::fmt_f64;
use crate::output::display_name;
use crate::uds::UdsError;
use nap_core::decimal::UniformTimes;
use nap_core::filter::FilterError;
use std::io::{BufRead, Read};
use thiserror::Error;

/// One channel: its values and what its file says about them.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// Display name of the file (`FILE:COL` for a column).
    pub name: String,
    /// The values, in the file's unit (UDS values widened exactly from
    /// single precision; text values as parsed).
    pub values: Vec<f64>,
    /// When the samples were taken.
    pub timing: Timing,
    /// The file's format and what it says of the unit.
    pub source: Source,
}

/// When a channel's samples were taken, as far as its file says.
#[derive(Debug, Clone, PartialEq)]
pub enum Timing {
    /// The file says nothing (an ASCII list): the caller gives the
    /// interval, and the channel shares the time base of the others.
    Unstated,
    /// Uniformly: sample `k` at `first + k * interval`, as the file states
    /// them (UDS: `NFP * DEL` and DEL).
    Uniform(UniformTimes),
    /// Each sample's time, read with it (a 7-column file's `t` column): one
    /// time per value.
    Column(Vec<f64>),
}

/// Where a channel came from: the format, and what the file states about
/// its unit and time base (for conversions and messages).
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// A bare list of numbers.
    Ascii,
    /// A UDS-1992 file: its YUNITS (trimmed) and its first point NFP.
    Uds {
        /// The unit as the file spells it.
        yunits: String,
        /// Index of the first point.
        nfp: i64,
    },
    /// Column `column` (1..=6: ax ay az wdotx wdoty wdotz) of a 7-column
    /// experimental file, in the format's in/s^2 or rad/s^2.
    SevenColumn {
        /// Index into `t ax ay az wdotx wdoty wdotz`.
        column: usize,
    },
    /// An ISO-MME channel: its code and its `Unit`.
    IsoMme {
        /// `Channel code` as written.
        code: String,
        /// `Unit`, parsed.
        unit: Unit,
        /// `Unit` as written.
        unit_text: String,
    },
    /// A column of a delimited file with a header row: no unit.
    Delimited {
        /// The column's header.
        header: String,
        /// Its 1-based number.
        index: usize,
    },
}

impl Source {
    /// The format, for messages: `ASCII`, `UDS`, `7-column`, `ISO-MME`,
    /// `CSV`.
    pub fn kind(&self) -> &'static str {
        match self {
            Source::Ascii => "ASCII",
            Source::Uds { .. } => "UDS",
            Source::SevenColumn { .. } => "7-column",
            Source::IsoMme { .. } => "ISO-MME",
            Source::Delimited { .. } => "CSV",
        }
    }

    /// Whether the file states no unit (ASCII, a CSV column): the caller's
    /// unit applies.
    pub fn is_unitless(&self) -> bool {
        matches!(self, Source::Ascii | Source::Delimited { .. })
    }

    /// The unit as the file states it, and the name of the field that
    /// states it: `("YUNITS", "G'S")`. `None` for a file that states none.
    pub fn stated_unit(&self) -> Option<(&'static str, &str)> {
        match self {
            Source::Uds { yunits, .. } => Some(("YUNITS", yunits)),
            Source::IsoMme { unit_text, .. } => Some(("Unit", unit_text)),
            Source::Ascii | Source::SevenColumn { .. } | Source::Delimited { .. } => None,
        }
    }

    /// What the file calls its sample interval, for messages (`DEL`,
    /// `Sampling interval`).
    pub fn interval_field(&self) -> &'static str {
        match self {
            Source::Uds { .. } => "DEL",
            Source::IsoMme { .. } => "Sampling interval",
            Source::Ascii | Source::SevenColumn { .. } | Source::Delimited { .. } => "interval",
        }
    }

    /// How the file states an interval, for messages: `DEL 0.0001 s`.
    pub fn describe_interval(&self, dt: f64) -> String {
        format!("{} {dt} s", self.interval_field())
    }

    /// How the file states its first time, for messages:
    /// `NFP -5 (-0.0005 s)`.
    pub fn describe_start(&self, t0: f64) -> String {
        match self {
            Source::Uds { nfp, .. } => format!("NFP {nfp} ({t0} s)"),
            Source::IsoMme { .. } => format!("Time of first sample {t0} s"),
            Source::Ascii | Source::SevenColumn { .. } | Source::Delimited { .. } => {
                format!("first sample at {t0} s")
            }
        }
    }

    /// One line of provenance: `UDS, YUNITS G'S` (`... ignored` when the
    /// unit is overridden), `ASCII` or `ASCII, g` (with the unit it was
    /// read in, if the caller names it), `7-column, in/s^2`, `ISO-MME
    /// 11HEADCG00H3ACX0, Unit g`, `CSV column #2 "a0x", g`.
    pub fn describe(&self, ignore_units: bool, ascii_unit: Option<&str>) -> String {
        match (self, ascii_unit) {
            (Source::SevenColumn { column }, _) => {
                format!(
                    "7-column, {}",
                    if *column <= 3 { "in/s^2" } else { "rad/s^2" }
                )
            }
            (
                Source::IsoMme {
                    code, unit_text, ..
                },
                _,
            ) => format!(
                "ISO-MME {code}, Unit {unit_text}{}",
                if ignore_units { " ignored" } else { "" }
            ),
            (Source::Delimited { header, index }, u) => match u {
                Some(u) => format!("CSV column #{index} {header:?}, {u}"),
                None => format!("CSV column #{index} {header:?}"),
            },
            (Source::Uds { yunits, .. }, _) if ignore_units => {
                format!("UDS, YUNITS {yunits} ignored")
            }
            (Source::Uds { yunits, .. }, _) => format!("UDS, YUNITS {yunits}"),
            (Source::Ascii, None) => "ASCII".to_string(),
            (Source::Ascii, Some(u)) => format!("ASCII, {u}"),
        }
    }
}

/// An error reading a channel file or lining channels up.
#[derive(Debug, Error)]
pub enum ChannelError {
    /// A 7-column file's column that is not a linear acceleration, where
    /// one is wanted.
    #[error(
        "{name}: an accelerometer channel is a linear acceleration: give the column ax, ay \
         or az"
    )]
    NotLinearColumn {
        /// The channel (`FILE:wdotx`).
        name: String,
    },
    /// A 7-column file's linear column where an angular acceleration is
    /// wanted.
    #[error("{name}: an angular channel is an angular acceleration: give the column wdotx, wdoty or wdotz")]
    NotAngularColumn {
        /// The channel (`FILE:ax`).
        name: String,
    },
    /// A 7-column file without samples.
    #[error("{name}: no samples")]
    NoSamples {
        /// The file.
        name: String,
    },
    /// A 7-column file named as a whole channel (it would be read as one
    /// long channel of all its numbers).
    #[error(
        "{name} looks like a 7-column file (t ax ay az wdotx wdoty wdotz): give \
         {name}:ax, {name}:ay or {name}:az (or wdotx, wdoty, wdotz)"
    )]
    SevenColumnFile {
        /// The file.
        name: String,
    },
    /// The time column of a 7-column file named as a channel.
    #[error("{name}:t: the time column is not a channel; give ax, ay, az, wdotx, wdoty or wdotz")]
    TimeColumn {
        /// The file.
        name: String,
    },
    /// A column a 7-column file does not have.
    #[error(
        "{name}: a 7-column file has no column {column}; its columns are t ax ay az wdotx \
         wdoty wdotz (or #1 to #7)"
    )]
    NoSevenColumn {
        /// The file.
        name: String,
        /// The column asked for (`"bx"`, `#9`).
        column: String,
    },
    /// A file with a header row of columns named as a whole channel.
    #[error(
        "{name} has a header row of columns ({columns}): give {name}:NAME (a column's \
         header) or {name}:#K (its number, 1-based)"
    )]
    NeedsColumn {
        /// The file.
        name: String,
        /// The header row, as found (cut).
        columns: String,
    },
    /// A column asked of a file that holds a single channel.
    #[error("{name}: {kind} holds one channel and no columns: give {name} without :{column}")]
    NoColumns {
        /// The file.
        name: String,
        /// What the file is (`a UDS-1992 file`).
        kind: &'static str,
        /// The column asked for.
        column: String,
    },
    /// A file of another tool given as a channel.
    #[error(
        "{name} is {}, not a channel: {}",
        .kind.describe(),
        .kind.read_by().unwrap_or("no tool of the toolchain reads it")
    )]
    WrongKind {
        /// The file.
        name: String,
        /// What it is.
        kind: FileKind,
    },
    /// An ISO-MME test or listing file given as one channel.
    #[error(
        "{name} is {what}, not one channel: give {name}:CODE (a 16-character channel code) \
         or the channel file (Channel/TEST.001)"
    )]
    IsoNotChannel {
        /// The file.
        name: String,
        /// What it is.
        what: &'static str,
    },
    /// A spec that names no channel.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// stdin named twice as a whole channel, or as a whole channel and as
    /// columns: it can be read once.
    #[error(
        "`-` (stdin) can feed one whole channel, or columns of one file (`-:ax -:ay ...`), \
         not both and not twice"
    )]
    StdinTwice,
    /// An ISO-MME test or channel that cannot be read (names the file and
    /// line).
    #[error(transparent)]
    Iso(#[from] IsoError),
    /// A delimited file that cannot be read (names the file, line and
    /// column).
    #[error(transparent)]
    Delimited(#[from] DelimitedError),
    /// A file that changed between the pass that checked it and the pass
    /// that streams it.
    #[error("{name} changed while it was read: it had {before} samples, now {now}")]
    Changed {
        /// The file.
        name: String,
        /// Samples when it was checked.
        before: usize,
        /// Samples read now (at least).
        now: usize,
    },
    /// A time column whose stamps are not equally spaced.
    #[error(
        "{label}: {name}: sample {index} is at {} s, {} intervals off the equally spaced times \
         from {} s every {} s",
        fmt_f64(*.time), .off, fmt_f64(*.first), fmt_f64(*.interval)
    )]
    ColumnNotUniform {
        /// The channel's role.
        label: String,
        /// Its file.
        name: String,
        /// 0-based sample index.
        index: usize,
        /// Its time.
        time: f64,
        /// How far off, in intervals (`0.300`).
        off: String,
        /// The first time.
        first: f64,
        /// The interval.
        interval: f64,
    },
    /// The zero-offset correction or the CFC filter refused a channel.
    #[error("{label}: {name}: {error}")]
    Filter {
        /// The channel's role.
        label: String,
        /// Its file.
        name: String,
        /// What the filter said.
        error: FilterError,
    },
    /// A text channel that cannot be read (names `file:line`).
    #[error(transparent)]
    Format(#[from] FormatError),
    /// A UDS-1992 file that cannot be read (names the file and byte).
    #[error(transparent)]
    Uds(#[from] UdsError),
    /// The file cannot be opened (missing, a directory, no permission).
    #[error("{name}: {error}")]
    Open {
        /// The file.
        name: String,
        /// What the operating system said. Not a `source`: it is already in
        /// the message, and an error chain would print it twice.
        error: std::io::Error,
    },
    /// A file of a channel role that cannot be read whole.
    #[error("{label}: cannot read {name}: {error}")]
    Read {
        /// The channel's role.
        label: String,
        /// The file.
        name: String,
        /// What the operating system said (in the message, so not a
        /// `source`).
        error: std::io::Error,
    },
    /// An error of the channel of a role.
    #[error("{label}: {error}")]
    Labelled {
        /// The channel's role.
        label: String,
        /// What went wrong (in the message, so not a `source`).
        error: Box<ChannelError>,
    },
    /// A UDS file that reads but that a channel cannot be made of.
    #[error("{name}: {field} {found}: {why}")]
    Unsupported {
        /// The file.
        name: String,
        /// The curve-header field at fault.
        field: &'static str,
        /// Its value.
        found: String,
        /// Why it cannot be used.
        why: &'static str,
    },
    /// A stated unit not in the table of [`Unit::parse_yunits`].
    #[error(
        "{name}: {field} {unit:?} is not a unit of acceleration this tool knows \
         (G'S, IN/SEC**2, FT/SEC**2, M/SEC**2, CM/SEC**2, MM/SEC**2, RADIANS/SEC**2, \
         DEG/SEC**2)"
    )]
    UnknownUnit {
        /// The file.
        name: String,
        /// The field that states it (`YUNITS`).
        field: &'static str,
        /// The unit as found.
        unit: String,
    },
    /// A channel whose unit measures the other quantity.
    #[error(
        "{label}: {name}: {field} {unit:?} is {}, but {label} is {}",
        .found.describe(), .want.describe()
    )]
    WrongQuantity {
        /// The channel's role (e.g. `--gdotx`).
        label: String,
        /// The file.
        name: String,
        /// The field that states the unit (`YUNITS`).
        field: &'static str,
        /// The unit as found.
        unit: String,
        /// What the unit measures.
        found: Quantity,
        /// What the channel must measure.
        want: Quantity,
    },
    /// A value that overflows when converted or scaled.
    #[error(
        "{name}: sample {index}: {} {unit} is beyond the range of f64 in {target}",
        crate::numbers::fmt_f64(*.value)
    )]
    Overflow {
        /// The file.
        name: String,
        /// 0-based sample index.
        index: usize,
        /// The value read.
        value: f64,
        /// What it was taken to be in (e.g. `g`, `rad/s^2 x 1000`).
        unit: String,
        /// The toolchain unit it overflowed in.
        target: &'static str,
    },
    /// No sample interval anywhere.
    #[error("no sample interval: ASCII channels carry none")]
    NoInterval,
    /// No channel and no sample count.
    #[error("no channel given, so no record length")]
    NoLength,
    /// The sample interval given and a channel's stated one disagree.
    #[error("the sample interval given, {given} s, disagrees with {label}: {name}: {stated}")]
    IntervalDisagrees {
        /// The interval given.
        given: f64,
        /// The channel's role.
        label: String,
        /// The file.
        name: String,
        /// What the file states, e.g. `DEL 0.0001 s`.
        stated: String,
    },
    /// Two channels that disagree in sample interval or first time.
    #[error("{a_label} and {b_label} {what}: {a}, {b}")]
    Disagree {
        /// First channel's role.
        a_label: String,
        /// Second channel's role.
        b_label: String,
        /// What differs (`are sampled differently`, `start at different times`).
        what: &'static str,
        /// What the first channel's file says, e.g. `a.uds: DEL 0.0001 s`.
        a: String,
        /// What the second channel's file says.
        b: String,
    },
    /// Channels of different lengths and no truncation asked for.
    #[error("the channels differ in length: {list}")]
    LengthMismatch {
        /// Every channel as `label (file): N samples`.
        list: String,
    },
    /// A truncation longer than a channel.
    #[error("{label}: {name} has only {len} samples, fewer than the {want} asked for")]
    TooShort {
        /// The channel's role.
        label: String,
        /// Its file.
        name: String,
        /// Its length.
        len: usize,
        /// The length asked for.
        want: usize,
    },
    /// Two time columns that disagree.
    #[error(
        "{a_label} and {b_label} have different time columns: {a_name}: sample {index} at {} s, \
         {b_name}: at {} s",
        fmt_f64(*.a_time), fmt_f64(*.b_time)
    )]
    TimeColumnsDiffer {
        /// The channel whose column differs.
        a_label: String,
        /// Its file.
        a_name: String,
        /// The channel whose column gives the times.
        b_label: String,
        /// Its file.
        b_name: String,
        /// The first sample where they differ.
        index: usize,
        /// Its time in the first.
        a_time: f64,
        /// Its time in the second.
        b_time: f64,
    },
    /// A time column whose step is not the interval of the other channels.
    #[error(
        "{label}: {name}: the time column steps {} s, but {from} is {} s",
        fmt_f64(*.step), fmt_f64(*.interval)
    )]
    ColumnStep {
        /// The channel.
        label: String,
        /// Its file.
        name: String,
        /// The column's mean step.
        step: f64,
        /// The interval it should have.
        interval: f64,
        /// Where that interval comes from.
        from: IntervalFrom,
    },
    /// A time column that starts elsewhere than the stated time base.
    #[error(
        "{label}: {name}: the time column starts at {} s, the {kind} channels at {} s",
        fmt_f64(*.start), fmt_f64(*.base)
    )]
    ColumnStart {
        /// The channel.
        label: String,
        /// Its file.
        name: String,
        /// The column's first time.
        start: f64,
        /// The format of the channels that state the time base (`UDS`).
        kind: &'static str,
        /// Their first time.
        base: f64,
    },
}

impl Channel {
    /// The number of samples.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// Whether the channel has no samples (no reader yields one).
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// The values in the toolchain's unit of `want`, times `scale`.
    ///
    /// A channel whose file states no unit (ASCII, a CSV column) is taken
    /// to be in `ascii_unit`. A stated unit (UDS YUNITS, ISO-MME `Unit`)
    /// must be a known unit of `want`'s quantity, unless `ignore_units`,
    /// which takes the values to be in `ascii_unit` too (Section 5.4 fed
    /// linear head data, in G's, to the angular inputs). A 7-column column
    /// is in/s^2 or rad/s^2 by its format. `label` names the channel's role
    /// in messages. A value that overflows is an error.
    pub fn values_in(
        &self,
        label: &str,
        want: Quantity,
        ascii_unit: Unit,
        ignore_units: bool,
        scale: f64,
    ) -> Result<Vec<f64>, ChannelError> {
        let unit = source_unit(
            &self.source,
            &self.name,
            label,
            want,
            ascii_unit,
            ignore_units,
        )?;
        let mut out = Vec::with_capacity(self.values.len());
        convert_into(&self.values, unit, scale, &self.name, 0, &mut out)?;
        Ok(out)
    }

    /// What lining up needs to know of the channel ([`time_base_of`]), for
    /// a caller that will use its first `samples` samples.
    pub fn summary(&self, samples: Option<usize>) -> Summary<'_> {
        let timing = match &self.timing {
            Timing::Unstated => StreamTiming::Unstated,
            Timing::Uniform(t) => StreamTiming::Uniform(*t),
            Timing::Column(t) => {
                let used = samples.map_or(t.len(), |n| n.min(t.len()));
                StreamTiming::Column {
                    first: t.first().copied().unwrap_or(0.0),
                    end: t.get(used.saturating_sub(1)).copied().unwrap_or(0.0),
                }
            }
        };
        Summary {
            name: &self.name,
            source: &self.source,
            len: self.values.len(),
            timing,
        }
    }
}

/// The unit of a channel's values, for the role `label` that wants `want`
/// (see [`Channel::values_in`]).
pub fn source_unit(
    source: &Source,
    name: &str,
    label: &str,
    want: Quantity,
    ascii_unit: Unit,
    ignore_units: bool,
) -> Result<Unit, ChannelError> {
    let wrong = |field: &'static str, unit: &str, found: Quantity| ChannelError::WrongQuantity {
        label: label.to_string(),
        name: name.to_string(),
        field,
        unit: unit.to_string(),
        found,
        want,
    };
    let unit = match source {
        // The format fixes the unit: neither the caller's nor ignoring
        // applies.
        Source::SevenColumn { column } => {
            let unit = if *column <= 3 {
                Unit::IN_S2
            } else {
                Unit::RAD_S2
            };
            if unit.quantity != want {
                return Err(match want {
                    Quantity::Linear => ChannelError::NotLinearColumn {
                        name: name.to_string(),
                    },
                    _ => ChannelError::NotAngularColumn {
                        name: name.to_string(),
                    },
                });
            }
            return Ok(unit);
        }
        _ if ignore_units || source.is_unitless() => ascii_unit,
        Source::Uds { yunits, .. } => {
            let unit = Unit::parse_yunits(yunits).ok_or_else(|| ChannelError::UnknownUnit {
                name: name.to_string(),
                field: "YUNITS",
                unit: yunits.clone(),
            })?;
            if unit.quantity != want {
                return Err(wrong("YUNITS", yunits, unit.quantity));
            }
            unit
        }
        Source::IsoMme {
            unit, unit_text, ..
        } => {
            let unit = *unit;
            if unit.quantity != want {
                return Err(wrong("Unit", unit_text, unit.quantity));
            }
            unit
        }
        Source::Ascii | Source::Delimited { .. } => ascii_unit,
    };
    Ok(unit)
}

/// Appends `values` (a chunk that starts at sample `offset` of the channel
/// `name`) to `out` in the toolchain's unit, times `scale`; a value that
/// overflows is an error naming its sample.
pub fn convert_into(
    values: &[f64],
    unit: Unit,
    scale: f64,
    name: &str,
    offset: usize,
    out: &mut Vec<f64>,
) -> Result<(), ChannelError> {
    out.reserve(values.len());
    for (k, &value) in values.iter().enumerate() {
        let v = unit.to_toolchain(value) * scale;
        if !v.is_finite() {
            let shown = if scale == 1.0 {
                unit.name.to_string()
            } else {
                format!("{} x {scale}", unit.name)
            };
            return Err(ChannelError::Overflow {
                name: name.to_string(),
                index: offset + k,
                value,
                unit: shown,
                target: unit.quantity.unit_name(),
            });
        }
        out.push(v);
    }
    Ok(())
}

/// Reads a channel from `r` (called `name` in messages), of whichever kind
/// [`detect`](crate::detect::detect) finds: UDS-1992, an ISO-MME channel file (on an implicit time
/// base: an explicit one needs its test), else ASCII. A file of another
/// kind (a 7-column file, a CSV with a header row, a trace, ...) is refused
/// with what it is. For bytes in hand; files and specs open with
/// [`open_spec`].
pub fn read_channel<R: BufRead + Send>(mut r: R, name: &str) -> Result<Channel, ChannelError> {
    let head = read_head_data(&mut r).map_err(|e| FormatError::io(name, e))?;
    let rest: Box<dyn BufRead + Send + '_> = Box::new(std::io::Cursor::new(head.clone()).chain(r));
    open::read_once(rest, &head, name, &ReadOptions::default())
}

/// Reads the channel file at `path` (`-` is stdin).
pub fn read_channel_path(path: &str) -> Result<Channel, ChannelError> {
    let name = display_name(path, true);
    let r = open_spec(path, &ReadOptions::default()).map_err(|e| match e {
        ChannelError::Spec(SpecError {
            kind: SpecErrorKind::NoSuchFile { error, .. },
            ..
        }) => ChannelError::Open { name, error },
        other => other,
    })?;
    r.into_channel()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::detect;
    use proptest::prelude::*;

    #[test]
    fn the_seven_column_rule_reads_the_first_data_line() {
        let text = b"# t ax ay az wdotx wdoty wdotz\n0 1 2 3 4 5 6\n0.5 7 8 9 10 11 12\n";
        assert_eq!(detect(text), FileKind::SevenColumn);
        assert_ne!(detect(b"1 2 3\n4 5 6\n"), FileKind::SevenColumn);
    }

    #[test]
    fn provenance_says_the_format_and_unit() {
        let uds = Source::Uds {
            yunits: "G'S".into(),
            nfp: 0,
        };
        assert_eq!(uds.describe(false, None), "UDS, YUNITS G'S");
        assert_eq!(uds.describe(true, Some("g")), "UDS, YUNITS G'S ignored");
        assert_eq!(Source::Ascii.describe(false, None), "ASCII");
        assert_eq!(Source::Ascii.describe(true, Some("g")), "ASCII, g");
        assert_eq!(
            Source::SevenColumn { column: 1 }.describe(true, Some("g")),
            "7-column, in/s^2"
        );
        assert_eq!(uds.describe_interval(0.0001), "DEL 0.0001 s");
        assert_eq!(uds.describe_start(-0.0005), "NFP 0 (-0.0005 s)");
    }

    #[test]
    fn overflow_on_conversion_is_an_error() {
        let c = read_channel("1e308\n".as_bytes(), "big").unwrap();
        assert_eq!(
            c.values_in("--qdotx", Quantity::Linear, Unit::G, false, 1.0)
                .unwrap_err()
                .to_string(),
            "big: sample 0: 1e308 g is beyond the range of f64 in in/s^2"
        );
    }

    #[test]
    fn a_seven_column_column_is_in_inches_per_second_squared() {
        let text = b"0 1 2 3 4 5 6\n0.5 7 8 9 10 11 12\n";
        let c = read_seven_column(text, "s.txt", 1).unwrap();
        // Neither the unit given for ASCII channels nor `ignore_units`
        // applies: the format fixes the unit.
        for ignore in [false, true] {
            assert_eq!(
                c.values_in("--a0x", Quantity::Linear, Unit::G, ignore, 1.0)
                    .unwrap(),
                vec![1.0, 7.0]
            );
        }
    }

    proptest! {
        #[test]
        fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..600),
                                    uds in any::<bool>()) {
            let mut b = bytes;
            if uds {
                // Give the UDS reader a go at the rest of the bytes.
                b.splice(0..0, b"UDS-1992    ".iter().copied());
            }
            if let Err(e) = read_channel(&b[..], "fuzz") {
                prop_assert!(e.to_string().starts_with("fuzz"), "{}", e);
            }
        }
    }
}
