//! Records read from nap's files, column by column, for drawing.
//!
//! One way in for every file napplot draws: [`read_record`] asks
//! [`nap_io::detect()`] what the file is and hands it to nap-io's reader of
//! that kind, keeping only the parameters asked for:
//!
//! * a **trace** (naplab's and napfld's output, csv or the report's NAPLABG
//!   layout; docs/FORMATS.md "Trace file"): the 15 parameters of the report's
//!   Table 1 after the time, `wx wy wz` in rad/s, `rx ry rz qdotx qdoty
//!   qdotz` in g (the file's unit), `wdotx ... gdotz` in rad/s²; a csv
//!   trace with bands (`napfld --covariance`'s, [`nap_io::bands`]) also
//!   gives each of `wx ... wdotz` its standard deviation ([`Param::sd`]);
//! * a **7-column** experimental file (expfile's output): `ax ay az` in g
//!   (the file's in/s² divided by g = 386.089 in/s², so that they overlay a
//!   trace's linear columns on one axis), `wdotx wdoty wdotz` in rad/s²;
//! * a **channel** (one signal per file): whatever
//!   [`nap_io::channels::read_channel`] reads (ASCII lists and UDS-1992
//!   files today; ISO-MME channels and logger CSV columns as nap-io learns
//!   them), as one parameter `value`. A stated unit of acceleration is
//!   converted to g or rad/s²; any other stated unit is kept as written; an
//!   ASCII list has no unit and no time, so the caller gives its interval.
//!
//! Bad input never gets as far as a picture: an empty record, a value that
//! is not a finite number, a parameter the file does not have (the message
//! lists the ones it has) are [`FigureError`]s naming the file, and the
//! line where the reader knows it.

use std::io::{BufRead, Read};
use std::path::Path;

use nap_core::constants::G;
use nap_core::decimal::UniformTimes;
use nap_io::bands::{sd_index, BandsReader, SD_NAMES};
use nap_io::channels::{read_channel, read_channel_path, uds_channel, Channel, Quantity, Timing};
use nap_io::detect::{detect, FileKind, HEAD_LEN};
use nap_io::experimental::{ExperimentalReader, EXPERIMENTAL_NAMES};
use nap_io::numbers::{fmt_f64, is_comment_or_blank};
use nap_io::output::{display_name, open_input};
use nap_io::trace::TRACE_NAMES;
use nap_io::uds::read_uds;
use nap_io::{ChannelError, FormatError, Unit};

use crate::error::FigureError;
use crate::six::{UNIT_ANGULAR_ACC, UNIT_ANGULAR_VEL, UNIT_G};

/// The name of a channel's one parameter.
pub const CHANNEL_PARAM: &str = "value";

/// Names of the three kinds of quantity, as the y axis reads them.
const LINEAR: &str = "Linear acceleration";
const ANGULAR_ACC: &str = "Angular acceleration";
const ANGULAR_VEL: &str = "Angular velocity";
/// A channel whose unit is not one of acceleration.
const VALUE: &str = "Value";

/// What kind of file a record came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RecordKind {
    /// A trace file (csv or report layout).
    Trace,
    /// A 7-column experimental file.
    SevenColumn,
    /// A channel file (one signal).
    Channel,
}

impl RecordKind {
    /// The kind in words, for messages: `a trace`.
    pub fn describe(self) -> &'static str {
        match self {
            RecordKind::Trace => "a trace",
            RecordKind::SevenColumn => "a 7-column file",
            RecordKind::Channel => "a channel",
        }
    }

    /// The parameters a record of this kind has, in file order.
    pub fn params(self) -> &'static [&'static str] {
        match self {
            RecordKind::Trace => &TRACE_NAMES[1..],
            RecordKind::SevenColumn => &EXPERIMENTAL_NAMES[1..],
            RecordKind::Channel => &[CHANNEL_PARAM],
        }
    }
}

/// The quantity (as the y axis names it) and the unit of a trace's or a
/// 7-column file's parameter, as drawn.
pub fn quantity_of(name: &str) -> Option<(&'static str, &'static str)> {
    Some(match name {
        "wx" | "wy" | "wz" => (ANGULAR_VEL, UNIT_ANGULAR_VEL),
        "rx" | "ry" | "rz" | "qdotx" | "qdoty" | "qdotz" | "ax" | "ay" | "az" => (LINEAR, UNIT_G),
        "wdotx" | "wdoty" | "wdotz" | "gdotx" | "gdoty" | "gdotz" => {
            (ANGULAR_ACC, UNIT_ANGULAR_ACC)
        }
        _ => return None,
    })
}

