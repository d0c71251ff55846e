//! Channel files: one measured signal per file, the inputs of expfile (the
//! report's EXPERFILE, Appendix J) and nap9.
//!
//! Two kinds are read, told apart by their first bytes:
//!
//! * **ASCII**: one or more numbers per line, blank- and/or comma-separated,
//!   as the report's UDS2ASCII wrote them (`FORMAT(1X,6(G12.5,1X))`, six per
//!   line, the last line shorter) or one per line as NHTSA's UDSConv and our
//!   `uds2ascii` write them. Blank lines and `#`/`*` comment lines are
//!   skipped. The file carries no time and no unit: the caller supplies both.
//!   Strict as every reader here: a word, NaN, an infinity or `1e400` is an
//!   error naming `file:line`.
//! * **UDS-1992** (the file opens with the `UDS-1992` tag; see [`crate::uds`]):
//!   values, sample interval DEL, first point NFP (sample `k` at
//!   `(NFP + k) * DEL` seconds) and units YUNITS come from the file.
//!
//! [`Unit`] converts units to the toolchain's in/s^2 and rad/s^2, and
//! [`time_base`] lines several channels up on one time base (equal lengths,
//! equal intervals and first times, optional truncation and decimation),
//! giving each output sample's time exactly as a decimal product, so that
//! sample 3 of a 0.0001 s record is at 0.0003 s, not 0.00030000000000000003.

use crate::error::{quote, FormatError, ParseError};
use crate::experimental::{ExperimentalReader, EXPERIMENTAL_NAMES};
use crate::numbers::{is_comment_or_blank, parse_f64, tokens, LineReader};
use crate::output::{display_name, open_input};
use crate::uds::{read_uds, UdsError, UdsFile};
use nap_core::constants::G;
use nap_core::Vec6;
use std::io::{BufRead, Read};
use thiserror::Error;

/// Relative difference within which a sample interval given on the command
/// line and a UDS file's DEL count as the same: DEL is single precision,
/// good to about 6e-8, and a user types it to a few digits.
pub const DT_TOLERANCE: f64 = 1e-6;

/// The tag a UDS-1992 file opens with (blank padded to 12 bytes).
const UDS_TAG: &[u8] = b"UDS-1992";

/// What a channel measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Linear acceleration (the toolchain's unit: in/s^2).
    Linear,
    /// Angular acceleration (the toolchain's unit: rad/s^2).
    Angular,
}

impl Quantity {
    /// The quantity and its toolchain unit, for messages.
    pub fn describe(self) -> &'static str {
        match self {
            Quantity::Linear => "a linear acceleration (in/s^2)",
            Quantity::Angular => "an angular acceleration (rad/s^2)",
        }
    }
}

/// A unit of acceleration and how to convert it to the toolchain's unit:
/// `value * mul / div`. Kept as a fraction so that each conversion is the
/// one the unit is defined by (g is 386.089 in/s^2, the report's GC; an inch
/// is 0.0254 m exactly), each rounded once, and so that the unit of the
/// toolchain itself (`mul = div = 1`) returns every value bit-identical.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// What the unit measures.
    pub quantity: Quantity,
    /// The unit's canonical spelling, for messages and provenance.
    pub name: &'static str,
    /// Multiplier to the toolchain's unit.
    pub mul: f64,
    /// Divisor to the toolchain's unit.
    pub div: f64,
}

impl Unit {
    /// Standard gravity: x 386.089 to in/s^2 (EXPERFILE's GC).
    pub const G: Unit = Unit::linear("g", G, 1.0);
    /// in/s^2, the toolchain's linear unit.
    pub const IN_S2: Unit = Unit::linear("in/s^2", 1.0, 1.0);
    /// ft/s^2: x 12.
    pub const FT_S2: Unit = Unit::linear("ft/s^2", 12.0, 1.0);
    /// m/s^2: / 0.0254.
    pub const M_S2: Unit = Unit::linear("m/s^2", 1.0, 0.0254);
    /// cm/s^2: / 2.54.
    pub const CM_S2: Unit = Unit::linear("cm/s^2", 1.0, 2.54);
    /// mm/s^2: / 25.4.
    pub const MM_S2: Unit = Unit::linear("mm/s^2", 1.0, 25.4);
    /// rad/s^2, the toolchain's angular unit.
    pub const RAD_S2: Unit = Unit::angular("rad/s^2", 1.0, 1.0);
    /// deg/s^2: x pi / 180.
    pub const DEG_S2: Unit = Unit::angular("deg/s^2", std::f64::consts::PI, 180.0);

    const fn linear(name: &'static str, mul: f64, div: f64) -> Unit {
        Unit {
            quantity: Quantity::Linear,
            name,
            mul,
            div,
        }
    }

    const fn angular(name: &'static str, mul: f64, div: f64) -> Unit {
        Unit {
            quantity: Quantity::Angular,
            name,
            mul,
            div,
        }
    }

    /// The unit a UDS YUNITS field (or a user) spells `text`, or `None`.
    ///
    /// Case and blanks do not matter; `SEC`/`SECONDS` may stand for `S`,
    /// `**2`, `^2` or `/S/S` for the square, and the long names of the
    /// lengths and angles for their symbols. The table:
    ///
    /// | spellings (e.g.)                              | unit    | to toolchain |
    /// |-----------------------------------------------|---------|--------------|
    /// | `G'S`, `G`, `GS`                              | g       | x 386.089    |
    /// | `IN/SEC**2`, `IN/S^2`, `INCHES/SEC**2`        | in/s^2  | x 1          |
    /// | `FT/SEC**2`, `FEET/SEC**2`                    | ft/s^2  | x 12         |
    /// | `M/SEC**2`, `M/S**2`, `METERS/SEC**2`         | m/s^2   | / 0.0254     |
    /// | `CM/SEC**2`                                   | cm/s^2  | / 2.54       |
    /// | `MM/SEC**2`                                   | mm/s^2  | / 25.4       |
    /// | `RADIANS/SEC**2`, `RAD/SEC**2`, `R/S**2`      | rad/s^2 | x 1          |
    /// | `DEG/SEC**2`, `DEGREES/SEC**2`                | deg/s^2 | x pi / 180   |
    ///
    /// ```
    /// use nap_io::channels::Unit;
    /// assert_eq!(Unit::parse("G'S"), Some(Unit::G));
    /// assert_eq!(Unit::parse("RADIANS/SEC**2"), Some(Unit::RAD_S2));
    /// assert_eq!(Unit::parse(" m/s^2 "), Some(Unit::M_S2));
    /// assert_eq!(Unit::parse("RADIANS/SEC"), None); // a velocity
    /// ```
    pub fn parse(text: &str) -> Option<Unit> {
        let mut s: String = text
            .chars()
            .filter(|c| !c.is_whitespace() && !matches!(c, '(' | ')'))
            .collect::<String>()
            .to_ascii_uppercase();
        // Longest spellings first, so that `SECONDS` is not read as `SEC`
        // followed by `ONDS`.
        for (long, short) in [
            ("**2", "2"),
            ("^2", "2"),
            ("SECONDS", "S"),
            ("SECOND", "S"),
            ("SEC", "S"),
            ("RADIANS", "RAD"),
            ("RADIAN", "RAD"),
            ("DEGREES", "DEG"),
            ("DEGREE", "DEG"),
            ("METERS", "M"),
            ("METRES", "M"),
            ("METER", "M"),
            ("METRE", "M"),
            ("INCHES", "IN"),
            ("INCH", "IN"),
            ("FEET", "FT"),
            ("FOOT", "FT"),
        ] {
            s = s.replace(long, short);
        }
        // `M/S/S` is `M/S2`; only at the end, so that `INCHES/S2` stays.
        if let Some(stem) = s.strip_suffix("/S/S") {
            s = format!("{stem}/S2");
        }
        let unit = match s.as_str() {
            "G'S" | "G" | "GS" | "G'" => Unit::G,
            "IN/S2" => Unit::IN_S2,
            "FT/S2" => Unit::FT_S2,
            "M/S2" => Unit::M_S2,
            "CM/S2" => Unit::CM_S2,
            "MM/S2" => Unit::MM_S2,
            "RAD/S2" | "R/S2" => Unit::RAD_S2,
            "DEG/S2" => Unit::DEG_S2,
            _ => return None,
        };
        Some(unit)
    }

    /// `v` in the toolchain's unit.
    #[inline]
    pub fn convert(&self, v: f64) -> f64 {
        v * self.mul / self.div
    }
}