/// One parameter of a record: its values at the record's times.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// Its name (`gdoty`, or [`CHANNEL_PARAM`]).
    pub name: String,
    /// The quantity, as the y axis names it (`Angular acceleration`).
    pub quantity: String,
    /// The unit the values are in (`rad/s²`; empty when unknown).
    pub unit: String,
    /// One value per time.
    pub values: Vec<f64>,
    /// The standard deviation of each value, in the values' unit, when the
    /// file has it (a trace with bands); none otherwise.
    pub sd: Option<Vec<f64>>,
}

/// A record read for drawing: its times and the parameters asked for.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Display name of the file (`<stdin>` for `-`).
    pub name: String,
    /// A title from the file's header: the name, with what the header says
    /// of the run (a report-layout trace's STIME, DTIME, FTIME and arm; a
    /// UDS file's TITLE and curve description).
    pub title: String,
    /// The kind of file.
    pub kind: RecordKind,
    /// Sample times in s, increasing.
    pub times: Vec<f64>,
    /// The parameters asked for, in the order asked.
    pub params: Vec<Param>,
}

impl Record {
    /// The parameter called `name`.
    pub fn param(&self, name: &str) -> Option<&Param> {
        self.params.iter().find(|p| p.name == name)
    }
}

/// How to read records whose files leave something unsaid.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ReadOptions {
    /// The sample interval (s) of a channel whose file states none (an
    /// ASCII list); its first sample is at t = 0.
    pub interval: Option<f64>,
}

/// The canonical (lower-case) name of parameter `asked` of a `kind`
/// record, or an error that lists the valid ones.
pub fn check_param(name: &str, kind: RecordKind, asked: &str) -> Result<String, FigureError> {
    let lower = asked.trim().to_ascii_lowercase();
    if kind.params().contains(&lower.as_str()) {
        Ok(lower)
    } else {
        Err(FigureError::UnknownParam {
            name: name.to_string(),
            param: asked.to_string(),
            kind: kind.describe(),
            valid: kind.params().join(" "),
        })
    }
}

/// Data lines [`detect`] may look at: an error-term file is told from an
/// ASCII channel by its second.
const HEAD_DATA_LINES: usize = 2;

/// Reads the first bytes of `r` up to and including its second data line
/// (with the comments and blank lines before), at most [`HEAD_LEN`]: what
/// [`detect`] looks at. The caller reads on with `head.chain(r)`.
fn read_head(r: &mut impl BufRead) -> std::io::Result<Vec<u8>> {
    let mut head = Vec::with_capacity(256);
    let mut data = 0;
    loop {
        let start = head.len();
        let room = (HEAD_LEN - start) as u64;
        let n = r.by_ref().take(room).read_until(b'\n', &mut head)?;
        if !is_comment_or_blank(&String::from_utf8_lossy(&head[start..])) {
            data += 1;
        }
        if n == 0 || head.len() >= HEAD_LEN || data == HEAD_DATA_LINES {
            return Ok(head);
        }
    }
}

/// Reads the record at `path` (`-` is stdin), keeping the parameters
/// `params` (names of [`RecordKind::params`], any case; a channel's one
/// signal is kept whatever is asked).
pub fn read_record(
    path: &str,
    params: &[&str],
    options: ReadOptions,
) -> Result<Record, FigureError> {
    let name = display_name(path, true);
    // A path that is no plain file (a test folder, `TEST.mme:CODE`) can only
    // be a channel: nap-io's channel reader says what it makes of it.
    if path != "-" && !Path::new(path).is_file() {
        let channel = read_channel_path(path)?;
        return channel_record(channel, name.clone(), name, options);
    }
    let mut r = open_input(path).map_err(|error| FigureError::Open {
        name: name.clone(),
        error,
    })?;
    let head = read_head(&mut r).map_err(|e| FormatError::io(&name, e))?;
    match detect(&head) {
        FileKind::Trace(_) => read_trace(head.as_slice().chain(r), &name, params),
        FileKind::SevenColumn => read_seven(head.as_slice().chain(r), &name, params),
        FileKind::Uds => {
            let mut bytes = head;
            r.read_to_end(&mut bytes)
                .map_err(|e| FormatError::io(&name, e))?;
            let file = read_uds(&bytes, &name).map_err(ChannelError::from)?;
            let title = uds_title(&name, &file);
            let channel = uds_channel(file, &name)?;
            channel_record(channel, name, title, options)
        }
        FileKind::Empty => Err(FigureError::Empty {
            name,
            what: "nothing but blanks and comments",
        }),
        kind @ (FileKind::Coefficients | FileKind::ErrorTerms) => Err(FigureError::NotARecord {
            name,
            kind: kind.describe(),
        }),
        // Everything else is a channel of some format; nap-io's reader
        // tells them apart and says what is wrong with one it cannot read.
        _ => {
            let channel = read_channel(head.as_slice().chain(r), &name)?;
            channel_record(channel, name.clone(), name, options)
        }
    }
}