/// An error reading a channel file or lining channels up.
#[derive(Debug, Error)]
pub enum ChannelError {
    /// A 7-column file's column that is not a linear acceleration.
    #[error(
        "{name}:{column}: an accelerometer channel is a linear acceleration: give the \
         column ax, ay or az"
    )]
    NotLinearColumn {
        /// The file.
        name: String,
        /// The column asked for.
        column: &'static str,
    },
    /// A 7-column file without samples.
    #[error("{name}: no samples")]
    NoSamples {
        /// The file.
        name: String,
    },
    /// An ASCII channel that cannot be read (names `file:line`).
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
    /// YUNITS not in the table of [`Unit::parse`].
    #[error(
        "{name}: YUNITS {unit:?} is not a unit of acceleration this tool knows \
         (G'S, IN/SEC**2, FT/SEC**2, M/SEC**2, CM/SEC**2, MM/SEC**2, RADIANS/SEC**2, \
         DEG/SEC**2); give --ignore-yunits to take the values as they are"
    )]
    UnknownUnit {
        /// The file.
        name: String,
        /// YUNITS as found.
        unit: String,
    },
    /// A channel whose unit measures the other quantity.
    #[error(
        "{label}: {name}: YUNITS {unit:?} is {}, but {label} is {}; give \
         --ignore-yunits to take the values as they are",
        .found.describe(), .want.describe()
    )]
    WrongQuantity {
        /// The channel's role (e.g. `--gdotx`).
        label: String,
        /// The file.
        name: String,
        /// YUNITS as found.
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
    #[error("no sample interval: ASCII channels carry none; give --dt")]
    NoInterval,
    /// No channel and no sample count.
    #[error("no channel given, so no record length: give at least one channel, or --samples N")]
    NoLength,
    /// The sample interval given and a UDS file's DEL disagree.
    #[error("--dt {given} s disagrees with {label}: {name}: DEL {del} s")]
    IntervalDisagrees {
        /// The interval given.
        given: f64,
        /// The channel's role.
        label: String,
        /// The file.
        name: String,
        /// Its DEL.
        del: f64,
    },
    /// Two UDS channels that disagree in sample interval or first time.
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
    #[error("the channels differ in length: {list}; give --samples N to use the first N of each")]
    LengthMismatch {
        /// Every channel as `label (file): N samples`.
        list: String,
    },
    /// A truncation longer than a channel.
    #[error("--samples {want}: {label}: {name} has only {len} samples")]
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
}

/// One channel: its values and what its file says about them.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// Display name of the file.
    pub name: String,
    /// The values, in the file's unit (UDS values widened exactly from
    /// single precision; ASCII values as parsed).
    pub values: Vec<f64>,
    /// Sample interval in seconds (UDS DEL), `None` for ASCII.
    pub dt: Option<f64>,
    /// Time of the first sample in seconds (UDS NFP * DEL), `None` for ASCII.
    pub t0: Option<f64>,
    /// Index of the first sample on its time base (UDS NFP), `None` for ASCII.
    pub first_index: Option<i64>,
    /// The unit as the file spells it (UDS YUNITS), `None` for ASCII.
    pub units: Option<String>,
}

impl Channel {
    /// Whether the channel came from a UDS file (it knows its time base).
    pub fn is_uds(&self) -> bool {
        self.dt.is_some()
    }

    /// The values in the toolchain's unit of `want`, times `scale`.
    ///
    /// An ASCII channel is taken to be in `ascii_unit`. A UDS channel is in
    /// its YUNITS, which must be a known unit of `want`'s quantity, unless
    /// `ignore_units`, which takes it to be in `ascii_unit` too (Section 5.4
    /// fed linear head data, in G's, to the angular inputs). `label` names
    /// the channel's role in messages. A value that overflows is an error.
    pub fn values_in(
        &self,
        label: &str,
        want: Quantity,
        ascii_unit: Unit,
        ignore_units: bool,
        scale: f64,
    ) -> Result<Vec<f64>, ChannelError> {
        let unit = match &self.units {
            Some(text) if !ignore_units => {
                let unit = Unit::parse(text).ok_or_else(|| ChannelError::UnknownUnit {
                    name: self.name.clone(),
                    unit: text.clone(),
                })?;
                if unit.quantity != want {
                    return Err(ChannelError::WrongQuantity {
                        label: label.to_string(),
                        name: self.name.clone(),
                        unit: text.clone(),
                        found: unit.quantity,
                        want,
                    });
                }
                unit
            }
            _ => ascii_unit,
        };
        let mut out = Vec::with_capacity(self.values.len());
        for (index, &value) in self.values.iter().enumerate() {
            let v = unit.convert(value) * scale;
            if !v.is_finite() {
                let unit = if scale == 1.0 {
                    unit.name.to_string()
                } else {
                    format!("{} x {scale}", unit.name)
                };
                return Err(ChannelError::Overflow {
                    name: self.name.clone(),
                    index,
                    value,
                    unit,
                    target: match want {
                        Quantity::Linear => "in/s^2",
                        Quantity::Angular => "rad/s^2",
                    },
                });
            }
            out.push(v);
        }
        Ok(out)
    }
}

/// Reads the numbers of an ASCII channel (see the module docs); `name` is
/// for messages. A file without a single number is an error.
pub fn read_ascii<R: BufRead>(r: R, name: &str) -> Result<Vec<f64>, FormatError> {
    let mut lines = LineReader::new(r, name);
    let mut values = Vec::new();
    while lines.next_data_line()? {
        let line = lines.text();
        for (i, tok) in tokens(line).enumerate() {
            let tok = tok.map_err(|field| lines.error(ParseError::EmptyField { field }))?;
            match parse_f64(tok) {
                Ok(v) => values.push(v),
                // `uds2ascii --time` writes a `time,value` header: say what
                // to give instead of only "not a number".
                Err(_) if values.is_empty() && i == 0 && tok.eq_ignore_ascii_case("time") => {
                    return Err(lines.error(ParseError::Unexpected {
                        expected: "the numbers of one channel (uds2ascii without --time, \
                                   or the UDS file itself)"
                            .into(),
                        found: format!("a header row {:?}", quote(line.trim())),
                    }));
                }
                Err(e) => return Err(lines.error(e.at(i + 1, tok))),
            }
        }
    }
    if values.is_empty() {
        return Err(lines.error(ParseError::UnexpectedEof {
            expected: "the numbers of a channel".into(),
        }));
    }
    Ok(values)
}

/// Reads a channel from `r`: UDS-1992 if it opens with the tag (read whole,
/// as the format needs), else ASCII (streamed line by line, so a large
/// binary file is refused at its first overlong line, not read into memory).
pub fn read_channel<R: BufRead>(mut r: R, name: &str) -> Result<Channel, ChannelError> {
    let mut head = Vec::with_capacity(UDS_TAG.len());
    (&mut r)
        .take(UDS_TAG.len() as u64)
        .read_to_end(&mut head)
        .map_err(|e| FormatError::io(name, e))?;
    if head != UDS_TAG {
        let values = read_ascii(head.as_slice().chain(r), name)?;
        return Ok(Channel {
            name: name.to_string(),
            values,
            dt: None,
            t0: None,
            first_index: None,
            units: None,
        });
    }
    let mut bytes = head;
    r.read_to_end(&mut bytes)
        .map_err(|e| FormatError::io(name, e))?;
    uds_channel(read_uds(&bytes, name)?, name)
}

/// Reads the channel file at `path` (`-` is stdin).
pub fn read_channel_path(path: &str) -> Result<Channel, ChannelError> {
    let name = display_name(path, true);
    let r = open_input(path).map_err(|error| ChannelError::Open {
        name: name.clone(),
        error,
    })?;
    read_channel(r, &name)
}

/// A channel of a UDS file: a uniformly sampled `Y` channel in time, whose
/// values are not scaled.
pub fn uds_channel(file: UdsFile, name: &str) -> Result<Channel, ChannelError> {
    let c = &file.curve;
    let unsupported = |field, found: &str, why| ChannelError::Unsupported {
        name: name.to_string(),
        field,
        found: format!("{found:?}"),
        why,
    };
    if file.is_xy() {
        return Err(unsupported(
            "CHANFORM",
            &c.chanform,
            "an X-Y channel has no uniform sample interval; a channel must be `Y`",
        ));
    }
    if !matches!(
        c.xunits.trim().to_ascii_uppercase().as_str(),
        "SECONDS" | "SECOND" | "SEC" | "S"
    ) {
        return Err(unsupported(
            "XUNITS",
            &c.xunits,
            "the abscissa must be time in SECONDS",
        ));
    }
    // SCLFAC is 1.0 for unscaled data; what a scaled file means is not
    // documented well enough to apply, so it is refused rather than guessed.
    if !(c.sclfac == 0.0 || c.sclfac == 1.0) {
        return Err(unsupported(
            "SCLFAC",
            ryu::Buffer::new().format(c.sclfac),
            "scaled data are not supported (1.0 means unscaled)",
        ));
    }
    let dt = file.sample_interval(name)?;
    let first = i64::from(c.nfp);
    Ok(Channel {
        name: name.to_string(),
        dt: Some(dt),
        t0: Some(decimal_time(first, dt)),
        first_index: Some(first),
        units: Some(c.yunits.trim().to_string()),
        values: file.y,
    })
}

/// The common time base of a set of channels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeBase {
    /// Sample interval of the channels, in seconds.
    pub dt: f64,
    /// Index of the first sample (UDS NFP; 0 for ASCII), so that sample `i`
    /// of every channel is at `(first_index + i) * dt`.
    pub first_index: i64,
    /// Samples used of each channel (after truncation).
    pub len: usize,
    /// Keep every `every`-th sample (1: all).
    pub every: usize,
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

    /// The output time step, `every * dt`.
    pub fn step(&self) -> f64 {
        decimal_time(self.every as i64, self.dt)
    }

    /// The time of output sample `k`: `(first_index + k * every) * dt`,
    /// formed exactly in decimal from the shortest form of `dt` and rounded
    /// once (never accumulated, so a long record does not drift).
    #[inline]
    pub fn time(&self, k: usize) -> f64 {
        decimal_time(self.first_index + (k * self.every) as i64, self.dt)
    }
}