/// The columns `params` of a trace.
fn read_trace<R: BufRead>(r: R, name: &str, params: &[&str]) -> Result<Record, FigureError> {
    let mut trace = BandsReader::new(r, name)?;
    let title = match trace.report_header() {
        Some(h) => {
            let a = h.arms.0;
            let arms = if h.arms.is_equal() {
                fmt_f64(a[0])
            } else {
                format!("{} {} {}", fmt_f64(a[0]), fmt_f64(a[1]), fmt_f64(a[2]))
            };
            format!(
                "{name}: STIME {} s, DTIME {} s, FTIME {} s, R {arms} in",
                fmt_f64(h.stime),
                fmt_f64(h.dtime),
                fmt_f64(h.ftime)
            )
        }
        None => name.to_string(),
    };
    let mut columns = Vec::with_capacity(params.len());
    for p in params {
        let c = check_param(name, RecordKind::Trace, p)?;
        // TRACE_NAMES[0] is the time; check_param accepted a name after it.
        let i = TRACE_NAMES.iter().position(|n| *n == c).unwrap_or(0);
        // The sd column of this parameter, if the file has sds at all.
        let s = if trace.has_bands() {
            sd_index(&c)
        } else {
            None
        };
        columns.push((c, i, s));
    }
    let mut times = Vec::new();
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
    let mut sds: Vec<Option<Vec<f64>>> = columns
        .iter()
        .map(|(_, _, s)| s.map(|_| Vec::new()))
        .collect();
    let mut v = [0.0; 16];
    let mut sd = [0.0; SD_NAMES.len()];
    while trace.read_values(&mut v, &mut sd)? {
        times.push(v[0]);
        for ((out, out_sd), &(_, i, s)) in values.iter_mut().zip(&mut sds).zip(&columns) {
            out.push(v[i]);
            if let (Some(out_sd), Some(s)) = (out_sd, s) {
                out_sd.push(sd[s]);
            }
        }
    }
    if times.is_empty() {
        return Err(FigureError::Empty {
            name: name.to_string(),
            what: "the trace has a header but no samples",
        });
    }
    let params = columns
        .into_iter()
        .zip(values)
        .zip(sds)
        .map(|(((c, _, _), values), sd)| {
            let (quantity, unit) = quantity_of(&c).unwrap_or((VALUE, ""));
            Param {
                name: c,
                quantity: quantity.to_string(),
                unit: unit.to_string(),
                values,
                sd,
            }
        })
        .collect();
    Ok(Record {
        name: name.to_string(),
        title,
        kind: RecordKind::Trace,
        times,
        params,
    })
}

/// The columns `params` of a 7-column file, linear ones in g.
fn read_seven<R: BufRead>(r: R, name: &str, params: &[&str]) -> Result<Record, FigureError> {
    // The reader's six-vector is angular first: [wdotx wdoty wdotz ax ay az].
    const SLOT: [(&str, usize); 6] = [
        ("ax", 3),
        ("ay", 4),
        ("az", 5),
        ("wdotx", 0),
        ("wdoty", 1),
        ("wdotz", 2),
    ];
    let mut columns = Vec::with_capacity(params.len());
    for p in params {
        let c = check_param(name, RecordKind::SevenColumn, p)?;
        let slot = SLOT.iter().find(|s| s.0 == c).map_or(0, |s| s.1);
        columns.push((c, slot));
    }
    let mut times = Vec::new();
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
    for sample in ExperimentalReader::new(r, name, 1.0) {
        let (t, x) = sample?;
        times.push(t);
        for (out, &(_, slot)) in values.iter_mut().zip(&columns) {
            // Linear columns are in/s^2 in the file; drawn in g.
            out.push(if slot >= 3 { x[slot] / G } else { x[slot] });
        }
    }
    if times.is_empty() {
        return Err(FigureError::Empty {
            name: name.to_string(),
            what: "no samples",
        });
    }
    let params = columns
        .into_iter()
        .zip(values)
        .map(|((c, _), values)| {
            let (quantity, unit) = quantity_of(&c).unwrap_or((VALUE, ""));
            Param {
                name: c,
                quantity: quantity.to_string(),
                unit: unit.to_string(),
                values,
                sd: None,
            }
        })
        .collect();
    Ok(Record {
        name: name.to_string(),
        title: name.to_string(),
        kind: RecordKind::SevenColumn,
        times,
        params,
    })
}

/// A UDS file's title: its name, then the header's TITLE and the curve's
/// description (CURDSC, else SENATT), those that are not blank.
fn uds_title(name: &str, file: &nap_io::uds::UdsFile) -> String {
    let c = &file.curve;
    let curve = if c.curdsc.trim().is_empty() {
        c.senatt.trim()
    } else {
        c.curdsc.trim()
    };
    let parts: Vec<&str> = [file.header.title.trim(), curve]
        .into_iter()
        .filter(|s| !s.is_empty())
        .collect();
    if parts.is_empty() {
        name.to_string()
    } else {
        format!("{name}: {}", parts.join(", "))
    }
}

/// A channel as a record of one parameter.
fn channel_record(
    channel: Channel,
    name: String,
    title: String,
    options: ReadOptions,
) -> Result<Record, FigureError> {
    let n = channel.values.len();
    if n == 0 {
        return Err(FigureError::Empty {
            name,
            what: "no samples",
        });
    }
    let times = match &channel.timing {
        Timing::Uniform(u) => times_of(u, n),
        Timing::Column(t) => t.clone(),
        Timing::Unstated => match options.interval {
            Some(dt) => times_of(&UniformTimes::new(0.0, dt), n),
            None => return Err(FigureError::NoInterval { name }),
        },
    };
    // The unit the file states, converted to the toolchain's g or rad/s²
    // when it is one of acceleration; kept as written otherwise.
    let stated = channel.source.stated_unit().map(|(_, u)| u.to_string());
    let drawn = stated
        .as_deref()
        .and_then(Unit::parse_yunits)
        .and_then(|u| match u.quantity {
            Quantity::Linear => Some((u, LINEAR, UNIT_G, G)),
            Quantity::Angular => Some((u, ANGULAR_ACC, UNIT_ANGULAR_ACC, 1.0)),
            // Not an acceleration (an ISO-MME `AV` or time channel): drawn
            // as written, like any other unit.
            Quantity::AngularVelocity | Quantity::Time => None,
        });
    let (quantity, unit_text, values) = match (drawn, stated) {
        (Some((u, quantity, text, div)), _) => {
            let mut out = Vec::with_capacity(n);
            for (index, &v) in channel.values.iter().enumerate() {
                let x = u.to_toolchain(v) / div;
                if !x.is_finite() {
                    return Err(FigureError::NonFinite { name, index });
                }
                out.push(x);
            }
            (quantity, text.to_string(), out)
        }
        (None, Some(text)) => (VALUE, text, channel.values),
        (None, None) => (VALUE, String::new(), channel.values),
    };
    if let Some(index) = values.iter().position(|v| !v.is_finite()) {
        return Err(FigureError::NonFinite { name, index });
    }
    Ok(Record {
        name,
        title,
        kind: RecordKind::Channel,
        times,
        params: vec![Param {
            name: CHANNEL_PARAM.to_string(),
            quantity: quantity.to_string(),
            unit: unit_text,
            values,
            sd: None,
        }],
    })
}

/// The `n` times of a uniform time base, each by the decimal rule.
fn times_of(u: &UniformTimes, n: usize) -> Vec<f64> {
    (0..n as i64).map(|i| u.at(i)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_trace_and_seven_column_parameter_has_a_quantity() {
        for kind in [RecordKind::Trace, RecordKind::SevenColumn] {
            for p in kind.params() {
                assert!(quantity_of(p).is_some(), "{p}");
            }
        }
    }

    #[test]
    fn a_parameter_is_matched_in_any_case_and_a_wrong_one_lists_the_valid() {
        assert_eq!(
            check_param("a.csv", RecordKind::Trace, "GDOTY").unwrap(),
            "gdoty"
        );
        let e = check_param("a.csv", RecordKind::SevenColumn, "rx").unwrap_err();
        assert_eq!(
            e.to_string(),
            "a.csv: no parameter \"rx\" in a 7-column file; its parameters: ax ay az wdotx wdoty wdotz"
        );
    }

    #[test]
    fn the_head_reaches_the_first_data_line() {
        let text = b"# one\n# two\n\n0 1 2 3 4 5 6\n# three\n1 2 3 4 5 6 7\n2 3 4 5 6 7 8\n";
        let mut r = &text[..];
        let head = read_head(&mut r).unwrap();
        assert_eq!(
            head,
            b"# one\n# two\n\n0 1 2 3 4 5 6\n# three\n1 2 3 4 5 6 7\n"
        );
        assert_eq!(detect(&head), FileKind::SevenColumn);
        // An error-term file is known by its second data line.
        let text = b"* E\n0,.001,.1,1.5\n0,0,0,0,0,0,0\n";
        assert_eq!(
            detect(&read_head(&mut &text[..]).unwrap()),
            FileKind::ErrorTerms
        );
    }
}