/// Powers of ten that are exact in f64.
const EXACT_POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// `n * dt` with `dt` read as the decimal of its shortest form, rounded once
/// to the nearest f64: `decimal_time(3, 0.0001)` is `0.0003`.
pub fn decimal_time(n: i64, dt: f64) -> f64 {
    if !dt.is_finite() {
        return n as f64 * dt;
    }
    let mut buf = ryu::Buffer::new();
    let s = buf.format_finite(dt);
    // ryu writes `0.0001`, `2.5e-5`, `10.0`: digits, a point, an exponent.
    let (digits, exp) = match s.split_once('e') {
        Some((d, e)) => (d, e.parse::<i32>().unwrap_or(0)),
        None => (s, 0),
    };
    let (int, frac) = digits.split_once('.').unwrap_or((digits, ""));
    let Ok(m) = format!("{int}{frac}").parse::<i128>() else {
        return n as f64 * dt;
    };
    let e = exp - frac.len() as i32;
    let p = i128::from(n) * m;
    // Fast path: an exact integer over an exact power of ten is one
    // correctly rounded division.
    if p.unsigned_abs() <= 1u128 << 53 && (-22..=0).contains(&e) {
        return p as f64 / EXACT_POW10[(-e) as usize];
    }
    format!("{p}e{e}").parse().unwrap_or(n as f64 * dt)
}

/// Lines up `channels` (each with the label of its role, e.g. `--qdotx`) on
/// one time base.
///
/// The interval is `dt` or the UDS channels' DEL (both given: they must
/// agree to [`DT_TOLERANCE`], and DEL is used); UDS channels must share DEL
/// and NFP, and ASCII channels are taken to share their time base (from 0
/// if there is no UDS channel). All channels must have the same length,
/// unless `samples` truncates them all to that many (more than a channel
/// has is an error). With no channel, `samples` gives the length.
pub fn time_base(
    channels: &[(&str, &Channel)],
    dt: Option<f64>,
    samples: Option<usize>,
    every: usize,
) -> Result<TimeBase, ChannelError> {
    let every = every.max(1);
    let uds: Vec<&(&str, &Channel)> = channels.iter().filter(|(_, c)| c.is_uds()).collect();
    let mut base_dt = dt;
    let mut first_index = 0;
    if let Some((a_label, a)) = uds.first() {
        let a_del = a.dt.unwrap_or_default();
        let a_nfp = a.first_index.unwrap_or_default();
        for (b_label, b) in &uds[1..] {
            let (b_del, b_nfp) = (b.dt.unwrap_or_default(), b.first_index.unwrap_or_default());
            let disagree = |what, a: String, b: String| ChannelError::Disagree {
                a_label: a_label.to_string(),
                b_label: b_label.to_string(),
                what,
                a,
                b,
            };
            if b_del != a_del {
                return Err(disagree(
                    "are sampled differently",
                    format!("{}: DEL {a_del} s", a.name),
                    format!("{}: DEL {b_del} s", b.name),
                ));
            }
            if b_nfp != a_nfp {
                let t0 = |c: &Channel| c.t0.unwrap_or_default();
                return Err(disagree(
                    "start at different times",
                    format!("{}: NFP {a_nfp} ({} s)", a.name, t0(a)),
                    format!("{}: NFP {b_nfp} ({} s)", b.name, t0(b)),
                ));
            }
        }
        if let Some(given) = dt {
            if (given - a_del).abs() > DT_TOLERANCE * a_del {
                return Err(ChannelError::IntervalDisagrees {
                    given,
                    label: a_label.to_string(),
                    name: a.name.clone(),
                    del: a_del,
                });
            }
        }
        base_dt = Some(a_del);
        first_index = a_nfp;
    }
    let dt = base_dt.ok_or(ChannelError::NoInterval)?;
    let len = match (samples, channels.first()) {
        (Some(want), _) => {
            if let Some((label, c)) = channels.iter().find(|(_, c)| c.values.len() < want) {
                return Err(ChannelError::TooShort {
                    label: label.to_string(),
                    name: c.name.clone(),
                    len: c.values.len(),
                    want,
                });
            }
            want
        }
        (None, None) => return Err(ChannelError::NoLength),
        (None, Some((_, first))) => {
            let n = first.values.len();
            if channels.iter().any(|(_, c)| c.values.len() != n) {
                let list = channels
                    .iter()
                    .map(|(label, c)| format!("{label} ({}): {}", c.name, c.values.len()))
                    .collect::<Vec<_>>()
                    .join(", ");
                return Err(ChannelError::LengthMismatch { list });
            }
            n
        }
    };
    Ok(TimeBase {
        dt,
        first_index,
        len,
        every,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::uds::{write_uds, NumForm};
    use proptest::prelude::*;

    fn ascii(text: &str) -> Result<Vec<f64>, FormatError> {
        read_ascii(text.as_bytes(), "ch.txt")
    }

    fn err(text: &str) -> String {
        ascii(text).unwrap_err().to_string()
    }

    #[test]
    fn ascii_reads_any_count_per_line_with_either_separator() {
        let t = "# uds2ascii\n* report\n\n  1.0000      2.5000     -3.0000      4.0000      5.0000      6.0000\n\
                 7,8\n9\n";
        assert_eq!(
            ascii(t).unwrap(),
            vec![1.0, 2.5, -3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
        );
        assert_eq!(ascii("1.5D+03\n.25\n").unwrap(), vec![1500.0, 0.25]);
    }

    #[test]
    fn ascii_errors_name_file_and_line() {
        assert_eq!(
            err("1 2\n3 NaN\n"),
            "ch.txt:2: field 2: expected a finite number, found \"NaN\""
        );
        assert_eq!(
            err("1\n\n1e400\n"),
            "ch.txt:3: field 1: expected a number within the range of f64, found \"1e400\""
        );
        assert_eq!(
            err("1 two\n"),
            "ch.txt:1: field 2: expected a number, found \"two\""
        );
        assert_eq!(
            err("1,,2\n"),
            "ch.txt:1: field 2: expected a number, found an empty field between separators"
        );
        assert_eq!(
            err("# only a comment\n"),
            "ch.txt:1: expected the numbers of a channel, found end of file"
        );
        assert_eq!(
            err(""),
            "ch.txt:1: expected the numbers of a channel, found end of file"
        );
        assert!(err("time,value\n0,1\n").starts_with(
            "ch.txt:1: expected the numbers of one channel (uds2ascii without --time"
        ));
        assert!(read_ascii(&b"1\n\xff\n"[..], "b")
            .unwrap_err()
            .to_string()
            .starts_with("b:2: "));
    }

    #[test]
    fn units_table() {
        let cases = [
            ("G'S", Unit::G),
            ("g", Unit::G),
            ("G's", Unit::G),
            ("IN/SEC**2", Unit::IN_S2),
            ("inches/sec^2", Unit::IN_S2),
            ("FT/SEC**2", Unit::FT_S2),
            ("M/SEC**2", Unit::M_S2),
            ("m/s/s", Unit::M_S2),
            ("METERS/SECOND**2", Unit::M_S2),
            ("CM/SEC**2", Unit::CM_S2),
            ("MM/SEC**2", Unit::MM_S2),
            ("RADIANS/SEC**2", Unit::RAD_S2),
            ("RAD/SEC**2", Unit::RAD_S2),
            ("R/(S**2)", Unit::RAD_S2),
            ("DEG/SEC**2", Unit::DEG_S2),
            ("DEGREES/SEC**2", Unit::DEG_S2),
        ];
        for (text, unit) in cases {
            assert_eq!(Unit::parse(text), Some(unit), "{text}");
        }
        for text in ["", "RADIANS/SEC", "NEWTONS", "G/S", "M/SEC"] {
            assert_eq!(Unit::parse(text), None, "{text}");
        }
        assert_eq!(Unit::G.convert(2.0), 2.0 * G);
        assert_eq!(Unit::M_S2.convert(9.80665), 9.80665 / 0.0254);
        assert_eq!(Unit::DEG_S2.convert(180.0), std::f64::consts::PI);
        assert_eq!(Unit::IN_S2.convert(0.1).to_bits(), 0.1f64.to_bits());
    }

    fn uds_file(y: &[f64], nfp: i32, del: f32, yunits: &str) -> UdsFile {
        let mut f = UdsFile::default();
        f.header.filever = "UDS-1992".into();
        f.header.nchan = 1;
        f.header.fileform = "Y".into();
        f.header.numform = NumForm::Ieee;
        f.curve.chanform = "Y".into();
        f.curve.yunits = yunits.into();
        f.curve.xunits = "SECONDS".into();
        f.curve.nfp = nfp;
        f.curve.nlp = nfp + y.len() as i32 - 1;
        f.curve.del = del;
        f.curve.sclfac = 1.0;
        f.y = y.to_vec();
        f
    }

    fn uds_bytes(y: &[f64], nfp: i32, del: f32, yunits: &str) -> Vec<u8> {
        write_uds(&uds_file(y, nfp, del, yunits)).unwrap()
    }

    #[test]
    fn detects_and_reads_uds() {
        let b = uds_bytes(&[1.0, 2.0, 3.5], -2, 1e-4, "G'S");
        let c = read_channel(&b[..], "a.uds").unwrap();
        assert_eq!(c.values, vec![1.0, 2.0, 3.5]);
        assert_eq!(c.dt, Some(0.0001));
        assert_eq!(c.t0, Some(-0.0002));
        assert_eq!(c.first_index, Some(-2));
        assert_eq!(c.units.as_deref(), Some("G'S"));
        let lin = c
            .values_in("--qdotx", Quantity::Linear, Unit::IN_S2, false, 1.0)
            .unwrap();
        assert_eq!(lin, vec![G, 2.0 * G, 3.5 * G]);
        let e = c
            .values_in("--gdotx", Quantity::Angular, Unit::RAD_S2, false, 1.0)
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "--gdotx: a.uds: YUNITS \"G'S\" is a linear acceleration (in/s^2), but --gdotx is \
             an angular acceleration (rad/s^2); give --ignore-yunits to take the values as they are"
        );
        // Section 5.4: linear head data taken as angular, times 1000.
        let ang = c
            .values_in("--gdotx", Quantity::Angular, Unit::RAD_S2, true, 1000.0)
            .unwrap();
        assert_eq!(ang, vec![1000.0, 2000.0, 3500.0]);
        let ascii = read_channel("1 2\n".as_bytes(), "a.txt").unwrap();
        assert!(!ascii.is_uds());
        assert_eq!(ascii.values, vec![1.0, 2.0]);
    }

    #[test]
    fn uds_channels_that_cannot_be_used() {
        let name = "x.uds";
        let mut f = uds_file(&[1.0], 0, 1e-4, "FURLONGS");
        let c = uds_channel(f.clone(), name).unwrap();
        assert!(c
            .values_in("--qdotx", Quantity::Linear, Unit::G, false, 1.0)
            .unwrap_err()
            .to_string()
            .starts_with("x.uds: YUNITS \"FURLONGS\" is not a unit"));
        assert_eq!(
            c.values_in("--qdotx", Quantity::Linear, Unit::G, true, 1.0)
                .unwrap(),
            vec![G]
        );
        f.curve.sclfac = 2.5;
        assert_eq!(
            uds_channel(f.clone(), name).unwrap_err().to_string(),
            "x.uds: SCLFAC \"2.5\": scaled data are not supported (1.0 means unscaled)"
        );
        f.curve.sclfac = 1.0;
        f.curve.xunits = "MSEC".into();
        assert!(uds_channel(f.clone(), name)
            .unwrap_err()
            .to_string()
            .starts_with("x.uds: XUNITS \"MSEC\""));
        // A truncated UDS file is the UDS reader's error.
        let b = uds_bytes(&[1.0], 0, 1e-4, "G'S");
        let e = read_channel(&b[..700], name).unwrap_err();
        assert!(e.to_string().starts_with("x.uds: truncated"), "{e}");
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
    fn decimal_times() {
        assert_eq!(decimal_time(3, 0.0001), 0.0003);
        assert_eq!(decimal_time(-100, 0.0001), -0.01);
        assert_eq!(decimal_time(3, 0.1), 0.3);
        assert_eq!(decimal_time(0, 0.1), 0.0);
        assert_eq!(decimal_time(7, 2.5e-5), 1.75e-4);
        assert_eq!(decimal_time(10, 10.0), 100.0);
        for k in 0..5000i64 {
            assert_eq!(decimal_time(k, 0.001), k as f64 / 1000.0);
        }
        // Beyond the fast path: the string route rounds once too.
        assert_eq!(decimal_time(1 << 50, 0.001), (1u64 << 50) as f64 / 1000.0);
    }

    fn ch(values: usize, uds: Option<(f64, i64)>) -> Channel {
        Channel {
            name: format!("f{values}"),
            values: vec![0.0; values],
            dt: uds.map(|u| u.0),
            t0: uds.map(|u| decimal_time(u.1, u.0)),
            first_index: uds.map(|u| u.1),
            units: uds.map(|_| "G'S".into()),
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
            "the channels differ in length: --qdotx (f10): 10, --gdotz (f9): 9; give --samples N \
             to use the first N of each"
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
            "--samples 10: --gdotz: f9 has only 9 samples"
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
        assert_eq!(
            (tb.dt, tb.first_index, tb.time(0), tb.time(1)),
            (0.0001, -5, -0.0005, -0.0003)
        );
        assert!(time_base(&[("--qdotx", &u)], Some(0.0001), None, 1).is_ok());
        assert_eq!(
            time_base(&[("--qdotx", &u)], Some(0.001), None, 1)
                .unwrap_err()
                .to_string(),
            "--dt 0.001 s disagrees with --qdotx: f10: DEL 0.0001 s"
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

        #[test]
        fn ascii_round_trips_bit_identical(xs in prop::collection::vec(
            any::<u64>().prop_map(f64::from_bits).prop_filter("finite", |v| v.is_finite()), 1..40),
            per_line in 1usize..7) {
            let text: String = xs.chunks(per_line)
                .map(|c| c.iter().map(|&x| crate::numbers::fmt_f64(x)).collect::<Vec<_>>().join(" ") + "\n")
                .collect();
            let back = ascii(&text).unwrap();
            prop_assert_eq!(back.len(), xs.len());
            for (a, b) in back.iter().zip(&xs) {
                prop_assert_eq!(a.to_bits(), b.to_bits());
            }
        }
    }
}

/// A channel argument: `FILE`, or `FILE:COL` for one column (`ax`, `ay`,
/// `az`, ...) of a 7-column experimental file (nap9's `--a0x lab.txt:ax`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ChannelSpec<'a> {
    /// The file (`-` for stdin).
    pub path: &'a str,
    /// Index into the 7-column row `t ax ay az wdotx wdoty wdotz`.
    pub column: Option<usize>,
}

impl<'a> ChannelSpec<'a> {
    /// Splits `FILE:COL` when COL is a 7-column name; anything else is a
    /// path (a path may hold colons).
    pub fn parse(text: &'a str) -> ChannelSpec<'a> {
        if let Some((path, col)) = text.rsplit_once(':') {
            if let Some(i) = EXPERIMENTAL_NAMES.iter().position(|n| *n == col) {
                return ChannelSpec {
                    path,
                    column: Some(i),
                };
            }
        }
        ChannelSpec {
            path: text,
            column: None,
        }
    }
}

/// Whether the first data line of an ASCII file holds seven fields: a
/// 7-column experimental file, which read as a channel would be flattened
/// into one long channel.
pub fn looks_seven_column(bytes: &[u8]) -> bool {
    if bytes.starts_with(UDS_TAG) {
        return false;
    }
    let text = String::from_utf8_lossy(&bytes[..bytes.len().min(1 << 16)]);
    text.lines()
        .find(|l| !is_comment_or_blank(l))
        .is_some_and(|l| tokens(l).count() == EXPERIMENTAL_NAMES.len())
}

/// Column `column` (1, 2 or 3: ax, ay, az, in/s^2) of a 7-column file as a
/// channel, with the file's t column.
pub fn read_seven_column(
    bytes: &[u8],
    name: &str,
    column: usize,
) -> Result<(Channel, Vec<f64>), ChannelError> {
    if !(1..=3).contains(&column) {
        return Err(ChannelError::NotLinearColumn {
            name: name.to_string(),
            column: EXPERIMENTAL_NAMES[column.min(EXPERIMENTAL_NAMES.len() - 1)],
        });
    }
    let rows =
        ExperimentalReader::new(bytes, name, 1.0).collect::<Result<Vec<(f64, Vec6)>, _>>()?;
    if rows.is_empty() {
        return Err(ChannelError::NoSamples {
            name: name.to_string(),
        });
    }
    // Rows are `[wdotx wdoty wdotz ax ay az]`: ax is slot 3.
    let channel = Channel {
        name: format!("{name}:{}", EXPERIMENTAL_NAMES[column]),
        values: rows.iter().map(|(_, x)| x[2 + column]).collect(),
        dt: None,
        t0: None,
        first_index: None,
        units: None,
    };
    Ok((channel, rows.iter().map(|(t, _)| *t).collect()))
}

#[cfg(test)]
mod seven_column_tests {
    use super::*;

    #[test]
    fn a_spec_names_a_column_only_with_a_known_suffix() {
        assert_eq!(
            ChannelSpec::parse("lab.txt:ay"),
            ChannelSpec {
                path: "lab.txt",
                column: Some(2)
            }
        );
        assert_eq!(
            ChannelSpec::parse("C:dir:file.txt"),
            ChannelSpec {
                path: "C:dir:file.txt",
                column: None
            }
        );
    }

    #[test]
    fn a_column_of_a_7_column_file_reads_with_its_times() {
        let text = b"# t ax ay az wdotx wdoty wdotz\n0 1 2 3 4 5 6\n0.5 7 8 9 10 11 12\n";
        assert!(looks_seven_column(text));
        let (c, t) = read_seven_column(text, "s.txt", 2).unwrap();
        assert_eq!(c.values, vec![2.0, 8.0]);
        assert_eq!(t, vec![0.0, 0.5]);
        assert_eq!(c.name, "s.txt:ay");
        let e = read_seven_column(text, "s.txt", 4).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("s.txt:wdotx: an accelerometer channel"),
            "{e}"
        );
        let e = read_seven_column(b"# nothing\n", "e.txt", 1).unwrap_err();
        assert_eq!(e.to_string(), "e.txt: no samples");
        assert!(!looks_seven_column(b"1 2 3\n4 5 6\n"));
    }
}
